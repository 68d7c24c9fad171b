//! Which template explains a photo pair best (`--category auto`): every
//! template's automatic scaling, in a small working frame, scored by its
//! silhouette IoU on both views.

use cloth2tex_mesh::Template;
use cloth2tex_raster::plain::raster_coverage;
use cloth2tex_raster::Projection;
use image::GrayImage;
use rayon::prelude::*;
use serde::Serialize;

use crate::inputs::View;
use crate::scaling::{scale_in_frames, Search};
use crate::Fitter;

/// Working size of the template scores (pixels on the longer side): a
/// quarter of the fit's area, enough to tell sleeves and legs apart.
pub const CHOICE_WORK_SIZE: u32 = 128;

/// How well one template's automatic scaling explains a photo pair.
#[derive(Clone, Debug, Serialize)]
pub struct TemplateScore {
    /// The template's name.
    pub template: String,
    /// Silhouette IoU after automatic scaling, front and back.
    pub iou: [f32; 2],
    /// The mean IoU of [`BANDS`] rows and as many columns of the garment's
    /// box, front and back: thin parts (shoulders, a gap between the legs
    /// or beside a sleeve) weigh as much as the body.
    pub bands: [f32; 2],
    /// The template's height-to-width stretch that automatic scaling chose.
    pub aspect: f32,
    /// The mean of the two.
    pub score: f32,
}

impl Fitter {
    /// Scores every one of `templates` on the `front` and `back` views (as
    /// given: their masks are not chosen per template), best first.
    pub fn score_templates(&self, templates: &[&Template], front: &View, back: &View) -> Vec<TemplateScore> {
        let views = [front, back];
        let mut scores: Vec<TemplateScore> = templates
            .par_iter()
            .map(|t| {
                let (_, scaled) = scale_in_frames(t, &views, CHOICE_WORK_SIZE, Search::Grids, &mut |_| {});
                let iou = [scaled.cameras[0].1, scaled.cameras[1].1];
                let bands: [f32; 2] = std::array::from_fn(|i| {
                    let cam = &scaled.cameras[i].0;
                    let mask = &scaled.prepared[i].0;
                    let pix: Vec<glam::Vec3> = scaled.template.mesh.positions.iter().map(|p| cam.project(*p)).collect();
                    let covered = raster_coverage(&pix, &scaled.template.mesh.faces, mask.height() as usize, mask.width() as usize);
                    band_iou(&covered, mask)
                });
                TemplateScore { template: t.name.clone(), iou, bands, aspect: scaled.aspect, score: 0.25 * (iou[0] + iou[1] + bands[0] + bands[1]) }
            })
            .collect();
        scores.sort_by(|a, b| b.score.total_cmp(&a.score).then_with(|| a.template.cmp(&b.template)));
        scores
    }
}

/// Rows (and columns) of the garment's box that [`TemplateScore::bands`] scores.
pub const BANDS: usize = 8;

/// The mean IoU of `covered` and `mask` over [`BANDS`] rows and as many
/// columns of the box of both.
fn band_iou(covered: &[bool], mask: &GrayImage) -> f32 {
    let w = mask.width() as usize;
    let inside = |i: usize| mask.as_raw()[i] > 127;
    let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
    for i in (0..covered.len()).filter(|&i| covered[i] || inside(i)) {
        let (x, y) = (i % w, i / w);
        (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x + 1), y1.max(y + 1));
    }
    if x0 >= x1 || y0 >= y1 {
        return 0.0;
    }
    // Per band: [intersection, union], rows first.
    let mut counts = vec![[0usize; 2]; 2 * BANDS];
    for y in y0..y1 {
        for x in x0..x1 {
            let (c, m) = (covered[y * w + x], inside(y * w + x));
            for band in [(y - y0) * BANDS / (y1 - y0), BANDS + (x - x0) * BANDS / (x1 - x0)] {
                counts[band][0] += usize::from(c && m);
                counts[band][1] += usize::from(c || m);
            }
        }
    }
    counts.iter().map(|[i, u]| *i as f32 / (*u).max(1) as f32).sum::<f32>() / counts.len() as f32
}

/// What a garment mask shows of its kind, before any template is fitted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Cues {
    /// A gap rises from the hem at the middle, between two parts, for at
    /// least [`MIN_LEG_GAP`] of the height: legs.
    pub legs: bool,
    /// Three parts side by side along [`MIN_SLEEVE_GAP`] of the height in
    /// the lower half: sleeves hanging apart from the body.
    pub sleeves_apart: bool,
}

/// Least height of the gap between legs, as a share of the mask's height:
/// above the slit of an open zip or a coat's vent.
const MIN_LEG_GAP: f32 = 0.12;

/// Least height of the rows with three parts side by side, as a share of
/// the mask's height: a long slit, not the ripples of a hem.
const MIN_SLEEVE_GAP: f32 = 0.08;

/// Shortest run of garment (or of gap) that counts, as a share of the mask's width.
const MIN_RUN: f32 = 0.015;

/// The [`Cues`] of `mask` (255 = garment): the runs of garment along each
/// row of the lower half of its box.
pub fn cues(mask: &GrayImage) -> Cues {
    let (x0, y0, x1, y1) = crate::frame::mask_box(mask);
    let (x0, x1) = (x0.max(0.0) as u32, (x1 as u32).min(mask.width()));
    let (y0, y1) = (y0.max(0.0) as u32, (y1 as u32).min(mask.height()));
    if x0 >= x1 || y0 >= y1 {
        return Cues::default();
    }
    let width = x1.saturating_sub(x0).max(1);
    let min_run = ((MIN_RUN * width as f32).ceil() as u32).max(2);
    let middle = (x0 + x1) / 2;
    let height = y1 - y0;
    let rows: Vec<Vec<(u32, u32)>> = (y0 + height / 2..y1).map(|y| runs_of(mask, y, x0, x1, min_run)).collect();
    // Two parts with the gap in the middle fifth of the box, from the hem
    // up, and no wider than 1.5 times the narrower part (two cuffs hanging
    // below a short jacket are far apart).
    let parted = |runs: &Vec<(u32, u32)>| {
        let [(a0, a1), (b0, b1)] = runs[..] else { return false };
        ((a1 + b0) / 2).abs_diff(middle) * 10 < width && 2 * (b0 - a1) <= 3 * (a1 - a0).min(b1 - b0)
    };
    let from_hem = rows.iter().rev().skip_while(|r| !parted(r)).take_while(|r| parted(r)).count() as u32;
    let hem_rows = rows.iter().rev().take_while(|r| !parted(r)).count() as u32;
    Cues {
        legs: hem_rows * 20 < height && from_hem as f32 >= MIN_LEG_GAP * height as f32,
        sleeves_apart: rows.iter().filter(|r| r.len() >= 3).count() as f32 >= MIN_SLEEVE_GAP * height as f32,
    }
}

/// The runs of garment (start, end) along row `y` between `x0` and `x1`,
/// gaps and runs shorter than `min_run` ignored.
fn runs_of(mask: &GrayImage, y: u32, x0: u32, x1: u32, min_run: u32) -> Vec<(u32, u32)> {
    let mut runs: Vec<(u32, u32)> = Vec::new();
    let mut start = None;
    for x in x0..=x1 {
        let on = x < x1 && mask.get_pixel(x, y)[0] > 127;
        match (on, start) {
            (true, None) => start = Some(x),
            (false, Some(s)) => {
                // A gap too narrow to count joins the runs either side.
                match runs.last_mut() {
                    Some(last) if s - last.1 < min_run => last.1 = x,
                    _ => runs.push((s, x)),
                }
                start = None;
            }
            _ => {}
        }
    }
    runs.retain(|(s, e)| e - s >= min_run);
    runs
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 200 x 300 mask of the rectangle `x0..x1, y0..y1` less the `gaps`
    /// (x0, x1, from y up to the bottom).
    fn mask(gaps: &[(u32, u32, u32)]) -> GrayImage {
        GrayImage::from_fn(200, 300, |x, y| {
            let body = (20..180).contains(&x) && (20..280).contains(&y);
            let gap = gaps.iter().any(|&(g0, g1, gy)| (g0..g1).contains(&x) && y >= gy);
            image::Luma([if body && !gap { 255 } else { 0 }])
        })
    }

    #[test]
    fn legs_sleeves_and_slits_are_told_apart() {
        assert_eq!(cues(&mask(&[])), Cues::default(), "a plain box");
        // Trousers: a gap up half the height at the middle.
        assert_eq!(cues(&mask(&[(90, 110, 150)])), Cues { legs: true, sleeves_apart: false });
        // An open zip: a slit of 5% of the height is no crotch.
        assert_eq!(cues(&mask(&[(97, 103, 267)])), Cues::default());
        // Sleeves hanging apart: two slits beside the body, a third of the height.
        assert_eq!(cues(&mask(&[(45, 52, 190), (148, 155, 190)])), Cues { legs: false, sleeves_apart: true });
        // Two cuffs far apart below a short body are no legs.
        assert!(!cues(&mask(&[(45, 155, 250)])).legs);
    }
}
