//! The cloth: particles at the mesh's vertices, stretch and shear
//! constraints along its edges (rest lengths from the sewing pattern),
//! bending constraints across each inner edge (rest: the two triangles
//! unfolded flat), and pins.

use std::collections::HashMap;

use glam::Vec3;

/// A distance constraint between two particles.
#[derive(Clone, Copy, Debug)]
pub struct Link {
    /// The particles.
    pub a: u32,
    /// The particles.
    pub b: u32,
    /// Rest length (metres).
    pub rest: f32,
}

/// A garment mesh as a cloth.
#[derive(Clone, Debug)]
pub struct Cloth {
    /// Particle positions (metres).
    pub positions: Vec<Vec3>,
    /// Particle velocities (m/s).
    pub velocities: Vec<Vec3>,
    /// Triangles of the mesh.
    pub triangles: Vec<[u32; 3]>,
    /// Stretch and shear: one per mesh edge.
    pub edges: Vec<Link>,
    /// Bending: across each edge shared by two triangles, between their far corners.
    pub bends: Vec<Link>,
    /// Inverse mass per particle (1/kg; 0 for a pinned one).
    pub inverse_mass: Vec<f32>,
    /// Positions when the cloth was made (for telling neighbours from other layers).
    pub initial: Vec<Vec3>,
}

impl Cloth {
    /// A cloth of `triangles` starting at `positions`, whose rest state is
    /// `rest` (the same vertices laid out flat as the sewing pattern, each
    /// triangle at its cut size); `density` in kg/m².
    pub fn new(positions: Vec<Vec3>, triangles: Vec<[u32; 3]>, rest: &[Vec3], density: f32) -> Self {
        assert_eq!(positions.len(), rest.len(), "one rest position per vertex");
        let n = positions.len();
        let len = |a: u32, b: u32| rest[a as usize].distance(rest[b as usize]);
        // Each undirected edge and the far corners of its triangles.
        let mut far: HashMap<(u32, u32), Vec<u32>> = HashMap::new();
        let mut order: Vec<(u32, u32)> = Vec::new();
        let mut mass = vec![0f32; n];
        for t in &triangles {
            let [a, b, c] = t.map(|i| rest[i as usize]);
            let area = 0.5 * (b - a).cross(c - a).length();
            for k in 0..3 {
                let (i, j, o) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
                let key = (i.min(j), i.max(j));
                let entry = far.entry(key).or_insert_with(|| {
                    order.push(key);
                    Vec::new()
                });
                entry.push(o);
                mass[t[k] as usize] += density * area / 3.0;
            }
        }
        let edges: Vec<Link> = order.iter().map(|&(a, b)| Link { a, b, rest: len(a, b) }).collect();
        let bends = order
            .iter()
            .filter_map(|&(a, b)| {
                let f = &far[&(a, b)];
                (f.len() == 2).then(|| Link { a: f[0], b: f[1], rest: unfolded(len(a, b), len(a, f[0]), len(b, f[0]), len(a, f[1]), len(b, f[1])) })
            })
            .collect();
        let inverse_mass = mass.iter().map(|&m| if m > 0.0 { 1.0 / m } else { 0.0 }).collect();
        Cloth { initial: positions.clone(), velocities: vec![Vec3::ZERO; n], positions, triangles, edges, bends, inverse_mass }
    }

    /// Holds particle `i` where it is.
    pub fn pin(&mut self, i: usize) {
        self.inverse_mass[i] = 0.0;
    }

    /// Each edge's length over its rest length, minus one.
    pub fn strains(&self) -> Vec<f32> {
        self.edges.iter().map(|e| self.positions[e.a as usize].distance(self.positions[e.b as usize]) / e.rest.max(1e-9) - 1.0).collect()
    }
}

/// Distance between the far corners `c` and `d` of two triangles on the
/// edge `ab` (length `ab`), unfolded into one plane on either side of it.
fn unfolded(ab: f32, ac: f32, bc: f32, ad: f32, bd: f32) -> f32 {
    // Place a at the origin and b on +x; c above, d below.
    let x = |l1: f32, l2: f32| (l1 * l1 - l2 * l2 + ab * ab) / (2.0 * ab.max(1e-9));
    let (xc, xd) = (x(ac, bc), x(ad, bd));
    let (yc, yd) = ((ac * ac - xc * xc).max(0.0).sqrt(), -(ad * ad - xd * xd).max(0.0).sqrt());
    ((xc - xd).powi(2) + (yc - yd).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_of_two_triangles_has_five_edges_one_bend_and_its_mass() {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        // The same square folded along its diagonal: the bend's rest stays the flat diagonal.
        let folded = vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::new(0.0, 0.0, 1.0)];
        let c = Cloth::new(folded, vec![[0, 1, 2], [0, 2, 3]], &p, 0.2);
        assert_eq!(c.edges.len(), 5);
        assert_eq!(c.bends.len(), 1);
        assert!((c.bends[0].rest - 2f32.sqrt()).abs() < 1e-5, "{}", c.bends[0].rest);
        let mass: f32 = c.inverse_mass.iter().map(|w| 1.0 / w).sum();
        assert!((mass - 0.2).abs() < 1e-5);
    }
}
