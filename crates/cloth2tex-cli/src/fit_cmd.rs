//! `cloth2tex fit`: a front/back photo pair in, a textured 3D garment out.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Result};
use clap::Args;
use cloth2tex::staging::staged;
use cloth2tex::{Event, FitConfig, Garment, Options, Photo, Template};
use cloth2tex_fit::{Optimizer, TextureMethod, TextureSize};
use cloth2tex_mesh::BuildOptions;
use cloth2tex_synthetic::{pattern_texture, Scene};
use indicatif::{ProgressBar, ProgressStyle};

use crate::drape_args::{summary, with_progress, DrapeArgs};
use crate::inpaint_args::InpaintArgs;
use crate::page_args::PageArgs;

/// Arguments of `cloth2tex fit`.
#[derive(Args)]
#[command(after_help = "Examples:
  cloth2tex fit --example tshirt --out out/example
  cloth2tex fit --front front.jpg --back back.jpg --category tshirt --out out/tshirt
  cloth2tex fit --pair both.jpg --category tshirt --out out/tshirt")]
pub struct FitArgs {
    /// Front photo (PNG, JPEG or WebP; RGBA alpha is used as the mask).
    #[arg(long, required_unless_present_any = ["example", "pair"])]
    front: Option<PathBuf>,
    /// Back photo.
    #[arg(long, required_unless_present_any = ["example", "pair"])]
    back: Option<PathBuf>,
    /// One image with the front and the back side by side (front on the
    /// left) or one above the other (front on top): cut in two where the
    /// garments part, each cropped around its garment; masks come from
    /// alpha or segmentation, landmarks from the fit.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["front", "back", "front_mask", "back_mask", "front_landmarks", "back_landmarks", "example"])]
    pair: Option<PathBuf>,
    /// With --pair: the back is the left (or top) one.
    #[arg(long, requires = "pair")]
    back_left: bool,
    /// Garment category (see `templates list`), or `auto`: the built-in
    /// template that explains the photos best (its score and every other's
    /// go into report.json; a close call between unlike ones asks for review).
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
    /// Side of the recovered texture: pixels (16-4096), or `auto`: enough
    /// texels for every garment pixel of the photos (512-2048).
    #[arg(long, default_value_t = TextureSize::Auto)]
    texture_size: TextureSize,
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
    #[arg(long, default_value = "regional", value_parser = crate::optimizer_arg::parser())]
    optimizer: Optimizer,
    /// Fit each photo as it is, even where its garment leans: by default a
    /// garment leaning 2-15 degrees is turned upright first.
    #[arg(long)]
    keep_tilt: bool,
    /// Phase II: inpainting.
    #[command(flatten)]
    inpaint: InpaintArgs,
    /// Also drape the garment on this body (as `cloth2tex drape --body`),
    /// into the folder's `tryon/`.
    #[arg(long, value_name = "BODY")]
    drape: Option<String>,
    /// With --drape: the body and the garment's size.
    #[command(flatten)]
    drape_args: DrapeArgs,
    /// The HTML page.
    #[command(flatten)]
    page: PageArgs,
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
    let fit = FitConfig { steps: args.steps, texture_size: args.texture_size, texture, optimizer: args.optimizer, level: !args.keep_tilt, ..Default::default() };
    fit.check()?;
    let options = Options { fit, inpaint: args.inpaint.inpaint()? };
    // The body and the cut are checked before the fit's seconds are spent.
    let drape = match &args.drape {
        Some(_) if args.template.is_some() => {
            bail!("--drape drapes built-in categories only (their sewing patterns give the cloth its rest state), not --template")
        }
        Some(spec) => Some((args.drape_args.body(spec)?, args.drape_args.options()?)),
        None if args.drape_args != DrapeArgs::default() => bail!("the body and garment-size flags go with --drape BODY"),
        None => None,
    };
    let start = Instant::now();
    let show = Show { bars: !args.quiet, warnings: true };
    let (name, garment) = staged(&args.out, |dir| -> Result<(String, Garment)> {
        let (template, photos) = match &args.example {
            Some(name) => {
                let inputs = dir.join("inputs");
                std::fs::create_dir_all(&inputs)?;
                Scene::new(name, &[], Some(args.seed), 512)?.write_pair(&inputs, &pattern_texture(512, args.seed))?;
                let p = |side: &str| Photo::open(inputs.join(format!("{side}.png"))).with_landmarks_file(inputs.join(format!("{side}_landmarks.json")));
                (Some(cloth2tex::builtin_template(name)?), [p("front"), p("back")])
            }
            None => {
                let template = load_template(args.category.as_deref(), args.template.as_deref(), args.template_landmarks.as_deref())?;
                let photos = match &args.pair {
                    Some(pair) => cloth2tex::photos_side_by_side(pair, args.back_left)?,
                    None => {
                        let need = |p: &Option<PathBuf>, what: &str| p.clone().ok_or_else(|| anyhow::anyhow!("no {what} photo given"));
                        let front = Photo::open(need(&args.front, "front")?).with_files(args.front_mask.as_deref(), args.front_landmarks.as_deref());
                        let back = Photo::open(need(&args.back, "back")?).with_files(args.back_mask.as_deref(), args.back_landmarks.as_deref());
                        [front, back]
                    }
                };
                (template, photos)
            }
        };
        let mut garment = fit_with_progress(template.as_ref(), &photos, &options, show)?;
        garment.page = args.page.page();
        garment.write_into(dir)?;
        if let Some((body, drape_options)) = &drape {
            let mut tryon = with_progress(args.quiet, |progress| garment.drape(body, drape_options, progress))?;
            tryon.page = args.page.page();
            let tryon_dir = dir.join("tryon");
            std::fs::create_dir_all(&tryon_dir)?;
            tryon.write_into(&tryon_dir)?;
            if !args.quiet {
                println!("{}", summary(&tryon));
            }
        }
        Ok((garment.name.clone(), garment))
    })?;
    if !args.quiet {
        let r = garment.report();
        println!(
            "fitted {name} in {:.1} s: IoU front {:.3}, back {:.3}; {:.0}% of the texture observed",
            start.elapsed().as_secs_f64(),
            r.iou[0],
            r.iou[1],
            100.0 * r.observed_fraction
        );
        println!("wrote {}", args.out.display());
    }
    Ok(())
}

/// The category that lets the photos choose the template.
pub const AUTO: &str = "auto";

/// A built-in template by category, or the user's own mesh with its
/// landmarks; none for the category [`AUTO`].
pub fn load_template(category: Option<&str>, obj: Option<&Path>, landmarks: Option<&Path>) -> Result<Option<Template>> {
    Ok(match (obj, landmarks, category) {
        (Some(obj), _, Some(c)) => bail!("give either the category `{c}` or the template {}, not both", obj.display()),
        (Some(obj), Some(lm), _) => Some(Template::from_obj(obj, lm, &BuildOptions::default())?),
        (None, _, Some(AUTO)) => None,
        (None, _, Some(c)) => Some(cloth2tex::builtin_template(c)?),
        _ => bail!("give a category (or `auto`), or a template mesh with its landmarks"),
    })
}

/// What a fit prints on the terminal.
#[derive(Clone, Copy)]
pub struct Show {
    /// Progress bars per stage.
    pub bars: bool,
    /// Warnings on stderr.
    pub warnings: bool,
}

/// Fits `template` to the front and back `photos` (Phase I and II), with a
/// progress bar per stage when `show.bars`.
pub fn fit_with_progress(template: Option<&Template>, photos: &[Photo; 2], options: &Options, show: Show) -> Result<Garment> {
    let mut bar: Option<ProgressBar> = None;
    let style = ProgressStyle::with_template("{prefix:>11} [{bar:30}] {pos}/{len} {msg}").expect("style").progress_chars("=> ");
    let mut events = |e| match e {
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
    };
    let garment = match template {
        Some(t) => Garment::fit_with_events(t, &photos[0], &photos[1], options, &mut events),
        None => Garment::fit_auto(&photos[0], &photos[1], options, &mut events),
    };
    if let Some(b) = bar.take() {
        b.finish();
    }
    Ok(garment?)
}
