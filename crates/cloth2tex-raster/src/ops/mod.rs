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
    /// Hard raster with a z-buffer: the visible face per pixel `[H, W]`
    /// (-1 for background). Not differentiable.
    fn raster_faces(positions: FloatTensor<Self>, faces: IntTensor<Self>, height: usize, width: usize) -> IntTensor<Self>;
    /// Barycentric coordinates `[H, W, 3]` of each pixel centre in its face
    /// (`face_ids` `[H, W]`); differentiable with respect to `positions`.
    fn raster_bary(positions: FloatTensor<Self>, faces: IntTensor<Self>, face_ids: IntTensor<Self>) -> FloatTensor<Self>;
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

    pub fn raster_faces<B: HostTensors>(positions: FloatTensor<B>, f: IntTensor<B>, h: usize, w: usize) -> IntTensor<B> {
        let device = positions.device();
        let (face, _) = kernels::raster_hard(&points::<B>(&positions), &faces::<B>(&f), h, w);
        B::int_from_data(burn::tensor::TensorData::new(face, [h, w]), &device)
    }

    pub fn raster_bary<B: HostTensors>(positions: FloatTensor<B>, f: IntTensor<B>, ids: IntTensor<B>) -> FloatTensor<B> {
        let device = positions.device();
        let shape = ids.shape().to_vec();
        let out = kernels::bary_forward(&points::<B>(&positions), &faces::<B>(&f), &ints::<B>(&ids), shape[1]);
        float_tensor::<B>(out, &[shape[0], shape[1], 3], &device)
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
            fn raster_faces(p: FloatTensor<Self>, f: IntTensor<Self>, h: usize, w: usize) -> IntTensor<Self> {
                cpu::raster_faces::<Self>(p, f, h, w)
            }
            fn raster_bary(p: FloatTensor<Self>, f: IntTensor<Self>, ids: IntTensor<Self>) -> FloatTensor<Self> {
                cpu::raster_bary::<Self>(p, f, ids)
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
