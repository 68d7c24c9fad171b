//! Mesh quality figures: the checks every template must pass.

use serde::Serialize;

use crate::mesh::Mesh;
use crate::topology::{edge_faces, uv_islands};

/// Quality figures of a mesh.
#[derive(Clone, Debug, Serialize)]
pub struct Quality {
    /// Edges used by more than two faces.
    pub non_manifold_edges: usize,
    /// Two-face edges whose faces traverse them the same way (flipped faces).
    pub inconsistent_edges: usize,
    /// Faces with repeated vertices or (near) zero area.
    pub degenerate_faces: usize,
    /// Smallest triangle angle in 3D, degrees.
    pub min_angle_deg: f32,
    /// Smallest triangle angle in UV space, degrees.
    pub min_uv_angle_deg: f32,
    /// Share of faces with a 3D angle under 20 degrees.
    pub sliver_fraction: f32,
    /// Longest edge over shortest edge, over all faces.
    pub edge_ratio: f32,
    /// Number of UV islands.
    pub uv_islands: usize,
    /// Share of UV-covered texels covered by more than one face (at 1024^2).
    pub uv_overlap: f32,
}

fn angles(p: [glam::Vec3; 3]) -> [f32; 3] {
    let ang = |a: glam::Vec3, b: glam::Vec3, c: glam::Vec3| (b - a).angle_between(c - a).to_degrees();
    [ang(p[0], p[1], p[2]), ang(p[1], p[2], p[0]), ang(p[2], p[0], p[1])]
}

/// Measures a mesh.
pub fn measure(mesh: &Mesh) -> Quality {
    let edges = edge_faces(&mesh.faces);
    let non_manifold_edges = edges.values().filter(|l| l.len() > 2).count();
    let inconsistent_edges = edges.values().filter(|l| l.len() == 2 && l[0].1 == l[1].1).count();
    let (mut min_angle, mut min_uv, mut slivers) = (180f32, 180f32, 0usize);
    let (mut shortest, mut longest) = (f32::INFINITY, 0f32);
    let mut degenerate = 0;
    for f in 0..mesh.face_count() {
        let t = mesh.faces[f];
        let p = mesh.triangle(f);
        if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || mesh.face_normal(f).length() < 1e-12 {
            degenerate += 1;
            continue;
        }
        let a = angles(p).into_iter().fold(180f32, f32::min);
        min_angle = min_angle.min(a);
        slivers += usize::from(a < 20.0);
        let uv = mesh.uv_triangle(f).map(|q| q.extend(0.0));
        min_uv = min_uv.min(angles(uv).into_iter().fold(180f32, f32::min));
        for k in 0..3 {
            let len = p[k].distance(p[(k + 1) % 3]);
            shortest = shortest.min(len);
            longest = longest.max(len);
        }
    }
    Quality {
        non_manifold_edges,
        inconsistent_edges,
        degenerate_faces: degenerate,
        min_angle_deg: min_angle,
        min_uv_angle_deg: min_uv,
        sliver_fraction: slivers as f32 / mesh.face_count().max(1) as f32,
        edge_ratio: longest / shortest.max(1e-12),
        uv_islands: uv_islands(mesh).1,
        uv_overlap: uv_overlap(mesh, 1024),
    }
}

/// Share of covered texel centres (res x res) inside more than one UV triangle.
pub fn uv_overlap(mesh: &Mesh, res: usize) -> f32 {
    let mut hits = vec![0u8; res * res];
    for f in 0..mesh.face_count() {
        let [a, b, c] = mesh.uv_triangle(f).map(|q| q * res as f32);
        let area = (b - a).perp_dot(c - a);
        if area.abs() < 1e-12 {
            continue;
        }
        let (lo, hi) = (a.min(b).min(c), a.max(b).max(c));
        let (x0, x1) = ((lo.x - 0.5).ceil().max(0.0) as usize, ((hi.x - 0.5).floor() as usize).min(res - 1));
        let (y0, y1) = ((lo.y - 0.5).ceil().max(0.0) as usize, ((hi.y - 0.5).floor() as usize).min(res - 1));
        for y in y0..=y1 {
            for x in x0..=x1 {
                let q = glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                let w0 = (b - q).perp_dot(c - q) / area;
                let w1 = (c - q).perp_dot(a - q) / area;
                let w2 = 1.0 - w0 - w1;
                // Strictly inside (shared edges are not overlaps).
                if w0 > 1e-4 && w1 > 1e-4 && w2 > 1e-4 {
                    hits[y * res + x] = hits[y * res + x].saturating_add(1);
                }
            }
        }
    }
    let covered = hits.iter().filter(|&&h| h > 0).count();
    let doubled = hits.iter().filter(|&&h| h > 1).count();
    doubled as f32 / covered.max(1) as f32
}
