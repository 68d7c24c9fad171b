//! SSIM and PSNR against scikit-image on a synthetic pair: the golden values
//! were computed once by `golden.py` (scikit-image 0.26) from the same formulas.

use cloth2tex_metrics::{psnr, psnr_masked, ssim, ssim_masked};
use image::{GrayImage, Luma, Rgb, RgbImage};

fn pair() -> (RgbImage, RgbImage, GrayImage) {
    let (w, h) = (40u32, 30u32);
    let a = RgbImage::from_fn(w, h, |x, y| Rgb(std::array::from_fn(|c| ((x * 7 + y * 13 + c as u32 * 50 + (x * y) % 31) % 256) as u8)));
    let b = RgbImage::from_fn(w, h, |x, y| {
        let p = a.get_pixel(x, y);
        Rgb(std::array::from_fn(|c| (p[c] as i32 + ((x * 31 + y * 17 + c as u32 * 7) % 41) as i32 - 20).clamp(0, 255) as u8))
    });
    let mask = GrayImage::from_fn(w, h, |x, y| Luma([if (8..30).contains(&x) && (5..25).contains(&y) { 255 } else { 0 }]));
    (a, b, mask)
}

#[test]
fn ssim_matches_scikit_image() {
    let (a, b, m) = pair();
    assert!((ssim(&a, &b) - 0.9328175791208908).abs() < 1e-9, "{}", ssim(&a, &b));
    assert!((ssim_masked(&a, &b, &m) - 0.9324139494091866).abs() < 1e-9, "{}", ssim_masked(&a, &b, &m));
    assert!((ssim(&a, &a) - 1.0).abs() < 1e-12);
}

#[test]
fn psnr_matches_scikit_image() {
    let (a, b, m) = pair();
    assert!((psnr(&a, &b) - 26.853017766420177).abs() < 1e-9, "{}", psnr(&a, &b));
    assert!((psnr_masked(&a, &b, &m) - 26.884649979001296).abs() < 1e-9);
    assert!(psnr(&a, &a).is_infinite());
}
