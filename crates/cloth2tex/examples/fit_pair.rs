//! Fits a built-in template to a front/back photo pair and writes the
//! whole output folder: the library's entry point in a few lines.
//!
//! `cargo run --release -p cloth2tex --example fit_pair -- FRONT BACK CATEGORY OUT [STEPS]`

use cloth2tex::{FitConfig, Garment, Options, Photo};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [front, back, category, out] = &args[..args.len().min(4)] else {
        return Err("usage: fit_pair FRONT BACK CATEGORY OUT [STEPS]".into());
    };
    let steps = args.get(4).map_or(Ok(FitConfig::default().steps), |s| s.parse())?;
    let template = cloth2tex::builtin_template(category)?;
    let options = Options { fit: FitConfig { steps, ..FitConfig::default() }, ..Options::default() };
    let garment = Garment::fit(&template, Photo::open(front), Photo::open(back), &options)?;
    garment.save(out)?;
    let r = garment.report();
    println!("{category}: silhouette IoU {:.3} / {:.3}, written to {out}", r.iou[0], r.iou[1]);
    Ok(())
}
