//! Phase I of cloth2tex: fits a garment template to a front/back photo pair
//! and recovers the UV texture from both views. [`Fitter::fit`] runs the
//! method's four stages in turn: the inputs (each [`View`]'s photo, mask and
//! landmarks, the automatic masks the template explains best, turned
//! upright where the garment leans), automatic scaling (a camera per view, one
//! stretch and pose of the template), silhouette matching of the
//! deformation graph, and texture recovery; then it renders the result and
//! measures it ([`Report`]).

mod adam;
mod bake;
mod choose;
mod config;
mod deform;
mod error;
mod facing;
mod figures;
mod frame;
#[cfg(test)]
mod gradient_tests;
mod inputs;
mod level;
mod mask_choice;
mod optimize;
mod regions;
mod report;
mod review;
mod rotation;
mod scaling;
mod silhouette;
mod silhouette_runs;
mod texture_size;

/// Texture recovery pieces other crates build on (evaluation baselines,
/// synthetic data): projecting photos into the UV texture, filling holes.
pub mod texture {
    pub use crate::bake::{bake, fill_holes, sample, Photo, MIN_FACING};
    pub use crate::facing::{encode_normal, normal_map};
    pub use cloth2tex_raster::UvRaster;
}

/// Inner pieces of the fit, public for this crate's own tests only: not a
/// stable interface.
#[doc(hidden)]
pub mod pieces {
    pub use crate::frame::{mask_box, WorkFrame};
}

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::time::Instant;

use cloth2tex_mesh::{Mesh, Panel, Template};
use cloth2tex_raster::{render, Material, OrthoCamera, Projection, RenderOptions, Shading, UvRaster};
use glam::Vec2;
use image::{GrayImage, RgbaImage};

pub use cloth2tex_mesh::labelme::write_labelme;
pub use cloth2tex_mesh::landmarks::VOCABULARY;
pub use choose::{cues, Cues, TemplateScore, CHOICE_WORK_SIZE};
pub use config::{FitConfig, Optimizer, TextureMethod, Weights, STEPS, TEXTURE_SIZES, WORK_SIZES};
pub use error::FitError;
pub use figures::{alpha_iou, mean_distance, photometric_error};
pub use inputs::{alpha_mask, jpeg_is_whole, open_image, read_labelme, MaskSource, View, MAX_PIXELS, MIN_MASK_PIXELS, MIN_SIDE};
pub use level::{ground_colour, inside_page, tilt, Levelling, Tilt, MAX_TILT, MIN_GAIN, MIN_SYMMETRY, MIN_TILT};
pub use mask_choice::{MAX_OUTLINE_SHARE, SWITCH_MARGIN};
pub use report::{Event, Fit, Report, StageReport};
pub use review::Review;
pub use texture_size::{auto_texture_size, TextureSize, AUTO_MAX, AUTO_MIN, AUTO_STEP};

use frame::WorkFrame;
use scaling::{planned_candidates, scale_in_frames, Scaled, Search};
use silhouette::ViewTarget;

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
    pub fn review(&self, template: &Template, front: &View, back: &View) -> Review {
        let chosen = self.inputs(template, front, back);
        let views = [&*chosen[0], &*chosen[1]];
        let (_, scaled) = scale_in_frames(template, &views, self.config.work_size, Search::Full, &mut |_| {});
        review::review_views(views, [scaled.cameras[0].1, scaled.cameras[1].1])
    }

    /// The `front` and `back` views as the fit uses them: with the
    /// automatic masks `template` explains best (see
    /// [`View::with_best_mask`]), then turned upright where they lean (see
    /// [`View::levelled`]; unless `config.level` is off). The lean is
    /// measured on the chosen mask: a mask that took a shadow in is
    /// lopsided. Views prepared so come back borrowed.
    pub fn inputs<'a>(&self, template: &Template, front: &'a View, back: &'a View) -> [Cow<'a, View>; 2] {
        // A view levelled may have new automatic masks to choose from.
        let best = |v: &View, panel| v.with_best_mask(&template.mesh, panel, self.config.work_size).into_owned();
        let prepare = |view: &'a View, panel: Panel| match view.with_best_mask(&template.mesh, panel, self.config.work_size) {
            chosen if !self.config.level => chosen,
            Cow::Borrowed(v) => match v.levelled() {
                Cow::Borrowed(upright) => Cow::Borrowed(upright),
                Cow::Owned(levelled) => Cow::Owned(best(&levelled, panel)),
            },
            Cow::Owned(v) => Cow::Owned(best(&v.levelled(), panel)),
        };
        [prepare(front, Panel::Front), prepare(back, Panel::Back)]
    }

    /// Fits `template` to the `front` and `back` views.
    pub fn fit(&self, template: &Template, front: &View, back: &View, events: &mut dyn FnMut(Event)) -> Result<Fit, FitError> {
        let cfg = &self.config;
        cfg.check()?;
        let mut log = Log { events, warnings: Vec::new(), stages: Vec::new() };

        // 0. The inputs, with the automatic masks the template explains best, upright.
        let chosen = self.inputs(template, front, back);
        let views = [&*chosen[0], &*chosen[1]];
        warn_of_sizes(views, &mut log);
        warn_of_levelling(views, &mut log);

        // A template cut from a pattern keeps its flat pattern for the fitted one.
        let template_positions = (!template.shape.is_empty()).then(|| template.mesh.positions.clone());

        // 1. Automatic scaling.
        let scaling = automatic_scaling(template, views, cfg.work_size, &mut log);
        let template = &scaling.template;

        // 2. Silhouette matching.
        let (mesh, losses) = match_silhouettes(template, &scaling.targets, cfg, &mut log)?;
        // Cameras at input resolution.
        let cameras: [OrthoCamera; 2] = std::array::from_fn(|i| {
            scaling.frames[i].photo_camera(&scaling.targets[i].camera, views[i].image.width(), views[i].image.height())
        });

        // 3. Texture recovery.
        let texture_size = cfg.texture_size.resolve(template, [&views[0].mask, &views[1].mask]);
        let (texture, observed, observed_fraction) = recover_texture(&mesh, views, &cameras, cfg, texture_size, &mut log);

        // Renders and figures.
        let t0 = Instant::now();
        let opts = RenderOptions { material: Material::Texture(&texture), shading: Shading::Emission, supersample: 2 };
        let renders: [RgbaImage; 2] = std::array::from_fn(|i| render(&mesh, &cameras[i], &opts));
        let iou: [f32; 2] = std::array::from_fn(|i| alpha_iou(&renders[i], &views[i].mask));
        let photometric_error: [f32; 2] = std::array::from_fn(|i| photometric_error(&renders[i], views[i]));
        let landmarks: [BTreeMap<String, Vec2>; 2] = std::array::from_fn(|i| {
            let ids = template.landmarks.view(Panel::BOTH[i]);
            ids.iter().map(|(l, &v)| (l.clone(), cameras[i].project(mesh.positions[v as usize]).truncate())).collect()
        });
        let landmark_error_px: [Option<f32>; 2] = std::array::from_fn(|i| mean_distance(&landmarks[i], &views[i].landmarks));
        log.finished("render", t0, None);

        let Log { warnings, stages, .. } = log;
        let [front, back] = views;
        let report = Report {
            iou,
            masks: [front.mask_source, back.mask_source],
            mask_how: [front.mask_how.clone(), back.mask_how.clone()],
            scaling_iou: scaling.iou,
            aspect: scaling.aspect,
            pose: scaling.pose.into_iter().collect(),
            landmark_error_px,
            photometric_error,
            stages,
            observed_fraction,
            texture_size,
            losses,
            config: cfg.clone(),
            warnings,
            tilt_degrees: views.map(|v| v.levelling.map_or(0.0, |l| -l.degrees)),
            review: scaling.review,
        };
        Ok(Fit { mesh, panels: template.face_panels.clone(), template_positions, texture, observed, cameras, renders, landmarks, report })
    }
}

/// What a fit gathers as it runs: the events it reports, the warnings it
/// raises and each stage's seconds.
struct Log<'e> {
    /// Where progress and warnings go as they happen.
    events: &'e mut dyn FnMut(Event),
    /// The warnings raised so far.
    warnings: Vec<String>,
    /// The stages finished so far.
    stages: Vec<StageReport>,
}

impl Log<'_> {
    /// Reports the warning `message` and keeps it for the report.
    fn warn(&mut self, message: String) {
        (self.events)(Event::Warning(message.clone()));
        self.warnings.push(message);
    }

    /// Records that stage `name`, started at `start`, has ended with `loss`.
    fn finished(&mut self, name: &'static str, start: Instant, loss: Option<f32>) {
        self.stages.push(StageReport { name, seconds: start.elapsed().as_secs_f64(), loss });
    }
}

/// Stage 0, the inputs: photos of different sizes are fitted with a camera
/// each, which the user should know.
fn warn_of_sizes([front, back]: [&View; 2], log: &mut Log) {
    if front.image.dimensions() != back.image.dimensions() {
        log.warn(format!(
            "{} is {}x{} but {} is {}x{}: each view is fitted with its own camera",
            front.source.display(),
            front.image.width(),
            front.image.height(),
            back.source.display(),
            back.image.width(),
            back.image.height()
        ));
    }
}

/// Stage 0, the inputs: a photo turned upright is said, since every
/// output shows it so.
fn warn_of_levelling(views: [&View; 2], log: &mut Log) {
    for view in views {
        if let Some(turn) = view.levelling {
            let way = if turn.degrees < 0.0 { "clockwise" } else { "anticlockwise" };
            log.warn(format!(
                "{}: the garment leans {:.1} degrees {way}: the photo was turned upright before fitting, and the outputs show it so",
                view.source.display(),
                turn.degrees.abs()
            ));
        }
    }
}

/// What automatic scaling hands on to the later stages.
struct Scaling {
    /// The template's height-to-width stretch.
    aspect: f32,
    /// The blendshape weights of its pose.
    pose: Vec<(String, f32)>,
    /// The posed and stretched template.
    template: Template,
    /// Per view, the working frame.
    frames: Vec<WorkFrame>,
    /// Per view, the IoU of the scaled template with the mask.
    iou: [f32; 2],
    /// The checks that do not trust the mask.
    review: Review,
    /// Per view, what silhouette matching fits to.
    targets: Vec<ViewTarget>,
}

/// Stage 1, automatic scaling at working resolution (`work_size` pixels on
/// the longer side): per view a camera (scale, placement), and one
/// height-to-width stretch and pose of the template shared by both views
/// (garments differ in proportions).
fn automatic_scaling(template: &Template, views: [&View; 2], work_size: u32, log: &mut Log) -> Scaling {
    let t0 = Instant::now();
    (log.events)(Event::Stage("scaling", planned_candidates(template)));
    for (view, panel) in views.iter().zip(Panel::BOTH) {
        let known = template.landmarks.view(panel);
        if view.landmarks.is_empty() {
            log.warn(format!(
                "{}: no landmarks given: the landmark term is off for this view and its landmarks are read off the fit",
                view.source.display()
            ));
        } else if !view.landmarks.keys().any(|label| known.contains_key(label)) {
            log.warn(format!("{}: none of its landmark labels exist on template `{}`", view.source.display(), template.name));
        }
    }
    let (frames, scaled) = scale_in_frames(template, &views, work_size, Search::Full, &mut *log.events);
    let Scaled { aspect, pose, template, cameras, prepared } = scaled;
    let iou = [cameras[0].1, cameras[1].1];
    let review = review::review_views(views, iou);
    for reason in &review.reasons {
        log.warn(format!("needs review: {reason}"));
    }
    let targets: Vec<ViewTarget> =
        prepared.into_iter().zip(&cameras).map(|((mask, landmarks), (camera, _))| ViewTarget { camera: *camera, mask, landmarks }).collect();
    log.finished("scaling", t0, None);
    Scaling { aspect, pose, template, frames, iou, review, targets }
}

/// Stage 2, silhouette matching: the deformation graph of the scaled
/// `template` optimised against both views' `targets`. Returns the fitted
/// mesh (the best step's) and the loss per step.
fn match_silhouettes(template: &Template, targets: &[ViewTarget], cfg: &FitConfig, log: &mut Log) -> Result<(Mesh, Vec<f32>), FitError> {
    let t0 = Instant::now();
    (log.events)(Event::Stage("silhouette", cfg.steps));
    let deformer = deform::Deformer::new(template);
    let (lo, hi) = template.mesh.bounds();
    let extent = lo.abs().max(hi.abs()).max_element();
    let events = &mut *log.events;
    let fitted = silhouette::fit(&deformer, &template.mesh.faces, extent, targets, &cfg.weights, cfg.steps, cfg.optimizer, cfg.sigma, &mut |s, l| {
        events(Event::Step(s, l))
    });
    if fitted.losses.iter().any(|l| !l.is_finite()) || fitted.positions.iter().any(|p| !p.is_finite()) {
        return Err(FitError::Diverged(format!(
            "silhouette matching diverged (loss became NaN at step {}): check the masks and landmarks",
            fitted.losses.len()
        )));
    }
    let best_loss = fitted.losses.get(fitted.best_step).copied();
    log.finished("silhouette", t0, best_loss);
    let mut mesh = template.mesh.clone();
    mesh.positions = fitted.positions;
    Ok((mesh, fitted.losses))
}

/// Stage 3, texture recovery: both photos baked into the fitted `mesh`'s UV
/// texture of `size` texels a side, then optimised where the configuration
/// says so. Returns the
/// texture, its observed texels and their share of the panels' texels.
fn recover_texture(mesh: &Mesh, views: [&View; 2], cameras: &[OrthoCamera; 2], cfg: &FitConfig, size: u32, log: &mut Log) -> (RgbaImage, GrayImage, f32) {
    let t0 = Instant::now();
    (log.events)(Event::Stage("texture", 1));
    let photos: Vec<bake::Photo> = (0..2).map(|i| bake::Photo { camera: cameras[i], image: &views[i].image, mask: &views[i].mask }).collect();
    let uv = UvRaster::new(mesh, size);
    let (baked, observed) = bake::bake(mesh, &photos, &uv);
    (log.events)(Event::Step(0, 0.0));
    let used = uv.used();
    let texture = match cfg.texture {
        TextureMethod::Bake => baked,
        TextureMethod::Optimize(steps) => {
            (log.events)(Event::Stage("optimize", steps));
            let events = &mut *log.events;
            optimize::optimize(mesh, &photos, &baked, &used, steps, &mut |s, l| events(Event::Step(s, l)))
        }
    };
    log.finished("texture", t0, None);
    let n_used = used.as_raw().iter().filter(|&&u| u > 0).count();
    let n_seen = observed.as_raw().iter().filter(|&&u| u > 0).count();
    (texture, observed, n_seen as f32 / n_used.max(1) as f32)
}
