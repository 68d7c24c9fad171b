//! Evaluation of cloth2tex: the TPS-warping baseline of texture recovery and
//! the scores (SSIM, PSNR) of recovered textures against their ground truth,
//! inside the UV panels and over the whole texture.

pub mod tps;
mod tps_texture;

use image::{imageops, DynamicImage, GrayImage, RgbImage, RgbaImage};
use serde::Serialize;

pub use tps_texture::{tps_texture, TpsView};

/// Scores of one texture against its ground truth.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Scores {
    /// SSIM inside the UV panels.
    pub ssim: f64,
    /// PSNR (dB) inside the UV panels.
    pub psnr: f64,
    /// SSIM over the whole texture.
    pub ssim_whole: f64,
    /// PSNR (dB) over the whole texture.
    pub psnr_whole: f64,
}

/// An RGBA image composed over a solid `background` colour, as RGB.
pub fn compose(image: &RgbaImage, background: [u8; 3]) -> RgbImage {
    let [r, g, b] = background;
    let mut ground = RgbaImage::from_pixel(image.width(), image.height(), image::Rgba([r, g, b, 255]));
    imageops::overlay(&mut ground, image, 0, 0);
    DynamicImage::ImageRgba8(ground).to_rgb8()
}

/// Highest PSNR a sample scores (dB): identical images have an infinite
/// PSNR, which would make any mean over samples infinite.
pub const PSNR_CAP: f64 = 100.0;

/// Scores `texture` against `truth` (both composed on black outside the
/// panels), inside `panels` and over the whole image; PSNR at most [`PSNR_CAP`].
pub fn score(texture: &RgbaImage, truth: &RgbaImage, panels: &GrayImage) -> Scores {
    let (a, b) = (compose(&mask_out(texture, panels), [0; 3]), compose(&mask_out(truth, panels), [0; 3]));
    Scores {
        ssim: cloth2tex_metrics::ssim_masked(&a, &b, panels),
        psnr: cloth2tex_metrics::psnr_masked(&a, &b, panels).min(PSNR_CAP),
        ssim_whole: cloth2tex_metrics::ssim(&a, &b),
        psnr_whole: cloth2tex_metrics::psnr(&a, &b).min(PSNR_CAP),
    }
}

/// `texture` made transparent outside `panels`.
fn mask_out(texture: &RgbaImage, panels: &GrayImage) -> RgbaImage {
    let mut t = texture.clone();
    for (p, m) in t.pixels_mut().zip(panels.pixels()) {
        if m[0] <= 127 {
            p[3] = 0;
        }
    }
    t
}
