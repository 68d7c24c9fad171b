//! The differentiable rasterisation primitives as burn custom operations
//! (a backend extension), with their own backward passes.

// NdArray is deprecated upstream but still served by the same host path.
#![allow(deprecated)]

mod autodiff;
#[cfg(feature = "wgpu")]
mod cube;
mod host;
pub mod kernels;

use burn::backend::tensor::{FloatTensor, IntTensor};
use burn::backend::{backend_extension, Backend, Flex, NdArray, TensorMetadata};

pub(crate) use host::HostTensors;
use host::{faces, float_tensor, floats, ints, points};

/// Rasterisation primitives. Positions are `[V, 3]` (pixel x, pixel y, depth);
/// faces are `[F, 3]` vertex indices.
#[backend_extension(Autodiff, Flex, NdArray, Cube: cfg(feature = "wgpu"))]
pub trait RasterBackend: Backend {
    /// Hard raster with a z-buffer: the visible face per pixel `[H, W]` (-1
    /// for background; not differentiable) and the barycentric coordinates
    /// `[H, W, 3]` of each pixel centre in it (differentiable with respect
    /// to `positions`).
    fn raster(positions: FloatTensor<Self>, faces: IntTensor<Self>, height: usize, width: usize) -> (IntTensor<Self>, FloatTensor<Self>);
    /// Per-pixel attributes `[H, W, C]` from `attributes` `[A, C]` indexed per
    /// face corner by `attribute_faces` `[F, 3]`; differentiable with respect to
    /// the attributes and the barycentrics.
    fn raster_interpolate(
        attributes: FloatTensor<Self>,
        bary: FloatTensor<Self>,
        attribute_faces: IntTensor<Self>,
        face_ids: IntTensor<Self>,
    ) -> FloatTensor<Self>;
    /// Bilinear lookup of `texture` `[TH, TW, C]` at `uv` `[..., 2]` (v up) ->
    /// `[..., C]`; differentiable with respect to both.
    fn raster_texture(texture: FloatTensor<Self>, uv: FloatTensor<Self>) -> FloatTensor<Self>;
    /// SoftRas silhouette `[H, W]` with sharpness `sigma` (pixels squared);
    /// differentiable with respect to `positions`.
    fn raster_soft_silhouette(positions: FloatTensor<Self>, faces: IntTensor<Self>, height: usize, width: usize, sigma: f32) -> FloatTensor<Self>;
}

/// The CPU implementation shared by every CPU backend.
pub(crate) mod cpu {
    use super::*;

    pub fn raster<B: HostTensors>(positions: FloatTensor<B>, f: IntTensor<B>, h: usize, w: usize) -> (IntTensor<B>, FloatTensor<B>) {
        let device = positions.device();
        let (face, bary) = kernels::raster_hard_bary(&points::<B>(&positions), &faces::<B>(&f), h, w);
        (B::int_from_data(burn::tensor::TensorData::new(face, [h, w]), &device), float_tensor::<B>(bary, &[h, w, 3], &device))
    }

    pub fn interpolate<B: HostTensors>(attr: FloatTensor<B>, bary: FloatTensor<B>, af: IntTensor<B>, ids: IntTensor<B>) -> FloatTensor<B> {
        let device = attr.device();
        let shape = ids.shape().to_vec();
        let (a, ashape) = floats::<B>(&attr);
        let c = ashape[1];
        let out = kernels::interpolate_forward(&a, c, &faces::<B>(&af), &ints::<B>(&ids), &floats::<B>(&bary).0);
        float_tensor::<B>(out, &[shape[0], shape[1], c], &device)
    }

    pub fn texture<B: HostTensors>(tex: FloatTensor<B>, uv: FloatTensor<B>) -> FloatTensor<B> {
        let device = tex.device();
        let (t, ts) = floats::<B>(&tex);
        let (u, mut us) = floats::<B>(&uv);
        let out = kernels::texture_forward(&t, ts[1], ts[0], ts[2], &u);
        *us.last_mut().expect("uv has a last axis") = ts[2];
        float_tensor::<B>(out, &us, &device)
    }

    pub fn soft_silhouette<B: HostTensors>(positions: FloatTensor<B>, f: IntTensor<B>, h: usize, w: usize, sigma: f32) -> FloatTensor<B> {
        let device = positions.device();
        let out = kernels::soft_silhouette_forward(&points::<B>(&positions), &faces::<B>(&f), h, w, sigma);
        float_tensor::<B>(out, &[h, w], &device)
    }
}

macro_rules! cpu_backend {
    ($backend:ty) => {
        impl RasterBackend for $backend {
            fn raster(p: FloatTensor<Self>, f: IntTensor<Self>, h: usize, w: usize) -> (IntTensor<Self>, FloatTensor<Self>) {
                cpu::raster::<Self>(p, f, h, w)
            }
            fn raster_interpolate(a: FloatTensor<Self>, b: FloatTensor<Self>, af: IntTensor<Self>, ids: IntTensor<Self>) -> FloatTensor<Self> {
                cpu::interpolate::<Self>(a, b, af, ids)
            }
            fn raster_texture(t: FloatTensor<Self>, uv: FloatTensor<Self>) -> FloatTensor<Self> {
                cpu::texture::<Self>(t, uv)
            }
            fn raster_soft_silhouette(p: FloatTensor<Self>, f: IntTensor<Self>, h: usize, w: usize, s: f32) -> FloatTensor<Self> {
                cpu::soft_silhouette::<Self>(p, f, h, w, s)
            }
        }
    };
}

cpu_backend!(Flex);
cpu_backend!(NdArray);
