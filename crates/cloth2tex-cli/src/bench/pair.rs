//! `cloth2tex bench pair`: each catalog pair's front and back joined side
//! by side (or one above the other) into one image, as many listings show
//! them, as it is (white) and composited onto marketplace-style
//! backgrounds; the image cut in two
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
    /// Views the image shows: 2 (front and back) is a pair; 1 (the front
    /// alone) and 3 (front, back and the front mirrored, as a listing with
    /// a third view) are to be refused, so any cut of them is wrong.
    pub views: usize,
    /// The cut column, or why the image was refused.
    pub cut: Result<u32, String>,
    /// Garment pixels (hand-made masks) on the wrong side of the cut.
    pub misplaced: usize,
    /// IoU of each half's automatic mask against the hand-made one (0 where refused).
    pub mask_iou: [f32; 2],
    /// Seconds to find the cut.
    pub seconds: f64,
}

/// How the images of one number of views, all to be refused, fared.
#[derive(Serialize)]
pub struct Refusals {
    /// Views each image shows (1 or 3).
    pub views: usize,
    /// Images of that many views.
    pub images: usize,
    /// How many of them were cut (each cut is wrong).
    pub cut: usize,
    /// Mean seconds to refuse (or cut) one.
    pub mean_seconds: f64,
}

impl Refusals {
    /// The figures of the `rows` that show `views` views.
    pub fn of(rows: &[Row], views: usize) -> Refusals {
        let set: Vec<&Row> = rows.iter().filter(|r| r.views == views).collect();
        let cut = set.iter().filter(|r| r.cut.is_ok()).count();
        let mean_seconds = set.iter().map(|r| r.seconds).sum::<f64>() / set.len().max(1) as f64;
        Refusals { views, images: set.len(), cut, mean_seconds }
    }
}

/// `first` and `second` side by side on one canvas of `ground`,
/// top-aligned (`stacked`: one above the other, left-aligned).
fn joined<P: image::Pixel<Subpixel = u8>>(first: &image::ImageBuffer<P, Vec<u8>>, second: &image::ImageBuffer<P, Vec<u8>>, ground: P, stacked: bool) -> image::ImageBuffer<P, Vec<u8>> {
    let (w, h) = if stacked { (first.width().max(second.width()), first.height() + second.height()) } else { (first.width() + second.width(), first.height().max(second.height())) };
    let mut out = image::ImageBuffer::from_pixel(w, h, ground);
    imageops::replace(&mut out, first, 0, 0);
    let (x, y) = if stacked { (0, first.height()) } else { (first.width(), 0) };
    imageops::replace(&mut out, second, x as i64, y as i64);
    out
}

/// The coordinate across which the garments are laid out: the column,
/// or the row where `stacked`.
fn along<T>(x: T, y: T, stacked: bool) -> T {
    if stacked {
        y
    } else {
        x
    }
}

/// Scores one joined image with its joined hand-made mask, the front
/// left (top, `stacked`) of `front_edge`; with `keep`, saves the image
/// there with the cut drawn in red and the two photos' boxes in green.
fn score(pair: &str, kind: String, image: &RgbImage, truth: &GrayImage, front_edge: u32, stacked: bool, template: &Template, fitter: &Fitter, keep: Option<&Path>) -> Result<Row> {
    let start = Instant::now();
    let found = pair_cut(image, None, &SegmentOptions::default()).map_err(|e| e.to_string());
    let seconds = start.elapsed().as_secs_f64();
    if let Some(dir) = keep {
        let mut shown = image.clone();
        if let Ok(p) = &found {
            let red = image::Rgb([255, 0, 0]);
            match p.stacked {
                true => (0..shown.width()).for_each(|x| shown.put_pixel(x, p.cut, red)),
                false => (0..shown.height()).for_each(|y| shown.put_pixel(p.cut, y, red)),
            }
            for &(x0, y0, x1, y1) in &p.photos {
                let green = image::Rgb([0, 170, 0]);
                (x0..x1).for_each(|x| [y0, y1 - 1].iter().for_each(|&y| shown.put_pixel(x, y, green)));
                (y0..y1).for_each(|y| [x0, x1 - 1].iter().for_each(|&x| shown.put_pixel(x, y, green)));
            }
        }
        std::fs::create_dir_all(dir)?;
        shown.save(dir.join(format!("{}_{kind}.jpg", pair.replace('/', "_"))))?;
    }
    // Which garment a truth pixel belongs to: the front's lie before its photo's edge.
    let front = |x: u32, y: u32| along(x, y, stacked) < front_edge;
    let (mut misplaced, mut mask_iou_pair) = (0, [0.0; 2]);
    if let Ok(p) = &found {
        // A cut across the other way is wrong too: every garment pixel is then misplaced on one side.
        misplaced = truth.enumerate_pixels().filter(|(x, y, v)| v[0] > 127 && (front(*x, *y) != (along(*x, *y, p.stacked) < p.cut) || p.stacked != stacked)).count();
        let views: Vec<Option<(View, GrayImage)>> = p
            .photos
            .iter()
            .zip([true, false])
            .map(|(&(x0, y0, x1, y1), is_front)| {
                let photo = image.view(x0, y0, x1 - x0, y1 - y0).to_image();
                let own = GrayImage::from_fn(x1 - x0, y1 - y0, |x, y| {
                    let v = truth.get_pixel(x0 + x, y0 + y)[0];
                    image::Luma([if front(x0 + x, y0 + y) == is_front { v } else { 0 }])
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
    Ok(Row { pair: pair.to_string(), kind, views: 2, cut, misplaced, mask_iou: mask_iou_pair, seconds })
}

/// Runs the joined catalog pairs of `root` and `per_pair` composites of
/// each (the background kinds in turn, seeds drawn from `seed`), then each
/// front photo alone and each pair with a third view, and their composites
/// alike (to be refused); `stacked`
/// joins the front above the back; `keep` receives each image with its
/// cut drawn.
pub fn run(root: &Path, per_pair: usize, seed: u64, stacked: bool, keep: Option<&Path>, mut each: impl FnMut(&Row)) -> Result<Vec<Row>> {
    // Masks are scored in the photos' frame: no levelling.
    let fitter = Fitter::new(FitConfig { level: false, ..Default::default() });
    let mut rows = Vec::new();
    for (index, (category, dir)) in catalog_pairs(root)?.into_iter().enumerate() {
        let template = Template::builtin(&library::spec(&category)?.name, &BuildOptions::default())?;
        let pair = format!("{category}/{}", dir.file_name().unwrap().to_string_lossy());
        let [front, back] = [truth(&dir, "front")?, truth(&dir, "back")?];
        let image = joined(&front.image, &back.image, image::Rgb([255; 3]), stacked);
        let mask = joined(&front.truth, &back.truth, image::Luma([0]), stacked);
        // A third view: the front mirrored after the back.
        let third = joined(&image, &imageops::flip_horizontal(&front.image), image::Rgb([255; 3]), stacked);
        let third_mask = joined(&mask, &imageops::flip_horizontal(&front.truth), image::Luma([0]), stacked);
        for (views, (image, mask)) in [(2, (&image, &mask)), (1, (&front.image, &front.truth)), (3, (&third, &third_mask))] {
            let mut run_one = |kind: String, image: &RgbImage, mask: &GrayImage, edge: u32| -> Result<()> {
                let name = match views {
                    1 => format!("single-{kind}"),
                    3 => format!("three-{kind}"),
                    _ => kind,
                };
                let row = Row { views, ..score(&pair, name, image, mask, edge, stacked, &template, &fitter, keep)? };
                each(&row);
                rows.push(row);
                Ok(())
            };
            // Where the front's photo ends in the joined image (all of it, for a front alone).
            let (w, h) = if views == 1 { image.dimensions() } else { front.image.dimensions() };
            let front_edge = along(w, h, stacked);
            run_one("catalog".into(), image, mask, front_edge)?;
            for k in 0..per_pair {
                let kind = Kind::ALL[(index + k) % Kind::ALL.len()];
                let s = seed.wrapping_mul(1_000_003).wrapping_add((index * 64 + k) as u64);
                let c = composite(image, mask, kind, s, image.width().max(image.height()));
                // The composite places the joined garments as one: the front's photo edge moves with them.
                let d = &c.draws;
                let edge = (d.zoom * front_edge as f32 + along(d.shift.0, d.shift.1, stacked)).round().max(0.0) as u32;
                let name = serde_json::to_value(kind)?.as_str().unwrap_or("composite").to_string();
                run_one(format!("{name}-{k}"), &c.image, &c.mask, edge)?;
            }
        }
    }
    Ok(rows)
}
