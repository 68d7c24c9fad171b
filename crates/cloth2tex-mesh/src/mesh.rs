//! The triangle mesh shared by every crate: welded positions for topology,
//! and separate UV coordinates per face corner (seams split UVs, not vertices).

use glam::{Vec2, Vec3};

/// Which garment panel a face belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Panel {
    /// Seen by the front camera (+z).
    Front,
    /// Seen by the back camera (-z).
    Back,
}

impl Panel {
    /// Both panels, front first.
    pub const BOTH: [Panel; 2] = [Panel::Front, Panel::Back];

    /// Lower-case name, as used in file names and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Panel::Front => "front",
            Panel::Back => "back",
        }
    }
}

/// A triangle mesh with per-corner UVs.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// Vertex positions (metres; y up, front facing +z).
    pub positions: Vec<Vec3>,
    /// Triangles as indices into `positions`, counter-clockwise seen from outside.
    pub faces: Vec<[u32; 3]>,
    /// UV coordinates in [0,1]^2 (v up, OBJ convention).
    pub uvs: Vec<Vec2>,
    /// Triangles as indices into `uvs`, one per entry of `faces`.
    pub face_uvs: Vec<[u32; 3]>,
}

impl Mesh {
    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles.
    pub fn face_count(&self) -> usize {
        self.faces.len()
    }

    /// The three corner positions of face `f`.
    pub fn triangle(&self, f: usize) -> [Vec3; 3] {
        self.faces[f].map(|i| self.positions[i as usize])
    }

    /// The three corner UVs of face `f`.
    pub fn uv_triangle(&self, f: usize) -> [Vec2; 3] {
        self.face_uvs[f].map(|i| self.uvs[i as usize])
    }

    /// Unnormalised face normal (length = twice the area).
    pub fn face_normal(&self, f: usize) -> Vec3 {
        let [a, b, c] = self.triangle(f);
        (b - a).cross(c - a)
    }

    /// Area-weighted vertex normals, normalised.
    pub fn vertex_normals(&self) -> Vec<Vec3> {
        let mut n = vec![Vec3::ZERO; self.positions.len()];
        for (f, face) in self.faces.iter().enumerate() {
            let fnrm = self.face_normal(f);
            for &i in face {
                n[i as usize] += fnrm;
            }
        }
        n.into_iter().map(|v| v.normalize_or_zero()).collect()
    }

    /// Axis-aligned bounding box (min, max) of the positions.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        bounds_of(&self.positions)
    }

    /// Signed volume enclosed by the surface (positive for outward-facing
    /// triangles; meaningful for nearly closed garments).
    pub fn signed_volume(&self) -> f32 {
        (0..self.faces.len())
            .map(|f| {
                let [a, b, c] = self.triangle(f);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    /// The same mesh with every position moved by `offsets * weight`.
    pub fn displaced(&self, offsets: &[Vec3], weight: f32) -> Mesh {
        let mut m = self.clone();
        for (p, o) in m.positions.iter_mut().zip(offsets) {
            *p += *o * weight;
        }
        m
    }

    /// Vertex adjacency lists built from the face edges.
    pub fn vertex_neighbours(&self) -> Vec<Vec<u32>> {
        let mut adj = vec![Vec::new(); self.positions.len()];
        for face in &self.faces {
            for k in 0..3 {
                let (a, b) = (face[k], face[(k + 1) % 3]);
                adj[a as usize].push(b);
                adj[b as usize].push(a);
            }
        }
        for list in &mut adj {
            list.sort_unstable();
            list.dedup();
        }
        adj
    }
}

/// Axis-aligned bounding box (min, max) of a point set.
pub fn bounds_of(points: &[Vec3]) -> (Vec3, Vec3) {
    points.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    )
}
