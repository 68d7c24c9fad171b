//! Edge structure of a mesh: which faces use each edge, UV islands, and the
//! seams and openings along the UV panel borders.

use std::collections::{BTreeMap, HashMap};

use glam::Vec2;

use crate::mesh::Mesh;

/// For each undirected edge `(min, max)`, the faces using it and whether
/// they traverse it as `min -> max`; in edge order, so whatever is built
/// from it (loss terms summed over edges) comes out the same on every run.
pub fn edge_faces(faces: &[[u32; 3]]) -> BTreeMap<(u32, u32), Vec<(usize, bool)>> {
    let mut map: BTreeMap<(u32, u32), Vec<(usize, bool)>> = BTreeMap::new();
    for (f, t) in faces.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            map.entry((a.min(b), a.max(b))).or_default().push((f, a < b));
        }
    }
    map
}

/// Connected components of faces that share UV edges; returns an island
/// index per face and the island count.
pub fn uv_islands(mesh: &Mesh) -> (Vec<usize>, usize) {
    let n = mesh.face_count();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for list in edge_faces(&mesh.face_uvs).values() {
        for w in list.windows(2) {
            let (a, b) = (find(&mut parent, w[0].0), find(&mut parent, w[1].0));
            parent[a] = b;
        }
    }
    let mut ids = HashMap::new();
    let island: Vec<usize> = (0..n)
        .map(|f| {
            let root = find(&mut parent, f);
            let next = ids.len();
            *ids.entry(root).or_insert(next)
        })
        .collect();
    (island, ids.len())
}

/// A border edge of a UV island, in UV space.
#[derive(Clone, Copy, Debug)]
pub struct BorderEdge {
    /// UV end points.
    pub uv: [Vec2; 2],
    /// Sewn to another panel (true) or an opening of the garment (false).
    pub sewn: bool,
}

/// Border edges of the UV islands, as (face, corner k): the edge runs from
/// corner k to corner k + 1 of that face.
fn border_corners(mesh: &Mesh) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for (&(a, b), list) in &edge_faces(&mesh.face_uvs) {
        let [(f, _)] = list[..] else { continue };
        let uvt = mesh.face_uvs[f];
        let k = (0..3)
            .find(|&k| {
                let (x, y) = (uvt[k], uvt[(k + 1) % 3]);
                (x.min(y), x.max(y)) == (a, b)
            })
            .expect("edge belongs to its face");
        out.push((f, k));
    }
    out
}

/// Every UV border edge, marked sewn where the 3D edge has a second face.
pub fn uv_border_edges(mesh: &Mesh) -> Vec<BorderEdge> {
    let geometric = edge_faces(&mesh.faces);
    border_corners(mesh)
        .into_iter()
        .map(|(f, k)| {
            let (t, uvt) = (mesh.faces[f], mesh.face_uvs[f]);
            let (p, q) = (t[k], t[(k + 1) % 3]);
            let sewn = geometric.get(&(p.min(q), p.max(q))).is_some_and(|l| l.len() > 1);
            BorderEdge { uv: [mesh.uvs[uvt[k] as usize], mesh.uvs[uvt[(k + 1) % 3] as usize]], sewn }
        })
        .collect()
}

/// Whether each vertex (position index) lies on a UV island border.
pub fn uv_border_vertices(mesh: &Mesh) -> Vec<bool> {
    let mut on = vec![false; mesh.vertex_count()];
    for (f, k) in border_corners(mesh) {
        on[mesh.faces[f][k] as usize] = true;
        on[mesh.faces[f][(k + 1) % 3] as usize] = true;
    }
    on
}
