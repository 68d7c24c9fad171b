//! `cloth2tex bench pair`: each catalog pair's front and back joined side
//! by side into one image, as many listings show them, as it is (white)
//! and composited onto marketplace-style backgrounds; the image cut in two
//! ([`pair_cut`]) and each photo's automatic mask scored against the
//! hand-made one.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use cloth2tex_fit::{FitConfig, Fitter, View};
use cloth2tex_metrics::mask_iou;
use cloth2tex_mesh::{library, BuildOptions, Template};
use cloth2tex_segment::{pair_cut, SegmentOptions};
use cloth2tex_synthetic::marketplace::{composite, Kind};
use image::{imageops, GenericImageView, GrayImage, RgbImage};
use serde::Serialize;

use super::fit::catalog_pairs;
use super::segment::truth;

/// Figures of one joined image.
#[derive(Serialize)]
pub struct Row {
    /// `<category>/<id>`.
    pub pair: String,
    /// `catalog` (the photos joined as they are) or the background kind.
    pub kind: String,
    /// The front photo alone, which is to be refused: any cut is wrong.
    pub single: bool,
    /// The cut column, or why the image was refused.
    pub cut: Result<u32, String>,
    /// Garment pixels (hand-made masks) on the wrong side of the cut.
    pub misplaced: usize,
    /// IoU of each half's automatic mask against the hand-made one (0 where refused).
    pub mask_iou: [f32; 2],
    /// Seconds to find the cut.
    pub seconds: f64,
}

/// `left` and `right` side by side on one canvas of `ground`, top-aligned.
fn joined<P: image::Pixel<Subpixel = u8>>(left: &image::ImageBuffer<P, Vec<u8>>, right: &image::ImageBuffer<P, Vec<u8>>, ground: P) -> image::ImageBuffer<P, Vec<u8>> {
    let mut out = image::ImageBuffer::from_pixel(left.width() + right.width(), left.height().max(right.height()), ground);
    imageops::replace(&mut out, left, 0, 0);
    imageops::replace(&mut out, right, left.width() as i64, 0);
    out
}

/// Scores one joined image with its joined hand-made mask, the front
/// left; with `keep`, saves the image there with the cut drawn in red
/// and the two photos' boxes in green.
fn score(pair: &str, kind: String, image: &RgbImage, truth: &GrayImage, front_width: u32, template: &Template, fitter: &Fitter, keep: Option<&Path>) -> Result<Row> {
    let start = Instant::now();
    let found = pair_cut(image, None, &SegmentOptions::default()).map_err(|e| e.to_string());
    let seconds = start.elapsed().as_secs_f64();
    if let Some(dir) = keep {
        let mut shown = image.clone();
        if let Ok(p) = &found {
            (0..shown.height()).for_each(|y| shown.put_pixel(p.cut, y, image::Rgb([255, 0, 0])));
            for &(x0, y0, x1, y1) in &p.photos {
                let green = image::Rgb([0, 170, 0]);
                (x0..x1).for_each(|x| [y0, y1 - 1].iter().for_each(|&y| shown.put_pixel(x, y, green)));
                (y0..y1).for_each(|y| [x0, x1 - 1].iter().for_each(|&x| shown.put_pixel(x, y, green)));
            }
        }
        std::fs::create_dir_all(dir)?;
        shown.save(dir.join(format!("{}_{kind}.jpg", pair.replace('/', "_"))))?;
    }
    // Which garment a truth pixel belongs to: the front's lie left of its photo's edge.
    let (mut misplaced, mut mask_iou_pair) = (0, [0.0; 2]);
    if let Ok(p) = &found {
        misplaced = truth.enumerate_pixels().filter(|(x, _, v)| v[0] > 127 && ((*x < front_width) != (*x < p.cut))).count();
        let views: Vec<Option<(View, GrayImage)>> = p
            .photos
            .iter()
            .zip([true, false])
            .map(|(&(x0, y0, x1, y1), front)| {
                let photo = image.view(x0, y0, x1 - x0, y1 - y0).to_image();
                let own = GrayImage::from_fn(x1 - x0, y1 - y0, |x, y| {
                    let v = truth.get_pixel(x0 + x, y0 + y)[0];
                    image::Luma([if (x0 + x < front_width) == front { v } else { 0 }])
                });
                View::from_image(photo.into(), Path::new(pair), None, &mut |_| {}).ok().map(|v| (v, own))
            })
            .collect();
        if let [Some((f, ft)), Some((b, bt))] = &views[..] {
            let [f, b] = fitter.inputs(template, f, b);
            mask_iou_pair = [mask_iou(&f.mask, ft), mask_iou(&b.mask, bt)];
        }
    }
    let cut = found.map(|p| p.cut);
    Ok(Row { pair: pair.to_string(), kind, single: false, cut, misplaced, mask_iou: mask_iou_pair, seconds })
}

/// Runs the joined catalog pairs of `root` and `per_pair` composites of
/// each (the background kinds in turn, seeds drawn from `seed`), then each
/// front photo alone and its composites alike (to be refused); `keep`
/// receives each image with its cut drawn.
pub fn run(root: &Path, per_pair: usize, seed: u64, keep: Option<&Path>, mut each: impl FnMut(&Row)) -> Result<Vec<Row>> {
    // Masks are scored in the photos' frame: no levelling.
    let fitter = Fitter::new(FitConfig { level: false, ..Default::default() });
    let mut rows = Vec::new();
    for (index, (category, dir)) in catalog_pairs(root)?.into_iter().enumerate() {
        let template = Template::builtin(&library::spec(&category)?.name, &BuildOptions::default())?;
        let pair = format!("{category}/{}", dir.file_name().unwrap().to_string_lossy());
        let [front, back] = [truth(&dir, "front")?, truth(&dir, "back")?];
        let image = joined(&front.image, &back.image, image::Rgb([255; 3]));
        let mask = joined(&front.truth, &back.truth, image::Luma([0]));
        for (single, (image, mask)) in [(false, (&image, &mask)), (true, (&front.image, &front.truth))] {
            let mut run_one = |kind: String, image: &RgbImage, mask: &GrayImage, edge: u32| -> Result<()> {
                let name = if single { format!("single-{kind}") } else { kind };
                let row = Row { single, ..score(&pair, name, image, mask, edge, &template, &fitter, keep)? };
                each(&row);
                rows.push(row);
                Ok(())
            };
            run_one("catalog".into(), image, mask, if single { image.width() } else { front.image.width() })?;
            for k in 0..per_pair {
                let kind = Kind::ALL[(index + k) % Kind::ALL.len()];
                let s = seed.wrapping_mul(1_000_003).wrapping_add((index * 64 + k) as u64);
                let c = composite(image, mask, kind, s, image.width());
                // The composite scales the joined garments as one: the front's photo edge moves with them.
                let edge = if single { c.image.width() } else { column_between(&c.mask) };
                let name = serde_json::to_value(kind)?.as_str().unwrap_or("composite").to_string();
                run_one(format!("{name}-{k}"), &c.image, &c.mask, edge)?;
            }
        }
    }
    Ok(rows)
}

/// The middle of the widest run of empty columns inside `mask`'s box:
/// where the front's garment ends and the back's begins.
fn column_between(mask: &GrayImage) -> u32 {
    let full: Vec<bool> = (0..mask.width()).map(|x| (0..mask.height()).any(|y| mask.get_pixel(x, y)[0] > 127)).collect();
    let (first, last) = (full.iter().position(|&f| f).unwrap_or(0), full.iter().rposition(|&f| f).unwrap_or(0));
    let (mut best, mut run_start) = ((0, first), None);
    for x in first..=last {
        match (full[x], run_start) {
            (false, None) => run_start = Some(x),
            (true, Some(s)) => {
                if x - s > best.0 {
                    best = (x - s, (s + x) / 2);
                }
                run_start = None;
            }
            _ => {}
        }
    }
    best.1 as u32
}
