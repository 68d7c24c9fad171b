//! The body as a collider: a signed distance field on a grid, exact within
//! a narrow band around the surface (the distance to the nearest triangle,
//! signed by the normal there), clamped beyond it; inside and outside told
//! apart by a flood fill from the grid's border.

use glam::{IVec3, Vec3};

use crate::geometry::closest_on_triangle;

/// Cells on each side of the surface where distances are exact.
const BAND_CELLS: i32 = 3;

/// A triangle mesh turned into a signed distance field.
pub struct Collider {
    origin: Vec3,
    cell: f32,
    dims: IVec3,
    /// Signed distance at each grid point (metres; negative inside).
    dist: Vec<f32>,
    positions: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    normals: Vec<Vec3>,
    /// Triangles by coarse bucket, for exact queries.
    buckets: Buckets,
}

struct Buckets {
    origin: Vec3,
    size: f32,
    dims: IVec3,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Buckets {
    fn new(positions: &[Vec3], triangles: &[[u32; 3]], origin: Vec3, extent: Vec3, size: f32) -> Self {
        let dims = ((extent / size).ceil().as_ivec3()).max(IVec3::ONE);
        let n = (dims.x * dims.y * dims.z) as usize;
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); n];
        for (f, t) in triangles.iter().enumerate() {
            let [a, b, c] = t.map(|i| positions[i as usize]);
            let lo = (((a.min(b).min(c)) - origin) / size).floor().as_ivec3().clamp(IVec3::ZERO, dims - 1);
            let hi = (((a.max(b).max(c)) - origin) / size).floor().as_ivec3().clamp(IVec3::ZERO, dims - 1);
            for z in lo.z..=hi.z {
                for y in lo.y..=hi.y {
                    for x in lo.x..=hi.x {
                        lists[(x + dims.x * (y + dims.y * z)) as usize].push(f as u32);
                    }
                }
            }
        }
        let mut start = Vec::with_capacity(n + 1);
        let mut items = Vec::new();
        for l in lists {
            start.push(items.len() as u32);
            items.extend(l);
        }
        start.push(items.len() as u32);
        Buckets { origin, size, dims, start, items }
    }

    fn cell_of(&self, p: Vec3) -> IVec3 {
        ((p - self.origin) / self.size).floor().as_ivec3()
    }

    fn cell(&self, c: IVec3) -> &[u32] {
        if c.cmplt(IVec3::ZERO).any() || c.cmpge(self.dims).any() {
            return &[];
        }
        let i = (c.x + self.dims.x * (c.y + self.dims.y * c.z)) as usize;
        &self.items[self.start[i] as usize..self.start[i + 1] as usize]
    }
}

impl Collider {
    /// The distance field of the mesh (`positions`, counter-clockwise
    /// `triangles`) with grid spacing `cell` metres.
    pub fn new(positions: &[Vec3], triangles: &[[u32; 3]], cell: f32) -> Self {
        let (lo, hi) = positions.iter().fold((Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        let margin = Vec3::splat(cell * (BAND_CELLS + 2) as f32);
        let origin = lo - margin;
        let dims = (((hi + margin - origin) / cell).ceil().as_ivec3()) + 1;
        let normals = vertex_normals(positions, triangles);
        let buckets = Buckets::new(positions, triangles, origin, hi + margin - origin, 0.03);
        let n = (dims.x * dims.y * dims.z) as usize;
        let band = cell * BAND_CELLS as f32;
        let mut dist = vec![f32::INFINITY; n];
        let mut sign = vec![1f32; n];
        let index = |g: IVec3| (g.x + dims.x * (g.y + dims.y * g.z)) as usize;
        for t in triangles {
            let [a, b, c] = t.map(|i| positions[i as usize]);
            let g0 = ((a.min(b).min(c) - origin) / cell).floor().as_ivec3() - BAND_CELLS;
            let g1 = ((a.max(b).max(c) - origin) / cell).ceil().as_ivec3() + BAND_CELLS;
            let (g0, g1) = (g0.max(IVec3::ZERO), g1.min(dims - 1));
            for z in g0.z..=g1.z {
                for y in g0.y..=g1.y {
                    for x in g0.x..=g1.x {
                        let g = IVec3::new(x, y, z);
                        let p = origin + g.as_vec3() * cell;
                        let (q, w) = closest_on_triangle(p, a, b, c);
                        let d = (p - q).length();
                        let i = index(g);
                        if d < dist[i] && d <= band {
                            dist[i] = d;
                            let n = normals[t[0] as usize] * w[0] + normals[t[1] as usize] * w[1] + normals[t[2] as usize] * w[2];
                            sign[i] = if (p - q).dot(n) < 0.0 { -1.0 } else { 1.0 };
                        }
                    }
                }
            }
        }
        // Flood fill from the border through the cells beyond the band: those reached are outside.
        let mut outside = vec![false; n];
        let mut stack = vec![IVec3::ZERO];
        outside[0] = true;
        while let Some(g) = stack.pop() {
            for d in [IVec3::X, IVec3::NEG_X, IVec3::Y, IVec3::NEG_Y, IVec3::Z, IVec3::NEG_Z] {
                let h = g + d;
                if h.cmplt(IVec3::ZERO).any() || h.cmpge(dims).any() {
                    continue;
                }
                let i = index(h);
                if !outside[i] && (dist[i].is_infinite() || sign[i] > 0.0) {
                    outside[i] = true;
                    stack.push(h);
                }
            }
        }
        for i in 0..n {
            dist[i] = if dist[i].is_finite() {
                dist[i] * sign[i]
            } else if outside[i] {
                band
            } else {
                -band
            };
        }
        Collider { origin, cell, dims, dist, positions: positions.to_vec(), triangles: triangles.to_vec(), normals, buckets }
    }

    /// Signed distance at `p` (trilinear; clamped to the band far from the
    /// surface) and its gradient.
    pub fn distance(&self, p: Vec3) -> (f32, Vec3) {
        let g = (p - self.origin) / self.cell;
        let max = (self.dims - 2).as_vec3();
        let gc = g.clamp(Vec3::ZERO, max);
        let i = gc.floor().min(max).as_ivec3();
        let f = gc - i.as_vec3();
        let at = |dx: i32, dy: i32, dz: i32| self.dist[((i.x + dx) + self.dims.x * ((i.y + dy) + self.dims.y * (i.z + dz))) as usize];
        let (c000, c100, c010, c110) = (at(0, 0, 0), at(1, 0, 0), at(0, 1, 0), at(1, 1, 0));
        let (c001, c101, c011, c111) = (at(0, 0, 1), at(1, 0, 1), at(0, 1, 1), at(1, 1, 1));
        let lerp = |a: f32, b: f32, t: f32| a + (b - a) * t;
        let (x00, x10, x01, x11) = (lerp(c000, c100, f.x), lerp(c010, c110, f.x), lerp(c001, c101, f.x), lerp(c011, c111, f.x));
        let (y0, y1) = (lerp(x00, x10, f.y), lerp(x01, x11, f.y));
        let d = lerp(y0, y1, f.z);
        let dx = lerp(lerp(c100 - c000, c110 - c010, f.y), lerp(c101 - c001, c111 - c011, f.y), f.z);
        let dy = lerp(x10 - x00, x11 - x01, f.z);
        let dz = y1 - y0;
        // Outside the grid, the distance grows with the distance to it.
        let outside = (g - gc).length() * self.cell;
        (d + outside, Vec3::new(dx, dy, dz) / self.cell)
    }

    /// The nearest point of the mesh to `p` within `reach` metres: the
    /// point, the surface normal there and the signed distance (negative inside).
    pub fn closest(&self, p: Vec3, reach: f32) -> Option<(Vec3, Vec3, f32)> {
        let c = self.buckets.cell_of(p);
        let r = (reach / self.buckets.size).ceil() as i32;
        let mut best: Option<(f32, Vec3, [f32; 3], [u32; 3])> = None;
        for z in -r..=r {
            for y in -r..=r {
                for x in -r..=r {
                    for &f in self.buckets.cell(c + IVec3::new(x, y, z)) {
                        let t = self.triangles[f as usize];
                        let [a, b, cc] = t.map(|i| self.positions[i as usize]);
                        let (q, w) = closest_on_triangle(p, a, b, cc);
                        let d = (p - q).length();
                        if d <= reach && best.is_none_or(|(bd, ..)| d < bd) {
                            best = Some((d, q, w, t));
                        }
                    }
                }
            }
        }
        best.map(|(d, q, w, t)| {
            let n = (self.normals[t[0] as usize] * w[0] + self.normals[t[1] as usize] * w[1] + self.normals[t[2] as usize] * w[2]).normalize_or_zero();
            (q, n, if (p - q).dot(n) < 0.0 { -d } else { d })
        })
    }

    /// Exact signed distance from `p` to the mesh (`None` beyond `reach` metres).
    pub fn exact_distance(&self, p: Vec3, reach: f32) -> Option<f32> {
        self.closest(p, reach).map(|(_, _, d)| d)
    }
}

fn vertex_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
    let mut n = vec![Vec3::ZERO; positions.len()];
    for t in triangles {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        let f = (b - a).cross(c - a);
        for &i in t {
            n[i as usize] += f;
        }
    }
    n.into_iter().map(|v| v.normalize_or_zero()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A closed UV sphere of radius `r`.
    pub fn sphere(r: f32, rings: u32, segments: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let mut p = vec![Vec3::new(0.0, r, 0.0)];
        for i in 1..rings {
            let th = std::f32::consts::PI * i as f32 / rings as f32;
            for j in 0..segments {
                let ph = std::f32::consts::TAU * j as f32 / segments as f32;
                p.push(Vec3::new(r * th.sin() * ph.cos(), r * th.cos(), r * th.sin() * ph.sin()));
            }
        }
        p.push(Vec3::new(0.0, -r, 0.0));
        let last = p.len() as u32 - 1;
        let idx = |i: u32, j: u32| 1 + (i - 1) * segments + (j % segments);
        let mut t = Vec::new();
        for j in 0..segments {
            t.push([0, idx(1, j + 1), idx(1, j)]);
            t.push([last, idx(rings - 1, j), idx(rings - 1, j + 1)]);
        }
        for i in 1..rings - 1 {
            for j in 0..segments {
                t.push([idx(i, j), idx(i, j + 1), idx(i + 1, j)]);
                t.push([idx(i, j + 1), idx(i + 1, j + 1), idx(i + 1, j)]);
            }
        }
        (p, t)
    }

    #[test]
    fn a_sphere_s_field_matches_its_radius_near_the_surface_and_its_sign_far_inside() {
        let (p, t) = sphere(0.2, 40, 80);
        let c = Collider::new(&p, &t, 0.01);
        for (q, want) in [(Vec3::new(0.21, 0.0, 0.0), 0.01), (Vec3::new(0.0, -0.195, 0.0), -0.005), (Vec3::new(0.1, 0.1, 0.1414), 0.0)] {
            let (d, g) = c.distance(q);
            let exact = c.exact_distance(q, 0.05).unwrap();
            // The mesh is a polygon, a little inside the true sphere.
            assert!((d - want).abs() < 2e-3 && (exact - want).abs() < 2e-3, "{q}: {d} / {exact} vs {want}");
            assert!(g.normalize().dot(q.normalize()) > 0.95, "{q}: gradient {g}");
        }
        assert!(c.distance(Vec3::ZERO).0 < -0.02, "the centre is inside");
        assert!(c.distance(Vec3::new(0.5, 0.0, 0.0)).0 > 0.02, "far away is outside");
    }
}
