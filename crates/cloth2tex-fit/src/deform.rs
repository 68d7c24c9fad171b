//! Embedded deformation on tensors: per-node axis-angle rotations and
//! translations move the template's vertices, with the ARAP and
//! normal-consistency energies that keep the surface plausible.

use burn::tensor::{Device, Int, Tensor, TensorData};
use cloth2tex_mesh::{topology, Template};

/// Integer tensor from indices.
pub fn index_tensor(v: Vec<i64>, device: &Device) -> Tensor<1, Int> {
    let n = v.len();
    Tensor::from_data(TensorData::new(v, [n]), device)
}

/// Float tensor `[rows, cols]`.
pub fn matrix(v: Vec<f32>, rows: usize, cols: usize, device: &Device) -> Tensor<2> {
    Tensor::from_data(TensorData::new(v, [rows, cols]), device)
}

/// The constant data of a template's deformation graph, as tensors.
pub struct Deformer {
    k: usize,
    vertices: usize,
    /// Rest vertex positions repeated per binding, `[V k, 3]`.
    rest: Tensor<2>,
    /// Rest node positions, `[N, 3]`.
    nodes: Tensor<2>,
    /// Node of each binding, `[V k]`.
    bind: Tensor<1, Int>,
    /// Weight of each binding, `[V, k, 1]`.
    weights: Tensor<3>,
    /// ARAP node pairs (i, j).
    pair_i: Tensor<1, Int>,
    pair_j: Tensor<1, Int>,
    /// Face corners, flat `[F]` each.
    corners: [Tensor<1, Int>; 3],
    /// Faces sharing an edge.
    face_a: Tensor<1, Int>,
    face_b: Tensor<1, Int>,
    /// Number of graph nodes.
    pub node_count: usize,
    /// Each node's graph neighbours.
    pub neighbours: Vec<Vec<u32>>,
}

fn column<const D: usize>(t: Tensor<D>, k: usize) -> Tensor<D> {
    let mut ranges: [std::ops::Range<usize>; D] = std::array::from_fn(|d| 0..t.dims()[d]);
    ranges[D - 1] = k..k + 1;
    t.slice(ranges)
}

/// Cross product of `[n, 3]` rows.
pub fn cross(a: Tensor<2>, b: Tensor<2>) -> Tensor<2> {
    let (ax, ay, az) = (column(a.clone(), 0), column(a.clone(), 1), column(a, 2));
    let (bx, by, bz) = (column(b.clone(), 0), column(b.clone(), 1), column(b, 2));
    Tensor::cat(
        vec![ay.clone() * bz.clone() - az.clone() * by.clone(), az * bx.clone() - ax.clone() * bz, ax * by - ay * bx],
        1,
    )
}

/// Rotation matrices `[N, 3, 3]` from axis-angle vectors `[N, 3]` (Rodrigues).
pub fn rotations(omega: Tensor<2>) -> Tensor<3> {
    let n = omega.dims()[0];
    let device = omega.device();
    let theta = (omega.clone().powf_scalar(2.0).sum_dim(1) + 1e-12).sqrt(); // [N, 1]
    let k = omega / theta.clone();
    let (x, y, z) = (column(k.clone(), 0), column(k.clone(), 1), column(k, 2));
    let zero = Tensor::<2>::zeros([n, 1], &device);
    let skew = Tensor::cat(vec![zero.clone(), -z.clone(), y.clone(), z, zero.clone(), -x.clone(), -y, x, zero], 1).reshape([n, 3, 3]);
    let eye = Tensor::<2>::eye(3, &device).reshape([1, 3, 3]);
    let s = theta.clone().sin().reshape([n, 1, 1]);
    let c = (-theta.cos() + 1.0).reshape([n, 1, 1]);
    eye + skew.clone() * s + skew.clone().matmul(skew) * c
}

impl Deformer {
    /// Prepares the template's graph on `device`.
    pub fn new(t: &Template, device: &Device) -> Self {
        let g = &t.graph;
        let (v, k) = (t.mesh.vertex_count(), g.k);
        let rest: Vec<f32> = t.mesh.positions.iter().flat_map(|p| std::iter::repeat_n(p.to_array(), k)).flatten().collect();
        let nodes: Vec<f32> = g.node_positions.iter().flat_map(|p| p.to_array()).collect();
        let (mut pi, mut pj) = (Vec::new(), Vec::new());
        for (i, list) in g.neighbours.iter().enumerate() {
            for &j in list {
                pi.push(i as i64);
                pj.push(j as i64);
            }
        }
        let (mut fa, mut fb) = (Vec::new(), Vec::new());
        for list in topology::edge_faces(&t.mesh.faces).values() {
            if let [(a, _), (b, _)] = list[..] {
                fa.push(a as i64);
                fb.push(b as i64);
            }
        }
        let corner = |c: usize| index_tensor(t.mesh.faces.iter().map(|f| f[c] as i64).collect(), device);
        Deformer {
            k,
            vertices: v,
            rest: matrix(rest, v * k, 3, device),
            nodes: matrix(nodes, g.nodes.len(), 3, device),
            bind: index_tensor(g.vertex_nodes.iter().map(|&n| n as i64).collect(), device),
            weights: Tensor::from_data(TensorData::new(g.vertex_weights.clone(), [v, k, 1]), device),
            pair_i: index_tensor(pi, device),
            pair_j: index_tensor(pj, device),
            corners: [corner(0), corner(1), corner(2)],
            face_a: index_tensor(fa, device),
            face_b: index_tensor(fb, device),
            node_count: g.nodes.len(),
            neighbours: g.neighbours.clone(),
        }
    }

    /// Deformed vertex positions `[V, 3]` for node rotations and translations `[N, 3]`.
    pub fn deform(&self, omega: Tensor<2>, translation: Tensor<2>) -> Tensor<2> {
        let vk = self.vertices * self.k;
        let r = rotations(omega).select(0, self.bind.clone()); // [Vk, 3, 3]
        let g = self.nodes.clone().select(0, self.bind.clone()); // [Vk, 3]
        let t = translation.select(0, self.bind.clone());
        // R (v - g) as a broadcast product and a row sum: much faster than
        // a batched matmul of tens of thousands of 3 x 3 matrices.
        let local = (self.rest.clone() - g.clone()).reshape([vk, 1, 3]);
        let moved = (r * local).sum_dim(2).reshape([vk, 3]) + g + t;
        (moved.reshape([self.vertices, self.k, 3]) * self.weights.clone()).sum_dim(1).reshape([self.vertices, 3])
    }

    /// As-rigid-as-possible energy of the graph: mean over neighbouring
    /// nodes of |R_i (g_j - g_i) + g_i + t_i - (g_j + t_j)|^2.
    pub fn arap(&self, omega: Tensor<2>, translation: Tensor<2>) -> Tensor<1> {
        let n = self.pair_i.dims()[0];
        let r = rotations(omega).select(0, self.pair_i.clone());
        let (gi, gj) = (self.nodes.clone().select(0, self.pair_i.clone()), self.nodes.clone().select(0, self.pair_j.clone()));
        let (ti, tj) = (translation.clone().select(0, self.pair_i.clone()), translation.select(0, self.pair_j.clone()));
        let predicted = r.matmul((gj.clone() - gi.clone()).reshape([n, 3, 1])).reshape([n, 3]) + gi + ti;
        (predicted - gj - tj).powf_scalar(2.0).sum_dim(1).mean()
    }

    /// Normal consistency: mean of 1 - cos(angle) between the normals of faces sharing an edge.
    pub fn normal_consistency(&self, vertices: Tensor<2>) -> Tensor<1> {
        let [a, b, c] = self.corners.clone().map(|idx| vertices.clone().select(0, idx));
        let n = cross(b - a.clone(), c - a);
        let n = n.clone() / (n.powf_scalar(2.0).sum_dim(1) + 1e-20).sqrt();
        let (na, nb) = (n.clone().select(0, self.face_a.clone()), n.select(0, self.face_b.clone()));
        (-(na * nb).sum_dim(1) + 1.0).mean()
    }
}
