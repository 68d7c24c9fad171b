//! The CPU kernels behind the differentiable ops: plain Rust on slices,
//! shared by every CPU backend (one host path for Flex and NdArray).
//!
//! Vertex positions are in pixel units after the camera transform:
//! `(x, y, depth)` per vertex, pixel centres at half-integers, smaller depth
//! nearer. Faces index vertices. Background pixels have face id -1.

use glam::{Vec2, Vec3};
use rayon::prelude::*;

/// Marks a pixel that no face covers.
pub const BACKGROUND: i64 = -1;

fn cross(u: Vec2, v: Vec2) -> f32 {
    u.perp_dot(v)
}

/// Per pixel, the visible face (or `BACKGROUND`) and its depth (+inf where none).
pub fn raster_hard(pix: &[Vec3], faces: &[[u32; 3]], h: usize, w: usize) -> (Vec<i64>, Vec<f32>) {
    let mut depth = vec![f32::INFINITY; h * w];
    let mut face = vec![BACKGROUND; h * w];
    for (f, t) in faces.iter().enumerate() {
        let [a, b, c] = t.map(|i| pix[i as usize]);
        let area = cross((b - a).truncate(), (c - a).truncate());
        if area.abs() < 1e-12 || !area.is_finite() {
            continue;
        }
        let (lo, hi) = (a.min(b).min(c), a.max(b).max(c));
        let x0 = (lo.x - 0.5).ceil().max(0.0) as i64;
        let y0 = (lo.y - 0.5).ceil().max(0.0) as i64;
        let x1 = ((hi.x - 0.5).floor() as i64).min(w as i64 - 1);
        let y1 = ((hi.y - 0.5).floor() as i64).min(h as i64 - 1);
        for y in y0..=y1 {
            for x in x0..=x1 {
                let q = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                let w0 = cross(b.truncate() - q, c.truncate() - q) / area;
                let w1 = cross(c.truncate() - q, a.truncate() - q) / area;
                let w2 = 1.0 - w0 - w1;
                if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                    continue;
                }
                let z = w0 * a.z + w1 * b.z + w2 * c.z;
                let i = y as usize * w + x as usize;
                if z < depth[i] {
                    depth[i] = z;
                    face[i] = f as i64;
                }
            }
        }
    }
    (face, depth)
}

/// Edge functions of pixel centre `q` in triangle `(a, b, c)` and their sum.
fn edges(q: Vec2, a: Vec2, b: Vec2, c: Vec2) -> ([f32; 3], f32) {
    let e = [cross(b - q, c - q), cross(c - q, a - q), cross(a - q, b - q)];
    (e, e[0] + e[1] + e[2])
}

fn centre(i: usize, w: usize) -> Vec2 {
    Vec2::new((i % w) as f32 + 0.5, (i / w) as f32 + 0.5)
}

fn corners(pix: &[Vec3], face: [u32; 3]) -> [Vec2; 3] {
    face.map(|i| pix[i as usize].truncate())
}

/// Barycentric coordinates (3 per pixel) of each covered pixel centre.
pub fn bary_forward(pix: &[Vec3], faces: &[[u32; 3]], face_ids: &[i64], w: usize) -> Vec<f32> {
    let mut out = vec![0f32; face_ids.len() * 3];
    for (i, &f) in face_ids.iter().enumerate() {
        if f < 0 {
            continue;
        }
        let [a, b, c] = corners(pix, faces[f as usize]);
        let (e, area) = edges(centre(i, w), a, b, c);
        for k in 0..3 {
            out[3 * i + k] = e[k] / area;
        }
    }
    out
}

/// Gradient of `bary_forward` with respect to the vertex positions (x, y;
/// depth gets none), given the gradient of its output.
pub fn bary_backward(pix: &[Vec3], faces: &[[u32; 3]], face_ids: &[i64], w: usize, grad: &[f32]) -> Vec<f32> {
    let mut out = vec![0f32; pix.len() * 3];
    // d cross(u, v) / du = (v.y, -v.x); / dv = (-u.y, u.x).
    let du = |v: Vec2| Vec2::new(v.y, -v.x);
    let dv = |u: Vec2| Vec2::new(-u.y, u.x);
    for (i, &f) in face_ids.iter().enumerate() {
        if f < 0 {
            continue;
        }
        let g = [grad[3 * i], grad[3 * i + 1], grad[3 * i + 2]];
        if g == [0.0; 3] {
            continue;
        }
        let t = faces[f as usize];
        let [a, b, c] = corners(pix, t);
        let q = centre(i, w);
        let (e, area) = edges(q, a, b, c);
        let (qa, qb, qc) = (a - q, b - q, c - q);
        // dE_k / d(a, b, c).
        let de = [
            [Vec2::ZERO, du(qc), dv(qb)],
            [dv(qc), Vec2::ZERO, du(qa)],
            [du(qb), dv(qa), Vec2::ZERO],
        ];
        let darea: [Vec2; 3] = std::array::from_fn(|v| de[0][v] + de[1][v] + de[2][v]);
        for v in 0..3 {
            let mut acc = Vec2::ZERO;
            for k in 0..3 {
                acc += g[k] * (de[k][v] * area - darea[v] * e[k]) / (area * area);
            }
            let o = 3 * t[v] as usize;
            out[o] += acc.x;
            out[o + 1] += acc.y;
        }
    }
    out
}

/// Per-pixel attributes: `attr` is `[A, C]`, `attr_faces` indexes it per face corner.
pub fn interpolate_forward(attr: &[f32], c: usize, attr_faces: &[[u32; 3]], face_ids: &[i64], bary: &[f32]) -> Vec<f32> {
    let mut out = vec![0f32; face_ids.len() * c];
    for (i, &f) in face_ids.iter().enumerate() {
        if f < 0 {
            continue;
        }
        let t = attr_faces[f as usize];
        for k in 0..3 {
            let (b, base) = (bary[3 * i + k], t[k] as usize * c);
            for ch in 0..c {
                out[i * c + ch] += b * attr[base + ch];
            }
        }
    }
    out
}

/// Gradients of `interpolate_forward` for the attributes and the barycentrics.
pub fn interpolate_backward(
    attr: &[f32],
    c: usize,
    attr_faces: &[[u32; 3]],
    face_ids: &[i64],
    bary: &[f32],
    grad: &[f32],
) -> (Vec<f32>, Vec<f32>) {
    let mut g_attr = vec![0f32; attr.len()];
    let mut g_bary = vec![0f32; bary.len()];
    for (i, &f) in face_ids.iter().enumerate() {
        if f < 0 {
            continue;
        }
        let t = attr_faces[f as usize];
        for k in 0..3 {
            let (b, base) = (bary[3 * i + k], t[k] as usize * c);
            let mut dot = 0.0;
            for ch in 0..c {
                let g = grad[i * c + ch];
                g_attr[base + ch] += b * g;
                dot += attr[base + ch] * g;
            }
            g_bary[3 * i + k] = dot;
        }
    }
    (g_attr, g_bary)
}

/// The four texels and weights of a bilinear lookup at `uv` (v up, texel
/// centres at half-integers, clamped at the borders), plus the derivatives
/// of the interpolation fractions with respect to u and v (0 where clamped).
#[derive(Clone, Copy, Debug)]
pub struct Bilinear {
    /// Texel indices (row-major): (x0,y0), (x1,y0), (x0,y1), (x1,y1).
    pub texels: [usize; 4],
    /// Horizontal and vertical fractions.
    pub frac: Vec2,
    /// d frac.x / du and d frac.y / dv.
    pub dfrac: Vec2,
}

impl Bilinear {
    /// The lookup at `uv` in a `tw` x `th` texture.
    pub fn at(uv: Vec2, tw: usize, th: usize) -> Self {
        let axis = |t: f32, n: usize, scale: f32| {
            let raw = t * n as f32 - 0.5;
            let inside = raw > 0.0 && raw < (n - 1) as f32;
            let x = raw.clamp(0.0, (n - 1) as f32);
            let i0 = (x.floor() as usize).min(n.saturating_sub(2));
            let i1 = (i0 + 1).min(n - 1);
            (i0, i1, x - i0 as f32, if inside { scale * n as f32 } else { 0.0 })
        };
        let (x0, x1, fx, dx) = axis(uv.x, tw, 1.0);
        let (y0, y1, fy, dy) = axis(1.0 - uv.y, th, -1.0);
        Bilinear {
            texels: [y0 * tw + x0, y0 * tw + x1, y1 * tw + x0, y1 * tw + x1],
            frac: Vec2::new(fx, fy),
            dfrac: Vec2::new(dx, dy),
        }
    }

    /// Weights of the four texels.
    pub fn weights(&self) -> [f32; 4] {
        let Vec2 { x: fx, y: fy } = self.frac;
        [(1.0 - fx) * (1.0 - fy), fx * (1.0 - fy), (1.0 - fx) * fy, fx * fy]
    }
}

/// Bilinear sampling of `tex` (`[th, tw, c]`) at `uv` (`[n, 2]`) -> `[n, c]`.
pub fn texture_forward(tex: &[f32], tw: usize, th: usize, c: usize, uv: &[f32]) -> Vec<f32> {
    let n = uv.len() / 2;
    let mut out = vec![0f32; n * c];
    for i in 0..n {
        let s = Bilinear::at(Vec2::new(uv[2 * i], uv[2 * i + 1]), tw, th);
        for (t, wgt) in s.texels.iter().zip(s.weights()) {
            for ch in 0..c {
                out[i * c + ch] += wgt * tex[t * c + ch];
            }
        }
    }
    out
}

/// Gradients of `texture_forward` for the texture and the UVs.
pub fn texture_backward(tex: &[f32], tw: usize, th: usize, c: usize, uv: &[f32], grad: &[f32]) -> (Vec<f32>, Vec<f32>) {
    let n = uv.len() / 2;
    let mut g_tex = vec![0f32; tex.len()];
    let mut g_uv = vec![0f32; uv.len()];
    for i in 0..n {
        let s = Bilinear::at(Vec2::new(uv[2 * i], uv[2 * i + 1]), tw, th);
        let [t00, t10, t01, t11] = s.texels;
        let Vec2 { x: fx, y: fy } = s.frac;
        let (mut du, mut dv) = (0.0, 0.0);
        for ch in 0..c {
            let g = grad[i * c + ch];
            for (t, wgt) in s.texels.iter().zip(s.weights()) {
                g_tex[t * c + ch] += wgt * g;
            }
            let v = |t: usize| tex[t * c + ch];
            du += g * ((1.0 - fy) * (v(t10) - v(t00)) + fy * (v(t11) - v(t01)));
            dv += g * ((1.0 - fx) * (v(t01) - v(t00)) + fx * (v(t11) - v(t10)));
        }
        g_uv[2 * i] = du * s.dfrac.x;
        g_uv[2 * i + 1] = dv * s.dfrac.y;
    }
    (g_tex, g_uv)
}

/// SoftRas probability that a face covers a pixel: `D = sigmoid(s * d^2 / sigma)`
/// with `d` the distance to the triangle's border and `s` +1 inside, -1 outside.
/// Faces farther than this many `sqrt(sigma)` from a pixel are skipped (D < 1e-4).
pub fn soft_cutoff(sigma: f32) -> f32 {
    (sigma * (1.0f32 / 1e-4 - 1.0).ln()).sqrt()
}

/// The smallest `1 - D` used, so that logs and divisions stay finite.
const MIN_OPEN: f32 = 1e-6;

/// Signed squared distance of `q` to a triangle's border and the closest
/// border point's edge: (s * d^2, edge k, position t along it).
fn signed_distance(q: Vec2, tri: [Vec2; 3]) -> (f32, usize, f32) {
    let (e, area) = edges(q, tri[0], tri[1], tri[2]);
    let inside = e.iter().all(|&x| x * area.signum() >= 0.0);
    let mut best = (f32::INFINITY, 0, 0.0);
    for k in 0..3 {
        let (p0, p1) = (tri[k], tri[(k + 1) % 3]);
        let d = p1 - p0;
        let t = ((q - p0).dot(d) / d.length_squared().max(1e-20)).clamp(0.0, 1.0);
        let dist2 = (q - (p0 + d * t)).length_squared();
        if dist2 < best.0 {
            best = (dist2, k, t);
        }
    }
    (if inside { best.0 } else { -best.0 }, best.1, best.2)
}

fn sigmoid(x: f32) -> f32 {
    1.0 / (1.0 + (-x).exp())
}

/// Pixel box `[x0, x1] x [y0, y1]` within `r` of a triangle, clipped to the image.
fn pixel_box(tri: [Vec2; 3], r: f32, h: usize, w: usize) -> Option<(usize, usize, usize, usize)> {
    let lo = tri[0].min(tri[1]).min(tri[2]) - Vec2::splat(r);
    let hi = tri[0].max(tri[1]).max(tri[2]) + Vec2::splat(r);
    if !(lo.is_finite() && hi.is_finite()) || hi.x < 0.0 || hi.y < 0.0 || lo.x > w as f32 || lo.y > h as f32 {
        return None;
    }
    let x0 = (lo.x - 0.5).ceil().max(0.0) as usize;
    let y0 = (lo.y - 0.5).ceil().max(0.0) as usize;
    let x1 = ((hi.x - 0.5).floor().max(0.0) as usize).min(w - 1);
    let y1 = ((hi.y - 0.5).floor().max(0.0) as usize).min(h - 1);
    (x0 <= x1 && y0 <= y1).then_some((x0, x1, y0, y1))
}

/// Calls `visit(pixel index, signed d^2, edge, t)` for every pixel within
/// the cut-off of face `tri`.
fn for_near_pixels(tri: [Vec2; 3], sigma: f32, h: usize, w: usize, mut visit: impl FnMut(usize, f32, usize, f32)) {
    let r = soft_cutoff(sigma);
    let Some((x0, x1, y0, y1)) = pixel_box(tri, r, h, w) else { return };
    let r2 = r * r;
    for y in y0..=y1 {
        for x in x0..=x1 {
            let q = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let (sd, k, t) = signed_distance(q, tri);
            if sd > -r2 {
                visit(y * w + x, sd, k, t);
            }
        }
    }
}

/// Soft silhouette `A = 1 - prod_f (1 - D_f)` per pixel. Work is face-major:
/// each face visits only the pixels within its cut-off box (the finest
/// binning there is), and the product is accumulated as a sum of logs, so
/// faces split across threads without ordering effects.
pub fn soft_silhouette_forward(pix: &[Vec3], faces: &[[u32; 3]], h: usize, w: usize, sigma: f32) -> Vec<f32> {
    let chunk = faces.len().div_ceil(rayon::current_num_threads().max(1) * 4).max(1);
    let log_open = faces
        .par_chunks(chunk)
        .fold(
            || vec![0f32; h * w],
            |mut acc, part| {
                for t in part {
                    for_near_pixels(corners(pix, *t), sigma, h, w, |i, sd, _, _| {
                        acc[i] += (1.0 - sigmoid(sd / sigma)).max(MIN_OPEN).ln();
                    });
                }
                acc
            },
        )
        .reduce(
            || vec![0f32; h * w],
            |mut a, b| {
                a.iter_mut().zip(b).for_each(|(x, y)| *x += y);
                a
            },
        );
    log_open.into_iter().map(|l| 1.0 - l.exp()).collect()
}

/// Gradient of `soft_silhouette_forward` for the vertex positions, from the
/// forward output `alpha` (`1 - alpha` is the product of all `1 - D`).
pub fn soft_silhouette_backward(
    pix: &[Vec3],
    faces: &[[u32; 3]],
    h: usize,
    w: usize,
    sigma: f32,
    alpha: &[f32],
    grad: &[f32],
) -> Vec<f32> {
    let per_face: Vec<[Vec2; 3]> = faces
        .par_iter()
        .map(|t| {
            let tri = corners(pix, *t);
            let mut g = [Vec2::ZERO; 3];
            for_near_pixels(tri, sigma, h, w, |i, sd, k, s| {
                if grad[i] == 0.0 {
                    return;
                }
                let d = sigmoid(sd / sigma);
                let open = 1.0 - d;
                if open < MIN_OPEN {
                    return;
                }
                // dA/dD = prod of the others = (1 - A) / (1 - D); dD/d(sd) = D (1 - D) / sigma.
                let dsd = grad[i] * (1.0 - alpha[i]) / open * d * open / sigma;
                // sd = sign * |q - c|^2 with c on edge k at s: d|q-c|^2/dp0 = -2 (q-c)(1-s), /dp1 = -2 (q-c) s.
                let q = centre(i, w);
                let (p0, p1) = (tri[k], tri[(k + 1) % 3]);
                let diff = q - (p0 + (p1 - p0) * s);
                let sign = if sd >= 0.0 { 1.0 } else { -1.0 };
                g[k] += -2.0 * sign * dsd * (1.0 - s) * diff;
                g[(k + 1) % 3] += -2.0 * sign * dsd * s * diff;
            });
            g
        })
        .collect();
    let mut out = vec![0f32; pix.len() * 3];
    for (t, g) in faces.iter().zip(per_face) {
        for k in 0..3 {
            out[3 * t[k] as usize] += g[k].x;
            out[3 * t[k] as usize + 1] += g[k].y;
        }
    }
    out
}
