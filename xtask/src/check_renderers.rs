//! `cargo xtask check-renderers`: Blender and the built-in renderer agree on
//! the same textured template variant (cameras and conventions match).

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use cloth2tex_mesh::Panel;
use cloth2tex_synthetic::{pattern_texture, Scene, StudioLook};

use crate::gen_data::Look;
use crate::python::render_blender;

/// Arguments of `cargo xtask check-renderers`.
#[derive(clap::Args)]
pub struct CheckArgs {
    /// Work folder (kept, for looking at the renders).
    #[arg(long)]
    out: PathBuf,
    /// Template.
    #[arg(long, default_value = "tshirt")]
    template: String,
    /// Seed of the variant and its texture.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Cycles samples per pixel (1-4096; default 8 for `flat`, 64 for `studio`).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=4096))]
    samples: Option<u32>,
    /// The look to compare (`studio`: the variant's studio look, seeded too).
    #[arg(long, value_enum, default_value_t = Look::Flat)]
    look: Look,
}

/// Smallest silhouette IoU accepted.
const MIN_IOU: f32 = 0.99;
/// Largest mean absolute colour difference accepted (0-255, inside both
/// silhouettes): emission only.
const MAX_DIFF: f32 = 3.0;
/// The same for the studio look: the built-in renderer's shadow maps and
/// unshadowed ambient light against Cycles' sampled suns and world.
const MAX_DIFF_STUDIO: f32 = 6.0;

/// Runs the check; fails when a view is out of tolerance.
pub fn run(args: CheckArgs) -> Result<()> {
    let scene = Scene::new(&args.template, &[], Some(args.seed), 512)?;
    let (scene, max_diff, samples) = match args.look {
        Look::Flat => (scene, MAX_DIFF, args.samples.unwrap_or(8)),
        Look::Studio => (scene.in_studio(&StudioLook::draw(args.seed)), MAX_DIFF_STUDIO, args.samples.unwrap_or(64)),
    };
    std::fs::create_dir_all(args.out.join("blender")).with_context(|| format!("{}: cannot create", args.out.display()))?;
    let texture = pattern_texture(512, args.seed);
    scene.write_pair(&args.out, &texture)?;
    render_blender(&args.out, &args.out.join("texture.png"), &args.out.join("blender"), samples)?;
    let mut bad = Vec::new();
    for panel in Panel::BOTH {
        let name = format!("{}.png", panel.name());
        let ours = image::open(args.out.join(&name))?.to_rgba8();
        let theirs = image::open(args.out.join("blender").join(&name)).with_context(|| format!("Blender's {name}"))?.to_rgba8();
        if ours.dimensions() != theirs.dimensions() {
            bail!("{name}: built-in {:?} vs Blender {:?}", ours.dimensions(), theirs.dimensions());
        }
        let iou = cloth2tex_metrics::iou(ours.pixels().map(|p| p[3] > 127), theirs.pixels().map(|p| p[3] > 127));
        let (mut sum, mut n) = (0f64, 0usize);
        for (a, b) in ours.pixels().zip(theirs.pixels()) {
            if a[3] > 127 && b[3] > 127 {
                sum += (0..3).map(|c| (a[c] as f64 - b[c] as f64).abs()).sum::<f64>() / 3.0;
                n += 1;
            }
        }
        let diff = (sum / n.max(1) as f64) as f32;
        println!("{:<5} mask IoU {iou:.4} (>= {MIN_IOU}), mean colour difference {diff:.2}/255 (<= {max_diff})", panel.name());
        if iou < MIN_IOU || diff > max_diff {
            bad.push(panel.name());
        }
    }
    if !bad.is_empty() {
        bail!("Blender and the built-in renderer disagree on the {} view(s); renders in {}", bad.join(" and "), args.out.display());
    }
    Ok(())
}
