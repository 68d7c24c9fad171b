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
use image::imageops::{self, FilterType};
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

/// How a catalog's photos are made harder before they are fitted, their
/// masks and landmarks alike: turned, shrunk, re-encoded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Distortion {
    /// Degrees the front is turned clockwise (the back anticlockwise; see
    /// [`View::turned`]).
    pub tilt: f32,
    /// Scale of the photos (1 keeps their size).
    pub shrink: f32,
    /// The JPEG quality the photos are re-encoded at, if any.
    pub jpeg: Option<u8>,
}

impl Default for Distortion {
    fn default() -> Self {
        Distortion { tilt: 0.0, shrink: 1.0, jpeg: None }
    }
}

impl Distortion {
    /// `truth` (a photo with its hand-made mask and landmarks) distorted,
    /// turned the other way for a back view (`clockwise` false).
    pub fn apply(&self, mut truth: View, clockwise: bool) -> View {
        if self.tilt != 0.0 {
            let tilt = if clockwise { self.tilt } else { -self.tilt };
            truth = truth.turned(&Levelling::new(tilt, truth.image.dimensions()));
        }
        if self.shrink != 1.0 {
            let (w, h) = truth.image.dimensions();
            let (sw, sh) = (((w as f32 * self.shrink).round() as u32).max(1), ((h as f32 * self.shrink).round() as u32).max(1));
            truth.image = imageops::resize(&truth.image, sw, sh, FilterType::Triangle);
            truth.mask = cloth2tex_segment::morphology::resized(&truth.mask, sw, sh);
            let scale = Vec2::new(sw as f32 / w as f32, sh as f32 / h as f32);
            truth.landmarks.values_mut().for_each(|p| *p *= scale);
        }
        if let Some(quality) = self.jpeg {
            truth.image = cloth2tex_synthetic::marketplace::jpeg_round_trip(&truth.image, quality);
        }
        truth
    }
}

/// One side of a catalog pair, its photo, mask and landmarks distorted
/// first (`clockwise`: the front's way of turning).
pub(crate) fn side(dir: &Path, side: &str, auto: bool, distortion: &Distortion, clockwise: bool) -> Result<Side> {
    let (photo, mask, lm) =
        (dir.join(format!("{side}.jpg")), dir.join(format!("{side}_mask.png")), dir.join(format!("{side}_landmarks.json")));
    let mut quiet = |_m: String| {};
    let truth = distortion.apply(View::load(&photo, Some(&mask), Some(&lm), &mut quiet)?, clockwise);
    let distorted = *distortion != Distortion::default();
    let start = Instant::now();
    let view = match (auto, distorted) {
        (false, _) => truth.clone(),
        (true, false) => View::load(&photo, None, None, &mut quiet)?,
        (true, true) => View::from_image(truth.image.clone().into(), &photo, None, &mut quiet)?,
    };
    let seconds = if auto { start.elapsed().as_secs_f64() } else { 0.0 };
    let landmarks = truth.landmarks.clone();
    Ok((view, truth.mask, landmarks, seconds))
}

/// Fits every pair (`auto`: from the bare photos), its photos first
/// distorted (see [`Distortion`]); `out` receives each fit's outputs when
/// given. Figures are taken in the frame of the photos as fitted (turned
/// upright where the fit did so).
pub fn run(
    root: &Path,
    config: &FitConfig,
    auto: bool,
    distortion: &Distortion,
    out: Option<&Path>,
    mut each: impl FnMut(&PairFigures),
) -> Result<Vec<PairFigures>> {
    let fitter = Fitter::new(config.clone());
    let mut rows = Vec::new();
    for (category, dir) in catalog_pairs(root)? {
        let spec = library::spec(&category)?;
        let template = Template::builtin(&spec.name, &BuildOptions::default())?;
        let [(front, front_mask, front_lm, t0), (back, back_mask, back_lm, t1)] = [side(&dir, "front", auto, distortion, true)?, side(&dir, "back", auto, distortion, false)?];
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

#[cfg(test)]
mod tests {
    use super::*;
    use image::Luma;

    /// A 200 x 160 photo of a dark 80 x 60 rectangle at (40, 50) on white,
    /// its mask, and a landmark at the rectangle's top-left corner.
    fn view() -> View {
        let inside = |x: u32, y: u32| (40..120).contains(&x) && (50..110).contains(&y);
        let photo = image::RgbImage::from_fn(200, 160, |x, y| image::Rgb(if inside(x, y) { [40, 60, 120] } else { [250; 3] }));
        let mask = GrayImage::from_fn(200, 160, |x, y| Luma([if inside(x, y) { 255 } else { 0 }]));
        let mut v = View::from_image(photo.into(), Path::new("t.jpg"), Some((&mask, Path::new("t_mask.png"))), &mut |_| {}).unwrap();
        v.landmarks.insert("corner".into(), Vec2::new(40.0, 50.0));
        v
    }

    /// Whether the mask holds the garment just inside the corner landmark.
    fn corner_on_mask(v: &View) -> bool {
        let p = v.landmarks["corner"];
        let centroid = {
            let on: Vec<Vec2> = v.mask.enumerate_pixels().filter(|(_, _, m)| m[0] > 127).map(|(x, y, _)| Vec2::new(x as f32, y as f32)).collect();
            on.iter().copied().sum::<Vec2>() / on.len() as f32
        };
        let inside = p + (centroid - p).normalize() * 3.0;
        v.mask.get_pixel(inside.x as u32, inside.y as u32)[0] > 127 && v.mask.get_pixel((p.x - 3.0) as u32, (p.y - 3.0) as u32)[0] <= 127
    }

    #[test]
    fn shrinking_and_reencoding_scale_photo_mask_and_landmarks_alike() {
        let d = Distortion { shrink: 0.5, jpeg: Some(40), ..Distortion::default() };
        let v = d.apply(view(), true);
        assert_eq!((v.image.dimensions(), v.mask.dimensions()), ((100, 80), (100, 80)));
        let area = v.mask.pixels().filter(|p| p[0] > 127).count() as i64;
        assert!((area - 40 * 30).abs() <= 70, "mask area {area}, not a quarter of 80 x 60");
        assert_eq!(v.landmarks["corner"], Vec2::new(20.0, 25.0));
        assert!(corner_on_mask(&v));
        // The re-encode moves colours a little, not the garment.
        let (garment, ground) = (v.image.get_pixel(40, 40), v.image.get_pixel(5, 5));
        assert!(garment[2] > 90 && garment[0] < 80 && ground[0] > 235, "{garment:?} {ground:?}");
        assert_ne!(v.image, Distortion { jpeg: None, ..d }.apply(view(), true).image, "the re-encode changed nothing");
    }

    #[test]
    fn the_back_turns_the_other_way_and_both_are_shrunk_after_turning() {
        let d = Distortion { tilt: 10.0, shrink: 0.5, jpeg: None };
        let turned = Distortion { shrink: 1.0, ..d }.apply(view(), true);
        let (front, back) = (d.apply(view(), true), d.apply(view(), false));
        let (tw, th) = turned.image.dimensions();
        assert_eq!(front.image.dimensions(), ((tw as f32 * 0.5).round() as u32, (th as f32 * 0.5).round() as u32));
        assert!(corner_on_mask(&front) && corner_on_mask(&back));
        // Turned clockwise, the top-left corner rises; anticlockwise, it falls.
        let centre_y = front.image.height() as f32 / 2.0;
        assert!(front.landmarks["corner"].y < back.landmarks["corner"].y - 5.0, "{:?} {:?}", front.landmarks, back.landmarks);
        assert!(back.landmarks["corner"].y < centre_y);
        assert_eq!(Distortion::default().apply(view(), true).image, view().image, "no distortion, no change");
    }
}
