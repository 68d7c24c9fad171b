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

/// Splits items `0..n` into one contiguous run per thread. Each run gets a
/// zeroed accumulator of `len` floats and its part of `out` (the same number
/// of floats per item, possibly none); `body(item, accumulator, slot)` runs
/// for each item, and the accumulators' sum is returned (scatter-adds
/// without locks, per-item outputs in the same pass). The runs are summed
/// in order, so on a given thread count every call gives the same floats.
fn par_scatter(n: usize, len: usize, out: &mut [f32], body: impl Fn(usize, &mut [f32], &mut [f32]) + Sync) -> Vec<f32> {
    let stride = out.len() / n.max(1);
    let parts = rayon::current_num_threads().max(1);
    let chunk = n.div_ceil(parts).max(1);
    let mut runs = Vec::with_capacity(parts);
    let mut rest = out;
    for p in 0..parts {
        let items = ((p + 1) * chunk).min(n).saturating_sub(p * chunk);
        let (run, tail) = rest.split_at_mut(items * stride);
        runs.push((p * chunk, items, run));
        rest = tail;
    }
    runs.into_par_iter()
        .map(|(first, items, run)| {
            let mut acc = vec![0f32; len];
            for j in 0..items {
                body(first + j, &mut acc, &mut run[j * stride..(j + 1) * stride]);
            }
            acc
        })
        .collect::<Vec<_>>()
        .into_iter()
        .reduce(add_into)
        .unwrap_or_else(|| vec![0f32; len])
}

/// `a += b`, elementwise and in parallel (the reduction of per-thread
/// accumulators).
fn add_into(mut a: Vec<f32>, b: Vec<f32>) -> Vec<f32> {
    const CHUNK: usize = 1 << 15;
    a.par_chunks_mut(CHUNK).zip(b.par_chunks(CHUNK)).for_each(|(a, b)| a.iter_mut().zip(b).for_each(|(x, y)| *x += y));
    a
}

/// Fills `out` (items of `stride` floats) in parallel blocks of items:
/// `body(first item, block)`.
#[inline(always)]
fn par_blocks(out: &mut [f32], stride: usize, body: impl Fn(usize, &mut [f32]) + Sync) {
    const BLOCK: usize = 2048;
    out.par_chunks_mut(BLOCK * stride).enumerate().for_each(|(b, block)| body(b * BLOCK, block));
}

/// Fills `out` (items of `stride` floats) in parallel: `body(item, slot)`.
#[inline(always)]
fn par_items(out: &mut [f32], stride: usize, body: impl Fn(usize, &mut [f32]) + Sync) {
    par_blocks(out, stride, |first, block| {
        for (j, slot) in block.chunks_exact_mut(stride).enumerate() {
            body(first + j, slot);
        }
    });
}

/// The channel count of a kernel instance: `C` when it is fixed at compile
/// time (the per-channel loops then unroll), else the run-time `c` (`C` = 0).
#[inline(always)]
fn width<const C: usize>(c: usize) -> usize {
    if C == 0 {
        c
    } else {
        C
    }
}

/// Calls `$f::<C>(args)` with `C` the channel count `$c` when it is 1 to 4,
/// else `$f::<0>(args)` (the count read at run time).
macro_rules! by_channels {
    ($c:expr, $f:ident($($arg:expr),*)) => {
        match $c {
            1 => $f::<1>($($arg),*),
            2 => $f::<2>($($arg),*),
            3 => $f::<3>($($arg),*),
            4 => $f::<4>($($arg),*),
            _ => $f::<0>($($arg),*),
        }
    };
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
                let area = cross((b - a).truncate(), (c - a).truncate());
                if area.abs() < 1e-12 || !area.is_finite() {
                    continue;
                }
                let (lo, hi) = (a.min(b).min(c), a.max(b).max(c));
                let (x0, x1) = centre_span(lo.x, hi.x, w);
                let (y0, y1) = centre_span(lo.y, hi.y, row0 + rows);
                let y0 = y0.max(row0 as i64);
                if x0 > x1 || y0 > y1 {
                    continue;
                }
                // The barycentrics are affine in the pixel centre: w_k = e_k . (x, y, 1),
                // with coordinates relative to corner a (no cancellation far from the origin).
                let inv = 1.0 / area;
                let (b_, c_) = ((b - a).truncate(), (c - a).truncate());
                let e0 = Vec3::new(b_.y - c_.y, c_.x - b_.x, b_.x * c_.y - b_.y * c_.x) * inv;
                let e1 = Vec3::new(c_.y, -c_.x, 0.0) * inv;
                for y in y0..=y1 {
                    let q0 = Vec3::new(x0 as f32 + 0.5 - a.x, y as f32 + 0.5 - a.y, 1.0);
                    let (mut w0, mut w1) = (e0.dot(q0), e1.dot(q0));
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
                        w0 += e0.x;
                        w1 += e1.x;
                    }
                }
            }
        });
    (face, depth, bary)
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
    par_items(&mut out, 3, |i, slot| {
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

/// The attribute corners of pixel `i`'s face, or `None` on background.
#[inline(always)]
fn corner_rows(f: i64, attr_faces: &[[u32; 3]]) -> Option<[u32; 3]> {
    usize::try_from(f).ok().map(|f| attr_faces[f])
}

/// Per-pixel attributes: `attr` is `[A, C]`, `attr_faces` indexes it per face corner.
pub fn interpolate_forward(attr: &[f32], c: usize, attr_faces: &[[u32; 3]], face_ids: &[i64], bary: &[f32]) -> Vec<f32> {
    by_channels!(c, interpolate_fwd(attr, c, attr_faces, face_ids, bary))
}

fn interpolate_fwd<const C: usize>(attr: &[f32], c: usize, attr_faces: &[[u32; 3]], face_ids: &[i64], bary: &[f32]) -> Vec<f32> {
    let mut out = vec![0f32; face_ids.len() * width::<C>(c)];
    par_items(&mut out, width::<C>(c), |i, px| {
        let c = width::<C>(c);
        let Some(t) = corner_rows(face_ids[i], attr_faces) else { return };
        for k in 0..3 {
            let (b, a) = (bary[3 * i + k], &attr[t[k] as usize * c..][..c]);
            for ch in 0..c {
                px[ch] += b * a[ch];
            }
        }
    });
    out
}

/// Gradients of `interpolate_forward` for the attributes (when
/// `attr_grad`; else an empty vector) and the barycentrics.
pub fn interpolate_backward(
    attr: &[f32],
    c: usize,
    attr_faces: &[[u32; 3]],
    face_ids: &[i64],
    bary: &[f32],
    grad: &[f32],
    attr_grad: bool,
) -> (Vec<f32>, Vec<f32>) {
    by_channels!(c, interpolate_bwd(attr, c, attr_faces, face_ids, bary, grad, attr_grad))
}

fn interpolate_bwd<const C: usize>(
    attr: &[f32],
    c: usize,
    attr_faces: &[[u32; 3]],
    face_ids: &[i64],
    bary: &[f32],
    grad: &[f32],
    attr_grad: bool,
) -> (Vec<f32>, Vec<f32>) {
    let mut g_bary = vec![0f32; bary.len()];
    let len = if attr_grad { attr.len() } else { 0 };
    let g_attr = par_scatter(face_ids.len(), len, &mut g_bary, |i, g_attr, gb| {
        let c = width::<C>(c);
        let Some(t) = corner_rows(face_ids[i], attr_faces) else { return };
        let g = &grad[i * c..][..c];
        for k in 0..3 {
            let base = t[k] as usize * c;
            let a = &attr[base..][..c];
            gb[k] = (0..c).map(|ch| a[ch] * g[ch]).sum();
            if attr_grad {
                let (b, ga) = (bary[3 * i + k], &mut g_attr[base..][..c]);
                for ch in 0..c {
                    ga[ch] += b * g[ch];
                }
            }
        }
    });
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
    #[inline(always)]
    pub fn at(uv: Vec2, tw: usize, th: usize) -> Self {
        #[inline(always)]
        fn axis(t: f32, n: usize, scale: f32) -> (usize, usize, f32, f32) {
            // Signed conversions only: unsigned ones cost several instructions.
            let last = (n as i32 - 1) as f32;
            let raw = t * (n as i32) as f32 - 0.5;
            let x = raw.clamp(0.0, last);
            // x >= 0, so truncation is floor (and avoids a libm call).
            let i0 = (x as i32).min(n as i32 - 2).max(0) as usize;
            let i1 = (i0 + 1).min(n - 1);
            let slope = if raw > 0.0 && raw < last { scale * (n as i32) as f32 } else { 0.0 };
            (i0, i1, x - i0 as i32 as f32, slope)
        }
        let (x0, x1, fx, dx) = axis(uv.x, tw, 1.0);
        let (y0, y1, fy, dy) = axis(1.0 - uv.y, th, -1.0);
        Bilinear {
            texels: [y0 * tw + x0, y0 * tw + x1, y1 * tw + x0, y1 * tw + x1],
            frac: Vec2::new(fx, fy),
            dfrac: Vec2::new(dx, dy),
        }
    }

    /// Weights of the four texels.
    #[inline(always)]
    pub fn weights(&self) -> [f32; 4] {
        let Vec2 { x: fx, y: fy } = self.frac;
        [(1.0 - fx) * (1.0 - fy), fx * (1.0 - fy), (1.0 - fx) * fy, fx * fy]
    }
}

/// Bilinear sampling of `tex` (`[th, tw, c]`) at `uv` (`[n, 2]`) -> `[n, c]`.
pub fn texture_forward(tex: &[f32], tw: usize, th: usize, c: usize, uv: &[f32]) -> Vec<f32> {
    by_channels!(c, texture_fwd(tex, tw, th, c, uv))
}

fn texture_fwd<const C: usize>(tex: &[f32], tw: usize, th: usize, c: usize, uv: &[f32]) -> Vec<f32> {
    let mut out = vec![0f32; uv.len() / 2 * width::<C>(c)];
    par_blocks(&mut out, width::<C>(c), |first, block| {
        let c = width::<C>(c);
        // A pixel at the previous pixel's UV copies its colour: a run of
        // background pixels (all at UV 0) costs one lookup.
        let mut prev = None;
        for j in 0..block.len() / c {
            let at = Vec2::new(uv[2 * (first + j)], uv[2 * (first + j) + 1]);
            if prev == Some(at) {
                block.copy_within((j - 1) * c..j * c, j * c);
                continue;
            }
            prev = Some(at);
            let s = Bilinear::at(at, tw, th);
            let px = &mut block[j * c..][..c];
            for (&t, wgt) in s.texels.iter().zip(s.weights()) {
                let texel = &tex[t * c..][..c];
                for ch in 0..c {
                    px[ch] += wgt * texel[ch];
                }
            }
        }
    });
    out
}

/// Gradients of `texture_forward` for the texture and the UVs. Pixels with
/// a zero output gradient (background under a mask) are skipped.
pub fn texture_backward(tex: &[f32], tw: usize, th: usize, c: usize, uv: &[f32], grad: &[f32]) -> (Vec<f32>, Vec<f32>) {
    by_channels!(c, texture_bwd(tex, tw, th, c, uv, grad))
}

fn texture_bwd<const C: usize>(tex: &[f32], tw: usize, th: usize, c: usize, uv: &[f32], grad: &[f32]) -> (Vec<f32>, Vec<f32>) {
    let mut g_uv = vec![0f32; uv.len()];
    let g_tex = par_scatter(uv.len() / 2, tex.len(), &mut g_uv, |i, g_tex, gu| {
        let c = width::<C>(c);
        let g = &grad[i * c..][..c];
        if g.iter().all(|&v| v == 0.0) {
            return;
        }
        let s = Bilinear::at(Vec2::new(uv[2 * i], uv[2 * i + 1]), tw, th);
        let Vec2 { x: fx, y: fy } = s.frac;
        // Per texel, its weight's share of the gradient and g . colour.
        let mut dots = [0f32; 4];
        for (k, wgt) in s.weights().into_iter().enumerate() {
            let t = s.texels[k] * c;
            let (texel, gt) = (&tex[t..][..c], &mut g_tex[t..][..c]);
            for ch in 0..c {
                gt[ch] += wgt * g[ch];
                dots[k] += g[ch] * texel[ch];
            }
        }
        // Differences of the dots: a flat texture gives exactly no UV gradient.
        let du = (1.0 - fy) * (dots[1] - dots[0]) + fy * (dots[3] - dots[2]);
        let dv = (1.0 - fx) * (dots[2] - dots[0]) + fx * (dots[3] - dots[1]);
        gu[0] = du * s.dfrac.x;
        gu[1] = dv * s.dfrac.y;
    });
    (g_tex, g_uv)
}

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

/// Calls `visit(pixel index, signed d^2, edge, t)` for every pixel within
/// the cut-off of face `tri`, except those `skip` marks.
fn for_near_pixels(
    tri: [Vec2; 3],
    sigma: f32,
    (h, w): (usize, usize),
    skip: &[bool],
    mut visit: impl FnMut(usize, f32, usize, f32),
) {
    let r = soft_cutoff(sigma);
    let Some((x0, x1, y0, y1)) = pixel_box(tri, r, h, w) else { return };
    let face = SoftFace::new(tri);
    let r2 = r * r;
    for y in y0..=y1 {
        for x in x0..=x1 {
            let i = y * w + x;
            if skip.get(i) == Some(&true) {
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
    let (face, _) = raster_hard(pix, faces, h, w);
    let covered: Vec<bool> = face.iter().map(|&f| f >= 0).collect();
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
/// (tests/saturation.rs); a fit runs 10-20% faster, and without the
/// gradients of the mesh's internal edges in that band its silhouettes
/// reach further (catalog IoU 0.972 / 0.975 instead of 0.963 / 0.967).
pub fn saturation_radius(sigma: f32) -> usize {
    sigma.sqrt().ceil() as usize + 1
}

fn soft_accumulate(pix: &[Vec3], faces: &[[u32; 3]], h: usize, w: usize, sigma: f32, skip: &[bool]) -> Vec<f32> {
    let table = SigmoidTable::get();
    let log_open = par_scatter(faces.len(), h * w, &mut [], |f, acc, _| {
        for_near_pixels(corners(pix, faces[f]), sigma, (h, w), skip, |i, sd, _, _| {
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
/// templates: tests/saturation.rs) and its gradient
/// only reflects the mesh's own internal edges.
pub fn soft_silhouette_forward(pix: &[Vec3], faces: &[[u32; 3]], h: usize, w: usize, sigma: f32) -> Vec<f32> {
    let skip = saturated_interior(pix, faces, h, w, saturation_radius(sigma));
    soft_accumulate(pix, faces, h, w, sigma, &skip)
}

/// The same silhouette visiting every face at every pixel within the
/// cut-off (no saturation shortcut): the reference for tests.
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
