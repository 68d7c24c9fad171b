//! Meshing of one 2D panel into near-uniform triangles: boundary samples
//! every `h`, a triangular lattice inside, a constrained Delaunay
//! triangulation, then Laplacian smoothing and a final re-triangulation.

use glam::Vec2;
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use crate::outline::{Loop, PanelOutline};
use crate::Error;

/// Where a boundary vertex came from: segment index in the outer loop and
/// sample index along that segment. Seam vertices with equal keys in the
/// front and back panel are the same 3D vertex.
pub type BoundaryKey = (usize, usize);

/// A triangulated panel.
#[derive(Clone, Debug)]
pub struct PanelMesh {
    /// 2D vertex positions (boundary vertices first).
    pub points: Vec<Vec2>,
    /// Counter-clockwise triangles.
    pub triangles: Vec<[u32; 3]>,
    /// For outer-boundary vertices, their key; `None` inside or on holes.
    pub keys: Vec<Option<BoundaryKey>>,
    /// Whether the vertex lies on a sewn seam (pinned flat by inflation).
    pub on_seam: Vec<bool>,
}

fn sample_loop(lp: &Loop, h: f32) -> Vec<(Vec2, BoundaryKey, bool)> {
    let count = lp.len();
    let mut out = Vec::new();
    for (k, seg) in lp.iter().enumerate() {
        let prev_seam = lp[(k + count - 1) % count].seam;
        for (i, q) in seg.sample(h).into_iter().enumerate() {
            out.push((q, (k, i), seg.seam || (i == 0 && prev_seam)));
        }
    }
    out
}

/// Whether `q` lies inside the closed polygon `poly` (even-odd rule).
pub(crate) fn point_in_loop(poly: &[Vec2], q: Vec2) -> bool {
    let mut inside = false;
    let mut j = poly.len() - 1;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[j]);
        if (a.y > q.y) != (b.y > q.y) && q.x < (b.x - a.x) * (q.y - a.y) / (b.y - a.y) + a.x {
            inside = !inside;
        }
        j = i;
    }
    inside
}

fn segment_distance(q: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let t = ((q - a).dot(ab) / ab.length_squared().max(1e-20)).clamp(0.0, 1.0);
    q.distance(a + ab * t)
}

/// Polygons (closed, as point rings) of the outer boundary and the holes.
struct Rings {
    outer: Vec<Vec2>,
    holes: Vec<Vec<Vec2>>,
}

impl Rings {
    fn contains(&self, q: Vec2) -> bool {
        point_in_loop(&self.outer, q) && !self.holes.iter().any(|h| point_in_loop(h, q))
    }
    fn all(&self) -> impl Iterator<Item = &Vec<Vec2>> {
        std::iter::once(&self.outer).chain(self.holes.iter())
    }
    /// A point where two ring edges cross, if any do.
    fn self_intersection(&self) -> Option<Vec2> {
        let edges: Vec<(Vec2, Vec2)> =
            self.all().flat_map(|r| (0..r.len()).map(move |i| (r[i], r[(i + 1) % r.len()]))).collect();
        for i in 0..edges.len() {
            for j in i + 1..edges.len() {
                let ((a, b), (c, d)) = (edges[i], edges[j]);
                if a == d || b == c || a == c || b == d {
                    continue;
                }
                let side = |p: Vec2, q: Vec2, r: Vec2| (q - p).perp_dot(r - p);
                if side(a, b, c) * side(a, b, d) < 0.0 && side(c, d, a) * side(c, d, b) < 0.0 {
                    return Some((a + b) * 0.5);
                }
            }
        }
        None
    }

    fn distance(&self, q: Vec2) -> f32 {
        self.all()
            .flat_map(|r| (0..r.len()).map(move |i| segment_distance(q, r[i], r[(i + 1) % r.len()])))
            .fold(f32::INFINITY, f32::min)
    }
}

/// Triangulates a panel with target edge length `h`.
pub fn triangulate(outline: &PanelOutline, h: f32) -> Result<PanelMesh, Error> {
    let outer = sample_loop(&outline.boundary, h);
    let holes: Vec<Vec<Vec2>> = outline
        .holes
        .iter()
        .map(|lp| sample_loop(lp, h).into_iter().map(|(q, _, _)| q).collect())
        .collect();
    let rings = Rings { outer: outer.iter().map(|(q, _, _)| *q).collect(), holes };
    if let Some(q) = rings.self_intersection() {
        return Err(Error::Mesh(format!(
            "the panel outline crosses itself near ({:.3}, {:.3}) m: check the shape parameters",
            q.x, q.y
        )));
    }

    let mut points: Vec<Vec2> = rings.outer.clone();
    let mut keys: Vec<Option<BoundaryKey>> = outer.iter().map(|(_, k, _)| Some(*k)).collect();
    let mut on_seam: Vec<bool> = outer.iter().map(|(_, _, s)| *s).collect();
    let mut ring_ranges = vec![(0, points.len())];
    for hole in &rings.holes {
        ring_ranges.push((points.len(), hole.len()));
        points.extend(hole);
        keys.extend(std::iter::repeat_n(None, hole.len()));
        on_seam.extend(std::iter::repeat_n(false, hole.len()));
    }
    let fixed = points.len();

    // Interior: a triangular lattice, kept clear of the boundary.
    let (lo, hi) = rings.outer.iter().fold(
        (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
        |(lo, hi), q| (lo.min(*q), hi.max(*q)),
    );
    let row = h * 3f32.sqrt() / 2.0;
    let rows = ((hi.y - lo.y) / row).ceil() as i32;
    let cols = ((hi.x - lo.x) / h).ceil() as i32 + 1;
    for j in 0..=rows {
        let y = lo.y + j as f32 * row;
        let shift = if j % 2 == 0 { 0.0 } else { 0.5 * h };
        for i in -1..=cols {
            let q = Vec2::new(lo.x + i as f32 * h + shift, y);
            if rings.contains(q) && rings.distance(q) > 0.6 * h {
                points.push(q);
                keys.push(None);
                on_seam.push(false);
            }
        }
    }

    let triangles = delaunay(&points, &ring_ranges)?;
    // Only points that start near the outline could leave it while smoothing.
    let near: Vec<bool> = points.iter().enumerate().map(|(i, q)| i >= fixed && rings.distance(*q) < 3.0 * h).collect();
    let keep = |i: usize, q: Vec2| !near[i] || (rings.contains(q) && rings.distance(q) > 0.3 * h);
    smooth(&mut points, &triangles, fixed, 10, keep);
    let triangles = delaunay(&points, &ring_ranges)?;
    Ok(compact(PanelMesh { points, triangles, keys, on_seam }))
}

/// Drops vertices that no triangle uses.
fn compact(mesh: PanelMesh) -> PanelMesh {
    let mut used = vec![false; mesh.points.len()];
    mesh.triangles.iter().flatten().for_each(|&i| used[i as usize] = true);
    let mut remap = vec![u32::MAX; mesh.points.len()];
    let mut out = PanelMesh { points: vec![], triangles: vec![], keys: vec![], on_seam: vec![] };
    for i in (0..mesh.points.len()).filter(|&i| used[i]) {
        remap[i] = out.points.len() as u32;
        out.points.push(mesh.points[i]);
        out.keys.push(mesh.keys[i]);
        out.on_seam.push(mesh.on_seam[i]);
    }
    out.triangles = mesh.triangles.iter().map(|t| t.map(|i| remap[i as usize])).collect();
    out
}

fn delaunay(points: &[Vec2], rings: &[(usize, usize)]) -> Result<Vec<[u32; 3]>, Error> {
    let mut cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::new();
    let mut handles = Vec::with_capacity(points.len());
    for q in points {
        let h = cdt
            .insert(Point2::new(q.x as f64, q.y as f64))
            .map_err(|e| Error::Mesh(format!("triangulation failed: {e:?}")))?;
        handles.push(h);
    }
    if handles.iter().enumerate().any(|(i, h)| h.index() != i) {
        return Err(Error::Mesh("panel has duplicate points".into()));
    }
    for &(start, len) in rings {
        for i in 0..len {
            cdt.add_constraint(handles[start + i], handles[start + (i + 1) % len]);
        }
    }
    // Inside/outside by flood fill from the convex hull: crossing a
    // constraint (the outline or a hole) toggles the side. Robust where a
    // centroid test is not (flat slivers between collinear boundary samples).
    let count = cdt.num_inner_faces() + 1;
    let mut inside: Vec<Option<bool>> = vec![None; count];
    let mut queue = std::collections::VecDeque::new();
    for face in cdt.inner_faces() {
        for e in face.adjacent_edges() {
            if e.rev().face().is_outer() && inside[face.fix().index()].is_none() {
                inside[face.fix().index()] = Some(e.is_constraint_edge());
                queue.push_back(face.fix());
            }
        }
    }
    while let Some(f) = queue.pop_front() {
        let state = inside[f.index()].expect("queued faces are labelled");
        for e in cdt.face(f).adjacent_edges() {
            if let Some(n) = e.rev().face().as_inner() {
                if inside[n.fix().index()].is_none() {
                    inside[n.fix().index()] = Some(state ^ e.is_constraint_edge());
                    queue.push_back(n.fix());
                }
            }
        }
    }
    let mut out = Vec::new();
    for face in cdt.inner_faces() {
        if inside[face.fix().index()] != Some(true) {
            continue;
        }
        let v = face.vertices().map(|v| v.fix().index() as u32);
        let [a, b, d] = v.map(|i| points[i as usize]);
        let area = (b - a).perp_dot(d - a);
        out.push(if area > 0.0 { v } else { [v[0], v[2], v[1]] });
    }
    Ok(out)
}

/// Moves free vertices halfway to the mean of their neighbours, where
/// `keep(vertex, new_place)` allows it.
fn smooth(
    points: &mut [Vec2],
    triangles: &[[u32; 3]],
    fixed: usize,
    iterations: usize,
    keep: impl Fn(usize, Vec2) -> bool,
) {
    let mut nbrs = vec![Vec::new(); points.len()];
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (t[k] as usize, t[(k + 1) % 3] as usize);
            nbrs[a].push(b);
            nbrs[b].push(a);
        }
    }
    for list in &mut nbrs {
        list.sort_unstable();
        list.dedup();
    }
    for _ in 0..iterations {
        let snapshot = points.to_vec();
        for i in fixed..points.len() {
            if nbrs[i].is_empty() {
                continue;
            }
            let mean = nbrs[i].iter().map(|&j| snapshot[j]).sum::<Vec2>() / nbrs[i].len() as f32;
            let moved = snapshot[i].lerp(mean, 0.5);
            if keep(i, moved) {
                points[i] = moved;
            }
        }
    }
}
