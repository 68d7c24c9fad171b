//! Phase I of cloth2tex: fits a garment template to a front/back photo pair
//! (automatic scaling, then silhouette matching of the deformation graph)
//! and recovers the UV texture from both views.

mod adam;
mod bake;
mod deform;
mod frame;
mod inputs;
mod mask_choice;
mod optimize;
mod regions;
mod review;
mod scaling;
mod shard;
mod silhouette;

/// Texture recovery pieces other crates build on (evaluation baselines,
/// synthetic data): projecting photos into the UV texture, filling holes.
pub mod texture {
    pub use crate::bake::{bake, fill_holes, sample, Photo, UvRaster, MIN_FACING};
}

/// Inner pieces of the fit, public for this crate's own tests only: not a
/// stable interface.
#[doc(hidden)]
pub mod pieces {
    pub use crate::deform::{rotations, Deformer};
    pub use crate::frame::WorkFrame;
    pub use crate::scaling::mask_box;
}

use std::collections::BTreeMap;
use std::time::Instant;

use burn::tensor::{Device, Int, Tensor, TensorData};
use cloth2tex_mesh::{Mesh, Panel, Template};
use cloth2tex_raster::{render, Material, OrthoCamera, Projection, RenderOptions};
use glam::Vec2;
use image::{GrayImage, RgbaImage};
use rayon::prelude::*;
use serde::Serialize;

pub use inputs::{jpeg_is_whole, open_image, read_labelme, write_labelme, MaskSource, View, MAX_PIXELS, MIN_MASK_PIXELS, MIN_SIDE, VOCABULARY};
pub use mask_choice::{MAX_OUTLINE_SHARE, SWITCH_MARGIN};
pub use review::Review;
pub use shard::{parse_shard, run_queue, take_shard};

/// Why a fit cannot run.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    /// Bad input files (the message names the file).
    #[error("{0}")]
    Input(String),
    /// The optimisation diverged.
    #[error("{0}")]
    Diverged(String),
}

/// Energy weights (the paper's): silhouette, landmarks, and ARAP / normal
/// consistency cosine-decayed from their start to their end value.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Weights {
    /// Silhouette IoU loss.
    pub silhouette: f32,
    /// Landmark distance (squared, in pixels of a 512-pixel image).
    pub landmarks: f32,
    /// ARAP at the start.
    pub arap: f32,
    /// ARAP at the end.
    pub arap_end: f32,
    /// Normal consistency at the start.
    pub normal: f32,
    /// Normal consistency at the end.
    pub normal_end: f32,
}

impl Default for Weights {
    /// The paper's weights, except that ARAP stays at 50 instead of
    /// decaying to 5: with less, the surface slides inside the silhouette
    /// and the recovered texture is smeared (synthetic pairs: SSIM 0.59 vs 0.51).
    fn default() -> Self {
        Weights { silhouette: 50.0, landmarks: 0.01, arap: 50.0, arap_end: 50.0, normal: 10.0, normal_end: 1.0 }
    }
}

/// How to fit.
#[derive(Clone, Debug, Serialize)]
pub struct FitConfig {
    /// Longer side of the working images for silhouette matching (pixels).
    pub work_size: u32,
    /// Adam steps of silhouette matching.
    pub steps: usize,
    /// Soft-silhouette sharpness at working resolution (pixels squared),
    /// annealed from the first value to the second.
    pub sigma: (f32, f32),
    /// Side of the recovered UV texture (pixels).
    pub texture_size: u32,
    /// Energy weights.
    pub weights: Weights,
    /// How the texture is recovered.
    pub texture: TextureMethod,
    /// The optimiser of silhouette matching.
    pub optimizer: Optimizer,
}

/// The optimiser of silhouette matching; they trade silhouette fit on
/// real photos against texture fidelity (README, Benchmarks).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Optimizer {
    /// Adam, one step scale per parameter (learning rate 0.002): the
    /// tightest silhouettes on real photos, but the surface wobbles inside
    /// the silhouette and smears the texture.
    Adam,
    /// Adam with one step scale for all rotations and one for all
    /// translations, the largest (learning rate 0.005): nodes with tiny
    /// gradients take tiny steps, so textures come out undistorted; slow to
    /// reach far mask pixels.
    Uniform,
    /// As `Uniform`, with one step scale per region of the graph (8 regions,
    /// learning rate 0.005): each region (a sleeve, a hood, a leg) moves at
    /// its own pace. Silhouettes nearly as tight as `Adam`, textures nearly
    /// as clean as `Uniform`.
    #[default]
    Regional,
}

impl std::str::FromStr for Optimizer {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "adam" => Ok(Optimizer::Adam),
            "uniform" => Ok(Optimizer::Uniform),
            "regional" => Ok(Optimizer::Regional),
            other => Err(format!("unknown optimiser `{other}` (regional, uniform, adam)")),
        }
    }
}

/// Texture recovery method.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum TextureMethod {
    /// Direct projection from the view that sees each texel best.
    Bake,
    /// The paper's image-based optimisation (L1 + total variation), started
    /// from the baked texture, for this many Adam steps.
    Optimize(usize),
}

/// Valid range of [`FitConfig::work_size`].
pub const WORK_SIZES: std::ops::RangeInclusive<u32> = 32..=2048;
/// Valid range of [`FitConfig::steps`] and of the steps of [`TextureMethod::Optimize`].
pub const STEPS: std::ops::RangeInclusive<usize> = 0..=20_000;
/// Valid range of [`FitConfig::texture_size`].
pub const TEXTURE_SIZES: std::ops::RangeInclusive<u32> = 16..=4096;

impl FitConfig {
    /// Checks every number against its stated range (finite, positive
    /// sigmas and non-negative weights), before any work starts.
    pub fn check(&self) -> Result<(), FitError> {
        let out = |what: &str, value: String, range: String| Err(FitError::Input(format!("{what} is {value}: it must lie in {range}")));
        if !WORK_SIZES.contains(&self.work_size) {
            return out("the working size", self.work_size.to_string(), format!("{WORK_SIZES:?}"));
        }
        if !STEPS.contains(&self.steps) {
            return out("the number of steps", self.steps.to_string(), format!("{STEPS:?}"));
        }
        if let TextureMethod::Optimize(n) = self.texture {
            if !STEPS.contains(&n) {
                return out("the number of texture steps", n.to_string(), format!("{STEPS:?}"));
            }
        }
        if !TEXTURE_SIZES.contains(&self.texture_size) {
            return out("the texture size", self.texture_size.to_string(), format!("{TEXTURE_SIZES:?}"));
        }
        let (a, b) = self.sigma;
        if !(a.is_finite() && b.is_finite() && a > 0.0 && b > 0.0) {
            return out("sigma", format!("({a}, {b})"), "finite positive numbers".into());
        }
        let w = &self.weights;
        for (name, v) in [("silhouette", w.silhouette), ("landmarks", w.landmarks), ("arap", w.arap), ("arap_end", w.arap_end), ("normal", w.normal), ("normal_end", w.normal_end)] {
            if !(v.is_finite() && v >= 0.0) {
                return out(&format!("the {name} weight"), v.to_string(), "finite numbers >= 0".into());
            }
        }
        Ok(())
    }
}

impl Default for FitConfig {
    fn default() -> Self {
        FitConfig {
            work_size: 256,
            steps: 150,
            sigma: (8.0, 0.2),
            texture_size: 512,
            weights: Weights::default(),
            texture: TextureMethod::Bake,
            optimizer: Optimizer::Regional,
        }
    }
}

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
    /// Silhouette loss per step.
    pub losses: Vec<f32>,
    /// The configuration used.
    pub config: FitConfig,
    /// Warnings raised.
    pub warnings: Vec<String>,
    /// Checks that do not trust the mask: whether this fit needs a human look, and why.
    #[serde(flatten)]
    pub review: review::Review,
}

/// A finished fit.
pub struct Fit {
    /// The fitted garment (template topology and UVs).
    pub mesh: Mesh,
    /// Recovered UV texture (RGBA; transparent outside the panels).
    pub texture: RgbaImage,
    /// Texels observed in either photo (255), at a facing of at least
    /// [`bake::MIN_FACING`].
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

fn faces_tensor(faces: &[[u32; 3]], device: &Device) -> Tensor<2, Int> {
    let flat: Vec<i64> = faces.iter().flatten().map(|&i| i as i64).collect();
    Tensor::from_data(TensorData::new(flat, [faces.len(), 3]), device)
}

/// Fits templates to photo pairs with one configuration.
pub struct Fitter {
    /// The configuration.
    pub config: FitConfig,
}

impl Fitter {
    /// A fitter with `config`.
    pub fn new(config: FitConfig) -> Self {
        Fitter { config }
    }

    /// The checks of [`review`] for `template` on the `front` and `back`
    /// views, after automatic scaling alone (no silhouette matching): what
    /// [`Report::review`] of a whole fit would say.
    pub fn review(&self, template: &Template, front: &View, back: &View) -> review::Review {
        let chosen = self.best_masks(template, front, back);
        let views = [&*chosen[0], &*chosen[1]];
        let (_, scaled) = scale_in_frames(template, &views, self.config.work_size, &mut |_| {});
        review::review_views(views, [scaled.cameras[0].1, scaled.cameras[1].1])
    }

    /// The `front` and `back` views with the automatic masks `template`
    /// explains best (see [`View::with_best_mask`]).
    pub fn best_masks<'a>(&self, template: &Template, front: &'a View, back: &'a View) -> [std::borrow::Cow<'a, View>; 2] {
        let [f, b] = Panel::BOTH;
        [front.with_best_mask(&template.mesh, f, self.config.work_size), back.with_best_mask(&template.mesh, b, self.config.work_size)]
    }

    /// Fits `template` to the `front` and `back` views.
    pub fn fit(&self, template: &Template, front: &View, back: &View, events: &mut dyn FnMut(Event)) -> Result<Fit, FitError> {
        let cfg = &self.config;
        cfg.check()?;
        let chosen = self.best_masks(template, front, back);
        let (front, back) = (&*chosen[0], &*chosen[1]);
        let mut warnings = Vec::new();
        let mut warn = |m: String, events: &mut dyn FnMut(Event)| {
            events(Event::Warning(m.clone()));
            warnings.push(m);
        };
        if front.image.dimensions() != back.image.dimensions() {
            warn(
                format!(
                    "{} is {}x{} but {} is {}x{}: each view is fitted with its own camera",
                    front.source.display(),
                    front.image.width(),
                    front.image.height(),
                    back.source.display(),
                    back.image.width(),
                    back.image.height()
                ),
                events,
            );
        }
        let views = [front, back];
        let mut stages = Vec::new();

        // 1. Automatic scaling, at working resolution: per view a camera
        // (scale, placement), and one height-to-width stretch of the
        // template shared by both views (garments differ in proportions).
        let t0 = Instant::now();
        events(Event::Stage("scaling", ASPECTS.len() + pose_shapes(template).count() * POSE_WEIGHTS.len()));
        for (view, panel) in views.iter().zip(Panel::BOTH) {
            let known = template.landmarks.view(panel);
            if view.landmarks.is_empty() {
                warn(
                    format!(
                        "{}: no landmarks given: the landmark term is off for this view and its landmarks are read off the fit",
                        view.source.display()
                    ),
                    events,
                );
            } else if !view.landmarks.keys().any(|label| known.contains_key(label)) {
                warn(format!("{}: none of its landmark labels exist on template `{}`", view.source.display(), template.name), events);
            }
        }
        let (frames, scaled) = scale_in_frames(template, &views, cfg.work_size, events);
        let Scaled { aspect, pose, template: stretched, cameras: cams, prepared } = scaled;
        let template = &stretched;
        let scaling_iou = [cams[0].1, cams[1].1];
        let review = review::review_views(views, scaling_iou);
        for reason in &review.reasons {
            warn(format!("needs review: {reason}"), events);
        }
        let targets: Vec<silhouette::ViewTarget> = prepared
            .into_iter()
            .zip(&cams)
            .map(|((mask, landmarks), (camera, _))| silhouette::ViewTarget { camera: *camera, mask, landmarks })
            .collect();
        stages.push(StageReport { name: "scaling", seconds: t0.elapsed().as_secs_f64(), loss: None });

        // 2. Silhouette matching.
        let t0 = Instant::now();
        events(Event::Stage("silhouette", cfg.steps));
        let device = Device::flex().autodiff();
        let deformer = deform::Deformer::new(template, &device);
        let faces = faces_tensor(&template.mesh.faces, &device);
        let (lo, hi) = template.mesh.bounds();
        let extent = lo.abs().max(hi.abs()).max_element();
        let fitted = silhouette::fit(&deformer, &faces, extent, &targets, &cfg.weights, cfg.steps, cfg.optimizer, cfg.sigma, &device, &mut |s, l| {
            events(Event::Step(s, l))
        });
        if fitted.losses.iter().any(|l| !l.is_finite()) || fitted.positions.iter().any(|p| !p.is_finite()) {
            return Err(FitError::Diverged(format!(
                "silhouette matching diverged (loss became NaN at step {}): check the masks and landmarks",
                fitted.losses.len()
            )));
        }
        let best_loss = fitted.losses.get(fitted.best_step).copied();
        stages.push(StageReport { name: "silhouette", seconds: t0.elapsed().as_secs_f64(), loss: best_loss });
        let mut mesh = template.mesh.clone();
        mesh.positions = fitted.positions;

        // Cameras at input resolution.
        let cameras: [OrthoCamera; 2] =
            std::array::from_fn(|i| frames[i].photo_camera(&targets[i].camera, views[i].image.width(), views[i].image.height()));

        // 3. Texture recovery.
        let t0 = Instant::now();
        events(Event::Stage("texture", 1));
        let photos: Vec<bake::Photo> = (0..2).map(|i| bake::Photo { camera: cameras[i], image: &views[i].image, mask: &views[i].mask }).collect();
        let uv = bake::UvRaster::new(&mesh, cfg.texture_size);
        let (baked, observed) = bake::bake(&mesh, &photos, &uv);
        events(Event::Step(0, 0.0));
        let used = uv.used();
        let texture = match cfg.texture {
            TextureMethod::Bake => baked,
            TextureMethod::Optimize(steps) => {
                events(Event::Stage("optimize", steps));
                optimize::optimize(&mesh, &photos, &baked, &used, steps, &mut |s, l| events(Event::Step(s, l)))
            }
        };
        stages.push(StageReport { name: "texture", seconds: t0.elapsed().as_secs_f64(), loss: None });
        let n_used = used.as_raw().iter().filter(|&&u| u > 0).count();
        let n_seen = observed.as_raw().iter().filter(|&&u| u > 0).count();

        // 4. Renders and figures.
        let t0 = Instant::now();
        let opts = RenderOptions { material: Material::Texture(&texture), shaded: false, supersample: 2 };
        let renders: [RgbaImage; 2] = std::array::from_fn(|i| render(&mesh, &cameras[i], &opts));
        let iou: [f32; 2] = std::array::from_fn(|i| alpha_iou(&renders[i], &views[i].mask));
        let photometric_error: [f32; 2] = std::array::from_fn(|i| photometric_error(&renders[i], views[i]));
        let landmarks: [BTreeMap<String, Vec2>; 2] = std::array::from_fn(|i| {
            let ids = template.landmarks.view(Panel::BOTH[i]);
            ids.iter().map(|(l, &v)| (l.clone(), cameras[i].project(mesh.positions[v as usize]).truncate())).collect()
        });
        let landmark_error_px: [Option<f32>; 2] = std::array::from_fn(|i| mean_distance(&landmarks[i], &views[i].landmarks));
        stages.push(StageReport { name: "render", seconds: t0.elapsed().as_secs_f64(), loss: None });
        let report = Report {
            iou,
            masks: [front.mask_source, back.mask_source],
            mask_how: [front.mask_how.clone(), back.mask_how.clone()],
            scaling_iou,
            aspect,
            pose: pose.into_iter().collect(),
            landmark_error_px,
            photometric_error,
            stages,
            observed_fraction: n_seen as f32 / n_used.max(1) as f32,
            losses: fitted.losses,
            config: cfg.clone(),
            warnings,
            review,
        };
        Ok(Fit { mesh, texture, observed, cameras, renders, landmarks, report })
    }
}

/// Margin of the working frame around the garment (a fraction of its longer side).
pub(crate) const FRAME_MARGIN: f32 = 0.06;

/// The outcome of automatic scaling in given working frames.
struct Scaled {
    /// The template's height-to-width stretch.
    aspect: f32,
    /// The blendshape weights of its pose.
    pose: Vec<(String, f32)>,
    /// The posed and stretched template.
    template: Template,
    /// Per view, the working camera and its IoU.
    cameras: Vec<(OrthoCamera, f32)>,
    /// Per view, the working mask and the landmarks (vertex, working pixel).
    prepared: Vec<(GrayImage, Vec<(u32, Vec2)>)>,
}

/// Automatic scaling in the views' working frames (`work_size` pixels on
/// the longer side). The silhouette term sees only the working frame: where
/// the scaled template reaches beyond it (an artist's long T-shirt on a
/// cropped one), the frame is widened to hold it and the scaling runs again
/// in that frame.
fn scale_in_frames(template: &Template, views: &[&View; 2], work_size: u32, events: &mut dyn FnMut(Event)) -> (Vec<frame::WorkFrame>, Scaled) {
    let frames: Vec<frame::WorkFrame> = views.iter().map(|v| frame::WorkFrame::around(&v.mask, work_size, FRAME_MARGIN)).collect();
    let scaled = scale_template(template, views, &frames, events);
    let wider: Vec<frame::WorkFrame> =
        frames.iter().zip(&scaled.cameras).map(|(f, (cam, _))| f.holding(&scaled.template.mesh, cam, FRAME_MARGIN)).collect();
    if wider == frames {
        return (frames, scaled);
    }
    let scaled = scale_template(template, views, &wider, events);
    (wider, scaled)
}

/// A candidate of automatic scaling and its score (both views' IoU, less
/// their landmark misses).
struct Candidate {
    score: f32,
    aspect: f32,
    pose: Vec<(String, f32)>,
    template: Template,
    cameras: Vec<(OrthoCamera, f32)>,
}

/// Automatic scaling of `template` to both views in their working `frames`:
/// every stretch of [`ASPECTS`] (and on past an end of it while that end is
/// the best), the best camera per view for each, the best stretch for both;
/// then, at that stretch, each blendshape in turn at the weights of
/// [`POSE_WEIGHTS`], kept at the best weight where it raises the score.
fn scale_template(template: &Template, views: &[&View; 2], frames: &[frame::WorkFrame], events: &mut dyn FnMut(Event)) -> Scaled {
    let prepared: Vec<(GrayImage, Vec<(u32, Vec2)>)> = views
        .iter()
        .zip(frames)
        .zip(Panel::BOTH)
        .map(|((view, frame), panel)| {
            let ids = template.landmarks.view(panel);
            let landmarks = view.landmarks.iter().filter_map(|(label, p)| ids.get(label).map(|&v| (v, frame.to_work(*p)))).collect();
            (frame.mask(&view.mask), landmarks)
        })
        .collect();
    let mut best: Option<Candidate> = None;
    let mut tried = 0;
    // Scores a candidate and keeps it if it is the best so far.
    let mut try_candidate = |aspect: f32, pose: Vec<(String, f32)>, best: &mut Option<Candidate>| {
        let candidate = stretch(posed(template, &pose), aspect);
        let cameras: Vec<(OrthoCamera, f32)> = prepared
            .par_iter()
            .zip(Panel::BOTH)
            .map(|((mask, lm), panel)| scaling::auto_scale(&candidate.mesh, panel, mask, lm))
            .collect();
        let score = cameras.iter().map(|c| c.1).sum::<f32>();
        events(Event::Step(tried, 2.0 - score));
        tried += 1;
        if best.as_ref().is_none_or(|b| score > b.score) {
            *best = Some(Candidate { score, aspect, pose, template: candidate, cameras });
        }
    };
    ASPECTS.iter().for_each(|&a| try_candidate(a, Vec::new(), &mut best));
    // Beyond the grid while the best stretch is the last one on that side.
    for (mut edge, factor) in [(ASPECTS[0], 1.0 / 1.12), (ASPECTS[ASPECTS.len() - 1], 1.12)] {
        while best.as_ref().is_some_and(|b| b.aspect == edge) && (0.5..=2.0).contains(&(edge * factor)) {
            edge *= factor;
            try_candidate(edge, Vec::new(), &mut best);
        }
    }
    let aspect = best.as_ref().expect("at least one aspect").aspect;
    for shape in pose_shapes(template) {
        let pose = best.as_ref().expect("a best candidate").pose.clone();
        for &w in &POSE_WEIGHTS {
            let trial: Vec<(String, f32)> = pose.iter().cloned().chain([(shape.name.clone(), w)]).collect();
            try_candidate(aspect, trial, &mut best);
        }
    }
    let Candidate { aspect, pose, template, cameras, .. } = best.expect("a best candidate");
    Scaled { aspect, pose, template, cameras, prepared }
}

/// Blendshape weights tried by automatic scaling, one blendshape at a time.
const POSE_WEIGHTS: [f32; 4] = [0.25, 0.5, 0.75, 1.0];

/// The blendshapes the pose search tries: those that move the surface more
/// within the image plane than in depth. The front and back silhouettes see
/// the first, but a sleeve swung toward the camera only as foreshortening,
/// which a shorter sleeve explains as well (and catalog garments lie flat).
fn pose_shapes(template: &Template) -> impl Iterator<Item = &cloth2tex_mesh::Blendshape> {
    template.blendshapes.iter().filter(|shape| {
        let (xy, z) = shape.offsets.iter().fold((0.0, 0.0), |(xy, z), o| (xy + o.truncate().length(), z + o.z.abs()));
        xy >= z
    })
}

/// The template posed by blendshape weights (graph nodes moved with their vertices).
fn posed(template: &Template, pose: &[(String, f32)]) -> Template {
    let mut t = template.clone();
    t.mesh = template.posed(pose).expect("the template's own blendshapes");
    t.graph.node_positions = t.graph.nodes.iter().map(|&v| t.mesh.positions[v as usize]).collect();
    t
}

/// Height-to-width stretches of the template tried by automatic scaling.
const ASPECTS: [f32; 7] = [0.8, 0.88, 0.94, 1.0, 1.06, 1.14, 1.25];

/// The template with every height multiplied by `aspect` (graph included).
fn stretch(mut t: Template, aspect: f32) -> Template {
    t.mesh.positions.iter_mut().for_each(|p| p.y *= aspect);
    t.graph.node_positions.iter_mut().for_each(|p| p.y *= aspect);
    t
}

/// Mean distance between the landmarks that `a` and `b` share (`None` if none).
pub fn mean_distance(a: &BTreeMap<String, Vec2>, b: &BTreeMap<String, Vec2>) -> Option<f32> {
    let d: Vec<f32> = a.iter().filter_map(|(l, p)| b.get(l).map(|q| p.distance(*q))).collect();
    (!d.is_empty()).then(|| d.iter().sum::<f32>() / d.len() as f32)
}

/// Mean absolute colour difference of a render and its photo inside both silhouettes.
pub fn photometric_error(render: &RgbaImage, view: &View) -> f32 {
    let (mut sum, mut n) = (0f64, 0usize);
    for ((r, p), m) in render.pixels().zip(view.image.pixels()).zip(view.mask.pixels()) {
        if r[3] == 255 && m[0] > 127 {
            sum += (0..3).map(|k| (r[k] as f64 - p[k] as f64).abs()).sum::<f64>() / 3.0;
            n += 1;
        }
    }
    (sum / n.max(1) as f64) as f32
}

/// IoU of a render's alpha (> 50%) against a mask.
pub fn alpha_iou(render: &RgbaImage, mask: &GrayImage) -> f32 {
    cloth2tex_metrics::iou(render.pixels().map(|p| p[3] > 127), mask.pixels().map(|m| m[0] > 127))
}
