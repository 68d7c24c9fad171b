//! Point, segment and triangle geometry the simulation and its checks share.

use glam::Vec3;

/// The point of triangle `(a, b, c)` closest to `p`, with its barycentric weights.
pub fn closest_on_triangle(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> (Vec3, [f32; 3]) {
    // Ericson, Real-Time Collision Detection, 5.1.5: Voronoi regions in turn.
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, [1.0, 0.0, 0.0]);
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (b, [0.0, 1.0, 0.0]);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (a + ab * v, [1.0 - v, v, 0.0]);
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (c, [0.0, 0.0, 1.0]);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (a + ac * w, [1.0 - w, 0.0, w]);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + (c - b) * w, [0.0, 1.0 - w, w]);
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    (a + ab * v + ac * w, [1.0 - v - w, v, w])
}

/// Whether the segment `p -> q` passes through the triangle `(a, b, c)`
/// (touching counts as not passing through).
pub fn segment_crosses_triangle(p: Vec3, q: Vec3, a: Vec3, b: Vec3, c: Vec3) -> bool {
    let n = (b - a).cross(c - a);
    let (dp, dq) = ((p - a).dot(n), (q - a).dot(n));
    if dp * dq >= 0.0 || n.length_squared() < 1e-20 {
        return false;
    }
    let x = p + (q - p) * (dp / (dp - dq));
    let inside = |u: Vec3, v: Vec3| (v - u).cross(x - u).dot(n) > 0.0;
    inside(a, b) && inside(b, c) && inside(c, a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_closest_point_agrees_with_a_dense_search() {
        let (a, b, c) = (Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.2, 0.0), Vec3::new(0.3, 1.0, 0.4));
        for i in 0..200 {
            let t = i as f32 * 0.37;
            let p = Vec3::new(t.sin() * 1.5, (t * 1.3).cos() * 1.5, (t * 0.7).sin());
            let (q, w) = closest_on_triangle(p, a, b, c);
            assert!((a * w[0] + b * w[1] + c * w[2] - q).length() < 1e-5);
            let mut best = f32::INFINITY;
            for u in 0..=100 {
                for v in 0..=(100 - u) {
                    let (u, v) = (u as f32 / 100.0, v as f32 / 100.0);
                    best = best.min((a + (b - a) * u + (c - a) * v - p).length());
                }
            }
            let d = (q - p).length();
            assert!(d <= best + 1e-5 && d > best - 0.02, "{d} vs {best}");
        }
    }

    #[test]
    fn a_segment_through_a_triangle_crosses_it_and_one_beside_does_not() {
        let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
        assert!(segment_crosses_triangle(Vec3::new(0.2, 0.2, -1.0), Vec3::new(0.2, 0.2, 1.0), a, b, c));
        assert!(!segment_crosses_triangle(Vec3::new(0.8, 0.8, -1.0), Vec3::new(0.8, 0.8, 1.0), a, b, c));
        assert!(!segment_crosses_triangle(Vec3::new(0.2, 0.2, 0.1), Vec3::new(0.2, 0.2, 1.0), a, b, c));
    }
}
