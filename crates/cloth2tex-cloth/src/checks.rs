//! What a draped garment is judged by: how far it sank into the body, how
//! much it stretched, and whether it passes through itself.

use glam::{IVec3, Vec3};
use serde::Serialize;

use crate::cloth::Cloth;
use crate::collider::Collider;
use crate::geometry::segment_crosses_triangle;

/// The figures of a draped cloth.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Checks {
    /// Deepest a particle lies inside the body (metres; 0 when none does).
    pub deepest_penetration_m: f32,
    /// Particles inside the body.
    pub particles_inside: usize,
    /// Median edge stretch over its rest length (fraction; negative: compressed).
    pub stretch_median: f32,
    /// 95th percentile of the edge stretch.
    pub stretch_p95: f32,
    /// Edges of the cloth that pass through one of its triangles.
    pub crossings: usize,
}

/// Measures `cloth` against the body `collider` (distances exact, from its triangles).
pub fn check(cloth: &Cloth, collider: &Collider) -> Checks {
    let mut deepest = 0f32;
    let mut inside = 0;
    for p in &cloth.positions {
        if let Some(d) = collider.exact_distance(*p, 0.05) {
            if d < 0.0 {
                inside += 1;
                deepest = deepest.max(-d);
            }
        }
    }
    let mut strains = cloth.strains();
    strains.sort_by(f32::total_cmp);
    let at = |q: f32| strains.get(((strains.len() as f32 - 1.0) * q).round() as usize).copied().unwrap_or(0.0);
    Checks {
        deepest_penetration_m: deepest,
        particles_inside: inside,
        stretch_median: at(0.5),
        stretch_p95: at(0.95),
        crossings: crossings(&cloth.positions, &cloth.triangles),
    }
}

/// Edges of the mesh that pass through one of its triangles (edges that
/// share a vertex with the triangle do not count).
pub fn crossings(positions: &[Vec3], triangles: &[[u32; 3]]) -> usize {
    let mut edges: Vec<(u32, u32)> = triangles.iter().flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])]).map(|(a, b)| (a.min(b), a.max(b))).collect();
    edges.sort_unstable();
    edges.dedup();
    // Triangles by cell of a grid as coarse as the longest edge.
    let longest = edges.iter().map(|&(a, b)| positions[a as usize].distance(positions[b as usize])).fold(1e-4, f32::max);
    let cell = longest.max(0.01);
    let key = |p: Vec3| (p / cell).floor().as_ivec3();
    let mut by_cell: std::collections::HashMap<IVec3, Vec<u32>> = std::collections::HashMap::new();
    for (f, t) in triangles.iter().enumerate() {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        let (lo, hi) = (key(a.min(b).min(c)), key(a.max(b).max(c)));
        for z in lo.z..=hi.z {
            for y in lo.y..=hi.y {
                for x in lo.x..=hi.x {
                    by_cell.entry(IVec3::new(x, y, z)).or_default().push(f as u32);
                }
            }
        }
    }
    let mut count = 0;
    let mut seen: Vec<u32> = Vec::new();
    for &(a, b) in &edges {
        let (p, q) = (positions[a as usize], positions[b as usize]);
        seen.clear();
        let (lo, hi) = (key(p.min(q)), key(p.max(q)));
        for z in lo.z..=hi.z {
            for y in lo.y..=hi.y {
                for x in lo.x..=hi.x {
                    if let Some(list) = by_cell.get(&IVec3::new(x, y, z)) {
                        seen.extend(list);
                    }
                }
            }
        }
        seen.sort_unstable();
        seen.dedup();
        let hit = seen.iter().any(|&f| {
            let t = triangles[f as usize];
            !t.contains(&a) && !t.contains(&b) && {
                let [u, v, w] = t.map(|i| positions[i as usize]);
                segment_crosses_triangle(p, q, u, v, w)
            }
        });
        count += hit as usize;
    }
    count
}
