//! Axis-angle rotations (Rodrigues' formula) with their derivatives, for the
//! deformation graph's hand-written gradients.

use glam::{Mat3, Vec3};

/// The skew-symmetric matrix `[w]x` with `[w]x v = w x v`.
fn skew(w: Vec3) -> Mat3 {
    Mat3::from_cols(Vec3::new(0.0, w.z, -w.y), Vec3::new(-w.z, 0.0, w.x), Vec3::new(w.y, -w.x, 0.0))
}

/// Below this angle (radians) the coefficients of Rodrigues' formula are
/// read off their Taylor series, which are exact to f32 there (above it,
/// they are computed in f64: their numerators cancel).
const SMALL: f64 = 1e-2;

/// A rotation and its derivatives with respect to the three components of
/// its axis-angle vector.
#[derive(Clone, Copy, Debug)]
pub struct Rotation {
    /// The rotation matrix.
    pub matrix: Mat3,
    /// `d matrix / d omega_k` for k = 0, 1, 2.
    pub derivatives: [Mat3; 3],
}

impl Rotation {
    /// `R = I + a [w]x + b [w]x^2` with `a = sin t / t`, `b = (1 - cos t) / t^2`
    /// and `t = |w|`, and its derivatives (exact at and near `w = 0`).
    pub fn new(omega: Vec3) -> Self {
        let t2 = omega.as_dvec3().length_squared();
        let t = t2.sqrt();
        // a, b and (da/dt) / t, (db/dt) / t.
        let (a, b, da, db) = if t < SMALL {
            (1.0 - t2 / 6.0, 0.5 - t2 / 24.0, -1.0 / 3.0 + t2 / 30.0, -1.0 / 12.0 + t2 / 180.0)
        } else {
            let (s, c) = t.sin_cos();
            (s / t, (1.0 - c) / t2, (t * c - s) / (t2 * t), (t * s - 2.0 * (1.0 - c)) / (t2 * t2))
        };
        let (a, b, da, db) = (a as f32, b as f32, da as f32, db as f32);
        let k = skew(omega);
        let k2 = k * k;
        let matrix = Mat3::IDENTITY + k * a + k2 * b;
        let derivatives = [Vec3::X, Vec3::Y, Vec3::Z].map(|e| {
            let ke = skew(e);
            let w = omega.dot(e);
            ke * a + (ke * k + k * ke) * b + k * (da * w) + k2 * (db * w)
        });
        Rotation { matrix, derivatives }
    }

    /// The gradient with respect to the axis-angle vector from the gradient
    /// `g` with respect to the matrix's entries.
    pub fn backward(&self, g: &Mat3) -> Vec3 {
        let dot = |m: &Mat3| m.x_axis.dot(g.x_axis) + m.y_axis.dot(g.y_axis) + m.z_axis.dot(g.z_axis);
        Vec3::new(dot(&self.derivatives[0]), dot(&self.derivatives[1]), dot(&self.derivatives[2]))
    }
}
