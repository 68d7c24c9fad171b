//! Synthetic catalog pairs: a template variant (shape parameters and
//! blendshape weights, fixed or drawn from a seed), framed by front and back
//! orthographic cameras, written as the files a renderer needs (`garment.obj`,
//! `uv_mask.png`, `cameras.json`, landmark JSONs) and rendered with the
//! built-in renderer into `front.png` / `back.png` ([`Scene::new`], then
//! [`Scene::write_pair`]; what fails is a [`SyntheticError`]). Also
//! marketplace-style composites of real photos ([`marketplace`]).

mod error;
pub mod look;
pub mod marketplace;
mod pattern;

use std::collections::BTreeMap;
use std::path::Path;

use cloth2tex_mesh::labelme::write_labelme;
use cloth2tex_mesh::spec::SplitMix64;
use cloth2tex_mesh::{library, BuildOptions, Mesh, Panel, Template};
use cloth2tex_raster::{render, Material, OrthoCamera, Projection, RenderOptions, Shading, StudioLights, UvRaster};
use image::RgbaImage;
use serde::Serialize;

pub use error::SyntheticError;
pub use look::StudioLook;
use look::{jittered, wrinkled};
pub use pattern::pattern_texture;

/// How a template was posed.
#[derive(Clone, Debug, Serialize)]
pub struct Pose {
    /// Template name.
    pub template: String,
    /// Blendshape weights applied.
    pub blendshapes: BTreeMap<String, f32>,
    /// Shape parameters used.
    pub shape: BTreeMap<String, f32>,
    /// Seed of a random pose, if any.
    pub seed: Option<u64>,
    /// Which draw of shape parameters from the seed built (0: the first;
    /// see [`SHAPE_DRAWS`]).
    pub shape_draw: Option<u64>,
}

/// Most draws of shape parameters from one seed: some combinations within
/// the parameters' ranges make a panel outline cross itself (about one
/// jacket seed in seven), and the next draw, made from the seed too, is
/// taken instead.
pub const SHAPE_DRAWS: u64 = 32;

/// The first shape drawn from `seed` (draw k from `seed` mixed with k) whose
/// template builds, which draw it was, and the template.
fn draw_shape(spec: &cloth2tex_mesh::spec::TemplateSpec, seed: u64) -> Result<(BTreeMap<String, f32>, u64, Template), SyntheticError> {
    let mut last = None;
    for draw in 0..SHAPE_DRAWS {
        let shape = spec.random_shape(seed.wrapping_add(draw.wrapping_mul(0x9E37_79B9_7F4A_7C15)));
        match Template::build(spec, &shape, &BuildOptions::default()) {
            Ok(template) => return Ok((shape, draw, template)),
            Err(e) => last = Some(e),
        }
    }
    Err(SyntheticError::NoShape { template: spec.name.clone(), seed, last: last.expect("at least one draw") })
}

/// What `cameras.json` holds.
#[derive(Serialize)]
struct Cameras<'a> {
    front: OrthoCamera,
    back: OrthoCamera,
    /// Each view's studio lights (world frame), when the scene has them.
    #[serde(skip_serializing_if = "Option::is_none")]
    lights: Option<[StudioLights; 2]>,
    #[serde(flatten)]
    pose: &'a Pose,
}

/// A posed template variant and the cameras that frame it.
pub struct Scene {
    /// The variant at rest (its UV layout is the one the texture lives on;
    /// Phase I starts from it).
    pub template: Template,
    /// The posed mesh.
    pub mesh: Mesh,
    /// How it was posed.
    pub pose: Pose,
    /// Front and back cameras: one framing, garment centred with a 6% margin.
    pub cameras: [OrthoCamera; 2],
    /// The front photo's studio lights; none for emission-only renders.
    pub lights: Option<StudioLights>,
}

impl Scene {
    /// Template `name` posed by blendshape `weights`; with `seed`, the
    /// missing weights are drawn in [0.1, 1.0] (folds, such as a hood
    /// fallen back, stay at 0) and the shape parameters
    /// within their ranges. Images are `size` x `size`.
    pub fn new(name: &str, weights: &[(String, f32)], seed: Option<u64>, size: u32) -> Result<Self, SyntheticError> {
        let spec = library::spec(name)?;
        let (shape, shape_draw, template) = match seed {
            None => (spec.default_shape(), None, Template::build(&spec, &spec.default_shape(), &BuildOptions::default())?),
            Some(s) => {
                let (shape, draw, template) = draw_shape(&spec, s)?;
                (shape, Some(draw), template)
            }
        };
        let mut chosen: BTreeMap<String, f32> = weights.iter().cloned().collect();
        if let Some(s) = seed {
            let mut rng = SplitMix64(s ^ 0x5EED);
            for b in template.blendshapes.iter().filter(|b| !b.fold) {
                chosen.entry(b.name.clone()).or_insert(0.1 + 0.9 * rng.next_f32());
            }
        }
        let list: Vec<(String, f32)> = chosen.iter().map(|(k, v)| (k.clone(), *v)).collect();
        let mesh = template.posed(&list)?;
        let (lo, hi) = mesh.bounds();
        // One framing for both views, so the garment has the same size in each.
        let front = OrthoCamera::framing(Panel::Front, lo, hi, size, size, 0.06);
        let pose = Pose { template: name.to_string(), blendshapes: chosen, shape, seed, shape_draw };
        Ok(Scene { template, mesh, pose, cameras: [front, front.flipped()], lights: None })
    }

    /// Writes what any renderer needs into `dir`: `garment.obj` +
    /// `garment.mtl` (textured by `texture.png`), `uv_mask.png` (texels the
    /// panels use, at `texture_size`), `cameras.json` and the projected
    /// landmarks `front_landmarks.json` / `back_landmarks.json` (labelme).
    pub fn write_layout(&self, dir: &Path, texture_size: u32) -> Result<(), SyntheticError> {
        for (cam, panel) in self.cameras.iter().zip(Panel::BOTH) {
            let lm: BTreeMap<String, glam::Vec2> = self
                .template
                .landmarks
                .view(panel)
                .iter()
                .map(|(l, &v)| (l.clone(), cam.project(self.mesh.positions[v as usize]).truncate()))
                .collect();
            let path = dir.join(format!("{}_landmarks.json", panel.name()));
            write_labelme(&path, &lm, &format!("{}.png", panel.name()), cam.width, cam.height)
                .map_err(|source| SyntheticError::Write { path: path.clone(), source })?;
        }
        cloth2tex_mesh::io::obj::write(&self.mesh, dir, "garment", Some("texture.png"))?;
        let uv = UvRaster::new(&self.mesh, texture_size).used();
        let path = dir.join("uv_mask.png");
        uv.save(&path).map_err(|source| SyntheticError::Image { path: path.clone(), source })?;
        let info = Cameras { front: self.cameras[0], back: self.cameras[1], lights: self.lights.map(|l| [l, l.turned()]), pose: &self.pose };
        let path = dir.join("cameras.json");
        std::fs::write(&path, serde_json::to_string_pretty(&info).expect("plain data serialises"))
            .map_err(|source| SyntheticError::Write { path: path.clone(), source })?;
        Ok(())
    }

    /// [`Scene::new`] in `look`'s studio: its occluding pose, if it has one
    /// and the template has sleeves or a hood, replaces those weights
    /// (the variant stays the seed's); then [`Scene::in_studio`].
    pub fn new_in_studio(name: &str, weights: &[(String, f32)], seed: Option<u64>, size: u32, look: &StudioLook) -> Result<Self, SyntheticError> {
        let scene = Scene::new(name, weights, seed, size)?;
        let pose = look.occluding_pose(&scene.template.blendshapes);
        if pose.is_empty() {
            return Ok(scene.in_studio(look));
        }
        let mut posed: Vec<(String, f32)> = weights.iter().filter(|(n, _)| !pose.iter().any(|(p, _)| p == n)).cloned().collect();
        posed.extend(pose);
        Ok(Scene::new(name, &posed, seed, size)?.in_studio(look))
    }

    /// The scene in `look`'s studio: the mesh wrinkled, the cameras
    /// jittered, the lights set.
    pub fn in_studio(self, look: &StudioLook) -> Scene {
        let mesh = wrinkled(&self.mesh, &look.wrinkles);
        let cameras = [0, 1].map(|i| jittered(self.cameras[i], &look.jitter[i]));
        Scene { mesh, cameras, lights: Some(look.lights), ..self }
    }

    /// Renders the front and back views with `texture` (RGBA, alpha =
    /// coverage, 3x3 supersampling): emission only, or lit by the studio
    /// lights (turned with the camera for the back).
    pub fn render(&self, texture: &RgbaImage) -> [RgbaImage; 2] {
        let shading = |i: usize| match self.lights {
            None => Shading::Emission,
            Some(l) => Shading::Studio(if i == 0 { l } else { l.turned() }),
        };
        [0, 1].map(|i| render(&self.mesh, &self.cameras[i], &RenderOptions { material: Material::Texture(texture), shading: shading(i), supersample: 3 }))
    }

    /// Writes the whole pair into `dir`: the layout files, `texture.png`,
    /// and the built-in renders `front.png` / `back.png`.
    pub fn write_pair(&self, dir: &Path, texture: &RgbaImage) -> Result<(), SyntheticError> {
        self.write_layout(dir, texture.width())?;
        texture.save(dir.join("texture.png")).map_err(|source| SyntheticError::Texture { dir: dir.to_path_buf(), source })?;
        for (img, panel) in self.render(texture).iter().zip(Panel::BOTH) {
            let path = dir.join(format!("{}.png", panel.name()));
            img.save(&path).map_err(|source| SyntheticError::Image { path: path.clone(), source })?;
        }
        Ok(())
    }
}
