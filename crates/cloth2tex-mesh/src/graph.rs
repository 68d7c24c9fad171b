//! Embedded deformation graph (Sumner et al. 2007): nodes are a geodesic
//! farthest-point sample of the vertices (one node per `decimation` vertices);
//! every vertex follows its k geodesically nearest nodes.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use glam::Vec3;
use serde::Serialize;

use crate::mesh::Mesh;

/// Default decimation factor (vertices per node), as in the paper.
pub const DEFAULT_DECIMATION: usize = 20;
/// Default number of nodes each vertex follows (the public code's k).
pub const DEFAULT_K: usize = 9;

/// A deformation graph bound to a mesh.
#[derive(Clone, Debug, Serialize)]
pub struct DeformationGraph {
    /// Mesh vertex index of each node.
    pub nodes: Vec<u32>,
    /// Rest position of each node.
    pub node_positions: Vec<Vec3>,
    /// Bindings per vertex.
    pub k: usize,
    /// `k` node indices per vertex, row-major (`vertex * k + j`).
    pub vertex_nodes: Vec<u32>,
    /// `k` weights per vertex, summing to 1 (padding slots weigh 0).
    pub vertex_weights: Vec<f32>,
    /// For each node, the nodes it shares a vertex with (its ARAP neighbourhood).
    pub neighbours: Vec<Vec<u32>>,
}

#[derive(PartialEq)]
struct Item(f32, u32, u32);
impl Eq for Item {}
impl Ord for Item {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then_with(|| (other.1, other.2).cmp(&(self.1, self.2)))
    }
}
impl PartialOrd for Item {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Edge-length-weighted adjacency of a mesh.
fn weighted_adjacency(mesh: &Mesh) -> Vec<Vec<(u32, f32)>> {
    mesh.vertex_neighbours()
        .into_iter()
        .enumerate()
        .map(|(i, list)| {
            let p = mesh.positions[i];
            list.into_iter().map(|j| (j, p.distance(mesh.positions[j as usize]))).collect()
        })
        .collect()
}

impl DeformationGraph {
    /// Builds the graph: `mesh.vertex_count() / decimation` nodes (at least 1),
    /// each vertex bound to its `k` nearest nodes.
    pub fn build(mesh: &Mesh, decimation: usize, k: usize) -> Self {
        let adj = weighted_adjacency(mesh);
        let n = mesh.vertex_count();
        let count = (n / decimation.max(1)).clamp(1, n.max(1));
        let nodes = farthest_points(&adj, count, mesh);
        let labels = k_nearest_sources(&adj, &nodes, k + 1);
        let mut vertex_nodes = Vec::with_capacity(n * k);
        let mut vertex_weights = Vec::with_capacity(n * k);
        let mut pairs = Vec::new();
        let node_pos: Vec<Vec3> = nodes.iter().map(|&v| mesh.positions[v as usize]).collect();
        for (v, list) in labels.iter().enumerate() {
            // A vertex no node reaches over edges (a stray vertex) follows the
            // nearest node in space.
            let fallback;
            let list = if list.is_empty() {
                let p = mesh.positions[v];
                let near = (0..node_pos.len())
                    .min_by(|&a, &b| node_pos[a].distance(p).total_cmp(&node_pos[b].distance(p)))
                    .unwrap_or(0);
                fallback = vec![(node_pos[near].distance(p), near as u32)];
                &fallback
            } else {
                list
            };
            // Sumner's weights (1 - d / d_max)^2, d_max = distance to the (k+1)-th node.
            let d_max = if list.len() > k { list[k].0 } else { list.last().map_or(1.0, |l| l.0) * 1.5 + 1e-6 };
            let mut w: Vec<f32> = list.iter().take(k).map(|(d, _)| (1.0 - d / d_max.max(1e-9)).max(1e-4).powi(2)).collect();
            let total: f32 = w.iter().sum();
            w.iter_mut().for_each(|x| *x /= total);
            let bound: Vec<u32> = list.iter().take(k).map(|(_, node)| *node).collect();
            for a in 0..bound.len() {
                for b in a + 1..bound.len() {
                    pairs.push((bound[a].min(bound[b]), bound[a].max(bound[b])));
                }
            }
            for j in 0..k {
                vertex_nodes.push(*bound.get(j).unwrap_or(&bound[0]));
                vertex_weights.push(*w.get(j).unwrap_or(&0.0));
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        let mut neighbours = vec![Vec::new(); nodes.len()];
        for (a, b) in pairs {
            neighbours[a as usize].push(b);
            neighbours[b as usize].push(a);
        }
        DeformationGraph { nodes, node_positions: node_pos, k, vertex_nodes, vertex_weights, neighbours }
    }

    /// The `(node, weight)` bindings of vertex `v`.
    pub fn bindings(&self, v: usize) -> impl Iterator<Item = (u32, f32)> + '_ {
        let r = v * self.k..(v + 1) * self.k;
        self.vertex_nodes[r.clone()].iter().copied().zip(self.vertex_weights[r].iter().copied())
    }
}

/// Geodesic farthest-point sampling, starting at the vertex nearest the centroid.
fn farthest_points(adj: &[Vec<(u32, f32)>], count: usize, mesh: &Mesh) -> Vec<u32> {
    let n = adj.len();
    let centroid = mesh.positions.iter().copied().sum::<Vec3>() / n.max(1) as f32;
    let first = (0..n)
        .min_by(|&a, &b| {
            mesh.positions[a].distance(centroid).total_cmp(&mesh.positions[b].distance(centroid))
        })
        .unwrap_or(0);
    let mut dist = vec![f32::INFINITY; n];
    let mut nodes = Vec::with_capacity(count);
    let mut next = first;
    let mut heap = BinaryHeap::new();
    while nodes.len() < count {
        nodes.push(next as u32);
        dist[next] = 0.0;
        heap.push(Item(0.0, next as u32, 0));
        while let Some(Item(d, v, _)) = heap.pop() {
            if d > dist[v as usize] {
                continue;
            }
            for &(u, w) in &adj[v as usize] {
                let nd = d + w;
                if nd < dist[u as usize] {
                    dist[u as usize] = nd;
                    heap.push(Item(nd, u, 0));
                }
            }
        }
        next = (0..n).max_by(|&a, &b| dist[a].total_cmp(&dist[b]).then(b.cmp(&a))).unwrap_or(0);
        if dist[next] == 0.0 {
            break;
        }
    }
    nodes
}

/// For every vertex, its `k` nearest sources by geodesic distance, nearest first.
fn k_nearest_sources(adj: &[Vec<(u32, f32)>], sources: &[u32], k: usize) -> Vec<Vec<(f32, u32)>> {
    let mut labels: Vec<Vec<(f32, u32)>> = vec![Vec::new(); adj.len()];
    let mut heap: BinaryHeap<Item> =
        sources.iter().enumerate().map(|(s, &v)| Item(0.0, v, s as u32)).collect();
    while let Some(Item(d, v, s)) = heap.pop() {
        let list = &mut labels[v as usize];
        if list.len() >= k || list.iter().any(|&(_, t)| t == s) {
            continue;
        }
        list.push((d, s));
        for &(u, w) in &adj[v as usize] {
            let l = &labels[u as usize];
            if l.len() < k && !l.iter().any(|&(_, t)| t == s) {
                heap.push(Item(d + w, u, s));
            }
        }
    }
    labels
}
