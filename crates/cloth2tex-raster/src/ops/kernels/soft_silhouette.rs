//! The SoftRas soft silhouette: per-face coverage probabilities from the
//! signed distance to the triangle, combined as `1 - prod(1 - D)`.

use glam::{Vec2, Vec3};
use rayon::prelude::*;

use super::parallel::par_scatter;
use super::raster::{centre, centre_span, corners, cross, raster_coverage};

/// SoftRas probability that a face covers a pixel: `D = sigmoid(s * d^2 / sigma)`
/// with `d` the distance to the triangle's border and `s` +1 inside, -1 outside.
/// Faces farther than this many `sqrt(sigma)` from a pixel are skipped (D < 1e-4).
pub fn soft_cutoff(sigma: f32) -> f32 {
    (sigma * (1.0f32 / 1e-4 - 1.0).ln()).sqrt()
}

/// The smallest `1 - D` used, so that logs stay finite.
pub const MIN_OPEN: f32 = 1e-6;

/// A projected triangle prepared for distance queries.
struct SoftFace {
    p: [Vec2; 3],
    d: [Vec2; 3],
    inv_len2: [f32; 3],
    orient: f32,
}

impl SoftFace {
    fn new(p: [Vec2; 3]) -> Self {
        let d = [p[1] - p[0], p[2] - p[1], p[0] - p[2]];
        SoftFace { p, d, inv_len2: d.map(|e| 1.0 / e.length_squared().max(1e-20)), orient: cross(d[0], -d[2]).signum() }
    }

    /// Signed squared distance of `q` to the border (+ inside) and the
    /// closest border point: (s * d^2, edge k, position t along it).
    fn signed_distance(&self, q: Vec2) -> (f32, usize, f32) {
        let mut best = (f32::INFINITY, 0, 0.0);
        let mut inside = true;
        for k in 0..3 {
            let w = q - self.p[k];
            inside &= cross(self.d[k], w) * self.orient >= 0.0;
            let t = (w.dot(self.d[k]) * self.inv_len2[k]).clamp(0.0, 1.0);
            let dist2 = (w - self.d[k] * t).length_squared();
            if dist2 < best.0 {
                best = (dist2, k, t);
            }
        }
        (if inside { best.0 } else { -best.0 }, best.1, best.2)
    }
}

/// `D = sigmoid(x)` and `ln(max(1 - D, MIN_OPEN))` tabulated over the `x`
/// the soft silhouette meets (from the cut-off, about -9.2, to where
/// `1 - D` reaches `MIN_OPEN`, about 13.8) and read with linear
/// interpolation (error below 1e-6): `exp` and `ln` were a fifth of a fit.
/// Computed in f64, so `1 - D` stays accurate where D is close to 1.
pub struct SigmoidTable {
    prob: Vec<f32>,
    log_open: Vec<f32>,
    /// `ln(MIN_OPEN)`.
    floor: f32,
    /// `ln(1 / MIN_OPEN - 1)`: from here on `1 - D` is clamped at
    /// `MIN_OPEN` (and the coverage has no gradient).
    clamped: f32,
}

impl SigmoidTable {
    const LO: f32 = -10.0;
    const HI: f32 = 14.0;
    /// Table entries per unit of `x`.
    const DENSITY: f32 = 256.0;

    /// The shared table.
    pub fn get() -> &'static SigmoidTable {
        static TABLE: std::sync::OnceLock<SigmoidTable> = std::sync::OnceLock::new();
        TABLE.get_or_init(|| {
            let n = ((Self::HI - Self::LO) * Self::DENSITY) as usize + 1;
            let xs = (0..n).map(|i| Self::LO as f64 + i as f64 / Self::DENSITY as f64);
            let (prob, log_open) = xs
                .map(|x| {
                    let prob = 1.0 / (1.0 + (-x).exp());
                    // ln(1 - sigmoid(x)) = -ln(1 + e^x), without forming 1 - D.
                    let log_open = -(x.max(0.0) + (-x.abs()).exp().ln_1p());
                    (prob as f32, log_open as f32)
                })
                .unzip();
            SigmoidTable { prob, log_open, floor: MIN_OPEN.ln(), clamped: (1.0 / MIN_OPEN - 1.0).ln() }
        })
    }

    #[inline(always)]
    fn read(table: &[f32], x: f32) -> f32 {
        let t = (x.clamp(Self::LO, Self::HI) - Self::LO) * Self::DENSITY;
        let i = (t as usize).min(table.len() - 2);
        let f = t - i as f32;
        table[i] + f * (table[i + 1] - table[i])
    }

    /// The `x` from which `1 - sigmoid(x)` is clamped at `MIN_OPEN`.
    pub fn clamped(&self) -> f32 {
        self.clamped
    }

    /// `sigmoid(x)`.
    #[inline(always)]
    pub fn prob(&self, x: f32) -> f32 {
        Self::read(&self.prob, x)
    }

    /// `ln(max(1 - sigmoid(x), MIN_OPEN))` (the table holds the smooth
    /// `ln(1 - sigmoid(x))`; the clamp comes after the interpolation).
    #[inline(always)]
    pub fn log_open(&self, x: f32) -> f32 {
        Self::read(&self.log_open, x).max(self.floor)
    }
}

/// Pixel box `[x0, x1] x [y0, y1]` within `r` of a triangle, clipped to the image.
fn pixel_box(tri: [Vec2; 3], r: f32, h: usize, w: usize) -> Option<(usize, usize, usize, usize)> {
    let lo = tri[0].min(tri[1]).min(tri[2]) - Vec2::splat(r);
    let hi = tri[0].max(tri[1]).max(tri[2]) + Vec2::splat(r);
    if !(lo.is_finite() && hi.is_finite()) || hi.x < 0.0 || hi.y < 0.0 || lo.x > w as f32 || lo.y > h as f32 {
        return None;
    }
    let ((x0, x1), (y0, y1)) = (centre_span(lo.x, hi.x, w), centre_span(lo.y, hi.y, h));
    (x0 <= x1 && y0 <= y1).then_some((x0 as usize, x1 as usize, y0 as usize, y1 as usize))
}

/// The pixels a pass leaves out, with their summed-area table, so that a
/// face whose whole cut-off box is left out is skipped at once (most faces
/// lie deep inside the silhouette, where the coverage has saturated).
pub(super) struct Skip<'a> {
    mask: &'a [bool],
    /// Left-out pixels in `[0, x) x [0, y)` at `y * (w + 1) + x`.
    table: Vec<u32>,
    w: usize,
}

impl<'a> Skip<'a> {
    /// The pixels `mask` marks in an image `w` pixels wide (an empty mask: none).
    pub(super) fn new(mask: &'a [bool], w: usize) -> Self {
        let h = mask.len() / w.max(1);
        let mut table = vec![0u32; (w + 1) * (h + 1)];
        for y in 0..h {
            let mut row = 0;
            for x in 0..w {
                row += u32::from(mask[y * w + x]);
                table[(y + 1) * (w + 1) + x + 1] = table[y * (w + 1) + x + 1] + row;
            }
        }
        Skip { mask, table, w }
    }

    /// Whether every pixel of the box `[x0, x1] x [y0, y1]` is left out.
    pub(super) fn all(&self, (x0, x1, y0, y1): (usize, usize, usize, usize)) -> bool {
        if self.mask.is_empty() {
            return false;
        }
        let at = |x: usize, y: usize| self.table[y * (self.w + 1) + x];
        let n = at(x1 + 1, y1 + 1) + at(x0, y0) - at(x0, y1 + 1) - at(x1 + 1, y0);
        n as usize == (x1 + 1 - x0) * (y1 + 1 - y0)
    }

    fn has(&self, i: usize) -> bool {
        self.mask.get(i) == Some(&true)
    }
}

/// Calls `visit(pixel index, signed d^2, edge, t)` for every pixel within
/// the cut-off of face `tri`, except those `skip` marks.
fn for_near_pixels(tri: [Vec2; 3], sigma: f32, (h, w): (usize, usize), skip: &Skip, mut visit: impl FnMut(usize, f32, usize, f32)) {
    let r = soft_cutoff(sigma);
    let Some(bounds) = pixel_box(tri, r, h, w) else { return };
    if skip.all(bounds) {
        return;
    }
    let (x0, x1, y0, y1) = bounds;
    let face = SoftFace::new(tri);
    let r2 = r * r;
    for y in y0..=y1 {
        for x in x0..=x1 {
            let i = y * w + x;
            if skip.has(i) {
                continue;
            }
            let (sd, k, t) = face.signed_distance(Vec2::new(x as f32 + 0.5, y as f32 + 0.5));
            if sd > -r2 {
                visit(i, sd, k, t);
            }
        }
    }
}

/// Pixels deep inside the silhouette: covered by the hard raster, with every
/// pixel within `radius` (a square window) covered too. There the soft
/// coverage has saturated: every face within the cut-off is part of a
/// closed surface around the pixel.
pub fn saturated_interior(pix: &[Vec3], faces: &[[u32; 3]], h: usize, w: usize, radius: usize) -> Vec<bool> {
    let covered = raster_coverage(pix, faces, h, w);
    // Erode along rows, then along columns, with running counts of holes.
    let erode = |src: &[bool], n: usize, len: usize, at: &dyn Fn(usize, usize) -> usize| {
        let mut out = vec![false; src.len()];
        for line in 0..n {
            let mut holes = vec![0u32; len + 1];
            for j in 0..len {
                holes[j + 1] = holes[j] + u32::from(!src[at(line, j)]);
            }
            for j in 0..len {
                let (a, b) = (j.saturating_sub(radius), (j + radius + 1).min(len));
                out[at(line, j)] = j >= radius && j + radius < len && holes[b] == holes[a];
            }
        }
        out
    };
    let rows = erode(&covered, h, w, &|y, x| y * w + x);
    erode(&rows, w, h, &|x, y| y * w + x)
}

/// Window radius (pixels) beyond which coverage counts as saturated: one
/// `sqrt(sigma)` (where a face's probability has fallen to sigmoid(-1)) and
/// a pixel. Against the exact sum on the templates, the pixels it skips
/// beyond those of the whole cut-off are as saturated as the interior is
/// (kernels/tests/saturation.rs); a fit runs 10-20% faster, and without the
/// gradients of the mesh's internal edges in that band its silhouettes
/// reach further (catalog IoU 0.972 / 0.975 instead of 0.963 / 0.967).
pub fn saturation_radius(sigma: f32) -> usize {
    sigma.sqrt().ceil() as usize + 1
}

fn soft_accumulate(pix: &[Vec3], faces: &[[u32; 3]], h: usize, w: usize, sigma: f32, skip: &[bool]) -> Vec<f32> {
    let table = SigmoidTable::get();
    let left_out = Skip::new(skip, w);
    let log_open = par_scatter(faces.len(), h * w, &mut [], |f, acc, _| {
        for_near_pixels(corners(pix, faces[f]), sigma, (h, w), &left_out, |i, sd, _, _| {
            acc[i] += table.log_open(sd / sigma);
        });
    });
    log_open.iter().zip(skip.iter().chain(std::iter::repeat(&false))).map(|(l, &s)| if s { 1.0 } else { 1.0 - l.exp() }).collect()
}

/// Soft silhouette `A = 1 - prod_f (1 - D_f)` per pixel. Work is face-major:
/// each face visits only the pixels within its cut-off box (the finest
/// binning there is), and the product is accumulated as a sum of logs, so
/// faces split across threads (each thread sums into its own image, and the
/// images are added in order: every run gives the same floats). Pixels deep
/// inside the silhouette ([`saturated_interior`]) are set to 1 without visiting
/// faces (and get no gradient): there `A` exceeds 0.95 (measured on the
/// templates: kernels/tests/saturation.rs) and its gradient
/// only reflects the mesh's own internal edges.
pub fn soft_silhouette_forward(pix: &[Vec3], faces: &[[u32; 3]], h: usize, w: usize, sigma: f32) -> Vec<f32> {
    let skip = saturated_interior(pix, faces, h, w, saturation_radius(sigma));
    soft_accumulate(pix, faces, h, w, sigma, &skip)
}

/// The same silhouette visiting every face at every pixel within the
/// cut-off (no saturation shortcut): the reference for tests.
#[cfg(test)]
pub fn soft_silhouette_exact(pix: &[Vec3], faces: &[[u32; 3]], h: usize, w: usize, sigma: f32) -> Vec<f32> {
    soft_accumulate(pix, faces, h, w, sigma, &[])
}

/// Gradient of `soft_silhouette_forward` for the vertex positions, from the
/// forward output `alpha` (`1 - alpha` is the product of all `1 - D`).
/// Pixels with `alpha` exactly 1 (saturated) are skipped.
pub fn soft_silhouette_backward(
    pix: &[Vec3],
    faces: &[[u32; 3]],
    h: usize,
    w: usize,
    sigma: f32,
    alpha: &[f32],
    grad: &[f32],
) -> Vec<f32> {
    // Saturated pixels (alpha exactly 1) and pixels without gradient add nothing.
    let silent: Vec<bool> = alpha.iter().zip(grad).map(|(&a, &g)| a >= 1.0 || g == 0.0).collect();
    let table = SigmoidTable::get();
    let silent = Skip::new(&silent, w);
    let per_face: Vec<[Vec2; 3]> = faces
        .par_iter()
        .map(|t| {
            let tri = corners(pix, *t);
            let mut g = [Vec2::ZERO; 3];
            for_near_pixels(tri, sigma, (h, w), &silent, |i, sd, k, s| {
                let x = sd / sigma;
                if x >= table.clamped() {
                    return;
                }
                // dA/dD = prod of the others = (1 - A) / (1 - D); dD/d(sd) = D (1 - D) / sigma.
                let dsd = grad[i] * (1.0 - alpha[i]) * table.prob(x) / sigma;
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
