//! Connected regions of a graph (farthest-point seeds by hop distance, each
//! node joining its nearest seed): the groups that share one step scale in
//! silhouette matching.

use std::collections::VecDeque;

/// Hop distance from the nearest of `seeds` and that seed's index, per node
/// (`usize::MAX` and 0 where no seed reaches).
fn nearest(neighbours: &[Vec<u32>], seeds: &[usize]) -> Vec<(usize, usize)> {
    let mut best = vec![(usize::MAX, 0); neighbours.len()];
    let mut queue = VecDeque::new();
    for (s, &node) in seeds.iter().enumerate() {
        best[node] = (0, s);
        queue.push_back(node);
    }
    while let Some(i) = queue.pop_front() {
        let (d, s) = best[i];
        for &j in &neighbours[i] {
            let j = j as usize;
            if best[j].0 == usize::MAX {
                best[j] = (d + 1, s);
                queue.push_back(j);
            }
        }
    }
    best
}

/// Splits the nodes of a graph (`neighbours[i]`: the nodes next to `i`)
/// into at most `k` regions of nearby nodes, as lists of node indices.
pub fn regions(neighbours: &[Vec<u32>], k: usize) -> Vec<Vec<usize>> {
    let n = neighbours.len();
    if n == 0 {
        return Vec::new();
    }
    let mut seeds = vec![0];
    while seeds.len() < k.min(n) {
        let dist = nearest(neighbours, &seeds);
        // The node farthest from every seed (an unreachable one first).
        let (far, &(d, _)) = dist.iter().enumerate().max_by_key(|(i, (d, _))| (*d, std::cmp::Reverse(*i))).expect("nodes");
        if d == 0 {
            break;
        }
        seeds.push(far);
    }
    let mut out = vec![Vec::new(); seeds.len()];
    for (i, (_, s)) in nearest(neighbours, &seeds).into_iter().enumerate() {
        out[s].push(i);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(n: usize) -> Vec<Vec<u32>> {
        (0..n).map(|i| [i.wrapping_sub(1), i + 1].into_iter().filter(|&j| j < n).map(|j| j as u32).collect()).collect()
    }

    #[test]
    fn a_path_splits_into_contiguous_pieces_covering_every_node() {
        let r = regions(&path(9), 3);
        assert_eq!(r.len(), 3);
        let mut all: Vec<usize> = r.iter().flatten().copied().collect();
        all.sort();
        assert_eq!(all, (0..9).collect::<Vec<_>>());
        for piece in &r {
            assert!(piece.windows(2).all(|w| w[1] == w[0] + 1), "contiguous: {r:?}");
        }
        // Seeds 0, 8, then 4 (ties go to the seed reached first): three pieces of three.
        assert_eq!(r, vec![vec![0, 1, 2], vec![6, 7, 8], vec![3, 4, 5]]);
    }

    #[test]
    fn one_region_is_everything_and_k_above_n_stops_at_n() {
        assert_eq!(regions(&path(4), 1), vec![vec![0, 1, 2, 3]]);
        assert_eq!(regions(&path(3), 10).len(), 3);
        assert!(regions(&[], 4).is_empty());
    }
}
