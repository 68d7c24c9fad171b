//! What a fit gives back: progress events while it runs, then the fitted
//! garment and its figures.

use std::collections::BTreeMap;

use cloth2tex_mesh::{Mesh, Panel};
use cloth2tex_raster::OrthoCamera;
use glam::Vec2;
use image::{GrayImage, RgbaImage};
use serde::Serialize;

use crate::config::FitConfig;
use crate::inputs::MaskSource;
use crate::review::Review;

/// Progress of a fit, for bars and logs.
#[derive(Clone, Debug)]
pub enum Event {
    /// A stage starts; it has `total` steps.
    Stage(&'static str, usize),
    /// A step of the current stage ended with this loss.
    Step(usize, f32),
    /// Something the user should know; the run goes on.
    Warning(String),
}

/// Seconds and loss of one stage.
#[derive(Clone, Debug, Serialize)]
pub struct StageReport {
    /// Stage name.
    pub name: &'static str,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Final (or best) loss, where the stage has one.
    pub loss: Option<f32>,
}

/// Figures of a fit, per view where it applies (front, back).
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// Silhouette IoU of the final render against the mask.
    pub iou: [f32; 2],
    /// IoU after automatic scaling, before deformation.
    pub scaling_iou: [f32; 2],
    /// Height-to-width stretch of the template chosen by automatic scaling.
    pub aspect: f32,
    /// Blendshape weights chosen by automatic scaling (the pose), by name.
    pub pose: BTreeMap<String, f32>,
    /// Where each view's garment mask came from.
    pub masks: [MaskSource; 2],
    /// How each automatic mask was found (none for mask files and alpha).
    pub mask_how: [Option<String>; 2],
    /// Mean landmark error in pixels (input resolution), where landmarks were given.
    pub landmark_error_px: [Option<f32>; 2],
    /// Per-stage seconds and losses.
    pub stages: Vec<StageReport>,
    /// Mean absolute colour difference (0-255) between render and photo
    /// where both the render and the mask cover a pixel.
    pub photometric_error: [f32; 2],
    /// Share of the UV panels' texels observed (see [`Fit::observed`]).
    pub observed_fraction: f32,
    /// Side of the recovered texture (texels), as `config.texture_size` resolved.
    pub texture_size: u32,
    /// Silhouette loss per step.
    pub losses: Vec<f32>,
    /// The configuration used.
    pub config: FitConfig,
    /// Warnings raised.
    pub warnings: Vec<String>,
    /// How far each photo's garment leaned, clockwise (degrees), where it
    /// was turned upright before fitting; 0 where it was fitted as it was.
    pub tilt_degrees: [f32; 2],
    /// Checks that do not trust the mask: whether this fit needs a human look, and why.
    #[serde(flatten)]
    pub review: Review,
}

/// A finished fit.
pub struct Fit {
    /// The fitted garment (template topology and UVs).
    pub mesh: Mesh,
    /// The panel of each of its faces (the template's).
    pub panels: Vec<Panel>,
    /// The template's vertex positions before the fit, where it is built
    /// from a sewing pattern (their x and y); none for a template read from
    /// a file. [`cloth2tex_mesh::Pattern::from_fit`] needs them.
    pub template_positions: Option<Vec<glam::Vec3>>,
    /// Recovered UV texture (RGBA; transparent outside the panels).
    pub texture: RgbaImage,
    /// Texels observed in either photo (255), at a facing of at least
    /// [`crate::texture::MIN_FACING`].
    pub observed: GrayImage,
    /// Cameras of the fitted mesh in the front and back photo (input resolution).
    pub cameras: [OrthoCamera; 2],
    /// The fitted textured mesh rendered with those cameras (RGBA, alpha = silhouette).
    pub renders: [RgbaImage; 2],
    /// The template's landmarks on the fitted mesh, projected into each photo
    /// (pixels): the detected landmarks of a view given none.
    pub landmarks: [BTreeMap<String, Vec2>; 2],
    /// Figures.
    pub report: Report,
}
