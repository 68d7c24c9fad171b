//! Catalog-style renders of a template: the `render` command and the
//! built-in examples of `fit --example`.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result};
use cloth2tex_fit::inputs::write_labelme;
use cloth2tex_mesh::spec::SplitMix64;
use cloth2tex_mesh::{library, BuildOptions, Mesh, Panel, Template};
use cloth2tex_raster::{render, Material, OrthoCamera, Projection, RenderOptions};
use image::{Rgba, RgbaImage};
use serde::Serialize;

/// How a template was posed for a render.
#[derive(Clone, Serialize)]
pub struct Pose {
    /// Template name.
    pub template: String,
    /// Blendshape weights applied.
    pub blendshapes: BTreeMap<String, f32>,
    /// Shape parameters used.
    pub shape: BTreeMap<String, f32>,
    /// Seed of `--random-pose`, if any.
    pub seed: Option<u64>,
}

/// What a render used, written as `cameras.json`.
#[derive(Serialize)]
struct Cameras {
    front: OrthoCamera,
    back: OrthoCamera,
    #[serde(flatten)]
    pose: Pose,
}

/// A template posed by blendshape weights, or by a random pose from `seed`
/// (weights in [0.1, 1.0], shape parameters within their ranges).
pub fn posed(name: &str, weights: &[(String, f32)], seed: Option<u64>) -> Result<(Template, Mesh, Pose)> {
    let spec = library::spec(name)?;
    let shape = seed.map_or_else(|| spec.default_shape(), |s| spec.random_shape(s));
    let template = Template::build(&spec, &shape, &BuildOptions::default())?;
    let mut chosen: BTreeMap<String, f32> = weights.iter().cloned().collect();
    if let Some(s) = seed {
        let mut rng = SplitMix64(s ^ 0x5EED);
        for b in &template.blendshapes {
            chosen.entry(b.name.clone()).or_insert(0.1 + 0.9 * rng.next_f32());
        }
    }
    let list: Vec<(String, f32)> = chosen.iter().map(|(k, v)| (k.clone(), *v)).collect();
    let mesh = template.posed(&list)?;
    let pose = Pose { template: name.to_string(), blendshapes: chosen, shape, seed };
    Ok((template, mesh, pose))
}

/// Renders `mesh` with `texture` into `dir`: `front.png`, `back.png` (RGBA,
/// alpha = mask, garment centred with a 6% margin), landmark JSONs,
/// `uv_mask.png` and `cameras.json`.
pub fn write_pair(dir: &Path, template: &Template, mesh: &Mesh, texture: &RgbaImage, size: u32, pose: Pose) -> Result<()> {
    let (lo, hi) = mesh.bounds();
    // One framing for both views, so the garment has the same size in each.
    let front = OrthoCamera::framing(Panel::Front, lo, hi, size, size, 0.06);
    let cams = [front, front.flipped()];
    let opts = RenderOptions { material: Material::Texture(texture), shaded: false, supersample: 3 };
    for (cam, panel) in cams.iter().zip(Panel::BOTH) {
        let img = render(mesh, cam, &opts);
        let path = dir.join(format!("{}.png", panel.name()));
        img.save(&path).with_context(|| format!("{}: cannot write", path.display()))?;
        let lm: BTreeMap<String, glam::Vec2> = template
            .landmarks
            .view(panel)
            .iter()
            .map(|(l, &v)| (l.clone(), cam.project(mesh.positions[v as usize]).truncate()))
            .collect();
        let lm_path = dir.join(format!("{}_landmarks.json", panel.name()));
        write_labelme(&lm_path, &lm, &format!("{}.png", panel.name()), size, size)
            .with_context(|| format!("{}: cannot write", lm_path.display()))?;
    }
    let uv = cloth2tex_fit::bake::UvRaster::new(mesh, texture.width()).used();
    uv.save(dir.join("uv_mask.png"))?;
    let info = Cameras { front: cams[0], back: cams[1], pose };
    std::fs::write(dir.join("cameras.json"), serde_json::to_string_pretty(&info)?)?;
    Ok(())
}

/// A garment-like test texture: coloured stripes and checks that differ
/// between the front panel (left half) and the back panel (right half).
pub fn pattern_texture(size: u32, seed: u64) -> RgbaImage {
    let mut rng = SplitMix64(seed);
    let palette: Vec<[u8; 3]> = (0..4).map(|_| [40 + (rng.next_f32() * 200.0) as u8, 40 + (rng.next_f32() * 200.0) as u8, 40 + (rng.next_f32() * 200.0) as u8]).collect();
    RgbaImage::from_fn(size, size, |x, y| {
        let (u, v) = (x as f32 / size as f32, y as f32 / size as f32);
        let c = if u < 0.5 {
            let stripe = ((v * 24.0) as u32) % 2;
            let block = (((u * 8.0) as u32) + ((v * 8.0) as u32)) % 2;
            palette[(stripe + 2 * block) as usize]
        } else {
            let check = (((u * 32.0) as u32) + ((v * 32.0) as u32)) % 2;
            palette[(check * 3) as usize]
        };
        Rgba([c[0], c[1], c[2], 255])
    })
}
