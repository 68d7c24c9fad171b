//! Inflation: gives a flat panel its 3D volume. Solves the Poisson equation
//! `-Laplace(u) = 1` on the panel with `u = 0` on sewn seams (openings are
//! free), then lifts each vertex by `z = k * (sqrt(2u + a^2) - a)`.
//! For a strip of width w this is an elliptic cross-section with half-depth
//! k * w / 2 (a = 0); `a` softens the slope where the panels meet.

use glam::Vec2;

/// Cotangent-Laplacian Poisson solve with Dirichlet zeros at `pinned`.
/// Returns `u` per vertex (square metres).
pub fn poisson_height(points: &[Vec2], triangles: &[[u32; 3]], pinned: &[bool]) -> Vec<f32> {
    let n = points.len();
    // Symmetric stiffness matrix as adjacency lists (i -> (j, w)), diagonal apart.
    let mut off: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
    let mut diag = vec![0f64; n];
    let mut mass = vec![0f64; n];
    for t in triangles {
        let idx = t.map(|i| i as usize);
        let p = idx.map(|i| points[i].as_dvec2());
        let area = 0.5 * (p[1] - p[0]).perp_dot(p[2] - p[0]).abs();
        for k in 0..3 {
            let (i, j, o) = (idx[(k + 1) % 3], idx[(k + 2) % 3], k);
            let (e1, e2) = (p[(o + 1) % 3] - p[o], p[(o + 2) % 3] - p[o]);
            let cot = e1.dot(e2) / e1.perp_dot(e2).abs().max(1e-18);
            let w = 0.5 * cot;
            off[i].push((j, w));
            off[j].push((i, w));
            diag[i] += w;
            diag[j] += w;
            mass[idx[k]] += area / 3.0;
        }
    }
    let apply = |x: &[f64], out: &mut [f64]| {
        for i in 0..n {
            out[i] = if pinned[i] {
                x[i]
            } else {
                diag[i] * x[i] - off[i].iter().filter(|(j, _)| !pinned[*j]).map(|(j, w)| w * x[*j]).sum::<f64>()
            };
        }
    };
    let b: Vec<f64> = (0..n).map(|i| if pinned[i] { 0.0 } else { mass[i] }).collect();
    conjugate_gradient(apply, &b, 2000, 1e-7).into_iter().map(|v| v.max(0.0) as f32).collect()
}

fn conjugate_gradient(apply: impl Fn(&[f64], &mut [f64]), b: &[f64], iters: usize, tol: f64) -> Vec<f64> {
    let n = b.len();
    let mut x = vec![0f64; n];
    let mut r = b.to_vec();
    let mut p = r.clone();
    let mut ap = vec![0f64; n];
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let mut rr = dot(&r, &r);
    let stop = tol * tol * rr.max(1e-300);
    for _ in 0..iters {
        if rr <= stop {
            break;
        }
        apply(&p, &mut ap);
        let alpha = rr / dot(&p, &ap).max(1e-300);
        for i in 0..n {
            x[i] += alpha * p[i];
            r[i] -= alpha * ap[i];
        }
        let rr_new = dot(&r, &r);
        let beta = rr_new / rr;
        rr = rr_new;
        for i in 0..n {
            p[i] = r[i] + beta * p[i];
        }
    }
    x
}

/// Lift of a vertex with Poisson value `u`: depth factor `k`, softness `a` (m).
pub fn lift(u: f32, k: f32, a: f32) -> f32 {
    k * ((2.0 * u + a * a).sqrt() - a)
}
