//! The ops on burn's CubeCL backend (wgpu): one GPU thread per pixel for
//! every forward pass; the backward passes read the tensors back and run the
//! CPU kernels (`autodiff.rs`). The hard raster and the soft silhouette test
//! every face at every pixel (no binning yet), and the soft silhouette is the
//! exact one (`kernels::soft_silhouette_exact`: no saturated-interior
//! shortcut), so the gradients are those of what the forward computed.

use burn::backend::cubecl::dtype_to_storage_type;
use burn::backend::tensor::{FloatTensor, IntTensor};
use burn::tensor::{DType, Shape};
use burn_cubecl::kernel::into_contiguous;
use burn_cubecl::ops::numeric::empty_device_dtype;
use burn_cubecl::tensor::CubeTensor;
use burn_cubecl::CubeBackend;
use cubecl::{calculate_cube_count_elemwise, prelude::*};

use super::kernels::{soft_cutoff, BACKGROUND};
use super::{HostTensors, RasterBackend};

/// Depth of "nothing drawn yet" (finite: WGSL has no infinity literal).
const FAR: f32 = 3.0e38;

/// An uninitialised output of `shape` and `dtype` on `like`'s device, and
/// the launch geometry for `threads` threads (one per output pixel).
fn output(like: &CubeTensor, shape: Vec<usize>, dtype: DType, threads: usize) -> (CubeTensor, CubeCount, CubeDim) {
    let out = empty_device_dtype(like.client.clone(), like.device.clone(), Shape::from(shape), dtype);
    let dim = CubeDim::new(&like.client, threads);
    (out, calculate_cube_count_elemwise(&like.client, threads, dim), dim)
}

/// Launches `$kernel` with one thread per element of `$threads`, writing a
/// new `$shape` output of `$dtype` on `$like`'s device: its arguments are the
/// `$input` tensors, the output, then the `$scalar`s. Evaluates to the output.
macro_rules! launch {
    ($kernel:ident, $like:expr, $shape:expr, $dtype:expr, $threads:expr; [$($input:expr),*] [$($scalar:expr),*]) => {{
        let (out, count, dim) = output(&$like, $shape, $dtype, $threads);
        $kernel::launch(&out.client, count, dim, $($input.into_tensor_arg(),)* out.clone().into_tensor_arg(), $($scalar),*);
        out
    }};
}

/// The storage types of a float and an int tensor, for `#[define(F, I)]`.
fn dtypes(float: &CubeTensor, int: &CubeTensor) -> [ElemType; 2] {
    [dtype_to_storage_type(float.dtype), dtype_to_storage_type(int.dtype)]
}

/// A face's three projected corners: pixel x, pixel y, depth.
#[derive(CubeType)]
struct Corners<F: Float> {
    ax: F,
    ay: F,
    az: F,
    bx: F,
    by: F,
    bz: F,
    cx: F,
    cy: F,
    cz: F,
}

/// The corners of face `f`.
#[cube]
fn corners<F: Float, I: Int>(pos: &Tensor<F>, faces: &Tensor<I>, f: usize) -> Corners<F> {
    let a = 3 * (u32::cast_from(faces[3 * f]) as usize);
    let b = 3 * (u32::cast_from(faces[3 * f + 1]) as usize);
    let c = 3 * (u32::cast_from(faces[3 * f + 2]) as usize);
    Corners::<F> {
        ax: pos[a],
        ay: pos[a + 1],
        az: pos[a + 2],
        bx: pos[b],
        by: pos[b + 1],
        bz: pos[b + 2],
        cx: pos[c],
        cy: pos[c + 1],
        cz: pos[c + 2],
    }
}

#[cube]
fn cross2<F: Float>(ax: F, ay: F, bx: F, by: F) -> F {
    ax * by - ay * bx
}

/// Hard raster: per pixel the nearest face whose triangle holds the pixel
/// centre (first face on ties), -1 on background.
#[cube(launch)]
fn raster_kernel<F: Float, I: Int>(
    pos: &Tensor<F>,
    faces: &Tensor<I>,
    out: &mut Tensor<I>,
    w: u32,
    background: i32,
    #[define(F, I)] _dtypes: [ElemType; 2],
) {
    let i = ABSOLUTE_POS;
    if i >= out.len() {
        terminate!();
    }
    let wu = w as usize;
    let qx = F::cast_from((i % wu) as u32) + F::new(0.5);
    let qy = F::cast_from((i / wu) as u32) + F::new(0.5);
    let mut best = F::new(FAR);
    let mut id = background;
    let nf = faces.len() / 3;
    for f in 0..nf {
        let t = corners::<F, I>(pos, faces, f);
        let (ax, ay, az, bx, by, bz, cx, cy, cz) = (t.ax, t.ay, t.az, t.bx, t.by, t.bz, t.cx, t.cy, t.cz);
        let area = cross2::<F>(bx - ax, by - ay, cx - ax, cy - ay);
        if F::abs(area) >= F::new(1e-12) {
            let w0 = cross2::<F>(bx - qx, by - qy, cx - qx, cy - qy) / area;
            let w1 = cross2::<F>(cx - qx, cy - qy, ax - qx, ay - qy) / area;
            let w2 = F::new(1.0) - w0 - w1;
            if w0 >= F::new(0.0) && w1 >= F::new(0.0) && w2 >= F::new(0.0) {
                let z = w0 * az + w1 * bz + w2 * cz;
                if z < best {
                    best = z;
                    id = i32::cast_from(f);
                }
            }
        }
    }
    out[i] = I::cast_from(id);
}

/// Barycentric coordinates of each covered pixel centre in its face.
#[cube(launch)]
fn bary_kernel<F: Float, I: Int>(
    pos: &Tensor<F>,
    faces: &Tensor<I>,
    ids: &Tensor<I>,
    out: &mut Tensor<F>,
    w: u32,
    #[define(F, I)] _dtypes: [ElemType; 2],
) {
    let i = ABSOLUTE_POS;
    if i >= ids.len() {
        terminate!();
    }
    let f = i32::cast_from(ids[i]);
    let mut e0 = F::new(0.0);
    let mut e1 = F::new(0.0);
    let mut e2 = F::new(0.0);
    if f >= 0 {
        let fu = f as usize;
        let wu = w as usize;
        let qx = F::cast_from((i % wu) as u32) + F::new(0.5);
        let qy = F::cast_from((i / wu) as u32) + F::new(0.5);
        let t = corners::<F, I>(pos, faces, fu);
        let (ax, ay, bx, by, cx, cy) = (t.ax - qx, t.ay - qy, t.bx - qx, t.by - qy, t.cx - qx, t.cy - qy);
        e0 = cross2::<F>(bx, by, cx, cy);
        e1 = cross2::<F>(cx, cy, ax, ay);
        e2 = cross2::<F>(ax, ay, bx, by);
        let area = e0 + e1 + e2;
        e0 /= area;
        e1 /= area;
        e2 /= area;
    }
    out[3 * i] = e0;
    out[3 * i + 1] = e1;
    out[3 * i + 2] = e2;
}

/// Per-pixel attributes `[HW, C]` from `attr` `[A, C]` through the raster.
#[cube(launch)]
fn interpolate_kernel<F: Float, I: Int>(
    attr: &Tensor<F>,
    bary: &Tensor<F>,
    attr_faces: &Tensor<I>,
    ids: &Tensor<I>,
    out: &mut Tensor<F>,
    c: u32,
    #[define(F, I)] _dtypes: [ElemType; 2],
) {
    let i = ABSOLUTE_POS;
    if i >= ids.len() {
        terminate!();
    }
    let cu = c as usize;
    let f = i32::cast_from(ids[i]);
    for ch in 0..cu {
        let mut v = F::new(0.0);
        if f >= 0 {
            let fu = f as usize;
            for k in 0..3usize {
                let corner = u32::cast_from(attr_faces[3 * fu + k]) as usize;
                v += bary[3 * i + k] * attr[corner * cu + ch];
            }
        }
        out[i * cu + ch] = v;
    }
}

/// `v` limited to `0..=hi` (and 0 when `hi` is negative).
#[cube]
fn clamp_index(v: i32, hi: i32) -> usize {
    let mut out = v;
    if out > hi {
        out = hi;
    }
    if out < 0 {
        out = 0;
    }
    out as usize
}

/// Bilinear lookup `[N, C]` of `tex` `[TH, TW, C]` at `uv` `[N, 2]` (v up,
/// clamped at the borders), as `kernels::Bilinear`.
#[cube(launch)]
fn texture_kernel<F: Float>(tex: &Tensor<F>, uv: &Tensor<F>, out: &mut Tensor<F>, tw: u32, th: u32, c: u32, #[define(F)] _dtype: ElemType) {
    let i = ABSOLUTE_POS;
    if i >= uv.len() / 2 {
        terminate!();
    }
    let rx = uv[2 * i] * F::cast_from(tw) - F::new(0.5);
    let ry = (F::new(1.0) - uv[2 * i + 1]) * F::cast_from(th) - F::new(0.5);
    let x = F::clamp(rx, F::new(0.0), F::cast_from(tw - 1));
    let y = F::clamp(ry, F::new(0.0), F::cast_from(th - 1));
    let x0 = clamp_index(i32::cast_from(x), tw as i32 - 2);
    let y0 = clamp_index(i32::cast_from(y), th as i32 - 2);
    let x1 = clamp_index(x0 as i32 + 1, tw as i32 - 1);
    let y1 = clamp_index(y0 as i32 + 1, th as i32 - 1);
    let fx = x - F::cast_from(x0 as u32);
    let fy = y - F::cast_from(y0 as u32);
    let cu = c as usize;
    let twu = tw as usize;
    for ch in 0..cu {
        let v00 = tex[(y0 * twu + x0) * cu + ch];
        let v01 = tex[(y0 * twu + x1) * cu + ch];
        let v10 = tex[(y1 * twu + x0) * cu + ch];
        let v11 = tex[(y1 * twu + x1) * cu + ch];
        let one = F::new(1.0);
        out[i * cu + ch] = (one - fx) * (one - fy) * v00 + fx * (one - fy) * v01 + (one - fx) * fy * v10 + fx * fy * v11;
    }
}

/// Squared distance from `(qx, qy)` to the segment `p -> p + d`.
#[cube]
fn segment_dist2<F: Float>(qx: F, qy: F, px: F, py: F, dx: F, dy: F) -> F {
    let wx = qx - px;
    let wy = qy - py;
    let len2 = F::max(dx * dx + dy * dy, F::new(1e-20));
    let t = F::clamp((wx * dx + wy * dy) / len2, F::new(0.0), F::new(1.0));
    let ex = wx - dx * t;
    let ey = wy - dy * t;
    ex * ex + ey * ey
}

/// SoftRas silhouette `1 - prod_f (1 - D_f)` per pixel over the faces
/// within the cut-off, `D = sigmoid(+-d^2 / sigma)` (+ inside).
#[cube(launch)]
fn soft_kernel<F: Float, I: Int>(
    pos: &Tensor<F>,
    faces: &Tensor<I>,
    out: &mut Tensor<F>,
    w: u32,
    sigma: f32,
    cutoff: f32,
    #[define(F, I)] _dtypes: [ElemType; 2],
) {
    let sigma = F::cast_from(sigma);
    let cutoff = F::cast_from(cutoff);
    let i = ABSOLUTE_POS;
    if i >= out.len() {
        terminate!();
    }
    let wu = w as usize;
    let qx = F::cast_from((i % wu) as u32) + F::new(0.5);
    let qy = F::cast_from((i / wu) as u32) + F::new(0.5);
    let r2 = cutoff * cutoff;
    let mut log_open = F::new(0.0);
    let nf = faces.len() / 3;
    for f in 0..nf {
        let t = corners::<F, I>(pos, faces, f);
        let (ax, ay, bx, by, cx, cy) = (t.ax, t.ay, t.bx, t.by, t.cx, t.cy);
        let near_x = qx >= F::min(ax, F::min(bx, cx)) - cutoff && qx <= F::max(ax, F::max(bx, cx)) + cutoff;
        let near_y = qy >= F::min(ay, F::min(by, cy)) - cutoff && qy <= F::max(ay, F::max(by, cy)) + cutoff;
        if near_x && near_y {
            // The winding's sign (+1 for a degenerate face, as f32::signum(0.0)).
            let mut orient = F::new(1.0);
            if cross2::<F>(bx - ax, by - ay, cx - ax, cy - ay) < F::new(0.0) {
                orient = F::new(-1.0);
            }
            let s0 = cross2::<F>(bx - ax, by - ay, qx - ax, qy - ay) * orient;
            let s1 = cross2::<F>(cx - bx, cy - by, qx - bx, qy - by) * orient;
            let s2 = cross2::<F>(ax - cx, ay - cy, qx - cx, qy - cy) * orient;
            let inside = s0 >= F::new(0.0) && s1 >= F::new(0.0) && s2 >= F::new(0.0);
            let d0 = segment_dist2::<F>(qx, qy, ax, ay, bx - ax, by - ay);
            let d1 = segment_dist2::<F>(qx, qy, bx, by, cx - bx, cy - by);
            let d2 = segment_dist2::<F>(qx, qy, cx, cy, ax - cx, ay - cy);
            let d = F::min(d0, F::min(d1, d2));
            let mut sd = d;
            if !inside {
                sd = F::new(0.0) - d;
            }
            if sd > F::new(0.0) - r2 {
                let prob = F::new(1.0) / (F::new(1.0) + F::exp(F::new(0.0) - sd / sigma));
                log_open += F::ln(F::max(F::new(1.0) - prob, F::new(1e-6)));
            }
        }
    }
    out[i] = F::new(1.0) - F::exp(log_open);
}

/// GPU tensors are copied to the host for the backward passes.
impl HostTensors for CubeBackend {}

/// The visible face per pixel (the forward hard raster).
fn raster_faces(p: FloatTensor<CubeBackend>, f: IntTensor<CubeBackend>, h: usize, w: usize) -> IntTensor<CubeBackend> {
    let (p, f) = (into_contiguous(p), into_contiguous(f));
    let (dtypes, dtype) = (dtypes(&p, &f), f.dtype);
    launch!(raster_kernel, f, vec![h, w], dtype, h * w; [p, f] [w as u32, BACKGROUND as i32, dtypes])
}

/// The barycentrics of each pixel centre in its face.
fn raster_bary(p: FloatTensor<CubeBackend>, f: IntTensor<CubeBackend>, ids: &IntTensor<CubeBackend>) -> FloatTensor<CubeBackend> {
    let (p, f, ids) = (into_contiguous(p), into_contiguous(f), into_contiguous(ids.clone()));
    let [h, w] = [ids.meta.shape()[0], ids.meta.shape()[1]];
    let (dtypes, dtype) = (dtypes(&p, &f), p.dtype);
    launch!(bary_kernel, p, vec![h, w, 3], dtype, h * w; [p, f, ids] [w as u32, dtypes])
}

impl RasterBackend for CubeBackend {
    fn rasterize(p: FloatTensor<Self>, f: IntTensor<Self>, h: usize, w: usize) -> (IntTensor<Self>, FloatTensor<Self>) {
        let ids = raster_faces(p.clone(), f.clone(), h, w);
        let bary = raster_bary(p, f, &ids);
        (ids, bary)
    }

    fn interpolate(a: FloatTensor<Self>, b: FloatTensor<Self>, af: IntTensor<Self>, ids: IntTensor<Self>) -> FloatTensor<Self> {
        let (a, b, af, ids) = (into_contiguous(a), into_contiguous(b), into_contiguous(af), into_contiguous(ids));
        let [h, w] = [ids.meta.shape()[0], ids.meta.shape()[1]];
        let c = a.meta.shape()[1];
        let (dtypes, dtype) = (dtypes(&a, &af), a.dtype);
        launch!(interpolate_kernel, a, vec![h, w, c], dtype, h * w; [a, b, af, ids] [c as u32, dtypes])
    }

    fn texture(t: FloatTensor<Self>, uv: FloatTensor<Self>) -> FloatTensor<Self> {
        let (t, uv) = (into_contiguous(t), into_contiguous(uv));
        let ts = t.meta.shape().to_vec();
        let mut shape = uv.meta.shape().to_vec();
        *shape.last_mut().expect("uv has a last axis") = ts[2];
        let n: usize = shape.iter().product::<usize>() / ts[2];
        let (storage, dtype) = (dtype_to_storage_type(t.dtype), t.dtype);
        launch!(texture_kernel, t, shape, dtype, n; [t, uv] [ts[1] as u32, ts[0] as u32, ts[2] as u32, storage])
    }

    fn soft_silhouette(p: FloatTensor<Self>, f: IntTensor<Self>, h: usize, w: usize, sigma: f32) -> FloatTensor<Self> {
        let (p, f) = (into_contiguous(p), into_contiguous(f));
        let (dtypes, dtype) = (dtypes(&p, &f), p.dtype);
        launch!(soft_kernel, p, vec![h, w], dtype, h * w; [p, f] [w as u32, sigma, soft_cutoff(sigma), dtypes])
    }
}

#[cfg(test)]
mod tests;
