//! Checks that do not trust the mask. A fit's silhouette IoU is scored
//! against the very mask it used, so a wrong mask (a frame's inner area, a
//! banner, half the ground) still scores well; these checks look at the
//! mask's shape against the photo, at the two views against each other and
//! at how well the undeformed template explains each mask. A fit that trips
//! one is flagged for review, with the reasons.

use image::{GrayImage, RgbImage};
use serde::Serialize;

/// Figures of one view's mask that the checks look at.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct MaskFigures {
    /// Share of the photo the mask covers.
    pub coverage: f32,
    /// Image sides along which the mask runs for more than [`BORDER_RUN`] of the side.
    pub borders: u32,
    /// Share of its bounding box the mask fills; where the mask leans (see
    /// [`crate::Tilt::needs_levelling`]), the larger of that and its share
    /// of the box turned upright with it.
    pub box_fill: f32,
    /// Share of the box the mask covers in the photo (box area / photo area).
    pub box_share: f32,
    /// Share of the mask's pixels within [`BACKGROUND_TOLERANCE`] of the
    /// photo's border colour (the median of its outer ring).
    pub background_share: f32,
    /// Height / width of the mask's box.
    pub box_aspect: f32,
    /// Share of the colour change from just outside the mask to
    /// [`EDGE_DEPTH`] inside it that happens at its outline (see
    /// [`edge_share`]).
    pub edge_share: f32,
}

/// Why a fit needs a human look (empty: none).
#[derive(Clone, Debug, Default, Serialize)]
pub struct Review {
    /// Whether any check tripped.
    pub review: bool,
    /// One sentence per tripped check.
    #[serde(rename = "review_reasons")]
    pub reasons: Vec<String>,
}

/// Share of an image side a mask must run along to count as touching it.
pub const BORDER_RUN: f32 = 0.1;
/// Largest channel difference from the border colour counted as background.
pub const BACKGROUND_TOLERANCE: u8 = 5;
/// Most of the photo a garment mask may cover.
pub const MAX_COVERAGE: f32 = 0.7;
/// Least of the photo a garment mask must cover.
pub const MIN_COVERAGE: f32 = 0.01;
pub use cloth2tex_segment::MAX_BOX_FILL;
/// Least of the photo that the box of a mask filling more than
/// [`MAX_BOX_FILL`] of it must cover for the mask to count as a panel.
pub const PANEL_BOX_SHARE: f32 = 0.25;
/// Most of the mask that may have the background colour.
pub const MAX_BACKGROUND_SHARE: f32 = 0.6;
/// Largest ratio of the front and back masks' coverage.
pub const MAX_AREA_RATIO: f32 = 1.6;
/// Largest ratio of the front and back masks' box aspects.
pub const MAX_ASPECT_RATIO: f32 = 1.4;
/// Least IoU of the scaled, undeformed template with a mask.
pub const MIN_SCALING_IOU: f32 = 0.7;
/// Least [`MaskFigures::edge_share`]: below it the mask's outline lies in a
/// gradual change of colour (a soft shadow or halo taken with the garment).
pub const MIN_EDGE_SHARE: f32 = 0.25;

/// Whether a mask that fills `box_fill` of its box, a box covering
/// `box_share` of the photo, is nearly a rectangle: a frame or panel, not
/// a garment.
pub(crate) fn nearly_a_rectangle(box_fill: f32, box_share: f32) -> bool {
    box_fill > MAX_BOX_FILL && box_share > PANEL_BOX_SHARE
}

impl MaskFigures {
    /// The figures of `mask` (garment > 127) on `photo`.
    pub fn of(photo: &RgbImage, mask: &GrayImage) -> Self {
        let (w, h) = mask.dimensions();
        let on = |x: u32, y: u32| mask.get_pixel(x, y)[0] > 127;
        let area = mask.pixels().filter(|p| p[0] > 127).count();
        let (x0, y0, x1, y1) = crate::frame::mask_box(mask);
        let run = |n: usize, len: u32| n as f32 > BORDER_RUN * len as f32;
        let sides = [
            run((0..w).filter(|&x| on(x, 0)).count(), w),
            run((0..w).filter(|&x| on(x, h - 1)).count(), w),
            run((0..h).filter(|&y| on(0, y)).count(), h),
            run((0..h).filter(|&y| on(w - 1, y)).count(), h),
        ];
        let total = (w * h) as f32;
        let box_area = if area == 0 { 1.0 } else { (x1 - x0) * (y1 - y0) };
        // A page pasted askew fills its own box as squarely as an upright one.
        let box_fill = match crate::tilt(mask).filter(crate::Tilt::needs_levelling) {
            Some(t) => (area as f32 / box_area).max(crate::frame::box_fill(&crate::Levelling::new(-t.degrees, (w, h)).mask(mask))),
            None => area as f32 / box_area,
        };
        let ring = cloth2tex_segment::border_colour(photo);
        let background = photo
            .pixels()
            .zip(mask.pixels())
            .filter(|(p, m)| m[0] > 127 && (0..3).all(|c| p[c].abs_diff(ring[c]) <= BACKGROUND_TOLERANCE))
            .count();
        MaskFigures {
            coverage: area as f32 / total,
            borders: sides.iter().filter(|&&s| s).count() as u32,
            box_fill,
            box_share: box_area / total,
            background_share: background as f32 / area.max(1) as f32,
            box_aspect: if area == 0 { 1.0 } else { (y1 - y0) / (x1 - x0) },
            edge_share: edge_share(photo, mask),
        }
    }

    /// The reasons this mask of the view `name` looks wrong.
    pub fn reasons(&self, name: &str) -> Vec<String> {
        let mut out = Vec::new();
        if self.coverage > MAX_COVERAGE {
            out.push(format!("the {name} mask covers {:.0}% of the photo", 100.0 * self.coverage));
        }
        if self.coverage < MIN_COVERAGE {
            out.push(format!("the {name} mask covers only {:.2}% of the photo", 100.0 * self.coverage));
        }
        if self.borders >= 2 {
            out.push(format!("the {name} mask runs along {} sides of the photo", self.borders));
        }
        if nearly_a_rectangle(self.box_fill, self.box_share) {
            out.push(format!("the {name} mask is nearly a rectangle ({:.0}% of its box): a frame or panel, not a garment", 100.0 * self.box_fill));
        }
        if self.background_share > MAX_BACKGROUND_SHARE {
            out.push(format!("{:.0}% of the {name} mask has the photo's border colour", 100.0 * self.background_share));
        }
        if self.edge_share < MIN_EDGE_SHARE {
            out.push(format!(
                "the {name} mask's outline lies in a gradual change of colour (edge share {:.2}): it may hold a shadow or halo",
                self.edge_share
            ));
        }
        out
    }
}

/// How deep inside the outline (a share of the mask box's longer side, at
/// least 4 pixels) [`edge_share`] follows the colour.
pub const EDGE_DEPTH: f32 = 0.04;

/// Where the colour changes across `mask`'s outline on `photo`: the mean
/// colours of the ring just outside the mask and of the rings 1, 2, ...
/// pixels inside it, down to [`EDGE_DEPTH`]; the share of the largest
/// change from the outside ring that the two outermost inside rings already
/// reach. A mask that follows the garment's edge changes colour at its
/// outline (near 1; the hand-made masks of the test sets: 0.42 or more);
/// one that took a soft shadow or a halo with it changes only gradually,
/// deep inside (low).
pub fn edge_share(photo: &RgbImage, mask: &GrayImage) -> f32 {
    use cloth2tex_segment::morphology::{dilate, erode};
    let (w, h) = mask.dimensions();
    let on: Vec<bool> = mask.as_raw().iter().map(|&v| v > 127).collect();
    let (x0, y0, x1, y1) = crate::frame::mask_box(mask);
    let depth = ((EDGE_DEPTH * (x1 - x0).max(y1 - y0)).ceil() as usize).max(4);
    // The mean colour of the pixels where `ring` holds.
    let mean = |ring: &dyn Fn(usize) -> bool| {
        let (mut sum, mut n) = ([0f32; 3], 0usize);
        for (_, p) in photo.pixels().enumerate().filter(|(i, _)| ring(*i)) {
            (0..3).for_each(|c| sum[c] += p[c] as f32);
            n += 1;
        }
        (n > 0).then(|| sum.map(|s| s / n as f32))
    };
    let grown = dilate(&on, w, h, 1);
    let Some(outside) = mean(&|i| grown[i] && !on[i]) else { return 1.0 };
    let mut change = Vec::with_capacity(depth);
    let mut current = on;
    for _ in 0..depth {
        let inner = erode(&current, w, h, 1);
        let Some(m) = mean(&|i| current[i] && !inner[i]) else { break };
        change.push((0..3).map(|c| (m[c] - outside[c]).powi(2)).sum::<f32>().sqrt());
        current = inner;
    }
    let largest = change.iter().copied().fold(0.0, f32::max);
    let at_outline = change.iter().take(2).copied().fold(0.0, f32::max);
    if largest < 1.0 { 1.0 } else { at_outline / largest }
}

/// The review of a fit of both `views` (front, back), given the scaled
/// template's IoU with each mask.
pub fn review_views(views: [&crate::inputs::View; 2], scaling_iou: [f32; 2]) -> Review {
    review(&views.map(|v| MaskFigures::of(&v.image, &v.mask)), scaling_iou)
}

/// The review of a fit from both views' mask figures and the scaled
/// template's IoU with each mask.
pub fn review(figures: &[MaskFigures; 2], scaling_iou: [f32; 2]) -> Review {
    let names = ["front", "back"];
    let mut reasons: Vec<String> = figures.iter().zip(names).flat_map(|(f, n)| f.reasons(n)).collect();
    let ratio = |a: f32, b: f32| a.max(b) / a.min(b).max(1e-6);
    let area = ratio(figures[0].coverage, figures[1].coverage);
    if area > MAX_AREA_RATIO {
        reasons.push(format!("the front and back masks differ in size ({area:.2}x)"));
    }
    let aspect = ratio(figures[0].box_aspect, figures[1].box_aspect);
    if aspect > MAX_ASPECT_RATIO {
        reasons.push(format!("the front and back masks differ in shape (box aspects {:.2} and {:.2})", figures[0].box_aspect, figures[1].box_aspect));
    }
    for (iou, n) in scaling_iou.iter().zip(names) {
        if *iou < MIN_SCALING_IOU {
            reasons.push(format!("the template explains the {n} mask poorly (IoU {iou:.2} after scaling)"));
        }
    }
    Review { review: !reasons.is_empty(), reasons }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{Luma, Rgb};

    fn mask_of(w: u32, h: u32, inside: impl Fn(u32, u32) -> bool) -> GrayImage {
        GrayImage::from_fn(w, h, |x, y| Luma([if inside(x, y) { 255 } else { 0 }]))
    }

    #[test]
    fn a_garment_passes_and_a_frames_inner_area_is_flagged() {
        let photo = RgbImage::from_fn(100, 100, |x, y| if (25..75).contains(&x) && (20..80).contains(&y) { Rgb([20, 40, 160]) } else { Rgb([255; 3]) });
        // A T-shirt-like shape: a body and two sleeves.
        let shirt = mask_of(100, 100, |x, y| ((35..65).contains(&x) && (20..80).contains(&y)) || ((25..75).contains(&x) && (20..40).contains(&y)));
        let f = MaskFigures::of(&photo, &shirt);
        assert!(f.reasons("front").is_empty(), "{f:?}");
        assert!(!review(&[f, f], [0.9, 0.9]).review);
        // Everything inside a 6-pixel frame.
        let inner = mask_of(100, 100, |x, y| (6..94).contains(&x) && (6..94).contains(&y));
        let g = MaskFigures::of(&photo, &inner);
        let reasons = g.reasons("front");
        assert!(reasons.iter().any(|r| r.contains("covers 77%")), "{reasons:?}");
        assert!(reasons.iter().any(|r| r.contains("rectangle")), "{reasons:?}");
        assert!(reasons.iter().any(|r| r.contains("border colour")), "{reasons:?}");
        let r = review(&[f, g], [0.9, 0.6]);
        assert!(r.review && r.reasons.iter().any(|r| r.contains("differ in size")) && r.reasons.iter().any(|r| r.contains("back mask poorly")));
    }

    #[test]
    fn a_mask_that_took_a_soft_halo_has_a_low_edge_share() {
        // A blue disc of radius 100 in a halo fading from grey to white over 8 pixels.
        let r = |x: u32, y: u32| ((x as f32 - 130.0).powi(2) + (y as f32 - 130.0).powi(2)).sqrt();
        let photo = RgbImage::from_fn(260, 260, |x, y| match r(x, y) {
            d if d <= 100.0 => Rgb([20, 40, 160]),
            d if d <= 108.0 => Rgb([(150.0 + 12.5 * (d - 100.0)) as u8; 3]),
            _ => Rgb([250; 3]),
        });
        let garment = MaskFigures::of(&photo, &mask_of(260, 260, |x, y| r(x, y) <= 100.0));
        let halo = MaskFigures::of(&photo, &mask_of(260, 260, |x, y| r(x, y) <= 108.0));
        assert!(garment.edge_share > 0.9, "{garment:?}");
        assert!(halo.edge_share < 0.15, "{halo:?}");
        assert!(halo.reasons("front").iter().any(|r| r.contains("shadow or halo")));
        assert!(garment.reasons("front").is_empty(), "{:?}", garment.reasons("front"));
    }

    #[test]
    fn a_mask_along_two_sides_is_flagged() {
        let photo = RgbImage::from_pixel(50, 50, Rgb([250; 3]));
        let corner = mask_of(50, 50, |x, y| x < 20 && y < 30);
        let f = MaskFigures::of(&photo, &corner);
        assert_eq!(f.borders, 2);
        assert!(f.reasons("back").iter().any(|r| r.contains("2 sides")));
    }
}
