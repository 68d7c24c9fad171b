//! Self-collision: particles closer than a thickness are pushed apart,
//! unless they started close (neighbours on the same layer). Candidates
//! come from a spatial hash rebuilt each step, in a fixed order.

use glam::{IVec3, Vec3};

/// A spatial hash of points with cells of one size.
pub struct Grid {
    cell: f32,
    table: Vec<u32>,
    start: Vec<u32>,
    mask: usize,
}

fn hash(c: IVec3, mask: usize) -> usize {
    let h = (c.x as i64).wrapping_mul(73856093) ^ (c.y as i64).wrapping_mul(19349663) ^ (c.z as i64).wrapping_mul(83492791);
    (h as usize) & mask
}

impl Grid {
    /// An empty grid with cells of `cell` metres.
    pub fn new(cell: f32, points: usize) -> Self {
        let size = (2 * points).next_power_of_two().max(16);
        Grid { cell, table: Vec::new(), start: vec![0; size + 1], mask: size - 1 }
    }

    fn cell_of(&self, p: Vec3) -> IVec3 {
        (p / self.cell).floor().as_ivec3()
    }

    /// Files `points` by cell (a counting sort: the order is the points' order).
    pub fn rebuild(&mut self, points: &[Vec3]) {
        self.start.iter_mut().for_each(|s| *s = 0);
        let keys: Vec<usize> = points.iter().map(|p| hash(self.cell_of(*p), self.mask)).collect();
        for &k in &keys {
            self.start[k + 1] += 1;
        }
        for i in 1..self.start.len() {
            self.start[i] += self.start[i - 1];
        }
        self.table.resize(points.len(), 0);
        let mut fill = self.start.clone();
        for (i, &k) in keys.iter().enumerate() {
            self.table[fill[k] as usize] = i as u32;
            fill[k] += 1;
        }
    }

    /// Calls `f` with every filed point that may lie within half a cell of
    /// `p`: those in the 2 x 2 x 2 cells nearest it.
    pub fn near(&self, p: Vec3, mut f: impl FnMut(u32)) {
        let g = p / self.cell;
        let c = g.floor().as_ivec3();
        // Toward the nearer neighbour along each axis.
        let toward = (g - c.as_vec3()).cmpge(Vec3::splat(0.5));
        let step = IVec3::select(toward, IVec3::ONE, IVec3::NEG_ONE);
        let mut seen = [usize::MAX; 8];
        for (n, corner) in (0..8).enumerate() {
            let d = IVec3::new(corner & 1, (corner >> 1) & 1, corner >> 2) * step;
            let k = hash(c + d, self.mask);
            // Two cells may share a bucket: visit it once.
            if seen[..n].contains(&k) {
                continue;
            }
            seen[n] = k;
            for &i in &self.table[self.start[k] as usize..self.start[k + 1] as usize] {
                f(i);
            }
        }
    }
}

/// Pushes apart every pair of particles nearer than `thickness` that
/// started more than `neighbour` metres apart; returns how many pairs.
pub fn separate(positions: &mut [Vec3], inverse_mass: &[f32], initial: &[Vec3], grid: &mut Grid, thickness: f32, neighbour: f32) -> usize {
    grid.rebuild(positions);
    let mut pairs = 0;
    for i in 0..positions.len() {
        let mut close: [u32; 32] = [0; 32];
        let mut n = 0;
        let p = positions[i];
        grid.near(p, |j| {
            let j = j as usize;
            if j > i
                && n < close.len()
                && positions[j].distance_squared(p) < thickness * thickness
                && initial[j].distance_squared(initial[i]) > neighbour * neighbour
            {
                close[n] = j as u32;
                n += 1;
            }
        });
        for &j in &close[..n] {
            let j = j as usize;
            let (wi, wj) = (inverse_mass[i], inverse_mass[j]);
            if wi + wj == 0.0 {
                continue;
            }
            let d = positions[i] - positions[j];
            let len = d.length();
            if len >= thickness || len < 1e-9 {
                continue;
            }
            let push = d / len * (thickness - len) / (wi + wj);
            positions[i] += push * wi;
            positions[j] -= push * wj;
            pairs += 1;
        }
    }
    pairs
}
