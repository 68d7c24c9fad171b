//! SSIM and PSNR of RGB images, computed as scikit-image computes them
//! (`structural_similarity(gaussian_weights=True, sigma=1.5,
//! use_sample_covariance=False, data_range=255, channel_axis=-1)` and
//! `peak_signal_noise_ratio`), over the whole image or inside a mask.

mod gaussian;
use image::{GrayImage, RgbImage};

mod overlap;

pub use overlap::{iou, mask_iou};

use gaussian::blur;
pub use gaussian::taps as ssim_window;

/// SSIM's stabilisers for 8-bit data: (0.01 * 255)^2 and (0.03 * 255)^2.
pub const C1: f64 = 6.5025;
/// See [`C1`].
pub const C2: f64 = 58.5225;

/// Border that scikit-image crops from the SSIM map before averaging
/// (half the 11-tap Gaussian window).
const CROP: u32 = 5;

/// Per-pixel SSIM averaged over the three channels (`w * h` values, row major).
pub fn ssim_map(a: &RgbImage, b: &RgbImage) -> Vec<f64> {
    assert_eq!(a.dimensions(), b.dimensions(), "SSIM needs images of one size");
    let (w, h) = a.dimensions();
    let n = (w * h) as usize;
    let mut out = vec![0.0; n];
    for c in 0..3 {
        let x: Vec<f64> = a.pixels().map(|p| p[c] as f64).collect();
        let y: Vec<f64> = b.pixels().map(|p| p[c] as f64).collect();
        let prod = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(p, q)| p * q).collect::<Vec<f64>>();
        let (ux, uy) = (blur(&x, w, h), blur(&y, w, h));
        let (uxx, uyy, uxy) = (blur(&prod(&x, &x), w, h), blur(&prod(&y, &y), w, h), blur(&prod(&x, &y), w, h));
        for i in 0..n {
            let (vx, vy, vxy) = (uxx[i] - ux[i] * ux[i], uyy[i] - uy[i] * uy[i], uxy[i] - ux[i] * uy[i]);
            let s = ((2.0 * ux[i] * uy[i] + C1) * (2.0 * vxy + C2))
                / ((ux[i] * ux[i] + uy[i] * uy[i] + C1) * (vx + vy + C2));
            out[i] += s / 3.0;
        }
    }
    out
}

/// Mean SSIM of the whole image, borders cropped as scikit-image does.
pub fn ssim(a: &RgbImage, b: &RgbImage) -> f64 {
    let (w, h) = a.dimensions();
    let map = ssim_map(a, b);
    let (mut sum, mut n) = (0.0, 0usize);
    for y in CROP..h.saturating_sub(CROP) {
        for x in CROP..w.saturating_sub(CROP) {
            sum += map[(y * w + x) as usize];
            n += 1;
        }
    }
    sum / n.max(1) as f64
}

/// Mean SSIM over the pixels where `mask` > 127 (windows may reach outside it).
pub fn ssim_masked(a: &RgbImage, b: &RgbImage, mask: &GrayImage) -> f64 {
    assert_eq!(a.dimensions(), mask.dimensions(), "the mask must have the images' size");
    let map = ssim_map(a, b);
    let (mut sum, mut n) = (0.0, 0usize);
    for (s, m) in map.iter().zip(mask.as_raw()) {
        if *m > 127 {
            sum += s;
            n += 1;
        }
    }
    sum / n.max(1) as f64
}

/// PSNR in dB over all pixels and channels (infinite for equal images).
pub fn psnr(a: &RgbImage, b: &RgbImage) -> f64 {
    psnr_where(a, b, |_| true)
}

/// PSNR in dB over the pixels where `mask` > 127.
pub fn psnr_masked(a: &RgbImage, b: &RgbImage, mask: &GrayImage) -> f64 {
    assert_eq!(a.dimensions(), mask.dimensions(), "the mask must have the images' size");
    let raw = mask.as_raw();
    psnr_where(a, b, |i| raw[i] > 127)
}

fn psnr_where(a: &RgbImage, b: &RgbImage, keep: impl Fn(usize) -> bool) -> f64 {
    assert_eq!(a.dimensions(), b.dimensions(), "PSNR needs images of one size");
    let (mut sum, mut n) = (0.0f64, 0usize);
    for (i, (p, q)) in a.pixels().zip(b.pixels()).enumerate() {
        if keep(i) {
            sum += (0..3).map(|c| (p[c] as f64 - q[c] as f64).powi(2)).sum::<f64>();
            n += 3;
        }
    }
    let mse = sum / n.max(1) as f64;
    10.0 * (255.0 * 255.0 / mse).log10()
}
