//! `cloth2tex bench segment`: automatic masks and the review checks on two
//! sets made from a catalog folder: its own photos as they are, and each
//! garment composited onto marketplace-style backgrounds (frames, banners
//! with text, price strips, logos, tinted and gradient grounds, shadows,
//! JPEG), with the hand-made masks as ground truth.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use cloth2tex_fit::{FitConfig, Fitter, View};
use cloth2tex_metrics::mask_iou;
use cloth2tex_mesh::{library, BuildOptions, Panel, Template};
use cloth2tex_synthetic::marketplace::{composite, Kind};
use image::{DynamicImage, GrayImage, RgbImage};
use serde::Serialize;

use super::fit::catalog_pairs;

/// Figures of one photo pair of either set.
#[derive(Serialize)]
pub struct Row {
    /// `<category>/<id>`.
    pub pair: String,
    /// `catalog` (the photo as it is) or the composite's background kind.
    pub kind: String,
    /// Seed of the composites (none for the catalog's own photos).
    pub seed: Option<u64>,
    /// IoU of the automatic masks against the true ones (0 where refused).
    pub mask_iou: [f32; 2],
    /// The segmentation's refusal, where it refused a view.
    pub refused: Option<String>,
    /// Whether the review checks flag the pair, and why.
    pub review: bool,
    /// The reasons.
    pub reasons: Vec<String>,
    /// Seconds of segmentation for both photos.
    pub seconds: f64,
}

/// One side of a pair to segment: the photo, its true mask, its name.
#[derive(Clone)]
pub(crate) struct Photo {
    pub(crate) image: RgbImage,
    pub(crate) truth: GrayImage,
    pub(crate) name: PathBuf,
}

/// The `side` photo of the pair folder `dir` with its hand-made mask.
pub(crate) fn truth(dir: &Path, side: &str) -> Result<Photo> {
    let name = dir.join(format!("{side}.jpg"));
    let view = View::load(&name, Some(&dir.join(format!("{side}_mask.png"))), None, &mut |_| {})?;
    Ok(Photo { image: view.image, truth: view.mask, name })
}

/// How pairs are scored: the fitter whose working size the mask choice
/// uses, whether pairs are reviewed, where photos and masks are kept.
struct How<'a> {
    fitter: &'a Fitter,
    review: bool,
    keep: Option<&'a Path>,
}

/// Segments both photos, lets the template choose among the candidate
/// masks, scores them and, with `review`, reviews the pair.
fn score(pair: &str, kind: String, seed: Option<u64>, sides: [Photo; 2], template: &Template, how: &How) -> Result<Row> {
    let How { fitter, review, keep } = *how;
    let start = Instant::now();
    let views: Vec<Result<View, String>> = sides
        .iter()
        .zip(Panel::BOTH)
        .map(|(p, panel)| {
            let view = View::from_image(DynamicImage::ImageRgb8(p.image.clone()), &p.name, None, &mut |_| {}).map_err(|e| e.to_string())?;
            Ok(view.with_best_mask(&template.mesh, panel, fitter.config.work_size).into_owned())
        })
        .collect();
    let seconds = start.elapsed().as_secs_f64();
    let mask_iou: [f32; 2] = std::array::from_fn(|i| views[i].as_ref().map_or(0.0, |v| mask_iou(&v.mask, &sides[i].truth)));
    let refused = views.iter().find_map(|v| v.as_ref().err().cloned());
    let (review, reasons) = match (&views[0], &views[1]) {
        (Ok(f), Ok(b)) if review => {
            let r = fitter.review(template, f, b);
            (r.review, r.reasons)
        }
        (Ok(_), Ok(_)) => (false, Vec::new()),
        _ => (true, vec!["segmentation refused".into()]),
    };
    if let Some(dir) = keep {
        let d = dir.join(pair).join(&kind);
        std::fs::create_dir_all(&d)?;
        for ((p, v), side) in sides.iter().zip(&views).zip(["front", "back"]) {
            p.image.save(d.join(format!("{side}.jpg")))?;
            p.truth.save(d.join(format!("{side}_mask.png")))?;
            if let Ok(v) = v {
                v.mask.save(d.join(format!("{side}_auto_mask.png")))?;
            }
        }
    }
    Ok(Row { pair: pair.to_string(), kind, seed, mask_iou, refused, review, reasons, seconds })
}

/// Runs both sets over the catalog at `root`: `per_pair` composites per
/// pair (the background kinds in turn), seeds drawn from `seed`; with
/// `review`, each pair is also reviewed after automatic scaling.
pub fn run(root: &Path, per_pair: usize, seed: u64, keep: Option<&Path>, review: bool, mut each: impl FnMut(&Row)) -> Result<Vec<Row>> {
    let fitter = Fitter::new(FitConfig::default());
    let how = How { fitter: &fitter, review, keep };
    let mut rows = Vec::new();
    let mut template: Option<Template> = None;
    for_each_pair(root, per_pair, seed, |set| {
        let name = library::spec(set.category)?.name;
        if template.as_ref().is_none_or(|t| t.name != name) {
            template = Some(Template::builtin(&name, &BuildOptions::default())?);
        }
        let row = score(set.pair, set.kind, set.seed, set.sides, template.as_ref().expect("built above"), &how)?;
        each(&row);
        rows.push(row);
        Ok(())
    })?;
    Ok(rows)
}

/// One photo pair of either set: a catalog pair as it is, or composited.
pub(crate) struct PairSet<'a> {
    /// The catalog's category folder.
    pub(crate) category: &'a str,
    /// `<category>/<id>`.
    pub(crate) pair: &'a str,
    /// `catalog`, or the composite's background kind and number.
    pub(crate) kind: String,
    /// Seed of the composite (none for the catalog's own photos).
    pub(crate) seed: Option<u64>,
    /// Front and back photos with their true masks.
    pub(crate) sides: [Photo; 2],
}

/// Calls `each` on every pair of the catalog at `root` as it is, then on
/// `per_pair` composites of it (the background kinds in turn, seeds drawn
/// from `seed`; one seed for both photos: a listing frames its front and
/// back alike).
pub(crate) fn for_each_pair(root: &Path, per_pair: usize, seed: u64, mut each: impl FnMut(PairSet) -> Result<()>) -> Result<()> {
    for (index, (category, dir)) in catalog_pairs(root)?.into_iter().enumerate() {
        let pair = format!("{category}/{}", dir.file_name().unwrap().to_string_lossy());
        let originals = [truth(&dir, "front")?, truth(&dir, "back")?];
        each(PairSet { category: &category, pair: &pair, kind: "catalog".into(), seed: None, sides: originals.clone() })?;
        for k in 0..per_pair {
            let kind = Kind::ALL[(index + k) % Kind::ALL.len()];
            let s = seed.wrapping_mul(1_000_003).wrapping_add((index * 64 + k) as u64);
            let sides: [Photo; 2] = std::array::from_fn(|i| {
                let o = &originals[i];
                let c = composite(&o.image, &o.truth, kind, s, o.image.width().max(o.image.height()));
                Photo { image: c.image, truth: c.mask, name: o.name.clone() }
            });
            let name = serde_json::to_value(kind)?.as_str().unwrap_or("composite").to_string();
            each(PairSet { category: &category, pair: &pair, kind: format!("{name}-{k}"), seed: Some(s), sides })?;
        }
    }
    Ok(())
}

/// Summary figures of one set.
#[derive(Serialize)]
pub struct Summary {
    /// Pairs in the set.
    pub pairs: usize,
    /// Mean automatic mask IoU over all photos.
    pub mean_mask_iou: f32,
    /// The lowest.
    pub min_mask_iou: f32,
    /// Photos whose mask IoU is below 0.8.
    pub wrong: usize,
    /// ... of which the review flags the pair.
    pub wrong_flagged: usize,
    /// Pairs whose masks are both at least 0.9.
    pub right: usize,
    /// ... of which the review flags the pair anyway.
    pub right_flagged: usize,
    /// Mean seconds of segmentation per pair.
    pub mean_seconds: f64,
}

/// The summary of `rows`.
pub fn summary<'a>(rows: impl Iterator<Item = &'a Row>) -> Summary {
    let rows: Vec<&Row> = rows.collect();
    let ious: Vec<(f32, bool)> = rows.iter().flat_map(|r| r.mask_iou.map(|m| (m, r.review))).collect();
    let right: Vec<&&Row> = rows.iter().filter(|r| r.mask_iou.iter().all(|&m| m >= 0.9)).collect();
    Summary {
        pairs: rows.len(),
        mean_mask_iou: ious.iter().map(|m| m.0).sum::<f32>() / ious.len().max(1) as f32,
        min_mask_iou: ious.iter().map(|m| m.0).fold(1.0, f32::min),
        wrong: ious.iter().filter(|m| m.0 < 0.8).count(),
        wrong_flagged: ious.iter().filter(|m| m.0 < 0.8 && m.1).count(),
        right: right.len(),
        right_flagged: right.iter().filter(|r| r.review).count(),
        mean_seconds: rows.iter().map(|r| r.seconds).sum::<f64>() / rows.len().max(1) as f64,
    }
}
