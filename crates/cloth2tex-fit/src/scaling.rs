//! Automatic scaling: the camera (scale and placement) that makes the
//! undeformed template's silhouette match the garment mask best (IoU).

use cloth2tex_mesh::{Mesh, Panel};
use cloth2tex_raster::plain::raster_hard;
use cloth2tex_raster::{OrthoCamera, Projection};
use glam::Vec3;
use image::GrayImage;

/// Intersection over union of the mesh's hard silhouette and `mask`.
pub fn silhouette_iou(mesh: &Mesh, cam: &OrthoCamera, mask: &GrayImage) -> f32 {
    let pix: Vec<Vec3> = mesh.positions.iter().map(|p| cam.project(*p)).collect();
    let (w, h) = (mask.width() as usize, mask.height() as usize);
    let (face, _) = raster_hard(&pix, &mesh.faces, h, w);
    let (mut inter, mut union) = (0usize, 0usize);
    for (f, m) in face.iter().zip(mask.as_raw()) {
        let (a, b) = (*f >= 0, *m > 127);
        inter += usize::from(a && b);
        union += usize::from(a || b);
    }
    inter as f32 / union.max(1) as f32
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

/// A camera for `view` with scale `s` (pixels per metre) that puts the
/// world point `anchor` at pixel `at`.
fn camera(view: Panel, mask: &GrayImage, s: f32, anchor: glam::Vec2, at: glam::Vec2) -> OrthoCamera {
    let (w, h) = (mask.width() as f32, mask.height() as f32);
    let sx = if view == Panel::Front { 1.0 } else { -1.0 };
    let centre = glam::Vec2::new(anchor.x - sx * (at.x - 0.5 * w) / s, anchor.y + (at.y - 0.5 * h) / s);
    OrthoCamera { view, centre, scale: s, width: mask.width(), height: mask.height() }
}

/// Finds the scale and placement of `mesh` seen from `view` that maximise
/// the silhouette IoU with `mask`: bounding boxes first, then a shrinking
/// coordinate search. With landmarks (vertex, target pixel), the score also
/// penalises their mean distance (relative to the mask's size), which keeps
/// garments whose outline is ambiguous (a hood, a cut-off hem) in place.
/// Returns the camera and its IoU.
pub fn auto_scale(mesh: &Mesh, view: Panel, mask: &GrayImage, landmarks: &[(u32, glam::Vec2)]) -> (OrthoCamera, f32) {
    let (lo, hi) = mesh.bounds();
    let (x0, y0, x1, y1) = mask_box(mask);
    let anchor = ((lo + hi) * 0.5).truncate();
    let size = (hi - lo).truncate();
    let s0 = ((x1 - x0) / size.x).min((y1 - y0) / size.y);
    let mut best = (s0, glam::Vec2::new(0.5 * (x0 + x1), 0.5 * (y0 + y1)));
    let diag = ((x1 - x0).powi(2) + (y1 - y0).powi(2)).sqrt();
    let score = |s: f32, at: glam::Vec2| {
        let cam = camera(view, mask, s, anchor, at);
        let miss = if landmarks.is_empty() {
            0.0
        } else {
            let total: f32 = landmarks.iter().map(|(v, p)| cam.project(mesh.positions[*v as usize]).truncate().distance(*p)).sum();
            total / landmarks.len() as f32 / diag
        };
        silhouette_iou(mesh, &cam, mask) - miss
    };
    let mut best_iou = score(best.0, best.1);
    for f in [0.8, 0.9, 1.1, 1.2, 1.3] {
        let iou = score(s0 * f, best.1);
        if iou > best_iou {
            (best_iou, best.0) = (iou, s0 * f);
        }
    }
    let mut step = (0.08, 0.04 * (x1 - x0).max(y1 - y0));
    for _ in 0..6 {
        let mut improved = true;
        while improved {
            improved = false;
            let (s, at) = best;
            let candidates = [
                (s * (1.0 + step.0), at),
                (s * (1.0 - step.0), at),
                (s, at + glam::Vec2::new(step.1, 0.0)),
                (s, at - glam::Vec2::new(step.1, 0.0)),
                (s, at + glam::Vec2::new(0.0, step.1)),
                (s, at - glam::Vec2::new(0.0, step.1)),
            ];
            for (cs, cat) in candidates {
                let iou = score(cs, cat);
                if iou > best_iou + 1e-5 {
                    (best_iou, best, improved) = (iou, (cs, cat), true);
                }
            }
        }
        step = (step.0 * 0.5, step.1 * 0.5);
    }
    let cam = camera(view, mask, best.0, anchor, best.1);
    let iou = silhouette_iou(mesh, &cam, mask);
    (cam, iou)
}

