//! A pattern piece's print: the garment's UV texture cut out along the
//! piece and laid in the piece's own coordinates, so that garment CAD can
//! put it on the imported piece.

use glam::Vec2;
use image::{Rgba, RgbaImage};

use crate::mesh::Mesh;
use crate::pattern::Piece;

/// Pixels per metre of a cut-out (one per millimetre).
pub const PX_PER_M: f32 = 1000.0;

/// The texture of `piece` of `mesh`, one pixel per millimetre: pixel
/// `(i, j)` covers piece point `(i + 0.5, height - j - 0.5)` mm, so the
/// image spans the piece's bounding box with its lower-left corner at the
/// origin. Transparent outside the piece.
pub fn cut_out(piece: &Piece, mesh: &Mesh, texture: &RgbaImage) -> RgbaImage {
    let (w, h) = ((piece.size.x * PX_PER_M).ceil().max(1.0) as u32, (piece.size.y * PX_PER_M).ceil().max(1.0) as u32);
    let mut out = RgbaImage::new(w, h);
    // Piece metres to pixel coordinates (y down).
    let to_px = |q: Vec2| Vec2::new(q.x * PX_PER_M, h as f32 - q.y * PX_PER_M);
    for (&f, corners) in piece.faces.iter().zip(&piece.corners) {
        let p = corners.map(to_px);
        let uv = mesh.uv_triangle(f);
        let area = (p[1] - p[0]).perp_dot(p[2] - p[0]);
        if area.abs() < 1e-9 {
            continue;
        }
        let lo = p.iter().fold(Vec2::splat(f32::INFINITY), |m, q| m.min(*q)).max(Vec2::ZERO);
        let hi = p.iter().fold(Vec2::splat(f32::NEG_INFINITY), |m, q| m.max(*q)).min(Vec2::new(w as f32, h as f32));
        for j in lo.y.floor() as u32..hi.y.ceil() as u32 {
            for i in lo.x.floor() as u32..hi.x.ceil() as u32 {
                let c = Vec2::new(i as f32 + 0.5, j as f32 + 0.5);
                let b = [(p[2] - p[1]).perp_dot(c - p[1]), (p[0] - p[2]).perp_dot(c - p[2]), (p[1] - p[0]).perp_dot(c - p[0])].map(|x| x / area);
                if b.iter().any(|&x| x < 0.0) {
                    continue;
                }
                let t = uv[0] * b[0] + uv[1] * b[1] + uv[2] * b[2];
                let texel = image::imageops::sample_bilinear(texture, t.x.clamp(0.0, 1.0), (1.0 - t.y).clamp(0.0, 1.0)).unwrap_or(Rgba([0, 0, 0, 0]));
                out.put_pixel(i, j, Rgba([texel[0], texel[1], texel[2], 255]));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pattern::Pattern;
    use crate::template::{BuildOptions, Template};

    #[test]
    fn each_piece_shows_its_own_half_of_the_texture() {
        let t = Template::builtin("skirt", &BuildOptions { vertices: 800, ..Default::default() }).unwrap();
        let pattern = Pattern::from_fit(&t.mesh, &t.mesh.positions, &t.face_panels).unwrap();
        // Red where the front panel's UVs are, blue elsewhere.
        let uv_front: Vec<Vec2> = (0..t.mesh.face_count()).filter(|&f| t.face_panels[f] == crate::Panel::Front).flat_map(|f| t.mesh.uv_triangle(f)).collect();
        let (lo, hi) = uv_front.iter().fold((Vec2::ONE, Vec2::ZERO), |(lo, hi), q| (lo.min(*q), hi.max(*q)));
        let texture = RgbaImage::from_fn(256, 256, |i, j| {
            let q = Vec2::new((i as f32 + 0.5) / 256.0, 1.0 - (j as f32 + 0.5) / 256.0);
            let front = q.cmpge(lo - 0.01).all() && q.cmple(hi + 0.01).all();
            if front { Rgba([255, 0, 0, 255]) } else { Rgba([0, 0, 255, 255]) }
        });
        for piece in &pattern.pieces {
            let img = cut_out(piece, &t.mesh, &texture);
            assert_eq!((img.width(), img.height()), ((piece.size.x * 1000.0).ceil() as u32, (piece.size.y * 1000.0).ceil() as u32));
            let opaque: Vec<_> = img.pixels().filter(|p| p[3] == 255).collect();
            // The cut-out covers the piece: its pixel count is its area in mm².
            let covered = opaque.len() as f32 / (piece.area() * 1e6);
            assert!((covered - 1.0).abs() < 0.01, "{}: {covered}", piece.name);
            let red = opaque.iter().filter(|p| p[0] > 128).count() as f32 / opaque.len() as f32;
            let want = if piece.panel == crate::Panel::Front { 1.0 } else { 0.0 };
            assert!((red - want).abs() < 0.02, "{}: {red} red", piece.name);
        }
    }
}
