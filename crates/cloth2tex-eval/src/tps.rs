//! Thin-plate splines in the plane: the smooth map that takes control points
//! exactly (or, with regularisation, nearly) onto their targets with the
//! least bending energy.

use glam::DVec2;

/// A fitted 2D thin-plate spline `f(p) = a + A p + sum_i w_i U(|p - c_i|)`,
/// `U(r) = r^2 ln r^2`.
#[derive(Clone, Debug)]
pub struct Tps {
    centres: Vec<DVec2>,
    weights: Vec<DVec2>,
    affine: [DVec2; 3],
}

fn kernel(r2: f64) -> f64 {
    if r2 <= 1e-300 { 0.0 } else { r2 * r2.ln() }
}

/// Solves the square system `m x = b` (row-major, `n` unknowns, two
/// right-hand sides) by Gaussian elimination with partial pivoting.
fn solve(mut m: Vec<f64>, mut b: Vec<DVec2>, n: usize) -> Option<Vec<DVec2>> {
    for col in 0..n {
        let pivot = (col..n).max_by(|&i, &j| m[i * n + col].abs().total_cmp(&m[j * n + col].abs()))?;
        if m[pivot * n + col].abs() < 1e-12 {
            return None;
        }
        for k in 0..n {
            m.swap(col * n + k, pivot * n + k);
        }
        b.swap(col, pivot);
        for row in col + 1..n {
            let f = m[row * n + col] / m[col * n + col];
            for k in col..n {
                m[row * n + k] -= f * m[col * n + k];
            }
            let bc = b[col];
            b[row] -= bc * f;
        }
    }
    let mut x = vec![DVec2::ZERO; n];
    for row in (0..n).rev() {
        let mut acc = b[row];
        for k in row + 1..n {
            acc -= x[k] * m[row * n + k];
        }
        x[row] = acc / m[row * n + row];
    }
    Some(x)
}

impl Tps {
    /// Fits the spline taking `from[i]` to `to[i]`; `smoothing` >= 0 trades
    /// exactness for less bending. `None` with fewer than 3 points or when
    /// the points are collinear.
    pub fn fit(from: &[DVec2], to: &[DVec2], smoothing: f64) -> Option<Self> {
        let n = from.len();
        if n < 3 || n != to.len() {
            return None;
        }
        let size = n + 3;
        let mut m = vec![0.0; size * size];
        for i in 0..n {
            for j in 0..n {
                m[i * size + j] = kernel(from[i].distance_squared(from[j])) + if i == j { smoothing } else { 0.0 };
            }
            let p = [1.0, from[i].x, from[i].y];
            for k in 0..3 {
                m[i * size + n + k] = p[k];
                m[(n + k) * size + i] = p[k];
            }
        }
        let mut b = to.to_vec();
        b.extend([DVec2::ZERO; 3]);
        let x = solve(m, b, size)?;
        Some(Tps { centres: from.to_vec(), weights: x[..n].to_vec(), affine: [x[n], x[n + 1], x[n + 2]] })
    }

    /// The spline at `p`.
    pub fn apply(&self, p: DVec2) -> DVec2 {
        let mut out = self.affine[0] + self.affine[1] * p.x + self.affine[2] * p.y;
        for (c, w) in self.centres.iter().zip(&self.weights) {
            out += *w * kernel(p.distance_squared(*c));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_its_control_points_and_keeps_affine_maps() {
        let from: Vec<DVec2> = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0), (0.4, 0.6)].iter().map(|&(x, y)| DVec2::new(x, y)).collect();
        let affine = |p: DVec2| DVec2::new(2.0 * p.x - 0.5 * p.y + 3.0, 0.25 * p.x + p.y - 1.0);
        let to: Vec<DVec2> = from.iter().map(|&p| affine(p)).collect();
        let tps = Tps::fit(&from, &to, 0.0).unwrap();
        // An affine map is reproduced everywhere, not only at the points.
        for q in [DVec2::new(0.3, 0.9), DVec2::new(-1.0, 2.0)] {
            assert!(tps.apply(q).distance(affine(q)) < 1e-9);
        }
        let bent: Vec<DVec2> = to.iter().enumerate().map(|(i, &p)| if i == 4 { p + DVec2::new(0.2, -0.1) } else { p }).collect();
        let tps = Tps::fit(&from, &bent, 0.0).unwrap();
        for (f, t) in from.iter().zip(&bent) {
            assert!(tps.apply(*f).distance(*t) < 1e-9);
        }
    }

    #[test]
    fn collinear_points_are_refused() {
        let from: Vec<DVec2> = (0..4).map(|i| DVec2::new(i as f64, 2.0 * i as f64)).collect();
        assert!(Tps::fit(&from, &from, 0.0).is_none());
    }
}
