//! Wrapping the garment around the body before it drapes: the body seen
//! from the front as two depth maps (its nearest and farthest surface at
//! each point of the picture plane), and each panel pushed out in depth
//! until it clears the body on its own side: the front in front, the back
//! behind, the sleeves around the arms. The seams stay where the pattern
//! puts them; the cloth then shrinks from this shape to its pattern.

use glam::Vec3;

/// The body's front (largest z) and back (smallest z) surface over a grid
/// in the x-y plane; `None` where the body is not.
pub struct DepthMaps {
    origin: [f32; 2],
    cell: f32,
    width: usize,
    height: usize,
    front: Vec<f32>,
    back: Vec<f32>,
}

impl DepthMaps {
    /// Rasterises `triangles` onto a grid of `cell` metres, then widens
    /// each surface by `reach` metres (a point near the body's outline
    /// takes the nearest depth there), so a panel clears the edges too.
    pub fn new(positions: &[Vec3], triangles: &[[u32; 3]], cell: f32, reach: f32) -> Self {
        let (lo, hi) = positions.iter().fold((Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        let pad = reach + 2.0 * cell;
        let origin = [lo.x - pad, lo.y - pad];
        let width = ((hi.x - lo.x + 2.0 * pad) / cell).ceil() as usize + 1;
        let height = ((hi.y - lo.y + 2.0 * pad) / cell).ceil() as usize + 1;
        let mut front = vec![f32::NEG_INFINITY; width * height];
        let mut back = vec![f32::INFINITY; width * height];
        for t in triangles {
            let [a, b, c] = t.map(|i| positions[i as usize]);
            let to_grid = |p: Vec3| [(p.x - origin[0]) / cell, (p.y - origin[1]) / cell];
            let (ga, gb, gc) = (to_grid(a), to_grid(b), to_grid(c));
            let x0 = ga[0].min(gb[0]).min(gc[0]).floor().max(0.0) as usize;
            let x1 = (ga[0].max(gb[0]).max(gc[0]).ceil() as usize).min(width - 1);
            let y0 = ga[1].min(gb[1]).min(gc[1]).floor().max(0.0) as usize;
            let y1 = (ga[1].max(gb[1]).max(gc[1]).ceil() as usize).min(height - 1);
            let area = (gb[0] - ga[0]) * (gc[1] - ga[1]) - (gc[0] - ga[0]) * (gb[1] - ga[1]);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let (px, py) = (x as f32, y as f32);
                    // Barycentric weights; a sliver seen edge-on counts at its corners.
                    let z = if area.abs() < 1e-9 {
                        if (px - ga[0]).abs() < 1.0 && (py - ga[1]).abs() < 1.0 {
                            a.z
                        } else {
                            continue;
                        }
                    } else {
                        let w1 = ((px - ga[0]) * (gc[1] - ga[1]) - (gc[0] - ga[0]) * (py - ga[1])) / area;
                        let w2 = ((gb[0] - ga[0]) * (py - ga[1]) - (px - ga[0]) * (gb[1] - ga[1])) / area;
                        let w0 = 1.0 - w1 - w2;
                        if w0 < -0.02 || w1 < -0.02 || w2 < -0.02 {
                            continue;
                        }
                        w0 * a.z + w1 * b.z + w2 * c.z
                    };
                    let i = y * width + x;
                    front[i] = front[i].max(z);
                    back[i] = back[i].min(z);
                }
            }
        }
        let mut maps = DepthMaps { origin, cell, width, height, front, back };
        maps.widen((reach / cell).round() as usize);
        maps
    }

    /// Each cell takes the outermost surface within `r` cells (a square
    /// neighbourhood, one axis at a time).
    fn widen(&mut self, r: usize) {
        let (w, h) = (self.width, self.height);
        for (map, outer) in [(&mut self.front, f32::max as fn(f32, f32) -> f32), (&mut self.back, f32::min)] {
            let mut rows = map.clone();
            for y in 0..h {
                for x in 0..w {
                    let (a, b) = (x.saturating_sub(r), (x + r).min(w - 1));
                    rows[y * w + x] = map[y * w + a..=y * w + b].iter().copied().fold(map[y * w + x], outer);
                }
            }
            for y in 0..h {
                for x in 0..w {
                    let (a, b) = (y.saturating_sub(r), (y + r).min(h - 1));
                    map[y * w + x] = (a..=b).map(|k| rows[k * w + x]).fold(rows[y * w + x], outer);
                }
            }
        }
    }

    /// The body's front and back depth at (`x`, `y`), where it is.
    pub fn at(&self, x: f32, y: f32) -> Option<(f32, f32)> {
        let gx = ((x - self.origin[0]) / self.cell).round();
        let gy = ((y - self.origin[1]) / self.cell).round();
        if gx < 0.0 || gy < 0.0 || gx as usize >= self.width || gy as usize >= self.height {
            return None;
        }
        let i = gy as usize * self.width + gx as usize;
        self.front[i].is_finite().then(|| (self.front[i], self.back[i]))
    }
}

/// Pushes each vertex out in depth from the plane `z = centre` until it
/// clears the body by `gap`: a vertex of the front panel (`side` +1) to
/// in front of the body's front, of the back panel (-1) behind its back.
/// The extra push is spread over each vertex's mesh `neighbours` so the panel stays smooth.
pub fn wrap(points: &mut [Vec3], side: &[f32], neighbours: &[Vec<u32>], maps: &DepthMaps, centre: f32, gap: f32) {
    let need: Vec<f32> = points
        .iter()
        .zip(side)
        .map(|(p, &s)| {
            let stand = s * (p.z - centre);
            match maps.at(p.x, p.y) {
                Some((front, back)) if s != 0.0 => {
                    let clear = if s > 0.0 { front - centre } else { centre - back } + gap;
                    (clear - stand).max(0.0)
                }
                _ => 0.0,
            }
        })
        .collect();
    let mut extra = need.clone();
    for _ in 0..SMOOTHING_PASSES {
        let previous = extra.clone();
        for (i, n) in neighbours.iter().enumerate() {
            if side[i] == 0.0 || n.is_empty() {
                continue;
            }
            let mean = n.iter().map(|&j| previous[j as usize]).sum::<f32>() / n.len() as f32;
            extra[i] = need[i].max(mean);
        }
    }
    for ((p, &s), e) in points.iter_mut().zip(side).zip(extra) {
        p.z += s * e;
    }
}

/// Passes that spread each vertex's push to its neighbours.
const SMOOTHING_PASSES: usize = 12;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panel_over_a_box_ends_in_front_of_it_and_one_beside_it_stays() {
        let (bp, bt) = cloth2tex_cloth::cuboid(Vec3::new(-0.1, -0.1, -0.05), Vec3::new(0.1, 0.1, 0.05));
        let maps = DepthMaps::new(&bp, &bt, 0.005, 0.01);
        let (front, back) = maps.at(0.0, 0.0).unwrap();
        assert!((front - 0.05).abs() < 1e-4 && (back + 0.05).abs() < 1e-4, "{front} {back}");
        assert!(maps.at(0.3, 0.0).is_none());
        let mut points = vec![Vec3::new(0.0, 0.0, 0.01), Vec3::new(0.0, 0.0, -0.01), Vec3::new(0.3, 0.0, 0.0)];
        wrap(&mut points, &[1.0, -1.0, 1.0], &[vec![], vec![], vec![]], &maps, 0.0, 0.005);
        assert!((points[0].z - 0.055).abs() < 1e-4, "{}", points[0].z);
        assert!((points[1].z + 0.055).abs() < 1e-4, "{}", points[1].z);
        assert_eq!(points[2].z, 0.0);
    }
}
