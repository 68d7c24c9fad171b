//! Embedded deformation: per-node axis-angle rotations and translations move
//! the template's vertices, with the ARAP and normal-consistency energies
//! that keep the surface plausible. Plain Rust with hand-written gradients
//! (checked against finite differences in src/gradient_tests.rs): a step of
//! silhouette matching costs about a millisecond here, where burn's autodiff
//! graph of the same energies took more than half of each step.

use cloth2tex_mesh::{topology, Template};
use glam::{Mat3, Vec3};

use crate::rotation::Rotation;

/// The constant data of a template's deformation graph.
pub struct Deformer {
    /// Bindings per vertex.
    k: usize,
    /// Rest vertex positions.
    rest: Vec<Vec3>,
    /// Rest node positions.
    nodes: Vec<Vec3>,
    /// Node and weight of each binding, `k` per vertex.
    bindings: Vec<(usize, f32)>,
    /// ARAP node pairs (i, j), each neighbour list in turn.
    pairs: Vec<(usize, usize)>,
    /// The mesh's faces.
    faces: Vec<[u32; 3]>,
    /// Faces sharing an edge.
    face_pairs: Vec<(usize, usize)>,
    /// Number of graph nodes.
    pub node_count: usize,
    /// Each node's graph neighbours.
    pub neighbours: Vec<Vec<u32>>,
}

/// A pose of the graph: each node's rotation and translation.
pub struct Pose {
    /// Per node, the rotation (with its derivatives).
    pub rotations: Vec<Rotation>,
    /// Per node, the translation.
    pub translations: Vec<Vec3>,
}

impl Pose {
    /// The pose of flat parameters: node `i`'s axis-angle rotation at
    /// `3i..3i+3` and its translation at `3(n+i)..3(n+i)+3`.
    pub fn new(params: &[f32]) -> Self {
        let n = params.len() / 6;
        let at = |i: usize| Vec3::from_slice(&params[3 * i..3 * i + 3]);
        Pose { rotations: (0..n).map(|i| Rotation::new(at(i))).collect(), translations: (n..2 * n).map(at).collect() }
    }
}

/// The gradient of an energy with respect to a [`Pose`]: per node, with
/// respect to the rotation matrix's entries and to the translation.
pub struct PoseGradient {
    /// Per node, with respect to the rotation matrix.
    pub rotations: Vec<Mat3>,
    /// Per node, with respect to the translation.
    pub translations: Vec<Vec3>,
}

impl PoseGradient {
    /// Zeros for `n` nodes.
    pub fn zeros(n: usize) -> Self {
        PoseGradient { rotations: vec![Mat3::ZERO; n], translations: vec![Vec3::ZERO; n] }
    }

    /// The gradient with respect to the flat parameters of [`Pose::new`].
    pub fn flat(&self, pose: &Pose) -> Vec<f32> {
        let rot = pose.rotations.iter().zip(&self.rotations).flat_map(|(r, g)| r.backward(g).to_array());
        rot.chain(self.translations.iter().flat_map(|t| t.to_array())).collect()
    }
}

/// `g += s a b^T`.
fn add_outer(g: &mut Mat3, s: f32, a: Vec3, b: Vec3) {
    *g += Mat3::from_cols(a * (s * b.x), a * (s * b.y), a * (s * b.z));
}

impl Deformer {
    /// Prepares the template's graph.
    pub fn new(t: &Template) -> Self {
        let g = &t.graph;
        let bindings = g.vertex_nodes.iter().zip(&g.vertex_weights).map(|(&n, &w)| (n as usize, w)).collect();
        let pairs = g.neighbours.iter().enumerate().flat_map(|(i, list)| list.iter().map(move |&j| (i, j as usize))).collect();
        let face_pairs = topology::edge_faces(&t.mesh.faces)
            .values()
            .filter_map(|list| if let [(a, _), (b, _)] = list[..] { Some((a, b)) } else { None })
            .collect();
        Deformer {
            k: g.k,
            rest: t.mesh.positions.clone(),
            nodes: g.node_positions.clone(),
            bindings,
            pairs,
            faces: t.mesh.faces.clone(),
            face_pairs,
            node_count: g.nodes.len(),
            neighbours: g.neighbours.clone(),
        }
    }

    /// The bindings of vertex `v`.
    fn bindings_of(&self, v: usize) -> &[(usize, f32)] {
        &self.bindings[v * self.k..(v + 1) * self.k]
    }

    /// Deformed vertex positions: `sum_j w_j (R_j (v - g_j) + g_j + t_j)` over each vertex's nodes.
    pub fn deform(&self, pose: &Pose) -> Vec<Vec3> {
        (0..self.rest.len())
            .map(|v| {
                self.bindings_of(v)
                    .iter()
                    .map(|&(j, w)| w * (pose.rotations[j].matrix * (self.rest[v] - self.nodes[j]) + self.nodes[j] + pose.translations[j]))
                    .sum()
            })
            .collect()
    }

    /// Adds to `grad` the gradient of an energy whose gradient with respect
    /// to the deformed vertices is `dverts`.
    pub fn deform_backward(&self, dverts: &[Vec3], grad: &mut PoseGradient) {
        for (v, &d) in dverts.iter().enumerate() {
            for &(j, w) in self.bindings_of(v) {
                add_outer(&mut grad.rotations[j], w, d, self.rest[v] - self.nodes[j]);
                grad.translations[j] += w * d;
            }
        }
    }

    /// As-rigid-as-possible energy of the graph, times `scale`: the mean over
    /// neighbouring nodes of |R_i (g_j - g_i) + g_i + t_i - (g_j + t_j)|^2;
    /// its gradient is added to `grad`.
    pub fn arap(&self, pose: &Pose, scale: f32, grad: &mut PoseGradient) -> f32 {
        let s = scale / self.pairs.len().max(1) as f32;
        let mut sum = 0.0f64;
        for &(i, j) in &self.pairs {
            let (gi, gj) = (self.nodes[i], self.nodes[j]);
            let e = pose.rotations[i].matrix * (gj - gi) + gi + pose.translations[i] - gj - pose.translations[j];
            sum += e.length_squared() as f64;
            add_outer(&mut grad.rotations[i], 2.0 * s, e, gj - gi);
            grad.translations[i] += 2.0 * s * e;
            grad.translations[j] -= 2.0 * s * e;
        }
        sum as f32 * s
    }

    /// Normal consistency of the deformed `verts`, times `scale`: the mean of
    /// 1 - cos(angle) between the normals of faces sharing an edge; its
    /// gradient is added to `dverts`.
    pub fn normal_consistency(&self, verts: &[Vec3], scale: f32, dverts: &mut [Vec3]) -> f32 {
        let corners = |f: &[u32; 3]| f.map(|i| verts[i as usize]);
        // Unnormalised normals and their lengths.
        let raw: Vec<(Vec3, f32)> = self
            .faces
            .iter()
            .map(|f| {
                let [a, b, c] = corners(f);
                let n = (b - a).cross(c - a);
                (n, (n.length_squared() + 1e-20).sqrt())
            })
            .collect();
        let unit: Vec<Vec3> = raw.iter().map(|(n, l)| *n / *l).collect();
        let s = scale / self.face_pairs.len().max(1) as f32;
        let mut sum = 0.0f64;
        let mut dunit = vec![Vec3::ZERO; unit.len()];
        for &(a, b) in &self.face_pairs {
            sum += (1.0 - unit[a].dot(unit[b])) as f64;
            dunit[a] -= s * unit[b];
            dunit[b] -= s * unit[a];
        }
        for (f, ((du, u), (_, l))) in self.faces.iter().zip(dunit.iter().zip(&unit).zip(&raw)) {
            // Through the normalisation, then the cross product n = (b - a) x (c - a).
            let dn = (*du - *u * u.dot(*du)) / *l;
            let [a, b, c] = corners(f);
            let (e1, e2) = (b - a, c - a);
            let (db, dc) = (e2.cross(dn), dn.cross(e1));
            dverts[f[0] as usize] -= db + dc;
            dverts[f[1] as usize] += db;
            dverts[f[2] as usize] += dc;
        }
        sum as f32 * s
    }
}
