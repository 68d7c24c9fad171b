//! `cloth2tex eval`: the paper's comparison table (texture recovery x
//! inpainting, SSIM and PSNR against the ground truth) over a synthetic test
//! set from `cargo xtask gen-data`, and fit figures on real catalog pairs.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use clap::Args;
use cloth2tex_eval::{score, tps_texture, Scores, TpsView};
use cloth2tex_fit::texture::normal_map;
use cloth2tex_fit::View;
use cloth2tex_inpaint::blend::{residual_mask, WHOLE};
use cloth2tex_inpaint::dataset::load_normals;
use cloth2tex_inpaint::delight::delight;
use cloth2tex_inpaint::{inpaint, Coarse, Method};
use cloth2tex_synthetic::Scene;
use glam::Vec3;
use image::{imageops, GrayImage, RgbImage, Rgba, RgbaImage};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

use cloth2tex::html;
use cloth2tex::staging::staged;

/// Arguments of `cloth2tex eval`.
#[derive(Args)]
pub struct EvalArgs {
    /// A synthetic set from `cargo xtask gen-data` (its `manifest.jsonl`).
    #[arg(long)]
    data: PathBuf,
    /// Report folder: `report.md`, `report.json`, image grids.
    #[arg(long)]
    out: PathBuf,
    /// Texture recovery methods: `tps`, `phase1`.
    #[arg(long, value_delimiter = ',', default_value = "tps,phase1")]
    methods: Vec<String>,
    /// Inpainting methods, comma separated.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "none,ns,pix2pixhd")]
    inpaint: Vec<crate::inpaint_args::InpaintArg>,
    /// A Pix2PixHD model file (default: the shipped model, built in).
    #[arg(long, value_name = "FILE")]
    model: Option<PathBuf>,
    /// Blend Pix2PixHD's output with this residual-mask band instead of the
    /// model's: 0-256 (the paper's blend), or `whole` (every panel texel).
    #[arg(long, value_parser = parse_band)]
    band: Option<u32>,
    /// Also run each inpainting on the texture with its baked light taken
    /// out first (rows `METHOD+delight`; a model that delights does it
    /// itself and has no such row), and picture it per category
    /// (`delight_CATEGORY.png`: Phase I's texture | delit | truth).
    #[arg(long)]
    delight: bool,
    /// Also score the best any hole filling can do: the recovered texture
    /// with the truth in its holes (rows `truth-in-holes`, and
    /// `truth-in-holes+delight` with `--delight`).
    #[arg(long)]
    bounds: bool,
    /// Also fit the real pairs of this catalog folder (laid out as
    /// `<category>/<id>/{front,back}.jpg` + masks + landmarks) and report their fit figures.
    #[arg(long)]
    real: Option<PathBuf>,
}

/// One row of the table.
#[derive(Serialize, Clone)]
struct Row {
    recovery: String,
    inpainting: String,
    category: String,
    samples: usize,
    ssim: f64,
    psnr: f64,
    ssim_whole: f64,
    psnr_whole: f64,
    seconds: f64,
}

/// The scores of one sample under one (recovery, inpainting).
#[derive(Serialize)]
struct SampleRow {
    id: String,
    category: String,
    recovery: String,
    inpainting: String,
    ssim: f64,
    psnr: f64,
}

/// Sums of scores of one (recovery, inpainting, category).
#[derive(Default)]
struct Acc {
    n: usize,
    s: Scores,
    seconds: f64,
}

impl Acc {
    fn add(&mut self, s: &Scores, seconds: f64) {
        self.n += 1;
        self.s.ssim += s.ssim;
        self.s.psnr += s.psnr;
        self.s.ssim_whole += s.ssim_whole;
        self.s.psnr_whole += s.psnr_whole;
        self.seconds += seconds;
    }

    fn row(&self, recovery: &str, inpainting: &str, category: &str) -> Row {
        let n = self.n.max(1) as f64;
        Row {
            recovery: recovery.into(),
            inpainting: inpainting.into(),
            category: category.into(),
            samples: self.n,
            ssim: self.s.ssim / n,
            psnr: self.s.psnr / n,
            ssim_whole: self.s.ssim_whole / n,
            psnr_whole: self.s.psnr_whole / n,
            seconds: self.seconds / n,
        }
    }
}

fn load(path: &Path) -> Result<image::DynamicImage> {
    image::open(path).with_context(|| format!("{}: cannot read", path.display()))
}

/// The samples of a gen-data manifest that finished: (folder, manifest entry).
fn samples(data: &Path) -> Result<Vec<(PathBuf, serde_json::Value)>> {
    let list = cloth2tex_inpaint::dataset::samples(data).map_err(anyhow::Error::msg)?;
    Ok(list.into_iter().map(|s| (s.dir, s.entry)).collect())
}

/// A view of a sample for the TPS baseline: the photo (`SIDE.png` with
/// the mask in its alpha, or the studio look's `SIDE.jpg` and
/// `SIDE_mask.png`) and the landmarks Phase I was given.
fn sample_view(dir: &Path, side: &str) -> Result<View> {
    let noisy = dir.join(format!("{side}_landmarks_noisy.json"));
    let lm = if noisy.is_file() { noisy } else { dir.join(format!("{side}_landmarks.json")) };
    let jpeg = dir.join(format!("{side}.jpg"));
    let (photo, mask) = if jpeg.is_file() { (jpeg, Some(dir.join(format!("{side}_mask.png")))) } else { (dir.join(format!("{side}.png")), None) };
    Ok(View::load(&photo, mask.as_deref(), Some(&lm), &mut |_| {})?)
}

/// A recovered texture: method name, texture, observed mask, normals, seconds.
type Recovered = (String, RgbaImage, GrayImage, RgbImage, f64);

/// Recovered textures of one sample. TPS has no fitted surface: its normals
/// are the template's.
fn recover(dir: &Path, meta: &serde_json::Value, methods: &[String]) -> Result<Vec<Recovered>> {
    let mut out = Vec::new();
    for m in methods {
        match m.as_str() {
            "phase1" => {
                let tex = load(&dir.join("coarse.png"))?.to_rgba8();
                let observed = load(&dir.join("observed_mask.png"))?.to_luma8();
                let normals = load_normals(dir).map_err(anyhow::Error::msg)?;
                out.push((m.clone(), tex, observed, normals, meta["seconds"]["phase1"].as_f64().unwrap_or(0.0)));
            }
            "tps" => {
                let start = Instant::now();
                let category = meta["category"].as_str().context("meta has no category")?;
                let seed = meta["seed"].as_u64().context("meta has no seed")?;
                let scene = Scene::new(category, &[], Some(seed), 512)?;
                let (front, back) = (sample_view(dir, "front")?, sample_view(dir, "back")?);
                let (fv, bv) = (tps_view(&front), tps_view(&back));
                let size = load(&dir.join("fine.png"))?.width();
                let (tex, observed) = tps_texture(&scene.template, [&fv, &bv], size);
                let normals = normal_map(&scene.template.mesh, [Vec3::Z, Vec3::NEG_Z], size);
                out.push((m.clone(), tex, observed, normals, start.elapsed().as_secs_f64()));
            }
            other => bail!("unknown recovery method `{other}` (tps, phase1)"),
        }
    }
    Ok(out)
}

fn tps_view(v: &View) -> TpsView<'_> {
    TpsView { image: &v.image, mask: &v.mask, landmarks: &v.landmarks }
}

/// Side-by-side grid of textures with a white gap.
fn grid(tiles: &[RgbaImage]) -> RgbaImage {
    let (w, h) = (tiles.iter().map(|t| t.width()).max().unwrap_or(1), tiles.iter().map(|t| t.height()).max().unwrap_or(1));
    let mut out = RgbaImage::from_pixel((w + 8) * tiles.len() as u32, h, Rgba([255, 255, 255, 255]));
    for (i, t) in tiles.iter().enumerate() {
        imageops::overlay(&mut out, t, (i as u32 * (w + 8)) as i64, 0);
    }
    out
}

/// `texture` with the truth in its holes (the residual mask without a
/// band): the best any hole filling can do.
fn truth_in_holes(texture: &RgbaImage, truth: &RgbaImage, observed: &GrayImage, panels: &GrayImage) -> RgbaImage {
    let mut out = texture.clone();
    for ((p, t), m) in out.pixels_mut().zip(truth.pixels()).zip(residual_mask(observed, panels, 0).pixels()) {
        if m[0] > 127 {
            *p = Rgba([t[0], t[1], t[2], p[3]]);
        }
    }
    out
}

/// A band: `whole` or a width of 0-256 texels.
fn parse_band(s: &str) -> Result<u32, String> {
    match s {
        "whole" => Ok(WHOLE),
        n => n.parse().ok().filter(|b| *b <= 256).ok_or_else(|| format!("`{s}`: a band is `whole` or 0-256 texels")),
    }
}

/// Runs `cloth2tex eval`.
pub fn run(args: EvalArgs) -> Result<()> {
    let list = samples(&args.data)?;
    let methods = args.inpaint.iter().map(|n| n.method(args.model.as_deref())).collect::<Result<Vec<_>>>()?;
    let methods: Vec<Method> = methods
        .into_iter()
        .map(|m| match (m, args.band) {
            (Method::Pix2PixHd(model), Some(band)) => {
                let mut model = (*model).clone();
                model.band = band;
                Method::Pix2PixHd(Arc::new(model))
            }
            (m, _) => m,
        })
        .collect();
    let bar = ProgressBar::new(list.len() as u64)
        .with_style(ProgressStyle::with_template("{prefix:>8} [{bar:30}] {pos}/{len} {msg} ({eta})").expect("style").progress_chars("=> "))
        .with_prefix("eval");
    let mut acc: BTreeMap<(String, String, String), Acc> = BTreeMap::new();
    let mut grids: BTreeMap<String, RgbaImage> = BTreeMap::new();
    // With --delight: Phase I's texture, delit, and the truth, per category.
    let mut delight_grids: BTreeMap<String, RgbaImage> = BTreeMap::new();
    let mut per_sample = Vec::new();
    for (dir, meta) in &list {
        let category = meta["category"].as_str().unwrap_or("?").to_string();
        bar.set_message(category.clone());
        let truth = load(&dir.join("fine.png"))?.to_rgba8();
        let panels = load(&dir.join("uv_mask.png"))?.to_luma8();
        let mut shown = truth.clone();
        for (p, m) in shown.pixels_mut().zip(panels.pixels()) {
            p[3] = if m[0] > 127 { 255 } else { 0 };
        }
        let mut tiles = vec![shown];
        for (rec, tex, observed, normals, secs) in recover(dir, meta, &args.methods)? {
            let coarse = Coarse { texture: &tex, observed: &observed, panels: &panels, normals: &normals };
            let delit = args.delight.then(|| {
                let start = Instant::now();
                (delight(coarse).0, start.elapsed().as_secs_f64())
            });
            if let (Some((d, _)), "phase1") = (&delit, rec.as_str()) {
                delight_grids.entry(category.clone()).or_insert_with(|| grid(&[tex.clone(), d.clone(), tiles[0].clone()]));
            }
            let inputs: Vec<(&RgbaImage, &str, f64)> = std::iter::once((&tex, "", 0.0)).chain(delit.as_ref().map(|(t, s)| (t, "+delight", *s))).collect();
            // Scores one completed texture as row `name`.
            let mut record = |name: String, done: &RgbaImage, seconds: f64| {
                let s = score(done, &truth, &panels);
                per_sample.push(SampleRow {
                    id: meta["id"].as_str().unwrap_or("?").into(),
                    category: category.clone(),
                    recovery: rec.clone(),
                    inpainting: name.clone(),
                    ssim: s.ssim,
                    psnr: s.psnr,
                });
                for cat in [category.clone(), "all".to_string()] {
                    acc.entry((rec.clone(), name.clone(), cat)).or_default().add(&s, seconds);
                }
            };
            if args.bounds {
                for &(tex, suffix, seconds) in &inputs {
                    record(format!("truth-in-holes{suffix}"), &truth_in_holes(tex, &truth, &observed, &panels), secs + seconds);
                }
            }
            // A model that delights does it itself: it is not given delit textures.
            let runs = inputs.iter().flat_map(|i| methods.iter().map(move |m| (i, m))).filter(|((_, suffix, _), m)| suffix.is_empty() || !m.delights());
            for (&(tex, suffix, delight_seconds), m) in runs {
                let start = Instant::now();
                let done = inpaint(Coarse { texture: tex, ..coarse }, m);
                record(format!("{}{suffix}", m.name()), &done, secs + delight_seconds + start.elapsed().as_secs_f64());
                if (suffix.is_empty() && matches!(m, Method::None)) || std::ptr::eq(m, methods.last().expect("a method")) {
                    tiles.push(done);
                }
            }
        }
        grids.entry(category).or_insert_with(|| grid(&tiles));
        bar.inc(1);
    }
    bar.finish();
    let rows: Vec<Row> = acc.iter().map(|((r, i, c), a)| a.row(r, i, c)).collect();
    let real = match &args.real {
        Some(root) => Some(crate::bench::real_pairs(root)?),
        None => None,
    };
    staged(&args.out, |dir| -> Result<()> {
        for (cat, g) in &grids {
            g.save(dir.join(format!("grid_{cat}.png")))?;
        }
        for (cat, g) in &delight_grids {
            g.save(dir.join(format!("delight_{cat}.png")))?;
        }
        let doc = serde_json::json!({"data": args.data, "rows": rows, "real": real, "samples": per_sample});
        std::fs::write(dir.join("report.json"), serde_json::to_string_pretty(&doc)?)?;
        let md = markdown(&rows, real.as_ref(), list.len());
        std::fs::write(dir.join("report.md"), &md)?;
        std::fs::write(dir.join("report.html"), report_page(&md, grids.keys()))?;
        Ok(())
    })?;
    print!("{}", markdown(&rows, real.as_ref(), list.len()));
    println!("wrote {}", args.out.display());
    Ok(())
}

/// The report as Markdown: the overall table in the paper's layout, then per category.
fn markdown(rows: &[Row], real: Option<&serde_json::Value>, n: usize) -> String {
    let mut s = format!("# cloth2tex evaluation\n\n{n} synthetic samples; SSIM and PSNR inside the UV panels (whole texture in brackets).\n\n");
    s += "| recovery | inpainting | SSIM | PSNR (dB) | seconds |\n| --- | --- | --- | --- | --- |\n";
    for r in rows.iter().filter(|r| r.category == "all") {
        s += &format!(
            "| {} | {} | {:.3} ({:.3}) | {:.2} ({:.2}) | {:.2} |\n",
            r.recovery, r.inpainting, r.ssim, r.ssim_whole, r.psnr, r.psnr_whole, r.seconds
        );
    }
    s += "\n## Per category\n\n| category | recovery | inpainting | samples | SSIM | PSNR (dB) |\n| --- | --- | --- | --- | --- | --- |\n";
    for r in rows.iter().filter(|r| r.category != "all") {
        s += &format!("| {} | {} | {} | {} | {:.3} | {:.2} |\n", r.category, r.recovery, r.inpainting, r.samples, r.ssim, r.psnr);
    }
    if let Some(real) = real {
        s += "\n## Real pairs (fit with their masks and landmarks)\n\n| pair | IoU front | IoU back | landmark error (px) | photo SSIM | photo PSNR (dB) |\n| --- | --- | --- | --- | --- | --- |\n";
        for p in real.as_array().into_iter().flatten() {
            s += &format!(
                "| {} | {:.3} | {:.3} | {} | {:.3} | {:.2} |\n",
                p["pair"].as_str().unwrap_or(""),
                p["iou"][0].as_f64().unwrap_or(0.0),
                p["iou"][1].as_f64().unwrap_or(0.0),
                p["landmark_error_px"][0].as_f64().map_or("-".into(), |v| format!("{v:.1}")),
                mean2(&p["photo_ssim"]),
                mean2(&p["photo_psnr"])
            );
        }
    }
    s
}

/// `report.html`: the report's tables, then the grid of each category.
fn report_page<'a>(md: &str, categories: impl Iterator<Item = &'a String>) -> String {
    let mut page = html::open("cloth2tex evaluation", "") + &html::from_markdown(md) + "<h2>Grids</h2>\n";
    for cat in categories {
        page += &html::figure(&format!("grid_{cat}.png"), cat, None);
    }
    page + html::CLOSE
}

/// The mean of a two-element JSON array of numbers.
fn mean2(v: &serde_json::Value) -> f64 {
    (v[0].as_f64().unwrap_or(0.0) + v[1].as_f64().unwrap_or(0.0)) / 2.0
}
