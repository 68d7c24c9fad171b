//! `cloth2tex render`: a template with a texture, rendered like a catalog photo pair.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;

use cloth2tex_synthetic::{Scene, StudioLook};

use cloth2tex::staging::staged;

/// Arguments of `cloth2tex render`.
#[derive(Args)]
pub struct RenderArgs {
    /// Built-in template (category).
    #[arg(long)]
    template: String,
    /// UV texture (PNG or JPEG).
    #[arg(long)]
    texture: PathBuf,
    /// Blendshape weight, as NAME=W with W in -1..=1 (repeatable).
    #[arg(long = "blendshape", value_parser = parse_weight)]
    blendshapes: Vec<(String, f32)>,
    /// Sample blendshape weights in [0.1, 1] and shape parameters within their ranges from this seed.
    #[arg(long)]
    random_pose: Option<u64>,
    /// Image side (pixels, 16-8192).
    #[arg(long, default_value_t = 512, value_parser = clap::value_parser!(u32).range(16..=8192))]
    size: u32,
    /// Render in the studio look drawn from this seed (lights with soft
    /// shadows, wrinkles, camera jitter, for 30% of the seeds a pose
    /// whose sleeves cross the body, and for 40% a hood fallen back, which
    /// override those `--blendshape` weights; the images stay PNG, the
    /// look is added to `cameras.json`).
    #[arg(long)]
    studio: Option<u64>,
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
}

fn parse_weight(s: &str) -> Result<(String, f32), String> {
    let (name, w) = s.split_once('=').ok_or_else(|| format!("`{s}`: expected NAME=WEIGHT"))?;
    let w: f32 = w.parse().map_err(|_| format!("`{s}`: the weight is not a number"))?;
    if !(-1.0..=1.0).contains(&w) {
        return Err(format!("`{s}`: a blendshape weight lies in -1..=1"));
    }
    Ok((name.to_string(), w))
}

/// Runs `cloth2tex render`.
pub fn run(args: RenderArgs) -> Result<()> {
    let tex = image::open(&args.texture)
        .with_context(|| format!("{}: not a readable image", args.texture.display()))?
        .to_rgba8();
    let scene = match args.studio {
        Some(seed) => Scene::new_in_studio(&args.template, &args.blendshapes, args.random_pose, args.size, &StudioLook::draw(seed))?,
        None => Scene::new(&args.template, &args.blendshapes, args.random_pose, args.size)?,
    };
    staged(&args.out, |dir| scene.write_pair(dir, &tex))?;
    println!("rendered {} to {}", args.template, args.out.display());
    Ok(())
}
