//! Automatic garment masks for product photos on a plain or near-plain
//! background: the background colour is estimated from the image border,
//! pixels that differ from it and are not reachable from the border through
//! background-like pixels are the garment; banners along the border, logos,
//! text and tags beside the garment are dropped, holes are filled.

mod background;
pub mod morphology;
mod regions;

use image::{GrayImage, Luma, RgbImage};

pub use background::Background;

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

/// The garment mask (255 = garment) of a product photo.
pub fn garment_mask(image: &RgbImage, opts: &SegmentOptions) -> Result<GrayImage, SegmentError> {
    let (w, h) = image.dimensions();
    let bg = Background::from_border(image);
    if bg.plain_share < opts.min_plain_border {
        return Err(SegmentError::NotPlain(100.0 * bg.plain_share));
    }
    let garment = match opts.tolerance {
        Some(t) => segment(image, &Background { tolerance: t, ..bg }, opts)?,
        None => {
            let low = segment(image, &bg, opts)?;
            let area = |m: &[bool]| m.iter().filter(|&&b| b).count() as f32;
            match segment(image, &Background { tolerance: bg.tolerance.max(SHADOW_TOLERANCE), ..bg }, opts) {
                Ok(high) if area(&high) >= KEEP_SHARE * area(&low) => high,
                _ => low,
            }
        }
    };
    Ok(GrayImage::from_fn(w, h, |x, y| Luma([if garment[(y * w + x) as usize] { 255 } else { 0 }])))
}

/// The garment as a row-major boolean mask, for one background tolerance.
fn segment(image: &RgbImage, bg: &Background, opts: &SegmentOptions) -> Result<Vec<bool>, SegmentError> {
    let (w, h) = image.dimensions();
    let mut fg = regions::not_reachable_from_border(w, h, |i| bg.matches(image.as_raw(), i));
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
        let got: Vec<bool> = mask.as_raw().iter().map(|&v| v > 127).collect();
        let inter = got.iter().zip(&truth).filter(|(a, b)| **a && **b).count();
        let union = got.iter().zip(&truth).filter(|(a, b)| **a || **b).count();
        assert!(inter as f32 / union as f32 > 0.98, "IoU {}", inter as f32 / union as f32);
    }

    #[test]
    fn white_on_white_falls_back_to_the_low_tolerance() {
        let (w, h) = (80u32, 80u32);
        let img = RgbImage::from_fn(w, h, |x, y| if (20..60).contains(&x) && (15..70).contains(&y) { Rgb([244, 243, 241]) } else { Rgb([251, 251, 251]) });
        let mask = garment_mask(&img, &SegmentOptions::default()).unwrap();
        assert_eq!(mask.as_raw().iter().filter(|&&v| v > 127).count(), 40 * 55);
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
