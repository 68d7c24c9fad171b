//! 2D drawing on RGBA images: filled triangles, lines and dots, for UV
//! layouts and overlays a person looks at.

use glam::Vec2;
use image::{Rgba, RgbaImage};

use crate::ops::kernels::centre_span;

fn blend(img: &mut RgbaImage, x: i64, y: i64, c: Rgba<u8>, cover: f32) {
    if x < 0 || y < 0 || x >= img.width() as i64 || y >= img.height() as i64 || cover <= 0.0 {
        return;
    }
    let a = cover.min(1.0) * c[3] as f32 / 255.0;
    let px = img.get_pixel_mut(x as u32, y as u32);
    for k in 0..3 {
        px[k] = (px[k] as f32 * (1.0 - a) + c[k] as f32 * a).round() as u8;
    }
    px[3] = (px[3] as f32 + (255.0 - px[3] as f32) * a).round() as u8;
}

/// Fills a triangle given in pixel coordinates (pixel centres inside it).
pub fn fill_triangle(img: &mut RgbaImage, t: [Vec2; 3], c: Rgba<u8>) {
    let [a, b, d] = t;
    let area = (b - a).perp_dot(d - a);
    if area.abs() < 1e-9 {
        return;
    }
    let (lo, hi) = (a.min(b).min(d), a.max(b).max(d));
    let (w, h) = (img.width() as usize, img.height() as usize);
    let ((x0, x1), (y0, y1)) = (centre_span(lo.x, hi.x, w), centre_span(lo.y, hi.y, h));
    for y in y0..=y1 {
        for x in x0..=x1 {
            let q = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let w0 = (b - q).perp_dot(d - q) / area;
            let w1 = (d - q).perp_dot(a - q) / area;
            if w0 >= 0.0 && w1 >= 0.0 && w0 + w1 <= 1.0 {
                blend(img, x, y, c, 1.0);
            }
        }
    }
}

/// Draws an antialiased line of the given width (pixels).
pub fn line(img: &mut RgbaImage, p: Vec2, q: Vec2, width: f32, c: Rgba<u8>) {
    let r = 0.5 * width;
    let (lo, hi) = (p.min(q) - Vec2::splat(r + 1.0), p.max(q) + Vec2::splat(r + 1.0));
    let pq = q - p;
    for y in lo.y.floor() as i64..=hi.y.ceil() as i64 {
        for x in lo.x.floor() as i64..=hi.x.ceil() as i64 {
            let s = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let t = ((s - p).dot(pq) / pq.length_squared().max(1e-12)).clamp(0.0, 1.0);
            let d = s.distance(p + pq * t);
            blend(img, x, y, c, r + 0.5 - d);
        }
    }
}

/// Draws an antialiased filled disk.
pub fn disk(img: &mut RgbaImage, centre: Vec2, radius: f32, c: Rgba<u8>) {
    line(img, centre, centre, 2.0 * radius, c);
}

/// A two-tone checkerboard texture with `cells` squares per side (shows UV
/// stretching in previews).
pub fn checker_texture(size: u32, cells: u32) -> RgbaImage {
    RgbaImage::from_fn(size, size, |x, y| {
        let odd = (x * cells / size + y * cells / size) % 2 == 1;
        if odd { Rgba([236, 236, 236, 255]) } else { Rgba([150, 170, 200, 255]) }
    })
}
