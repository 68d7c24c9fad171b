//! `cloth2tex bench fit` and `bench auto`: Phase I on every pair of a
//! catalog folder of real photos (`<category>/<id>/front.jpg`,
//! hand-made masks, hand-placed landmarks), either with those masks and
//! landmarks as inputs or from the bare photos (automatic masks and
//! landmarks, scored against the hand-made ones).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use cloth2tex_eval::compose;
use cloth2tex_fit::{alpha_iou, mean_distance, FitConfig, Fitter, Levelling, View};
use cloth2tex_metrics::{mask_iou, psnr_masked, ssim_masked};
use cloth2tex_mesh::{library, BuildOptions, Template};
use glam::Vec2;
use image::GrayImage;
use serde::Serialize;


/// Figures of one pair, front and back.
#[derive(Serialize)]
pub struct PairFigures {
    /// `<category>/<id>`.
    pub pair: String,
    /// Template used.
    pub template: String,
    /// Silhouette IoU of the fit against the hand-made masks.
    pub iou: [f32; 2],
    /// Mean landmark error (pixels) of the fit against the hand-placed landmarks.
    pub landmark_error_px: [Option<f32>; 2],
    /// The same as a percentage of the image width.
    pub landmark_error_pct: [Option<f32>; 2],
    /// SSIM of the renders against the photos inside the hand-made masks.
    pub photo_ssim: [f64; 2],
    /// PSNR (dB) of the renders against the photos inside the hand-made masks.
    pub photo_psnr: [f64; 2],
    /// Automatic masks only: their IoU against the hand-made ones.
    pub mask_iou: Option<[f32; 2]>,
    /// How far the fit found each photo's garment to lean, where it turned
    /// it upright (degrees clockwise; 0: fitted as it was).
    pub tilt_degrees: [f32; 2],
    /// Seconds spent on automatic inputs (segmentation of both photos).
    pub auto_seconds: f64,
    /// Seconds for the fit itself.
    pub seconds: f64,
}

/// The pairs of a catalog folder: (category, pair folder), sorted.
pub fn catalog_pairs(root: &Path) -> Result<Vec<(String, PathBuf)>> {
    let mut out = Vec::new();
    for cat in std::fs::read_dir(root).with_context(|| format!("{}: cannot read the catalog", root.display()))? {
        let cat = cat?.path();
        if !cat.is_dir() {
            continue;
        }
        for pair in std::fs::read_dir(&cat)? {
            let pair = pair?.path();
            if pair.join("front.jpg").is_file() {
                out.push((cat.file_name().unwrap().to_string_lossy().into_owned(), pair));
            }
        }
    }
    out.sort();
    Ok(out)
}

/// One side of a catalog pair: the view to fit, the hand-made mask and
/// landmarks, and the seconds that loading the bare photo took.
pub(crate) type Side = (View, GrayImage, BTreeMap<String, Vec2>, f64);

/// `tilt`: degrees by which the photo, its mask and its landmarks are
/// turned clockwise first (see [`View::turned`]).
pub(crate) fn side(dir: &Path, side: &str, auto: bool, tilt: f32) -> Result<Side> {
    let (photo, mask, lm) =
        (dir.join(format!("{side}.jpg")), dir.join(format!("{side}_mask.png")), dir.join(format!("{side}_landmarks.json")));
    let mut quiet = |_m: String| {};
    let mut truth = View::load(&photo, Some(&mask), Some(&lm), &mut quiet)?;
    if tilt != 0.0 {
        truth = truth.turned(&Levelling::new(tilt, truth.image.dimensions()));
    }
    let start = Instant::now();
    let view = match (auto, tilt != 0.0) {
        (false, _) => truth.clone(),
        (true, false) => View::load(&photo, None, None, &mut quiet)?,
        (true, true) => View::from_image(truth.image.clone().into(), &photo, None, &mut quiet)?,
    };
    let seconds = if auto { start.elapsed().as_secs_f64() } else { 0.0 };
    let landmarks = truth.landmarks.clone();
    Ok((view, truth.mask, landmarks, seconds))
}

/// Fits every pair (`auto`: from the bare photos), its photos first turned
/// by `tilt` degrees (the front clockwise, the back anticlockwise); `out`
/// receives each fit's outputs when given. Figures are taken in the frame
/// of the photos as fitted (turned upright where the fit did so).
pub fn run(root: &Path, config: &FitConfig, auto: bool, tilt: f32, out: Option<&Path>, mut each: impl FnMut(&PairFigures)) -> Result<Vec<PairFigures>> {
    let fitter = Fitter::new(config.clone());
    let mut rows = Vec::new();
    for (category, dir) in catalog_pairs(root)? {
        let spec = library::spec(&category)?;
        let template = Template::builtin(&spec.name, &BuildOptions::default())?;
        let [(front, front_mask, front_lm, t0), (back, back_mask, back_lm, t1)] = [side(&dir, "front", auto, tilt)?, side(&dir, "back", auto, -tilt)?];
        let chose = Instant::now();
        let [front, back] = fitter.inputs(&template, &front, &back);
        let auto_seconds = t0 + t1 + if auto { chose.elapsed().as_secs_f64() } else { 0.0 };
        let start = Instant::now();
        let fit = fitter.fit(&template, &front, &back, &mut |_| {})?;
        let seconds = start.elapsed().as_secs_f64();
        let pair = format!("{category}/{}", dir.file_name().unwrap().to_string_lossy());
        let garment = cloth2tex::Garment::complete(&spec.name, fit, [front.into_owned(), back.into_owned()], None);
        if let Some(o) = out {
            let d = o.join(&pair);
            std::fs::create_dir_all(&d)?;
            garment.write_into(&d)?;
        }
        let (fit, [front, back]) = (&garment.fit, &garment.views);
        // The hand-made masks and landmarks where the fit turned the photos.
        let turned = |v: &View, mask: GrayImage, lm: BTreeMap<String, Vec2>| match v.levelling {
            Some(turn) => (turn.mask(&mask), lm.into_iter().map(|(k, p)| (k, turn.point(p))).collect()),
            None => (mask, lm),
        };
        let [(front_mask, front_lm), (back_mask, back_lm)] = [turned(front, front_mask, front_lm), turned(back, back_mask, back_lm)];
        let (masks, truths, views) = ([&front_mask, &back_mask], [&front_lm, &back_lm], [front, back]);
        let err: [Option<f32>; 2] = std::array::from_fn(|i| mean_distance(&fit.landmarks[i], truths[i]));
        // Renders on white, as the catalog photos are.
        let renders = fit.renders.each_ref().map(|r| compose(r, [255; 3]));
        let row = PairFigures {
            pair,
            template: spec.name.clone(),
            iou: std::array::from_fn(|i| alpha_iou(&fit.renders[i], masks[i])),
            landmark_error_px: err,
            landmark_error_pct: std::array::from_fn(|i| err[i].map(|e| 100.0 * e / views[i].image.width() as f32)),
            photo_ssim: std::array::from_fn(|i| ssim_masked(&renders[i], &views[i].image, masks[i])),
            photo_psnr: std::array::from_fn(|i| psnr_masked(&renders[i], &views[i].image, masks[i])),
            mask_iou: auto.then(|| std::array::from_fn(|i| mask_iou(&views[i].mask, masks[i]))),
            tilt_degrees: fit.report.tilt_degrees,
            auto_seconds,
            seconds,
        };
        each(&row);
        rows.push(row);
    }
    Ok(rows)
}
