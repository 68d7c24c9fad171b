//! `cloth2tex fit`: a front/back photo pair in, a textured 3D garment out.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use clap::Args;
use cloth2tex_fit::inputs::write_labelme;
use cloth2tex_fit::{Event, Fit, FitConfig, Fitter, Optimizer, TextureMethod, View};
use cloth2tex_mesh::{io, BuildOptions, Panel, Template};
use cloth2tex_raster::draw;
use cloth2tex_synthetic::{pattern_texture, Scene};
use image::{imageops, Rgba, RgbaImage};
use indicatif::{ProgressBar, ProgressStyle};

use crate::inpaint_args::{complete, InpaintArgs};
use crate::output::{save_png, staged};
use cloth2tex_inpaint::Method;

/// Arguments of `cloth2tex fit`.
#[derive(Args)]
pub struct FitArgs {
    /// Front photo (PNG or JPEG; RGBA alpha is used as the mask).
    #[arg(long, required_unless_present = "example")]
    front: Option<PathBuf>,
    /// Back photo.
    #[arg(long, required_unless_present = "example")]
    back: Option<PathBuf>,
    /// Garment category (see `templates list`).
    #[arg(long, required_unless_present_any = ["example", "template"])]
    category: Option<String>,
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
    /// Mask of the front photo (255 = garment); without it the photo's alpha
    /// is used, or else the garment is segmented automatically.
    #[arg(long)]
    front_mask: Option<PathBuf>,
    /// Mask of the back photo.
    #[arg(long)]
    back_mask: Option<PathBuf>,
    /// Landmarks of the front photo (labelme JSON); without them the
    /// landmarks are detected by the fit and written to DIR.
    #[arg(long)]
    front_landmarks: Option<PathBuf>,
    /// Landmarks of the back photo (labelme JSON).
    #[arg(long)]
    back_landmarks: Option<PathBuf>,
    /// Your own template mesh instead of a built-in category.
    #[arg(long, requires = "template_landmarks")]
    template: Option<PathBuf>,
    /// Landmark JSON of --template.
    #[arg(long)]
    template_landmarks: Option<PathBuf>,
    /// Side of the recovered texture (pixels, 16-4096).
    #[arg(long, default_value_t = 512)]
    texture_size: u32,
    /// Silhouette-matching steps (0-20000).
    #[arg(long, default_value_t = FitConfig::default().steps)]
    steps: usize,
    /// Texture recovery: `bake` (direct projection) or `optimize` (the
    /// paper's image-based optimisation, started from the baked texture).
    #[arg(long, value_enum, default_value_t = TextureArg::Bake)]
    texture_method: TextureArg,
    /// Adam steps of `--texture-method optimize` (0-20000).
    #[arg(long, default_value_t = 100)]
    texture_steps: usize,
    /// Seed (for `--example` renders; the fit itself is deterministic).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Fit a built-in example made on the fly: the category's template,
    /// posed and textured, rendered front and back.
    #[arg(long, value_name = "CATEGORY")]
    example: Option<String>,
    /// Optimiser of silhouette matching: `regional` (the balance), `adam`
    /// (tightest silhouettes on real photos) or `uniform` (least texture
    /// distortion).
    #[arg(long, default_value = "regional")]
    optimizer: Optimizer,
    /// Phase II: inpainting.
    #[command(flatten)]
    inpaint: InpaintArgs,
    /// No progress bars.
    #[arg(long)]
    quiet: bool,
}

/// Texture recovery methods on the command line.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum TextureArg {
    /// Direct projection.
    Bake,
    /// Image-based optimisation.
    Optimize,
}

/// Runs `cloth2tex fit`.
pub fn run(args: FitArgs) -> Result<()> {
    let texture = match args.texture_method {
        TextureArg::Bake => TextureMethod::Bake,
        TextureArg::Optimize => TextureMethod::Optimize(args.texture_steps),
    };
    let config = FitConfig { steps: args.steps, texture_size: args.texture_size, texture, optimizer: args.optimizer, ..Default::default() };
    config.check()?;
    let inpaint = args.inpaint.method()?;
    staged(&args.out, |dir| {
        let (template, paths) = match &args.example {
            Some(name) => {
                let inputs = dir.join("inputs");
                std::fs::create_dir_all(&inputs)?;
                Scene::new(name, &[], Some(args.seed), 512)?.write_pair(&inputs, &pattern_texture(512, args.seed))?;
                let base = Template::builtin(name, &BuildOptions::default())?;
                let p = |n: &str| Some(inputs.join(n));
                (base, [p("front.png"), p("back.png"), None, None, p("front_landmarks.json"), p("back_landmarks.json")])
            }
            None => {
                let template = load_template(args.category.as_deref(), args.template.as_deref(), args.template_landmarks.as_deref())?;
                let a = &args;
                (template, [a.front.clone(), a.back.clone(), a.front_mask.clone(), a.back_mask.clone(), a.front_landmarks.clone(), a.back_landmarks.clone()])
            }
        };
        let start = Instant::now();
        let fit = fit_into(dir, &template, &paths, &config, &inpaint, Show { bars: !args.quiet, warnings: true })?;
        if !args.quiet {
            let r = &fit.report;
            println!(
                "fitted {} in {:.1} s: IoU front {:.3}, back {:.3}; {:.0}% of the texture observed",
                template.name,
                start.elapsed().as_secs_f64(),
                r.iou[0],
                r.iou[1],
                100.0 * r.observed_fraction
            );
        }
        Ok(())
    })?;
    if !args.quiet {
        println!("wrote {}", args.out.display());
    }
    Ok(())
}

/// A built-in template by category, or the user's own mesh with its landmarks.
pub fn load_template(category: Option<&str>, obj: Option<&Path>, landmarks: Option<&Path>) -> Result<Template> {
    Ok(match (obj, landmarks, category) {
        (Some(obj), _, Some(c)) => bail!("give either the category `{c}` or the template {}, not both", obj.display()),
        (Some(obj), Some(lm), _) => Template::from_obj(obj, lm, &BuildOptions::default())?,
        (None, _, Some(c)) => Template::builtin(c, &BuildOptions::default())?,
        _ => bail!("give a category, or a template mesh with its landmarks"),
    })
}

/// Input files of a fit: front, back, front mask, back mask, front
/// landmarks, back landmarks (front and back required).
pub type InputPaths = [Option<PathBuf>; 6];

/// What a fit prints on the terminal.
#[derive(Clone, Copy)]
pub struct Show {
    /// Progress bars per stage.
    pub bars: bool,
    /// Warnings on stderr.
    pub warnings: bool,
}

/// Loads the inputs, fits `template` and writes every output into `dir`.
pub fn fit_into(dir: &Path, template: &Template, paths: &InputPaths, config: &FitConfig, inpaint: &Method, show: Show) -> Result<Fit> {
    let [front, back, front_mask, back_mask, front_lm, back_lm] = paths;
    config.check()?;
    // Warnings of reading the inputs go to the terminal and to report.json.
    let mut read_warnings = Vec::new();
    let mut warn = |m: String| {
        if show.warnings {
            eprintln!("warning: {m}")
        }
        read_warnings.push(m);
    };
    let need = |p: &Option<PathBuf>, what: &str| p.clone().with_context(|| format!("no {what} photo given"));
    let front = View::load(&need(front, "front")?, front_mask.as_deref(), front_lm.as_deref(), &mut warn)?;
    let back = View::load(&need(back, "back")?, back_mask.as_deref(), back_lm.as_deref(), &mut warn)?;
    let fitter = Fitter::new(config.clone());
    // The automatic masks the template explains best, also in the outputs.
    let [front, back] = fitter.best_masks(template, &front, &back);
    let mut fit = fit_with_progress(&fitter, template, &front, &back, show)?;
    fit.report.warnings.splice(0..0, read_warnings);
    let (done, seconds) = complete(&fit.texture, &fit.observed, inpaint);
    let coarse = std::mem::replace(&mut fit.texture, done);
    write_outputs(dir, &fit, &front, &back, Some(&Inpainted { coarse: &coarse, method: inpaint.name(), seconds }))?;
    Ok(fit)
}

/// Runs the fitter with a progress bar per stage (when `show.bars`).
pub fn fit_with_progress(fitter: &Fitter, template: &Template, front: &View, back: &View, show: Show) -> Result<Fit> {
    let mut bar: Option<ProgressBar> = None;
    let style = ProgressStyle::with_template("{prefix:>11} [{bar:30}] {pos}/{len} {msg}").expect("style").progress_chars("=> ");
    let fit = fitter.fit(template, front, back, &mut |e| match e {
        Event::Stage(name, total) => {
            if let Some(b) = bar.take() {
                b.finish();
            }
            if show.bars {
                let b = ProgressBar::new(total as u64).with_style(style.clone()).with_prefix(name);
                bar = Some(b);
            }
        }
        Event::Step(_, loss) => {
            if let Some(b) = &bar {
                // A stage may take more steps than announced (automatic
                // scaling trying stretches beyond its grid, or again in a
                // wider frame): the bar grows instead of overflowing.
                if b.length().is_some_and(|len| b.position() >= len) {
                    b.inc_length(1);
                }
                b.inc(1);
                b.set_message(format!("loss {loss:.4}"));
            }
        }
        Event::Warning(m) if show.warnings => eprintln!("warning: {m}"),
        Event::Warning(_) => {}
    });
    if let Some(b) = bar.take() {
        b.finish();
    }
    Ok(fit?)
}

/// What Phase II did to a fit's texture.
pub struct Inpainted<'a> {
    /// Phase I's texture, before inpainting.
    pub coarse: &'a RgbaImage,
    /// The inpainting method's name.
    pub method: &'static str,
    /// Seconds it took.
    pub seconds: f64,
}

/// Writes every output of a fit into `dir` (with `texture_coarse.png` and
/// the report's `inpainting` entry when the texture was inpainted).
pub fn write_outputs(dir: &Path, fit: &Fit, front: &View, back: &View, inpainted: Option<&Inpainted>) -> Result<()> {
    let save = |img: &dyn Fn(&Path) -> image::ImageResult<()>, name: &str| {
        let path = dir.join(name);
        img(&path).with_context(|| format!("{}: cannot write", path.display()))
    };
    let png = save_png(&fit.texture, &dir.join("texture.png"))?;
    save(&|p| fit.observed.save(p), "observed_mask.png")?;
    save(&|p| fit.renders[0].save(p), "front_render.png")?;
    save(&|p| fit.renders[1].save(p), "back_render.png")?;
    save(&|p| overlay(fit, front, back).save(p), "overlay.png")?;
    io::obj::write(&fit.mesh, dir, "garment", Some("texture.png"))?;
    io::glb::write(&dir.join("garment.glb"), &fit.mesh, &[], Some(&png))?;
    for (i, view) in [front, back].iter().enumerate() {
        let side = Panel::BOTH[i].name();
        save(&|p| view.mask.save(p), &format!("{side}_mask.png"))?;
        let name = view.source.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let path = dir.join(format!("{side}_landmarks.json"));
        write_labelme(&path, &fit.landmarks[i], &name, view.image.width(), view.image.height())
            .with_context(|| format!("{}: cannot write", path.display()))?;
    }
    let mut report = serde_json::to_value(&fit.report)?;
    if let Some(p) = inpainted {
        save(&|path| p.coarse.save(path), "texture_coarse.png")?;
        report["inpainting"] = serde_json::json!({"method": p.method, "seconds": p.seconds});
    }
    std::fs::write(dir.join("report.json"), serde_json::to_string_pretty(&report)?)?;
    Ok(())
}

/// The inputs side by side with the fitted outline (red) and landmarks
/// (given: green, fitted: red).
fn overlay(fit: &Fit, front: &View, back: &View) -> RgbaImage {
    let views = [front, back];
    let (w0, h) = (front.image.width(), front.image.height().max(back.image.height()));
    let mut out = RgbaImage::from_pixel(w0 + back.image.width(), h, Rgba([255, 255, 255, 255]));
    for (i, view) in views.iter().enumerate() {
        let x0 = if i == 0 { 0 } else { w0 };
        let mut panel = image::DynamicImage::ImageRgb8(view.image.clone()).to_rgba8();
        let alpha = &fit.renders[i];
        for y in 0..alpha.height() {
            for x in 0..alpha.width() {
                let inside = alpha.get_pixel(x, y)[3] > 127;
                let edge = [(1i64, 0i64), (0, 1), (-1, 0), (0, -1)].iter().any(|(dx, dy)| {
                    let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                    nx >= 0 && ny >= 0 && nx < alpha.width() as i64 && ny < alpha.height() as i64
                        && (alpha.get_pixel(nx as u32, ny as u32)[3] > 127) != inside
                });
                if edge {
                    panel.put_pixel(x, y, Rgba([230, 20, 30, 255]));
                }
            }
        }
        for p in view.landmarks.values() {
            draw::disk(&mut panel, *p, 4.0, Rgba([20, 170, 60, 255]));
        }
        for p in fit.landmarks[i].values() {
            draw::disk(&mut panel, *p, 2.5, Rgba([230, 20, 30, 255]));
        }
        imageops::overlay(&mut out, &panel, x0 as i64, 0);
    }
    out
}
