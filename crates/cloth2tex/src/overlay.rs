//! The overlay picture: both photos with the fitted outline and landmarks.

use cloth2tex_fit::{Fit, View};
use cloth2tex_raster::draw;
use image::{imageops, Rgba, RgbaImage};

/// The inputs side by side with the fitted outline (red) and landmarks
/// (given: green, fitted: red).
pub(crate) fn overlay(fit: &Fit, views: &[View; 2]) -> RgbaImage {
    let [front, back] = views;
    let (w0, h) = (front.image.width(), front.image.height().max(back.image.height()));
    let mut out = RgbaImage::from_pixel(w0 + back.image.width(), h, Rgba([255, 255, 255, 255]));
    for (i, view) in views.iter().enumerate() {
        let x0 = if i == 0 { 0 } else { w0 };
        let mut panel = image::DynamicImage::ImageRgb8(view.image.clone()).to_rgba8();
        let alpha = &fit.renders[i];
        for y in 0..alpha.height() {
            for x in 0..alpha.width() {
                let inside = alpha.get_pixel(x, y)[3] > 127;
                let edge = [(1i64, 0i64), (0, 1), (-1, 0), (0, -1)].iter().any(|(dx, dy)| {
                    let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                    nx >= 0 && ny >= 0 && nx < alpha.width() as i64 && ny < alpha.height() as i64
                        && (alpha.get_pixel(nx as u32, ny as u32)[3] > 127) != inside
                });
                if edge {
                    panel.put_pixel(x, y, Rgba([230, 20, 30, 255]));
                }
            }
        }
        for p in view.landmarks.values() {
            draw::disk(&mut panel, *p, 4.0, Rgba([20, 170, 60, 255]));
        }
        for p in fit.landmarks[i].values() {
            draw::disk(&mut panel, *p, 2.5, Rgba([230, 20, 30, 255]));
        }
        imageops::overlay(&mut out, &panel, x0 as i64, 0);
    }
    out
}
