//! The working frame of a view: the garment's bounding box plus a margin,
//! resampled so its longer side has the working size. Fitting happens in
//! this frame, so a small garment in a large photo still fills the pixels.

use cloth2tex_mesh::{Mesh, Panel};
use cloth2tex_raster::{OrthoCamera, Projection};
use glam::Vec2;
use image::{GrayImage, Luma};

/// Maps between a photo's pixels and its working frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorkFrame {
    /// Photo pixel at the frame's top-left corner.
    pub origin: Vec2,
    /// Photo pixels per working pixel.
    pub step: f32,
    /// Working size (width, height).
    pub size: (u32, u32),
}

impl WorkFrame {
    /// The frame around `mask`'s garment, `margin` (a fraction of its longer
    /// side) on each side, with the longer side resampled to `longer` pixels.
    pub fn around(mask: &GrayImage, longer: u32, margin: f32) -> Self {
        Self::around_box(mask_box(mask), longer, margin)
    }

    /// The frame around the photo box `(x0, y0, x1, y1)`, as [`Self::around`].
    fn around_box((x0, y0, x1, y1): (f32, f32, f32, f32), longer: u32, margin: f32) -> Self {
        let pad = margin * (x1 - x0).max(y1 - y0);
        let (w, h) = (x1 - x0 + 2.0 * pad, y1 - y0 + 2.0 * pad);
        let step = w.max(h) / longer as f32;
        let size = (((w / step).round() as u32).max(8), ((h / step).round() as u32).max(8));
        WorkFrame { origin: Vec2::new(x0 - pad, y0 - pad), step, size }
    }

    /// This frame, or a larger one (same working size) that also holds
    /// `mesh` as the working camera `cam` sees it, with `margin` around the
    /// garment's and the mesh's boxes together.
    pub fn holding(&self, mesh: &Mesh, cam: &OrthoCamera, margin: f32) -> Self {
        let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
        for p in &mesh.positions {
            let q = cam.project(*p).truncate();
            (lo, hi) = (lo.min(q), hi.max(q));
        }
        let size = Vec2::new(self.size.0 as f32, self.size.1 as f32);
        if !(lo.is_finite() && hi.is_finite()) || (lo.cmpge(Vec2::ZERO).all() && hi.cmple(size).all()) {
            return *self;
        }
        // The current frame's box minus its margin is the garment's box.
        let pad = margin / (1.0 + 2.0 * margin) * size.max_element();
        let (glo, ghi) = (Vec2::splat(pad), size - Vec2::splat(pad));
        let (lo, hi) = (self.origin + lo.min(glo) * self.step, self.origin + hi.max(ghi) * self.step);
        Self::around_box((lo.x, lo.y, hi.x, hi.y), self.size.0.max(self.size.1), margin)
    }

    /// A photo point in working pixels.
    pub fn to_work(&self, p: Vec2) -> Vec2 {
        (p - self.origin) / self.step
    }

    /// The mask resampled into the frame (4 x 4 samples per pixel, majority;
    /// outside the photo counts as background).
    pub fn mask(&self, mask: &GrayImage) -> GrayImage {
        let (w, h) = (mask.width() as i64, mask.height() as i64);
        GrayImage::from_fn(self.size.0, self.size.1, |x, y| {
            let mut hits = 0;
            for sy in 0..4 {
                for sx in 0..4 {
                    let p = self.origin + Vec2::new(x as f32 + (sx as f32 + 0.5) / 4.0, y as f32 + (sy as f32 + 0.5) / 4.0) * self.step;
                    let (px, py) = (p.x.floor() as i64, p.y.floor() as i64);
                    hits += i32::from(px >= 0 && py >= 0 && px < w && py < h && mask.get_pixel(px as u32, py as u32)[0] > 127);
                }
            }
            Luma([if hits >= 8 { 255 } else { 0 }])
        })
    }

    /// The working-frame camera `cam` expressed for the whole photo (`width` x `height`).
    pub fn photo_camera(&self, cam: &OrthoCamera, width: u32, height: u32) -> OrthoCamera {
        let scale = cam.scale * self.step;
        // Where the frame's centre lands in the photo, relative to the photo's centre.
        let centre = self.origin + Vec2::new(self.size.0 as f32, self.size.1 as f32) * 0.5 * self.step;
        let shift = centre - Vec2::new(width as f32, height as f32) * 0.5;
        let sx = if cam.view == Panel::Front { 1.0 } else { -1.0 };
        OrthoCamera {
            view: cam.view,
            centre: Vec2::new(cam.centre.x - sx * shift.x / scale, cam.centre.y + shift.y / scale),
            scale,
            width,
            height,
        }
    }
}

/// Bounding box (x0, y0, x1, y1) of the mask's garment pixels.
pub fn mask_box(mask: &GrayImage) -> (f32, f32, f32, f32) {
    let (mut x0, mut y0, mut x1, mut y1) = (u32::MAX, u32::MAX, 0, 0);
    for (x, y, p) in mask.enumerate_pixels() {
        if p[0] > 127 {
            (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
        }
    }
    (x0 as f32, y0 as f32, x1 as f32 + 1.0, y1 as f32 + 1.0)
}

/// Share of its bounding box (see [`mask_box`]) that the mask's garment
/// pixels fill; 0 for an empty mask.
pub(crate) fn box_fill(mask: &GrayImage) -> f32 {
    let area = mask.pixels().filter(|p| p[0] > 127).count();
    if area == 0 {
        return 0.0;
    }
    let (x0, y0, x1, y1) = mask_box(mask);
    area as f32 / ((x1 - x0) * (y1 - y0))
}
