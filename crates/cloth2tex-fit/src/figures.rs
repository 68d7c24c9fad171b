//! Figures of a finished fit: landmark distance, colour difference and
//! silhouette overlap of the renders against the photos.

use std::collections::BTreeMap;

use glam::Vec2;
use image::{GrayImage, RgbaImage};

use crate::inputs::View;

/// Mean distance between the landmarks that `a` and `b` share (`None` if none).
pub fn mean_distance(a: &BTreeMap<String, Vec2>, b: &BTreeMap<String, Vec2>) -> Option<f32> {
    let d: Vec<f32> = a.iter().filter_map(|(l, p)| b.get(l).map(|q| p.distance(*q))).collect();
    (!d.is_empty()).then(|| d.iter().sum::<f32>() / d.len() as f32)
}

/// Mean absolute colour difference of a render and its photo inside both silhouettes.
pub fn photometric_error(render: &RgbaImage, view: &View) -> f32 {
    let (mut sum, mut n) = (0f64, 0usize);
    for ((r, p), m) in render.pixels().zip(view.image.pixels()).zip(view.mask.pixels()) {
        if r[3] == 255 && m[0] > 127 {
            sum += (0..3).map(|k| (r[k] as f64 - p[k] as f64).abs()).sum::<f64>() / 3.0;
            n += 1;
        }
    }
    (sum / n.max(1) as f64) as f32
}

/// IoU of a render's alpha (> 50%) against a mask.
pub fn alpha_iou(render: &RgbaImage, mask: &GrayImage) -> f32 {
    cloth2tex_metrics::iou(render.pixels().map(|p| p[3] > 127), mask.pixels().map(|m| m[0] > 127))
}
