//! Automatic garment masks for product photos on a plain or near-plain
//! background: the background colour is estimated from the image border,
//! pixels that differ from it and are not reachable from the border through
//! background-like pixels are the garment; banners along the border, logos,
//! text and tags beside the garment are dropped, holes are filled.

mod background;
pub mod morphology;
mod pair;
mod regions;

use image::{GrayImage, Luma, RgbImage};

pub use background::{border_colour, median_colour, Background};
pub use pair::{pair_cut, Pair, PairError, CROP_MARGIN, MAX_ASPECT_RATIO, MAX_BOX_OVERLAP, MIN_SECOND_AREA, MIN_SHARED_SPAN};
pub use regions::connected_regions;

/// A mask that fills more of its (large) box than this is a panel, not a
/// garment: a frame's inner ground, a banner.
pub const MAX_BOX_FILL: f32 = 0.92;

/// Why a photo cannot be segmented.
#[derive(Debug, thiserror::Error)]
pub enum SegmentError {
    /// The border is not one plain colour.
    #[error("the background is not plain enough to segment ({0:.0}% of the border has the background colour): give a mask file")]
    NotPlain(f32),
    /// Nothing differs from the background.
    #[error("no garment found: nothing differs from the background colour")]
    Empty,
}

/// Segmentation settings.
#[derive(Clone, Copy, Debug)]
pub struct SegmentOptions {
    /// Smallest share of border pixels that must match the background colour.
    pub min_plain_border: f32,
    /// Radius (pixels) of the opening that detaches thin things touching the garment.
    pub open_radius: u32,
    /// Background colour tolerance; `None` follows the border's noise.
    pub tolerance: Option<u8>,
}

impl Default for SegmentOptions {
    fn default() -> Self {
        SegmentOptions { min_plain_border: 0.5, open_radius: 2, tolerance: None }
    }
}

/// Colour tolerance that ignores soft shadows and edge halos, used unless
/// it loses much of the garment (a white garment on a white ground).
const SHADOW_TOLERANCE: u8 = 20;

/// Share of the low-tolerance garment area the shadow tolerance must keep.
const KEEP_SHARE: f32 = 0.85;

/// Share of it that the garment clear of darkened, smooth background (a
/// soft shadow) must keep: shadows can be large, but a light garment that
/// the shadow test swallows loses most of itself.
const SHADOW_KEEP_SHARE: f32 = 0.5;

/// Most frames, panels and inner grounds peeled off one inside another.
const MAX_DEPTH: u32 = 3;

/// Least share of its box a foreground region must fill to be a panel
/// (an inner ground inside a frame) rather than a garment ...
const PANEL_FILL: f32 = 0.9;

/// ... with each edge of its box at least this full ...
const PANEL_EDGE: f32 = 0.95;

/// ... and its box at least this share of the image, with at most
/// [`PANEL_OUTSIDE`] of its area outside that box (a line of text under
/// it; a garment's sleeves or legs reach further).
const PANEL_SHARE: f32 = 0.15;

/// See [`PANEL_SHARE`].
const PANEL_OUTSIDE: f32 = 0.03;

/// Radius (a share of the image's shorter side) of the opening that
/// detaches text and logos from a panel before its box is measured.
const PANEL_OPENING: f32 = 0.03;

/// How an automatic garment mask was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Method {
    /// Background colour tolerance (0-255 per channel).
    pub tolerance: u8,
    /// Whether the flood crossed soft shadows (darkened, smooth ground).
    pub shadows_crossed: bool,
    /// Frames, banners or panels peeled off around the garment.
    pub panels: u32,
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "tolerance {}", self.tolerance)?;
        if self.shadows_crossed {
            write!(f, ", shadows crossed")?;
        }
        match self.panels {
            0 => Ok(()),
            1 => write!(f, ", inside a frame"),
            n => write!(f, ", inside {n} frames"),
        }
    }
}

/// One automatic garment mask and how it was found.
#[derive(Clone, Debug)]
pub struct Candidate {
    /// The mask (255 = garment), the photo's size.
    pub mask: GrayImage,
    /// How it was found.
    pub method: Method,
}

/// The garment mask (255 = garment) of a product photo: the first of
/// [`garment_candidates`].
pub fn garment_mask(image: &RgbImage, opts: &SegmentOptions) -> Result<GrayImage, SegmentError> {
    Ok(garment_candidates(image, opts)?.swap_remove(0).mask)
}

/// The plausible garment masks of a product photo, the preferred one first,
/// no two alike. They differ in the background colour tolerance (the
/// border's own noise, or one that ignores edge halos) and in whether soft
/// shadows are crossed. A coloured frame or banner around an inner ground
/// is peeled off: where what lies inside the outer background is a filled
/// rectangle, the garment is looked for inside it, against that inner
/// ground (up to [`MAX_DEPTH`] times). Whoever knows the garment's shape (a
/// template) can choose among them.
pub fn garment_candidates(image: &RgbImage, opts: &SegmentOptions) -> Result<Vec<Candidate>, SegmentError> {
    Ok(distinct(image.dimensions(), candidates_in(image, opts, 0)?))
}

/// The candidates inside the panel with box `(x0, y0, x1, y1)` (exclusive
/// ends) of `image`, clear of its edge, against the panel's own ground, as
/// masks of the whole image: for a panel the caller knows of (one that was
/// not square in the photo). Empty where its ground cannot be segmented.
pub fn candidates_inside(image: &RgbImage, opts: &SegmentOptions, panel_box: (u32, u32, u32, u32)) -> Vec<Candidate> {
    distinct(image.dimensions(), inside_panel(image, opts, 0, panel_box))
}

/// `found` (row-major masks of a `w` x `h` image) as candidates, the first
/// of any two alike kept.
fn distinct((w, h): (u32, u32), found: Vec<(Vec<bool>, Method)>) -> Vec<Candidate> {
    let mut kept: Vec<(Vec<bool>, Method)> = Vec::new();
    for (garment, method) in found {
        if !kept.iter().any(|(k, _)| alike(k, &garment)) {
            kept.push((garment, method));
        }
    }
    let image_of = |g: &[bool]| GrayImage::from_fn(w, h, |x, y| Luma([if g[(y * w + x) as usize] { 255 } else { 0 }]));
    kept.into_iter().map(|(g, method)| Candidate { mask: image_of(&g), method }).collect()
}

/// Least IoU at which two candidates count as the same mask.
const ALIKE_IOU: f32 = 0.995;

fn alike(a: &[bool], b: &[bool]) -> bool {
    let (mut inter, mut union) = (0usize, 0usize);
    for (p, q) in a.iter().zip(b) {
        inter += usize::from(*p && *q);
        union += usize::from(*p || *q);
    }
    inter as f32 >= ALIKE_IOU * union.max(1) as f32
}

/// The candidates in `image` (row-major masks and how each was found), the
/// preferred first, peeling panels below `MAX_DEPTH`.
fn candidates_in(image: &RgbImage, opts: &SegmentOptions, depth: u32) -> Result<Vec<(Vec<bool>, Method)>, SegmentError> {
    let (w, h) = image.dimensions();
    let bg = Background::from_border(image);
    if bg.plain_share < opts.min_plain_border {
        return Err(SegmentError::NotPlain(100.0 * bg.plain_share));
    }
    let raw = image.as_raw();
    let method = |tolerance, shadows_crossed| Method { tolerance, shadows_crossed, panels: 0 };
    let plain = match opts.tolerance {
        Some(t) => vec![(segment(image, &bg.with_tolerance(t).matches_all(raw), None, opts)?, method(t, false))],
        None => {
            // The garment at the border's own tolerance (`low`); then,
            // preferred in this order where they keep enough of it: clear of
            // soft shadows and edge halos at a tolerance that ignores halos,
            // clear of soft shadows at the border's own tolerance (a garment
            // lighter than its ground keeps itself there), clear of halos.
            let area = |m: &[bool]| m.iter().filter(|&&b| b).count() as f32;
            let clear_of_shadows = |m: &[bool], fuller: &[bool], r: &Removal| area(m) >= SHADOW_KEEP_SHARE * area(fuller) && r.along_outline && !r.holds_garment;
            let low_background = bg.matches_all(raw);
            let low = segment(image, &low_background, None, opts)?;
            let low_shadows = bg.shadows(raw, &low_background);
            // (Where crossing shadows changes nothing, the mask is `low`'s.)
            let low_shadowless = segment(image, &low_background, Some(&low_shadows), opts).ok().filter(|m| !alike(m, &low));
            let high = bg.with_tolerance(bg.tolerance.max(SHADOW_TOLERANCE));
            let high_background = high.matches_all(raw);
            let high_shadows = high.shadows(raw, &high_background);
            let halo = segment(image, &high_background, None, opts).ok();
            let shadowless = segment(image, &high_background, Some(&high_shadows), opts).ok();
            let halo_kept = halo.as_ref().is_some_and(|m| area(m) >= KEEP_SHARE * area(&low));
            let high_fuller = if halo_kept { halo.as_ref().unwrap() } else { &low };
            let high_removal = shadowless.as_ref().map(|m| removal(m, high_fuller, w, h, &high_background, &high_shadows));
            // Where tolerance 20 keeps the garment and what it took for
            // shadow holds garment, the photo's light fabric passes for
            // shadow: no mask that crosses shadows is preferred. (Where it
            // does not keep it, a garment lighter than its ground, crossing
            // at the border's tolerance is what keeps it whole.)
            let garment_taken = halo_kept && high_removal.as_ref().is_some_and(|r| r.holds_garment);
            let low_shadow_kept = !garment_taken
                && low_shadowless.as_ref().is_some_and(|m| clear_of_shadows(m, &low, &removal(m, &low, w, h, &low_background, &low_shadows)));
            // Where the shadows found at the border's tolerance are kept, the
            // higher tolerance may take only a little more than they do.
            let least = KEEP_SHARE * area(if low_shadow_kept { low_shadowless.as_ref().unwrap() } else { &low });
            let shadow_kept = shadowless.as_ref().zip(high_removal.as_ref()).is_some_and(|(m, r)| clear_of_shadows(m, high_fuller, r) && area(m) >= least);
            let mut found = [
                (shadow_kept, shadowless.map(|m| (m, method(high.tolerance, true)))),
                (low_shadow_kept, low_shadowless.map(|m| (m, method(bg.tolerance, true)))),
                (halo_kept, halo.map(|m| (m, method(high.tolerance, false)))),
                (true, Some((low, method(bg.tolerance, false)))),
            ];
            // The kept ones first (the rule's choice leads), then the others.
            found.sort_by_key(|(kept, _)| !kept);
            found.into_iter().filter_map(|(_, m)| m).collect()
        }
    };
    let mut out = Vec::new();
    let mut peeled: Vec<(u32, u32, u32, u32)> = Vec::new();
    for (garment, how) in plain {
        // A panel whose ground can be segmented is never the garment.
        match panel(&garment, w, h).filter(|_| depth < MAX_DEPTH) {
            Some(b) if peeled.contains(&b) => {}
            Some(b) => {
                peeled.push(b);
                let inner = inside_panel(image, opts, depth, b);
                if inner.is_empty() {
                    out.push((garment, how));
                }
                out.extend(inner);
            }
            None => out.push((garment, how)),
        }
    }
    Ok(out)
}

/// The candidates inside the panel with box `(x0, y0, x1, y1)` of `image`,
/// as masks of the whole image (none where the panel's ground cannot be
/// segmented).
fn inside_panel(image: &RgbImage, opts: &SegmentOptions, depth: u32, (x0, y0, x1, y1): (u32, u32, u32, u32)) -> Vec<(Vec<bool>, Method)> {
    let (w, h) = image.dimensions();
    // Inside the panel, clear of its edge's JPEG ringing.
    let inset = inset(w, h);
    let (cx, cy, cw, ch) = (x0 + inset, y0 + inset, (x1 - x0).saturating_sub(2 * inset), (y1 - y0).saturating_sub(2 * inset));
    if cw < 16 || ch < 16 {
        return Vec::new();
    }
    let crop = image::imageops::crop_imm(image, cx, cy, cw, ch).to_image();
    let Ok(inner) = candidates_in(&crop, opts, depth + 1) else { return Vec::new() };
    inner
        .into_iter()
        .map(|(m, method)| {
            let mut out = vec![false; (w * h) as usize];
            for (i, &g) in m.iter().enumerate() {
                let (x, y) = (cx + i as u32 % cw, cy + i as u32 / cw);
                out[(y * w + x) as usize] = g;
            }
            (out, Method { panels: method.panels + 1, ..method })
        })
        .collect()
}

/// How far (a share of the image's longer side) a soft shadow reaches
/// beyond the garment's outline.
const SHADOW_REACH: f32 = 0.1;

/// Most of what the shadow pass removed that may be neither ground nor
/// shadow, past [`HALO`] pixels from the kept garment. A soft shadow on a
/// plain ground holds nothing else; a light part of a garment that the
/// pass took for shadow holds its print, seams and folds, which the flood
/// went around.
const MAX_SOLID: f32 = 0.1;

/// Width of the band beside the kept garment where its edge's halo lies.
const HALO: u32 = 3;

/// What the shadow pass removed from a mask.
struct Removal {
    /// It lies along the kept mask's outline, as a shadow beside a garment
    /// does (all but 5% within [`SHADOW_REACH`]), rather than being a broad
    /// part of a light garment that the shadow test took.
    along_outline: bool,
    /// More than [`MAX_SOLID`] of it is neither ground nor shadow.
    holds_garment: bool,
}

/// What `kept` leaves out of `fuller`, given which pixels look like the
/// `ground` and which like its `shadow` (the rest is solid).
fn removal(kept: &[bool], fuller: &[bool], w: u32, h: u32, ground: &[bool], shadow: &[bool]) -> Removal {
    let reach = (SHADOW_REACH * w.max(h) as f32).ceil() as u32;
    let dist = morphology::distance_within(kept, w, h, reach);
    let removed: Vec<usize> = (0..kept.len()).filter(|&i| fuller[i] && !kept[i]).collect();
    let far = removed.iter().filter(|&&i| dist[i] == u32::MAX).count();
    let held = removed.iter().filter(|&&i| dist[i] > HALO && !ground[i] && !shadow[i]).count();
    let n = removed.len().max(1) as f32;
    Removal { along_outline: far as f32 <= 0.05 * n, holds_garment: held as f32 > MAX_SOLID * n }
}

/// How far inside a panel's box its edges are measured and its inner ground
/// cropped: clear of JPEG's ringing, which reaches a chroma block (16 pixels).
fn inset(w: u32, h: u32) -> u32 {
    (w.min(h) / 50).max(8)
}

/// The box (x0, y0, x1, y1; exclusive ends) of `mask` if it is a panel: a
/// large, filled rectangle whose four box edges are full (a garment's box
/// is never full along all four: necklines, sleeves, legs, hems).
fn panel(mask: &[bool], w: u32, h: u32) -> Option<(u32, u32, u32, u32)> {
    if (mask.iter().filter(|&&m| m).count() as f32) < PANEL_FILL * PANEL_SHARE * (w * h) as f32 {
        return None;
    }
    // Text or a logo touching the panel would widen its box: open them away.
    let radius = (PANEL_OPENING * w.min(h) as f32).ceil() as u32;
    let mask = morphology::open(mask, w, h, radius);
    let at = |x: u32, y: u32| mask[(y * w + x) as usize];
    let (x0, y0, x1, y1) = core_box(&mask, w, h)?;
    let (bw, bh) = (x1 - x0, y1 - y0);
    let d = inset(w, h);
    if bw <= 2 * d || bh <= 2 * d {
        return None;
    }
    // The edges a little inside the box: JPEG ringing frays the outermost ones.
    let full = |n: usize, len: u32| n as f32 >= PANEL_EDGE * len as f32;
    let edges = full((x0..x1).filter(|&x| at(x, y0 + d)).count(), bw)
        && full((x0..x1).filter(|&x| at(x, y1 - 1 - d)).count(), bw)
        && full((y0..y1).filter(|&y| at(x0 + d, y)).count(), bh)
        && full((y0..y1).filter(|&y| at(x1 - 1 - d, y)).count(), bh);
    let area = (y0..y1).map(|y| (x0..x1).filter(|&x| at(x, y)).count()).sum::<usize>();
    let outside = mask.iter().filter(|&&m| m).count() - area;
    let fill = area as f32 / (bw * bh) as f32;
    (edges && fill >= PANEL_FILL && outside as f32 <= PANEL_OUTSIDE * area as f32 && (bw * bh) as f32 >= PANEL_SHARE * (w * h) as f32)
        .then_some((x0, y0, x1, y1))
}

/// Least share of the fullest row (column) a row (column) must hold to be
/// inside [`core_box`].
const CORE_SHARE: f32 = 0.5;

/// The box of `mask`'s rows and columns that hold at least [`CORE_SHARE`]
/// of the fullest one: a line of text under a panel, which an opening
/// leaves attached to it, stays outside.
fn core_box(mask: &[bool], w: u32, h: u32) -> Option<(u32, u32, u32, u32)> {
    let (mut rows, mut cols) = (vec![0u32; h as usize], vec![0u32; w as usize]);
    for (i, _) in mask.iter().enumerate().filter(|(_, &m)| m) {
        rows[i / w as usize] += 1;
        cols[i % w as usize] += 1;
    }
    let span = |counts: &[u32]| {
        let least = CORE_SHARE * *counts.iter().max()? as f32;
        let first = counts.iter().position(|&c| c > 0 && c as f32 >= least)?;
        let last = counts.iter().rposition(|&c| c > 0 && c as f32 >= least)?;
        Some((first as u32, last as u32 + 1))
    };
    let ((x0, x1), (y0, y1)) = (span(&cols)?, span(&rows)?);
    Some((x0, y0, x1, y1))
}

/// The garment as a row-major boolean mask, given which pixels look like
/// `background` (and, where given, which look like it in `shadow`, which
/// the flood crosses too).
fn segment(image: &RgbImage, background: &[bool], shadow: Option<&[bool]>, opts: &SegmentOptions) -> Result<Vec<bool>, SegmentError> {
    let (w, h) = image.dimensions();
    // Seeded from the plain background in the whole ring it was estimated
    // from, so a frayed outermost row (a cropped panel's edge) does not stop
    // the flood, and shadows are entered only from the ground beside them.
    let pass = |i: usize| background[i] || shadow.is_some_and(|s| s[i]);
    let mut fg = regions::not_reachable_from_ring(w, h, background::RING, |i| background[i], pass);
    regions::clear_border_bands(&mut fg, w, h, 0.9);
    let opened = morphology::open(&fg, w, h, opts.open_radius);
    let mut garment = regions::largest_component(&opened, w, h).ok_or(SegmentError::Empty)?;
    // Give back what the opening shaved off the kept garment's outline.
    let near = morphology::dilate(&garment, w, h, opts.open_radius + 1);
    garment.iter_mut().zip(&fg).zip(&near).for_each(|((g, f), n)| *g |= *f && *n);
    Ok(regions::fill_holes(&garment, w, h))
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgb;

    /// IoU of `mask` (garment > 127) with the row-major `truth`.
    fn iou(mask: &GrayImage, truth: &[bool]) -> f32 {
        let got: Vec<bool> = mask.as_raw().iter().map(|&v| v > 127).collect();
        let inter = got.iter().zip(truth).filter(|(a, b)| **a && **b).count();
        let union = got.iter().zip(truth).filter(|(a, b)| **a || **b).count();
        inter as f32 / union as f32
    }

    /// A blue garment-like blob on white, with a banner along the bottom, a
    /// logo in a corner and a faint shadow beside the blob.
    fn catalog_like() -> (RgbImage, Vec<bool>) {
        let (w, h) = (120u32, 100u32);
        let blob = |x: u32, y: u32| ((x as f32 - 60.0) / 30.0).powi(2) + ((y as f32 - 45.0) / 25.0).powi(2) < 1.0;
        let img = RgbImage::from_fn(w, h, |x, y| {
            if blob(x, y) {
                Rgb([30, 60, 200])
            } else if y >= 90 {
                Rgb([200, 20, 20])
            } else if x < 10 && y < 8 {
                Rgb([0, 0, 0])
            } else if blob(x.saturating_sub(3), y) {
                Rgb([236, 236, 236])
            } else {
                Rgb([250, 250, 250])
            }
        });
        (img, (0..w * h).map(|i| blob(i % w, i / w)).collect())
    }

    #[test]
    fn keeps_the_garment_and_drops_banner_logo_and_shadow() {
        let (img, truth) = catalog_like();
        let mask = garment_mask(&img, &SegmentOptions::default()).unwrap();
        let iou = iou(&mask, &truth);
        assert!(iou > 0.98, "IoU {iou}");
    }

    #[test]
    fn a_white_garment_on_a_tinted_ground_loses_its_shadow_but_not_itself() {
        // A white blob on a pale pink ground, with a soft shadow down and to
        // the right that fades from 0.9 of the ground to none over 12 pixels.
        // At a tolerance that ignores halos the white is ground; at the
        // border's own tolerance the shadow is crossed and the blob stays.
        let (w, h) = (160u32, 140u32);
        let ellipse = |x: f32, y: f32| ((x - 80.0) / 40.0).powi(2) + ((y - 65.0) / 35.0).powi(2);
        let ground = [232.0, 223.0, 227.0];
        let img = RgbImage::from_fn(w, h, |x, y| {
            let (x, y) = (x as f32, y as f32);
            if ellipse(x, y) < 1.0 {
                return Rgb([240, 236, 238]);
            }
            // Distance outside the shadow's own ellipse, shifted by (6, 8).
            let beyond = (ellipse(x - 6.0, y - 8.0).sqrt() - 1.0) * 38.0;
            let k = if beyond < 0.0 { 0.9 } else { 1.0 - 0.1 * (1.0 - beyond / 12.0).max(0.0) };
            Rgb(ground.map(|c| (k * c).round() as u8))
        });
        let truth: Vec<bool> = (0..w * h).map(|i| ellipse((i % w) as f32, (i / w) as f32) < 1.0).collect();
        let candidates = garment_candidates(&img, &SegmentOptions::default()).unwrap();
        let first = &candidates[0];
        assert!(first.method.shadows_crossed && first.method.tolerance < SHADOW_TOLERANCE, "{:?}", first.method);
        // The shadow's pixels next to the blob are not smooth and stay (a
        // one-pixel rim); the mask with the whole shadow scores 0.62.
        let iou = iou(&first.mask, &truth);
        assert!(iou > 0.95, "IoU {iou}");
    }

    #[test]
    fn a_light_printed_part_of_a_garment_is_not_taken_for_a_shadow() {
        // A beige body on white with a cream side panel 16 pixels wide along
        // its left, which fades into the ground over 6 pixels (as a photo's
        // soft edge does) and carries black dots. The cream is a plain
        // darkening of the white within the shadow test's tint, and the
        // panel lies within reach of the body's outline; its dots are
        // neither ground nor shadow, so crossing it as a shadow is refused.
        let (w, h) = (200u32, 160u32);
        let img = RgbImage::from_fn(w, h, |x, y| {
            let inside = (30..140).contains(&y);
            let dot = (x + 4) % 8 < 4 && (y + 4) % 8 < 4 && x > 46;
            match x {
                60..=139 if inside => Rgb([215, 205, 190]),
                44..=59 if inside && dot => Rgb([30, 30, 30]),
                44..=59 if inside => Rgb([245, 238, 230]),
                38..=43 if inside => {
                    let t = (x - 37) as f32 / 7.0;
                    Rgb([245.0, 238.0, 230.0].map(|c: f32| (255.0 + t * (c - 255.0)).round() as u8))
                }
                _ => Rgb([255, 255, 255]),
            }
        });
        let truth: Vec<bool> = (0..w * h).map(|i| (44..140).contains(&(i % w)) && (30..140).contains(&(i / w))).collect();
        let first = &garment_candidates(&img, &SegmentOptions::default()).unwrap()[0];
        assert!(!first.method.shadows_crossed, "{}", first.method);
        let iou = iou(&first.mask, &truth);
        assert!(iou > 0.95, "IoU {iou}");
    }

    #[test]
    fn white_on_white_falls_back_to_the_low_tolerance() {
        let (w, h) = (80u32, 80u32);
        let img = RgbImage::from_fn(w, h, |x, y| if (20..60).contains(&x) && (15..70).contains(&y) { Rgb([244, 243, 241]) } else { Rgb([251, 251, 251]) });
        let mask = garment_mask(&img, &SegmentOptions::default()).unwrap();
        assert_eq!(mask.as_raw().iter().filter(|&&v| v > 127).count(), 40 * 55);
    }

    #[test]
    fn a_frame_around_a_white_ground_is_peeled_off() {
        // An orange 10-pixel frame, a grey banner inside it along the top,
        // a white ground with a vertical gradient, and the blob on it.
        let (img, truth) = catalog_like();
        let (w, h) = img.dimensions();
        let framed = RgbImage::from_fn(w + 40, h + 50, |x, y| {
            if x < 10 || y < 10 || x >= w + 30 || y >= h + 40 {
                Rgb([240, 120, 20])
            } else if y < 22 {
                Rgb([90, 90, 100])
            } else if (20..w + 20).contains(&x) && (30..h + 30).contains(&y) && truth[((y - 30) * w + x - 20) as usize] {
                *img.get_pixel(x - 20, y - 30)
            } else {
                Rgb([250 - (y / 8) as u8; 3])
            }
        });
        let mask = garment_mask(&framed, &SegmentOptions::default()).unwrap();
        let want: Vec<bool> = (0..framed.width() * framed.height())
            .map(|i| {
                let (x, y) = (i % framed.width(), i / framed.width());
                (20..w + 20).contains(&x) && (30..h + 30).contains(&y) && truth[((y - 30) * w + x - 20) as usize]
            })
            .collect();
        let iou = iou(&mask, &want);
        assert!(iou > 0.97, "IoU {iou}");
    }

    #[test]
    fn a_line_of_text_under_a_panel_does_not_hide_it() {
        // A white ground inside an orange frame whose bottom strip is wide
        // and carries a white caption touching the ground: an opening leaves
        // the caption on the panel's box, which would then miss its bottom edge.
        let (img, truth) = catalog_like();
        let (w, h) = img.dimensions();
        let (fw, fh) = (w + 40, h + 60);
        let inside = |x: u32, y: u32| (20..w + 20).contains(&x) && (15..h + 15).contains(&y) && truth[((y - 15) * w + x - 20) as usize];
        let framed = RgbImage::from_fn(fw, fh, |x, y| {
            if inside(x, y) {
                *img.get_pixel(x - 20, y - 15)
            } else if (10..fw - 10).contains(&x) && (10..h + 25).contains(&y) || (20..52).contains(&x) && (h + 25..h + 37).contains(&y) {
                Rgb([250, 250, 250])
            } else {
                Rgb([240, 120, 20])
            }
        });
        let mask = garment_mask(&framed, &SegmentOptions::default()).unwrap();
        let want: Vec<bool> = (0..fw * fh).map(|i| inside(i % fw, i / fw)).collect();
        let iou = iou(&mask, &want);
        assert!(iou > 0.97, "IoU {iou}");
    }

    #[test]
    fn candidates_lead_with_the_mask_and_differ() {
        let (img, _) = catalog_like();
        let candidates = garment_candidates(&img, &SegmentOptions::default()).unwrap();
        assert_eq!(candidates[0].mask, garment_mask(&img, &SegmentOptions::default()).unwrap());
        // The faint shadow beside the blob: crossing it and not are both offered.
        assert!(candidates[0].method.shadows_crossed, "{:?}", candidates[0].method);
        assert!(candidates.iter().any(|c| !c.method.shadows_crossed), "{candidates:?}");
        for (i, a) in candidates.iter().enumerate() {
            let on = |m: &GrayImage| m.as_raw().iter().map(|&v| v > 127).collect::<Vec<bool>>();
            assert!(candidates[i + 1..].iter().all(|b| !alike(&on(&a.mask), &on(&b.mask))), "{i} repeats");
        }
        let method = Method { tolerance: 20, shadows_crossed: true, panels: 2 };
        assert_eq!(method.to_string(), "tolerance 20, shadows crossed, inside 2 frames");
    }

    #[test]
    fn a_busy_background_is_refused() {
        let mut state = 7u32;
        let img = RgbImage::from_fn(64, 64, |_, _| {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            Rgb([(state >> 24) as u8, (state >> 16) as u8, (state >> 8) as u8])
        });
        assert!(matches!(garment_mask(&img, &SegmentOptions::default()), Err(SegmentError::NotPlain(_))));
    }
}
