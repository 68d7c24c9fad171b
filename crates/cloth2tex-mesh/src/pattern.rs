//! The sewing pattern of a fitted garment: one flat piece per UV island
//! (the front and the back panel of a built-in template), with its cut
//! line, openings, the seams that sew it to other pieces and a grain line.
//! [`crate::io::dxf`] and [`crate::io::svg`] write it.
//!
//! A built-in template is cut from a flat pattern (its vertices' x and y).
//! The fitted garment's pieces are that pattern stretched as the fit
//! stretched the garment: each edge's flat length times its fitted over
//! its template length in 3D, laid flat as rigid as possible
//! ([`crate::flatten`]). A pose (a sleeve hanging down) bends no edge, so
//! the pieces keep the template's cut. All pieces are laid at once and
//! share the vertices of their seams, so seams sewn together are equally
//! long. The back is mirrored, as seen from behind.

use std::collections::{BTreeMap, HashMap};

use glam::{Vec2, Vec3};

use crate::flatten::flatten;

use crate::mesh::{Mesh, Panel};
use crate::topology::{edge_faces, uv_islands};
use crate::Error;

/// A turn of the cut line sharper than this (degrees, over
/// [`TURN_SPAN`] either side) makes a turn point.
pub const TURN_DEGREES: f32 = 35.0;
/// Arc length either side of a point over which its turn is measured (m).
pub const TURN_SPAN: f32 = 0.02;
/// How far an edge's stretch may stray from its piece's overall stretch
/// (a factor either way).
pub const MAX_LOCAL_STRETCH: f32 = 1.15;
/// Smallest piece a pattern may hold (m²).
pub const MIN_PIECE_AREA: f32 = 1e-4;

/// A stretch of a piece's cut line sewn to another piece.
#[derive(Clone, Debug)]
pub struct Seam {
    /// The same letter on both pieces it joins (`A`, `B`, ...).
    pub label: String,
    /// Its points along the cut line, piece coordinates (m).
    pub points: Vec<Vec2>,
}

impl Seam {
    /// Length along its points (m).
    pub fn length(&self) -> f32 {
        polyline_length(&self.points)
    }
}

/// One pattern piece, in its own coordinates: metres, x right and y up as
/// the piece is seen from outside, the lower-left corner of its bounding
/// box at the origin.
#[derive(Clone, Debug)]
pub struct Piece {
    /// Name (`FRONT`, `BACK`; numbered where a panel has several pieces).
    pub name: String,
    /// The panel it belongs to.
    pub panel: Panel,
    /// The closed cut line, counter-clockwise, without its first point repeated.
    pub outline: Vec<Vec2>,
    /// Whether each outline point is a turn point (else a curve point).
    pub turns: Vec<bool>,
    /// Openings cut inside the piece (a hood's face opening), closed.
    pub holes: Vec<Vec<Vec2>>,
    /// The stretches of the cut line sewn to other pieces.
    pub seams: Vec<Seam>,
    /// The grain line, from its start to its arrow end (straight down the garment).
    pub grain: [Vec2; 2],
    /// Width and height of the bounding box (m).
    pub size: Vec2,
    /// The mesh faces it is cut from.
    pub faces: Vec<usize>,
    /// Where the corners of each of those faces lie on the piece.
    pub corners: Vec<[Vec2; 3]>,
}

impl Piece {
    /// Area inside the cut line less the openings (m²).
    pub fn area(&self) -> f32 {
        ring_area(&self.outline) - self.holes.iter().map(|h| ring_area(h).abs()).sum::<f32>()
    }
}

/// Every piece of a garment.
#[derive(Clone, Debug)]
pub struct Pattern {
    /// The pieces, front ones first.
    pub pieces: Vec<Piece>,
    /// Whether each edge keeps the fit's own stretch (within
    /// [`MAX_LOCAL_STRETCH`] of its piece's); false where that made a cut
    /// line cross itself and each piece is its template's stretched as a whole.
    pub local_stretch: bool,
}

impl Pattern {
    /// The pattern of `fitted`, a fit of the built-in template whose vertices
    /// were at `template` (their x and y its flat pattern), its faces in
    /// `panels` (one per face). Fails, naming the piece, where one
    /// degenerates: no area, a cut line that crosses itself, or a boundary
    /// that touches itself.
    pub fn from_fit(fitted: &Mesh, template: &[Vec3], panels: &[Panel]) -> Result<Pattern, Error> {
        if panels.len() != fitted.face_count() || template.len() != fitted.vertex_count() {
            return Err(Error::Mesh(format!(
                "{} face panels and {} template vertices for {} faces and {} vertices",
                panels.len(),
                template.len(),
                fitted.face_count(),
                fitted.vertex_count()
            )));
        }
        // Where the fit's own stretch makes a cut line cross itself (the slit
        // under a hanging sleeve closing), each piece is stretched as a whole.
        Self::laid_flat(fitted, template, panels, MAX_LOCAL_STRETCH).or_else(|_| Self::laid_flat(fitted, template, panels, 1.0))
    }

    fn laid_flat(fitted: &Mesh, template: &[Vec3], panels: &[Panel], local: f32) -> Result<Pattern, Error> {
        let (island, count) = uv_islands(fitted);
        let mut groups: Vec<Vec<usize>> = vec![Vec::new(); count];
        for (f, &i) in island.iter().enumerate() {
            groups[i].push(f);
        }
        groups.retain(|g| !g.is_empty());
        let panel_of = |g: &[usize]| {
            let front = g.iter().filter(|&&f| panels[f] == Panel::Front).count();
            if 2 * front >= g.len() {
                Panel::Front
            } else {
                Panel::Back
            }
        };
        groups.sort_by_key(|g| (panel_of(g) != Panel::Front, g[0]));
        let edges = edge_faces(&fitted.faces);
        let mut seam_labels: HashMap<(u32, u32), String> = HashMap::new();
        let flat = lay_flat(fitted, template, &groups, local);
        let mut pieces = Vec::with_capacity(groups.len());
        for (i, faces) in groups.iter().enumerate() {
            let panel = panel_of(faces);
            let same = groups.iter().filter(|g| panel_of(g) == panel).count();
            let nth = groups[..i].iter().filter(|g| panel_of(g) == panel).count() + 1;
            let upper = panel.name().to_uppercase();
            let name = if same == 1 { upper } else { format!("{upper} {nth}") };
            let mirror = if panel == Panel::Front { 1.0 } else { -1.0 };
            let at = faces.iter().flat_map(|&f| fitted.faces[f]).map(|v| (v, Vec2::new(mirror * flat[v as usize].x, flat[v as usize].y))).collect();
            pieces.push(piece(fitted, &edges, faces, panel, name, &at, &mut seam_labels)?);
        }
        let mut pattern = Pattern { pieces, local_stretch: local > 1.0 };
        // Laying flat bends areas a little: scale the whole pattern (all its
        // seams alike) to the fitted fabric's area.
        let flat: f32 = pattern.pieces.iter().map(Piece::area).sum();
        let fabric: f32 = (0..fitted.face_count()).map(|f| fabric_area(fitted, template, f)).sum();
        pattern.scale((fabric / flat.max(1e-12)).sqrt());
        Ok(pattern)
    }

    /// Scales every piece by `s` about its origin.
    fn scale(&mut self, s: f32) {
        for p in &mut self.pieces {
            p.outline.iter_mut().chain(p.holes.iter_mut().flatten()).chain(p.seams.iter_mut().flat_map(|m| m.points.iter_mut())).for_each(|q| *q *= s);
            p.corners.iter_mut().flatten().for_each(|q| *q *= s);
            p.grain = p.grain.map(|q| q * s);
            p.size *= s;
        }
    }

    /// Where each piece's origin goes when the pieces are laid side by side,
    /// `gap` apart (m), bottoms aligned.
    pub fn layout(&self, gap: f32) -> Vec<Vec2> {
        let mut x = 0.0;
        self.pieces
            .iter()
            .map(|p| {
                let at = Vec2::new(x, 0.0);
                x += p.size.x + gap;
                at
            })
            .collect()
    }

    /// Width and height of [`Pattern::layout`].
    pub fn extent(&self, gap: f32) -> Vec2 {
        let w = self.pieces.iter().map(|p| p.size.x).sum::<f32>() + gap * self.pieces.len().saturating_sub(1) as f32;
        Vec2::new(w, self.pieces.iter().map(|p| p.size.y).fold(0.0, f32::max))
    }
}

/// One boundary edge of a piece, directed along its faces' winding.
struct Edge {
    to: u32,
    /// Another piece's face uses it too.
    sewn: bool,
}

fn piece(
    mesh: &Mesh,
    edges: &BTreeMap<(u32, u32), Vec<(usize, bool)>>,
    faces: &[usize],
    panel: Panel,
    name: String,
    flat_at: &HashMap<u32, Vec2>,
    seam_labels: &mut HashMap<(u32, u32), String>,
) -> Result<Piece, Error> {
    let fail = |why: String| Error::Mesh(format!("pattern piece {name}: {why}"));
    let mine: std::collections::HashSet<usize> = faces.iter().copied().collect();
    let mut next: BTreeMap<u32, Edge> = BTreeMap::new();
    for &f in faces {
        let t = mesh.faces[f];
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let users = &edges[&(a.min(b), a.max(b))];
            if users.iter().filter(|(g, _)| mine.contains(g)).count() != 1 {
                continue;
            }
            let sewn = users.iter().any(|(g, _)| !mine.contains(g));
            if next.insert(a, Edge { to: b, sewn }).is_some() {
                return Err(fail(format!("its boundary touches itself at vertex {a}")));
            }
        }
    }
    let flat = |v: u32| flat_at[&v];
    // Every loop of boundary vertices, each as (vertex, the edge leaving it is sewn).
    let mut loops: Vec<Vec<(u32, bool)>> = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for &start in next.keys() {
        if seen.contains(&start) {
            continue;
        }
        let mut ring = Vec::new();
        let mut v = start;
        while seen.insert(v) {
            let e = &next[&v];
            ring.push((v, e.sewn));
            v = e.to;
            if !next.contains_key(&v) {
                return Err(fail(format!("its boundary ends at vertex {v}")));
            }
        }
        if v != start {
            return Err(fail(format!("its boundary touches itself at vertex {v}")));
        }
        loops.push(ring);
    }
    let area = |ring: &[(u32, bool)]| ring_area(&ring.iter().map(|&(v, _)| flat(v)).collect::<Vec<_>>());
    let outer_count = loops.iter().filter(|r| area(r) > 0.0).count();
    if outer_count != 1 {
        return Err(fail(format!("{outer_count} outer cut lines (a panel folded over, seen from its camera?)")));
    }
    let outer_at = loops.iter().position(|r| area(r) > 0.0).expect("one outer loop");
    let mut outer = loops.swap_remove(outer_at);
    // Start where a seam begins, so no seam is split at the loop's start.
    if let Some(k) = (0..outer.len()).find(|&k| outer[k].1 && !outer[(k + outer.len() - 1) % outer.len()].1) {
        outer.rotate_left(k);
    }
    let points: Vec<Vec2> = outer.iter().map(|&(v, _)| flat(v)).collect();
    let holes: Vec<Vec<Vec2>> = loops.iter().map(|r| r.iter().map(|&(v, _)| flat(v)).collect()).collect();
    let lo = points.iter().fold(Vec2::splat(f32::INFINITY), |m, p| m.min(*p));
    let hi = points.iter().fold(Vec2::splat(f32::NEG_INFINITY), |m, p| m.max(*p));
    if let Some(at) = crossing(std::iter::once(&points).chain(&holes)) {
        return Err(fail(format!("its cut line crosses itself near ({:.3}, {:.3}) m on the piece", at.x - lo.x, at.y - lo.y)));
    }
    let shift = |ring: &[Vec2]| ring.iter().map(|p| *p - lo).collect::<Vec<_>>();
    let (outline, holes) = (shift(&points), holes.iter().map(|h| shift(h)).collect::<Vec<_>>());

    // Seams: maximal runs of sewn edges, lettered by their end vertices.
    let n = outer.len();
    let mut seams = Vec::new();
    let mut k = 0;
    while k < n {
        if !outer[k].1 {
            k += 1;
            continue;
        }
        let first = k;
        while k < n && outer[k].1 {
            k += 1;
        }
        let (a, b) = (outer[first].0, outer[k % n].0);
        let fresh = format!("{}", seam_letter(seam_labels.len()));
        let label = seam_labels.entry((a.min(b), a.max(b))).or_insert(fresh).clone();
        let pts = (first..=k).map(|i| outline[i % n]).collect();
        seams.push(Seam { label, points: pts });
    }
    let sewn_flags: Vec<bool> = outer.iter().map(|&(_, s)| s).collect();
    let turns = turn_points(&outline, &sewn_flags);
    let size = hi - lo;
    let piece = Piece {
        name: name.clone(),
        panel,
        grain: grain_line(&outline, size),
        outline,
        turns,
        holes,
        seams,
        size,
        faces: faces.to_vec(),
        corners: faces.iter().map(|&f| mesh.faces[f].map(|v| flat(v) - lo)).collect(),
    };
    if piece.area() < MIN_PIECE_AREA {
        return Err(fail(format!("its area is {:.5} m², below {MIN_PIECE_AREA} m²", piece.area())));
    }
    Ok(piece)
}

/// Flat positions of every vertex in the pattern's frame (the front's:
/// each back piece is its mirror image): the template pattern stretched
/// edge by edge as the fit stretched it (within a factor `local` of its
/// piece's overall stretch), all pieces laid flat at once, so that the
/// vertices of a seam, shared by the pieces it joins, lie where both agree.
fn lay_flat(fitted: &Mesh, template: &[Vec3], pieces: &[Vec<usize>], local: f32) -> Vec<Vec2> {
    let pattern: Vec<Vec2> = template.iter().map(|p| p.truncate()).collect();
    // Each edge's fitted over template length in 3D, with its pattern vector.
    let stretches = |f: usize| -> [(f32, Vec2); 3] {
        let t = fitted.faces[f];
        std::array::from_fn(|k| {
            let (a, b) = (t[(k + 1) % 3] as usize, t[(k + 2) % 3] as usize);
            let stretch = fitted.positions[a].distance(fitted.positions[b]) / template[a].distance(template[b]).max(1e-9);
            (stretch, pattern[b] - pattern[a])
        })
    };
    let edges: Vec<Vec<[(f32, Vec2); 3]>> = pieces.iter().map(|piece| piece.iter().map(|&f| stretches(f)).collect()).collect();
    let mut faces = Vec::new();
    let mut lengths = Vec::new();
    for (piece, edges) in pieces.iter().zip(&edges) {
        let overall = overall_stretch(edges.iter().flatten());
        // Away from the overall stretch by at most a factor `local`: a fold
        // or a pose crushes edges without the fabric shrinking.
        for (&f, e) in piece.iter().zip(edges) {
            faces.push(fitted.faces[f]);
            lengths.push(e.map(|(stretch, d)| {
                let base = (overall * d).length() / d.length().max(1e-9);
                base * (stretch / base).clamp(1.0 / local, local) * d.length()
            }));
        }
    }
    let overall = overall_stretch(edges.iter().flatten().flatten());
    let start: Vec<Vec2> = pattern.iter().map(|p| *p * overall).collect();
    // Held at the vertex nearest the middle.
    let middle = start.iter().sum::<Vec2>() / start.len().max(1) as f32;
    let nearest = (0..start.len()).min_by(|&a, &b| start[a].distance(middle).total_cmp(&start[b].distance(middle))).unwrap_or(0);
    flatten(start.len(), &faces, &lengths, &start, &[(nearest, start[nearest])])
}

/// The fabric of face `f` of a fit: its template pattern triangle's area
/// times its fitted over its template area in 3D.
pub fn fabric_area(fitted: &Mesh, template: &[Vec3], f: usize) -> f32 {
    let area = |p: [Vec3; 3]| 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length();
    let t = fitted.faces[f].map(|v| template[v as usize]);
    area(t.map(|p| p.truncate().extend(0.0))) * area(fitted.triangle(f)) / area(t).max(1e-12)
}

/// The stretch of a piece along x and along y: the median stretch of its
/// edges that run mostly across and of those that run mostly down.
fn overall_stretch<'a>(edges: impl Iterator<Item = &'a (f32, Vec2)>) -> Vec2 {
    let (mut across, mut down) = (Vec::new(), Vec::new());
    for &(stretch, d) in edges {
        if d.x.abs() > 2.0 * d.y.abs() {
            across.push(stretch);
        } else if d.y.abs() > 2.0 * d.x.abs() {
            down.push(stretch);
        }
    }
    let median = |mut v: Vec<f32>| {
        v.sort_by(f32::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(1.0)
    };
    Vec2::new(median(across), median(down))
}

/// `A` .. `Z`, then `AA`, `AB`, ...
fn seam_letter(i: usize) -> String {
    let letter = |k: usize| char::from(b'A' + (k % 26) as u8);
    if i < 26 {
        letter(i).to_string()
    } else {
        format!("{}{}", letter(i / 26 - 1), letter(i))
    }
}

/// Signed area of a closed ring (counter-clockwise positive).
fn ring_area(ring: &[Vec2]) -> f32 {
    0.5 * (0..ring.len()).map(|i| ring[i].perp_dot(ring[(i + 1) % ring.len()])).sum::<f32>()
}

fn polyline_length(points: &[Vec2]) -> f32 {
    points.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// A point where two edges of the closed `rings` cross, if any do.
fn crossing<'a>(rings: impl Iterator<Item = &'a Vec<Vec2>>) -> Option<Vec2> {
    let edges: Vec<(Vec2, Vec2)> = rings.flat_map(|r| (0..r.len()).map(move |i| (r[i], r[(i + 1) % r.len()]))).collect();
    let side = |p: Vec2, q: Vec2, r: Vec2| (q - p).perp_dot(r - p);
    for i in 0..edges.len() {
        let (a, b) = edges[i];
        let (lo, hi) = (a.min(b), a.max(b));
        for &(c, d) in &edges[i + 1..] {
            if c.max(d).cmplt(lo).any() || c.min(d).cmpgt(hi).any() || a == d || b == c || a == c || b == d {
                continue;
            }
            if side(a, b, c) * side(a, b, d) < 0.0 && side(c, d, a) * side(c, d, b) < 0.0 {
                return Some((a + b) * 0.5);
            }
        }
    }
    None
}

/// Turn points of a closed outline: where a seam starts or ends, and where
/// the line turns by more than [`TURN_DEGREES`] over [`TURN_SPAN`] either
/// side (the sharpest point of each such bend).
fn turn_points(outline: &[Vec2], sewn: &[bool]) -> Vec<bool> {
    let n = outline.len();
    // The point `span` of arc away from `i`, walking by `step` (+1 or n-1).
    let away = |i: usize, step: usize| {
        let (mut j, mut walked) = (i, 0.0);
        for _ in 0..n - 1 {
            let k = (j + step) % n;
            walked += outline[j].distance(outline[k]);
            j = k;
            if walked >= TURN_SPAN {
                break;
            }
        }
        outline[j]
    };
    let turn: Vec<f32> = (0..n)
        .map(|i| {
            let (a, b) = (outline[i] - away(i, n - 1), away(i, 1) - outline[i]);
            a.angle_to(b).abs().to_degrees()
        })
        .collect();
    (0..n)
        .map(|i| {
            let (prev, next) = ((i + n - 1) % n, (i + 1) % n);
            let seam_end = sewn[i] != sewn[prev];
            seam_end || (turn[i] > TURN_DEGREES && turn[i] >= turn[prev] && turn[i] > turn[next])
        })
        .collect()
}

/// The grain line: vertical, on the longest vertical chord inside the
/// piece, over its middle 70 %.
fn grain_line(outline: &[Vec2], size: Vec2) -> [Vec2; 2] {
    let chord = |x: f32| {
        // Heights where the vertical line at x crosses the outline.
        let mut ys: Vec<f32> = (0..outline.len())
            .filter_map(|i| {
                let (a, b) = (outline[i], outline[(i + 1) % outline.len()]);
                ((a.x > x) != (b.x > x)).then(|| a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x))
            })
            .collect();
        ys.sort_by(f32::total_cmp);
        ys.chunks_exact(2).map(|c| (c[0], c[1])).max_by(|p, q| (p.1 - p.0).total_cmp(&(q.1 - q.0))).unwrap_or((0.0, 0.0))
    };
    let candidates = (1..40).map(|k| size.x * k as f32 / 40.0);
    // Nearest the middle among chords within 1 % of the longest.
    let best = candidates.clone().map(|x| chord(x).1 - chord(x).0).fold(0.0, f32::max);
    let x = candidates
        .filter(|&x| chord(x).1 - chord(x).0 >= 0.99 * best)
        .min_by(|a, b| (a - 0.5 * size.x).abs().total_cmp(&(b - 0.5 * size.x).abs()))
        .unwrap_or(0.5 * size.x);
    let (y0, y1) = chord(x);
    let (mid, half) = (0.5 * (y0 + y1), 0.35 * (y1 - y0));
    [Vec2::new(x, mid + half), Vec2::new(x, mid - half)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::template::{BuildOptions, Template};

    fn tshirt() -> Template {
        Template::builtin("tshirt", &BuildOptions { vertices: 1500, ..Default::default() }).unwrap()
    }

    #[test]
    fn a_template_is_its_own_pattern() {
        let t = tshirt();
        let pattern = Pattern::from_fit(&t.mesh, &t.mesh.positions, &t.face_panels).unwrap();
        let names: Vec<_> = pattern.pieces.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["FRONT", "BACK"]);
        let spec = crate::library::spec("tshirt").unwrap();
        let outline = crate::outline::build(&spec, &spec.default_shape()).unwrap();
        for (piece, panel) in pattern.pieces.iter().zip([&outline.front, &outline.back]) {
            let drawn: Vec<Vec2> = panel.boundary.iter().flat_map(|s| s.sample(0.002)).collect();
            let (got, want) = (piece.area(), ring_area(&drawn).abs());
            // The mesh's boundary is the drawn outline sampled about 3 cm apart.
            assert!((got / want - 1.0).abs() < 0.01, "{}: {got} m² against {want} m² drawn", piece.name);
            assert!(piece.holes.is_empty());
            // Shoulder + sleeve top and underarm + side, on both sides.
            assert_eq!(piece.seams.len(), 4, "{}", piece.name);
            assert!(piece.turns.iter().filter(|t| **t).count() >= 10, "seam ends and the shoulder, cuff and hem corners");
            let inside = |q: Vec2| crate::triangulate::point_in_loop(&piece.outline, q);
            assert!(piece.grain.iter().all(|g| inside(*g)), "the grain line lies on the piece");
        }
        // A seam has the same length on both pieces it joins.
        let lengths = |p: &Piece| p.seams.iter().map(|s| (s.label.clone(), s.length())).collect::<BTreeMap<_, _>>();
        let (front, back) = (lengths(&pattern.pieces[0]), lengths(&pattern.pieces[1]));
        assert_eq!(front.keys().collect::<Vec<_>>(), back.keys().collect::<Vec<_>>());
        for (label, l) in &front {
            assert!((l - back[label]).abs() < 1e-5, "seam {label}: {l} against {}", back[label]);
        }
    }

    #[test]
    fn a_hood_keeps_its_face_opening_as_a_hole() {
        let t = Template::builtin("hoodie", &BuildOptions { vertices: 1500, ..Default::default() }).unwrap();
        let pattern = Pattern::from_fit(&t.mesh, &t.mesh.positions, &t.face_panels).unwrap();
        assert_eq!(pattern.pieces[0].holes.len(), 1);
        assert!(pattern.pieces[1].holes.is_empty());
    }

    #[test]
    fn a_lowered_sleeve_keeps_the_templates_cut() {
        let t = tshirt();
        let rest = Pattern::from_fit(&t.mesh, &t.mesh.positions, &t.face_panels).unwrap();
        // Both sleeves lowered by the template's own blendshape: few edges
        // bend, though blending offsets linearly shrinks the sleeves a little.
        let mesh = t.posed(&[("sleeve_lower".to_string(), 1.0)]).unwrap();
        let posed = Pattern::from_fit(&mesh, &t.mesh.positions, &t.face_panels).unwrap();
        for (a, b) in rest.pieces.iter().zip(&posed.pieces) {
            assert!((a.area() / b.area() - 1.0).abs() < 0.03, "{}: {} against {} m²", a.name, a.area(), b.area());
            assert!((a.size - b.size).abs().max_element() < 0.03, "{}: {} against {}", a.name, a.size, b.size);
        }
        // A garment fitted 10% wider gets pieces 10% wider.
        let wide = Mesh { positions: t.mesh.positions.iter().map(|p| Vec3::new(1.1 * p.x, p.y, p.z)).collect(), ..t.mesh.clone() };
        let wider = Pattern::from_fit(&wide, &t.mesh.positions, &t.face_panels).unwrap();
        let ratio = wider.pieces[0].size / rest.pieces[0].size;
        assert!((ratio.x - 1.1).abs() < 0.01 && (ratio.y - 1.0).abs() < 0.01, "{ratio}");
    }

    #[test]
    fn pieces_stretched_as_a_whole_are_the_pattern_scaled() {
        // The fallback where the fit's own stretch makes a cut line cross.
        let t = tshirt();
        let rest = Pattern::from_fit(&t.mesh, &t.mesh.positions, &t.face_panels).unwrap();
        let wide = Mesh { positions: t.mesh.positions.iter().map(|p| Vec3::new(1.2 * p.x, 0.9 * p.y, p.z)).collect(), ..t.mesh.clone() };
        let whole = Pattern::laid_flat(&wide, &t.mesh.positions, &t.face_panels, 1.0).unwrap();
        assert!(!whole.local_stretch);
        for (a, b) in rest.pieces.iter().zip(&whole.pieces) {
            // (Not exactly 1.2 x 0.9: the depth of the inflated panels kept
            // its size, and the whole pattern is scaled to the fabric's area.)
            let ratio = b.size / a.size;
            assert!((ratio - Vec2::new(1.2, 0.9)).abs().max_element() < 0.05, "{}: {ratio}", a.name);
            let off = a.outline.iter().zip(&b.outline).map(|(p, q)| (*p * ratio).distance(*q)).fold(0.0, f32::max);
            assert!(off < 0.002, "{}: a cut-line point {off} m off the pattern scaled by {ratio}", a.name);
        }
    }

    #[test]
    fn a_panel_shrunk_to_nothing_is_refused_with_its_name() {
        let t = tshirt();
        let tiny = Mesh { positions: t.mesh.positions.iter().map(|p| *p * 1e-3).collect(), ..t.mesh.clone() };
        let err = Pattern::from_fit(&tiny, &t.mesh.positions, &t.face_panels).unwrap_err().to_string();
        assert!(err.starts_with("pattern piece FRONT: its area is"), "{err}");
    }
}
