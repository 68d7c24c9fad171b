//! A cloth simulation for draping garments on bodies, on the CPU: a sewn
//! pattern's mesh as particles with stretch, shear and bending constraints
//! whose rest state is the flat pattern, gravity, collisions with the body
//! (a signed distance field, a few millimetres of thickness, friction) and
//! self-collision between layers; then the checks a drape is judged by.
//! Extended position-based dynamics (XPBD) with small substeps, in a fixed
//! order: the same inputs give the same positions bit for bit.
//!
//! ```
//! use cloth2tex_cloth::{check, simulate, Cloth, Collider, Material, Settings};
//! use glam::Vec3;
//!
//! // A 30 cm square of cloth, 4 x 4 quads, dropped from 2 cm above a box.
//! let (n, size) = (5u32, 0.3f32);
//! let flat: Vec<Vec3> = (0..n * n).map(|i| Vec3::new((i % n) as f32, 0.0, (i / n) as f32) * (size / (n - 1) as f32) - Vec3::new(0.15, 0.0, 0.15)).collect();
//! let start: Vec<Vec3> = flat.iter().map(|p| *p + Vec3::Y * 0.12).collect();
//! let tris = (0..n - 1).flat_map(|y| (0..n - 1).flat_map(move |x| { let i = y * n + x; [[i, i + n, i + 1], [i + 1, i + n, i + n + 1]] })).collect();
//! let mut cloth = Cloth::new(start, tris, &flat, 0.15);
//! let (bp, bt) = cloth2tex_cloth::cuboid(Vec3::splat(-0.1), Vec3::splat(0.1));
//! let body = Collider::new(&bp, &bt, 0.01);
//! let outcome = simulate(&mut cloth, &body, &Material::default(), &Settings::default(), &mut |_, _| {});
//! assert!(!outcome.blew_up);
//! assert!(check(&cloth, &body).deepest_penetration_m < 0.002);
//! ```

mod checks;
mod cloth;
mod collider;
mod geometry;
mod self_contact;
mod simulate;

pub use checks::{check, crossings, Checks};
pub use cloth::{Cloth, Link};
pub use collider::Collider;
pub use geometry::{closest_on_triangle, segment_crosses_triangle};
pub use simulate::{neighbour_radius, simulate, Material, Outcome, Settings};

use glam::Vec3;

/// A closed box from `lo` to `hi` as positions and outward triangles (for tests and examples).
pub fn cuboid(lo: Vec3, hi: Vec3) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let c = |i: u32| Vec3::new(if i & 1 == 0 { lo.x } else { hi.x }, if i & 2 == 0 { lo.y } else { hi.y }, if i & 4 == 0 { lo.z } else { hi.z });
    let positions = (0..8).map(c).collect();
    let quads: [[u32; 4]; 6] = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let triangles = quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
    (positions, triangles)
}
