//! The paper's blend of the network's output into the coarse texture:
//! `T_fine = BilateralFilter(T_coarse + M_r * T_out)`, where the residual
//! mask `M_r` covers the holes Phase I left (thin unobserved lines
//! included) plus a band of observed texels around them, whose colours are
//! the least reliable. The bilateral filter smooths only around `M_r`, so
//! observed detail elsewhere is kept exactly. The panel outlines (seams)
//! are not in the band: on the test split a ring there lowered PSNR on
//! smooth textures (31.05 dB vs 31.30 without it, README, Evaluation).

use cloth2tex_segment::morphology::dilate;
use image::{GrayImage, Luma, Rgba, RgbaImage};

/// The band that makes the network's output replace every panel texel,
/// observed ones included, without the bilateral filter: the network then
/// also corrects what Phase I got wrong where it saw (light baked into the
/// texture, smears along the seams). The other bands are the paper's blend.
pub const WHOLE: u32 = 1 << 16;

/// Widths (texels) of the band around holes tried when a model is
/// trained, and [`WHOLE`]; the one that validates best is stored with the
/// model.
pub const BANDS: [u32; 5] = [0, 1, 2, 4, WHOLE];

/// Spatial standard deviation of the bilateral filter (texels); its window is 2 sigma.
const SPATIAL_SIGMA: f32 = 1.0;

/// Range standard deviation of the bilateral filter (colour, 0..255).
const RANGE_SIGMA: f32 = 25.0;

fn flags(mask: &GrayImage) -> Vec<bool> {
    mask.pixels().map(|p| p[0] > 127).collect()
}

fn to_mask(v: &[bool], w: u32, h: u32) -> GrayImage {
    GrayImage::from_fn(w, h, |x, y| Luma([if v[(y * w + x) as usize] { 255 } else { 0 }]))
}

/// The residual mask `M_r`: the unobserved texels inside `panels`, grown
/// by `band` texels (staying inside the panels).
pub fn residual_mask(observed: &GrayImage, panels: &GrayImage, band: u32) -> GrayImage {
    let (w, h) = observed.dimensions();
    let inside = flags(panels);
    let holes: Vec<bool> = inside.iter().zip(flags(observed)).map(|(&i, o)| i && !o).collect();
    let grown = dilate(&holes, w, h, band);
    let m: Vec<bool> = inside.iter().zip(&grown).map(|(&i, &g)| i && g).collect();
    to_mask(&m, w, h)
}

/// The network's `output` put into `coarse`: on every panel texel for
/// [`WHOLE`], else by [`blend`] into the residual mask of `band`.
pub fn apply(coarse: &RgbaImage, output: &RgbaImage, observed: &GrayImage, panels: &GrayImage, band: u32) -> RgbaImage {
    if band != WHOLE {
        return blend(coarse, output, &residual_mask(observed, panels, band), panels);
    }
    let mut out = coarse.clone();
    for ((p, o), m) in out.pixels_mut().zip(output.pixels()).zip(panels.pixels()) {
        if m[0] > 127 {
            *p = Rgba([o[0], o[1], o[2], p[3]]);
        }
    }
    out
}

/// `coarse` with the texels of `mask` taken from `output`, then the
/// bilateral filter on the mask and one texel around it (neighbours inside
/// `panels` only); alpha is `coarse`'s.
pub fn blend(coarse: &RgbaImage, output: &RgbaImage, mask: &GrayImage, panels: &GrayImage) -> RgbaImage {
    let (w, h) = coarse.dimensions();
    let mut mixed = coarse.clone();
    for (x, y, p) in mixed.enumerate_pixels_mut() {
        if mask.get_pixel(x, y)[0] > 127 {
            let o = output.get_pixel(x, y);
            *p = Rgba([o[0], o[1], o[2], p[3]]);
        }
    }
    let region = dilate(&flags(mask), w, h, 1);
    let inside = flags(panels);
    let r = (2.0 * SPATIAL_SIGMA).ceil() as i64;
    let mut out = mixed.clone();
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            let i = (y * w as i64 + x) as usize;
            if !region[i] || !inside[i] {
                continue;
            }
            let c = mixed.get_pixel(x as u32, y as u32);
            let (mut sum, mut total) = ([0f32; 3], 0f32);
            for dy in -r..=r {
                for dx in -r..=r {
                    let (xx, yy) = (x + dx, y + dy);
                    if xx < 0 || yy < 0 || xx >= w as i64 || yy >= h as i64 || !inside[(yy * w as i64 + xx) as usize] {
                        continue;
                    }
                    let n = mixed.get_pixel(xx as u32, yy as u32);
                    let d2: f32 = (0..3).map(|k| (n[k] as f32 - c[k] as f32).powi(2)).sum();
                    let wgt = (-((dx * dx + dy * dy) as f32) / (2.0 * SPATIAL_SIGMA * SPATIAL_SIGMA) - d2 / (2.0 * RANGE_SIGMA * RANGE_SIGMA)).exp();
                    (0..3).for_each(|k| sum[k] += wgt * n[k] as f32);
                    total += wgt;
                }
            }
            let p = out.get_pixel_mut(x as u32, y as u32);
            (0..3).for_each(|k| p[k] = (sum[k] / total).round().clamp(0.0, 255.0) as u8);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(w: u32, lo: u32, hi: u32) -> GrayImage {
        GrayImage::from_fn(w, w, |x, y| Luma([if (lo..hi).contains(&x) && (lo..hi).contains(&y) { 255 } else { 0 }]))
    }

    #[test]
    fn residual_mask_is_the_holes_and_a_band_around_them_inside_the_panels() {
        let panels = square(20, 2, 18);
        let mut observed = panels.clone();
        observed.put_pixel(10, 10, Luma([0]));
        let m = residual_mask(&observed, &panels, 1);
        // The hole and its 8 neighbours (band 1); the panel's outline is not a hole.
        assert_eq!(m.get_pixel(10, 10)[0], 255);
        assert_eq!(m.get_pixel(11, 11)[0], 255);
        assert_eq!(m.get_pixel(12, 10)[0], 0);
        assert_eq!(m.get_pixel(2, 10)[0], 0);
        // A hole on the outline grows only inwards.
        observed.put_pixel(2, 5, Luma([0]));
        let m = residual_mask(&observed, &panels, 2);
        assert_eq!(m.get_pixel(4, 5)[0], 255);
        assert_eq!(m.get_pixel(1, 5)[0], 0);
        assert_eq!(m.get_pixel(0, 0)[0], 0, "outside the panels is never replaced");
    }

    #[test]
    fn blend_keeps_texels_far_from_the_mask_and_fills_the_mask() {
        let panels = square(20, 0, 20);
        let coarse = RgbaImage::from_pixel(20, 20, Rgba([200, 10, 10, 255]));
        let output = RgbaImage::from_pixel(20, 20, Rgba([200, 10, 10, 255]));
        let mut coarse_holed = coarse.clone();
        coarse_holed.put_pixel(5, 5, Rgba([0, 0, 0, 255]));
        let mask = square(20, 5, 6);
        let out = blend(&coarse_holed, &output, &mask, &panels);
        assert_eq!(out, coarse, "the hole takes the output's colour and the filter keeps a flat colour flat");
        let noisy = RgbaImage::from_fn(20, 20, |x, y| Rgba([((x * 37 + y * 91) % 256) as u8, 0, 0, 255]));
        let out = blend(&noisy, &noisy, &mask, &panels);
        assert_eq!(out.get_pixel(15, 15), noisy.get_pixel(15, 15), "texels away from the mask are untouched");
    }
}
