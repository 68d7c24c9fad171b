//! Horizontal cross-sections of a body and the girths a tape measure
//! takes of them (the convex hull's perimeter: a tape bridges hollows).

use std::collections::HashMap;

use glam::Vec2;
#[cfg(test)]
use glam::Vec3;
use serde::Serialize;

use crate::BodyMesh;

/// One closed piece of a cross-section (the torso, an arm, a leg).
#[derive(Clone, Debug)]
pub struct Section {
    /// Points of the cut, as (x, z).
    pub points: Vec<Vec2>,
}

impl Section {
    /// Lowest and highest x.
    pub fn x_range(&self) -> (f32, f32) {
        self.points.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), p| (lo.min(p.x), hi.max(p.x)))
    }

    /// Mean of the points.
    pub fn centre(&self) -> Vec2 {
        self.points.iter().copied().sum::<Vec2>() / self.points.len().max(1) as f32
    }

    /// The girth a tape measure takes: the perimeter of the convex hull (metres).
    pub fn girth(&self) -> f32 {
        let hull = convex_hull(&self.points);
        (0..hull.len()).map(|i| hull[i].distance(hull[(i + 1) % hull.len()])).sum()
    }

    /// Whether the section crosses the body's middle plane x = 0.
    pub fn spans_middle(&self) -> bool {
        let (lo, hi) = self.x_range();
        lo < 0.0 && hi > 0.0
    }
}

/// The closed pieces of the cut of `mesh` by the plane y = `y`.
pub fn sections(mesh: &BodyMesh, y: f32) -> Vec<Section> {
    // Each crossed edge gives a point; a triangle joins its two crossed edges.
    let mut point_of: HashMap<(u32, u32), usize> = HashMap::new();
    let mut points: Vec<Vec2> = Vec::new();
    let mut parent: Vec<usize> = Vec::new();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for t in &mesh.triangles {
        let mut ends = [0usize; 2];
        let mut n = 0;
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let (pa, pb) = (mesh.positions[a as usize], mesh.positions[b as usize]);
            if (pa.y < y) == (pb.y < y) || n == 2 {
                continue;
            }
            let key = (a.min(b), a.max(b));
            let id = *point_of.entry(key).or_insert_with(|| {
                let s = (y - pa.y) / (pb.y - pa.y);
                let p = pa.lerp(pb, s);
                points.push(Vec2::new(p.x, p.z));
                parent.push(points.len() - 1);
                points.len() - 1
            });
            ends[n] = id;
            n += 1;
        }
        if n == 2 {
            let (ra, rb) = (root(&mut parent, ends[0]), root(&mut parent, ends[1]));
            parent[ra] = rb;
        }
    }
    let mut groups: HashMap<usize, Vec<Vec2>> = HashMap::new();
    for i in 0..points.len() {
        let r = root(&mut parent, i);
        groups.entry(r).or_default().push(points[i]);
    }
    let mut out: Vec<Section> = groups.into_values().filter(|g| g.len() >= 3).map(|points| Section { points }).collect();
    // A deterministic order: left to right.
    out.sort_by(|a, b| a.centre().x.total_cmp(&b.centre().x));
    out
}

/// The torso's section at `y`: the piece that crosses the middle plane
/// with the longest girth.
pub fn torso(mesh: &BodyMesh, y: f32) -> Option<Section> {
    sections(mesh, y).into_iter().filter(Section::spans_middle).max_by(|a, b| a.girth().total_cmp(&b.girth()))
}

fn convex_hull(points: &[Vec2]) -> Vec<Vec2> {
    let mut p: Vec<Vec2> = points.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: Vec2, a: Vec2, b: Vec2| (a - o).perp_dot(b - o);
    let mut hull: Vec<Vec2> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Vec2>> = if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for &q in iter {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0 {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

/// A body's size as a tailor measures it (centimetres).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Measurements {
    /// Standing height.
    pub height_cm: f32,
    /// Chest (bust) girth.
    pub chest_cm: f32,
    /// Natural waist girth.
    pub waist_cm: f32,
    /// Hip girth.
    pub hips_cm: f32,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A closed box mesh from `lo` to `hi`.
    pub fn cuboid(lo: Vec3, hi: Vec3) -> BodyMesh {
        let c = |i: u32| Vec3::new(if i & 1 == 0 { lo.x } else { hi.x }, if i & 2 == 0 { lo.y } else { hi.y }, if i & 4 == 0 { lo.z } else { hi.z });
        let positions = (0..8).map(c).collect();
        let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
        let triangles = quads.iter().flat_map(|q: &[u32; 4]| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
        BodyMesh { positions, triangles }
    }

    #[test]
    fn a_box_cut_in_the_middle_has_its_perimeter_as_girth() {
        let mesh = cuboid(Vec3::new(-0.2, 0.0, -0.1), Vec3::new(0.2, 1.0, 0.1));
        let s = sections(&mesh, 0.5);
        assert_eq!(s.len(), 1);
        assert!((s[0].girth() - 1.2).abs() < 1e-5, "{}", s[0].girth());
        assert!(s[0].spans_middle());
        assert!(sections(&mesh, 1.5).is_empty());
    }

    #[test]
    fn two_boxes_give_two_sections_and_neither_is_a_torso() {
        let mut mesh = cuboid(Vec3::new(-0.3, 0.0, -0.1), Vec3::new(-0.1, 1.0, 0.1));
        let other = cuboid(Vec3::new(0.1, 0.0, -0.1), Vec3::new(0.3, 1.0, 0.1));
        mesh.triangles.extend(other.triangles.iter().map(|t| t.map(|i| i + 8)));
        mesh.positions.extend(other.positions);
        assert_eq!(sections(&mesh, 0.5).len(), 2);
        assert!(torso(&mesh, 0.5).is_none());
    }
}
