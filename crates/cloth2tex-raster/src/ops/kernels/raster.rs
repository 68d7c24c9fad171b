//! The hard raster: a z-buffer scan with barycentrics, and the gradient of
//! the barycentrics with respect to the vertex positions.

use glam::{Vec2, Vec3};
use rayon::prelude::*;

use super::parallel::par_scatter;

/// Marks a pixel that no face covers.
pub const BACKGROUND: i64 = -1;

pub(super) fn cross(u: Vec2, v: Vec2) -> f32 {
    u.perp_dot(v)
}

/// The pixels whose centres (at `i + 0.5`) lie in `[lo, hi]`, clipped to
/// `0..n`: the first and last index (none when first > last). Rounds by
/// integer conversion: `ceil` and `floor` are library calls on baseline
/// x86-64.
#[inline(always)]
pub fn centre_span(lo: f32, hi: f32, n: usize) -> (i64, i64) {
    let (a, b) = (lo - 0.5, hi - 0.5);
    let (ta, tb) = (a.max(0.0) as i64, b as i64);
    (ta + ((ta as f32) < a) as i64, (tb - ((tb as f32) > b) as i64).min(n as i64 - 1))
}

/// The first two barycentrics of a triangle as affine functions of the
/// pixel centre, `w_k = e_k . (x, y, 1)` in coordinates relative to its
/// first corner (no cancellation far from the origin).
struct Edges {
    e0: Vec3,
    e1: Vec3,
    /// Their change from one pixel to the next along a row.
    step: (f32, f32),
    /// The first corner.
    a: Vec2,
}

impl Edges {
    /// The edge functions of `(a, b, c)`; none for a degenerate triangle.
    #[inline(always)]
    fn new(a: Vec3, b: Vec3, c: Vec3) -> Option<Self> {
        let (b_, c_) = ((b - a).truncate(), (c - a).truncate());
        let area = cross(b_, c_);
        if area.abs() < 1e-12 || !area.is_finite() {
            return None;
        }
        let inv = 1.0 / area;
        let e0 = Vec3::new(b_.y - c_.y, c_.x - b_.x, b_.x * c_.y - b_.y * c_.x) * inv;
        let e1 = Vec3::new(c_.y, -c_.x, 0.0) * inv;
        Some(Edges { e0, e1, step: (e0.x, e1.x), a: a.truncate() })
    }

    /// `(w0, w1)` at the centre of pixel `(x, y)`.
    #[inline(always)]
    fn at(&self, x: i64, y: i64) -> (f32, f32) {
        let q = Vec3::new(x as f32 + 0.5 - self.a.x, y as f32 + 0.5 - self.a.y, 1.0);
        (self.e0.dot(q), self.e1.dot(q))
    }
}

/// Rows per band when work is split across threads by image rows.
const BAND: usize = 16;

/// Per pixel, the visible face (or `BACKGROUND`) and its depth (+inf where
/// none). Faces are binned into bands of rows that threads fill in parallel.
pub fn raster_hard(pix: &[Vec3], faces: &[[u32; 3]], h: usize, w: usize) -> (Vec<i64>, Vec<f32>) {
    let (face, depth, _) = raster_scan::<false>(pix, faces, h, w);
    (face, depth)
}

/// Per pixel, the visible face (or `BACKGROUND`) and the barycentrics of
/// the pixel centre in it (3 per pixel, zero on background): what
/// [`bary_forward`] gives for these faces, found in the same scan.
pub fn raster_hard_bary(pix: &[Vec3], faces: &[[u32; 3]], h: usize, w: usize) -> (Vec<i64>, Vec<f32>) {
    let (face, _, bary) = raster_scan::<true>(pix, faces, h, w);
    (face, bary)
}

/// The z-buffer scan behind [`raster_hard`]: face ids, depths and, when
/// `BARY`, the winning face's barycentrics (else an empty vector).
fn raster_scan<const BARY: bool>(pix: &[Vec3], faces: &[[u32; 3]], h: usize, w: usize) -> (Vec<i64>, Vec<f32>, Vec<f32>) {
    if h == 0 || w == 0 {
        return (Vec::new(), Vec::new(), Vec::new());
    }
    let bands = h.div_ceil(BAND);
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); bands];
    for (f, t) in faces.iter().enumerate() {
        let [a, b, c] = t.map(|i| pix[i as usize]);
        let (lo, hi) = (a.y.min(b.y).min(c.y), a.y.max(b.y).max(c.y));
        if !(lo.is_finite() && hi.is_finite()) || hi < 0.0 || lo > h as f32 {
            continue;
        }
        let (b0, b1) = ((lo.max(0.0) as usize) / BAND, ((hi.max(0.0) as usize) / BAND).min(bands - 1));
        for bin in &mut bins[b0..=b1] {
            bin.push(f as u32);
        }
    }
    let mut depth = vec![f32::INFINITY; h * w];
    let mut face = vec![BACKGROUND; h * w];
    let mut bary = vec![0f32; if BARY { h * w * 3 } else { 0 }];
    let mut bary_bands: Vec<&mut [f32]> =
        if BARY { bary.chunks_mut(BAND * w * 3).collect() } else { (0..bands).map(|_| Default::default()).collect() };
    depth
        .par_chunks_mut(BAND * w)
        .zip(face.par_chunks_mut(BAND * w))
        .zip(bins.par_iter().zip(bary_bands.par_iter_mut()))
        .enumerate()
        .for_each(|(band, ((depth, face), (bin, bary)))| {
            let (row0, rows) = (band * BAND, depth.len() / w);
            for &f in bin {
                let [a, b, c] = faces[f as usize].map(|i| pix[i as usize]);
                let Some(edges) = Edges::new(a, b, c) else { continue };
                let (lo, hi) = (a.min(b).min(c), a.max(b).max(c));
                let (x0, x1) = centre_span(lo.x, hi.x, w);
                let (y0, y1) = centre_span(lo.y, hi.y, row0 + rows);
                let y0 = y0.max(row0 as i64);
                if x0 > x1 || y0 > y1 {
                    continue;
                }
                for y in y0..=y1 {
                    let (mut w0, mut w1) = edges.at(x0, y);
                    let row = &mut face[(y as usize - row0) * w..][..w];
                    let zrow = &mut depth[(y as usize - row0) * w..][..w];
                    for x in x0 as usize..=x1 as usize {
                        let w2 = 1.0 - w0 - w1;
                        if w0 >= 0.0 && w1 >= 0.0 && w2 >= 0.0 {
                            let z = w0 * a.z + w1 * b.z + w2 * c.z;
                            if z < zrow[x] {
                                zrow[x] = z;
                                row[x] = f as i64;
                                if BARY {
                                    bary[3 * ((y as usize - row0) * w + x)..][..3].copy_from_slice(&[w0, w1, w2]);
                                }
                            }
                        }
                        w0 += edges.step.0;
                        w1 += edges.step.1;
                    }
                }
            }
        });
    (face, depth, bary)
}

/// Per pixel, whether any face covers it: the pixels [`raster_hard`] gives
/// a face, found by the same edge functions without a depth test, in one
/// thread (automatic scaling scores thousands of these, a view per thread).
pub fn raster_coverage(pix: &[Vec3], faces: &[[u32; 3]], h: usize, w: usize) -> Vec<bool> {
    let mut covered = vec![false; h * w];
    if h == 0 || w == 0 {
        return covered;
    }
    for t in faces {
        let [a, b, c] = t.map(|i| pix[i as usize]);
        let (lo, hi) = (a.min(b).min(c), a.max(b).max(c));
        if !(lo.is_finite() && hi.is_finite()) || hi.y < 0.0 || lo.y > h as f32 {
            continue;
        }
        let Some(edges) = Edges::new(a, b, c) else { continue };
        let (x0, x1) = centre_span(lo.x, hi.x, w);
        let (y0, y1) = centre_span(lo.y, hi.y, h);
        if x0 > x1 || y0 > y1 {
            continue;
        }
        for y in y0..=y1 {
            let (mut w0, mut w1) = edges.at(x0, y);
            let row = &mut covered[y as usize * w..][..w];
            for x in x0 as usize..=x1 as usize {
                row[x] |= w0 >= 0.0 && w1 >= 0.0 && 1.0 - w0 - w1 >= 0.0;
                w0 += edges.step.0;
                w1 += edges.step.1;
            }
        }
    }
    covered
}

/// Edge functions of pixel centre `q` in triangle `(a, b, c)` and their sum.
fn edges(q: Vec2, a: Vec2, b: Vec2, c: Vec2) -> ([f32; 3], f32) {
    let e = [cross(b - q, c - q), cross(c - q, a - q), cross(a - q, b - q)];
    (e, e[0] + e[1] + e[2])
}

pub(super) fn centre(i: usize, w: usize) -> Vec2 {
    Vec2::new((i % w) as f32 + 0.5, (i / w) as f32 + 0.5)
}

pub(super) fn corners(pix: &[Vec3], face: [u32; 3]) -> [Vec2; 3] {
    face.map(|i| pix[i as usize].truncate())
}

/// Barycentric coordinates (3 per pixel) of each covered pixel centre, one
/// pixel at a time: the reference for the scan's barycentrics.
#[cfg(test)]
pub fn bary_forward(pix: &[Vec3], faces: &[[u32; 3]], face_ids: &[i64], w: usize) -> Vec<f32> {
    let mut out = vec![0f32; face_ids.len() * 3];
    super::parallel::par_items(&mut out, 3, |i, slot| {
        let f = face_ids[i];
        if f < 0 {
            return;
        }
        let [a, b, c] = corners(pix, faces[f as usize]);
        let (e, area) = edges(centre(i, w), a, b, c);
        for k in 0..3 {
            slot[k] = e[k] / area;
        }
    });
    out
}

/// Gradient of `bary_forward` with respect to the vertex positions (x, y;
/// depth gets none), given the gradient of its output.
pub fn bary_backward(pix: &[Vec3], faces: &[[u32; 3]], face_ids: &[i64], w: usize, grad: &[f32]) -> Vec<f32> {
    // d cross(u, v) / du = (v.y, -v.x); / dv = (-u.y, u.x).
    let du = |v: Vec2| Vec2::new(v.y, -v.x);
    let dv = |u: Vec2| Vec2::new(-u.y, u.x);
    par_scatter(face_ids.len(), pix.len() * 3, &mut [], |i, out, _| {
        let f = face_ids[i];
        let g = [grad[3 * i], grad[3 * i + 1], grad[3 * i + 2]];
        if f < 0 || g == [0.0; 3] {
            return;
        }
        let t = faces[f as usize];
        let [a, b, c] = corners(pix, t);
        let q = centre(i, w);
        let (e, area) = edges(q, a, b, c);
        let (qa, qb, qc) = (a - q, b - q, c - q);
        // dE_k / d(a, b, c).
        let de = [[Vec2::ZERO, du(qc), dv(qb)], [dv(qc), Vec2::ZERO, du(qa)], [du(qb), dv(qa), Vec2::ZERO]];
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
    })
}

