//! The differentiable rasterisation primitives as burn custom operations
//! (a backend extension), with their own backward passes.

// NdArray is deprecated upstream but still served by the same host path.
#![allow(deprecated)]

mod autodiff;
mod cpu;
#[cfg(feature = "wgpu")]
mod cube;
mod host;
pub(crate) mod kernels;

use burn::backend::tensor::{FloatTensor, IntTensor};
use burn::backend::{backend_extension, Backend};

// The wgpu backend runs its backward passes on the host too.
#[cfg(feature = "wgpu")]
pub(crate) use host::HostTensors;

/// Rasterisation primitives. Positions are `[V, 3]` (pixel x, pixel y, depth);
/// faces are `[F, 3]` vertex indices.
#[backend_extension(Autodiff, Flex, NdArray, Cube: cfg(feature = "wgpu"))]
pub trait RasterBackend: Backend {
    /// Hard raster with a z-buffer: the visible face per pixel `[H, W]` (-1
    /// for background; not differentiable) and the barycentric coordinates
    /// `[H, W, 3]` of each pixel centre in it (differentiable with respect
    /// to `positions`).
    fn rasterize(positions: FloatTensor<Self>, faces: IntTensor<Self>, height: usize, width: usize) -> (IntTensor<Self>, FloatTensor<Self>);
    /// Per-pixel attributes `[H, W, C]` from `attributes` `[A, C]` indexed per
    /// face corner by `attribute_faces` `[F, 3]`; differentiable with respect to
    /// the attributes and the barycentrics.
    fn interpolate(
        attributes: FloatTensor<Self>,
        bary: FloatTensor<Self>,
        attribute_faces: IntTensor<Self>,
        face_ids: IntTensor<Self>,
    ) -> FloatTensor<Self>;
    /// Bilinear lookup of `texture` `[TH, TW, C]` at `uv` `[..., 2]` (v up) ->
    /// `[..., C]`; differentiable with respect to both.
    fn texture(texture: FloatTensor<Self>, uv: FloatTensor<Self>) -> FloatTensor<Self>;
    /// SoftRas silhouette `[H, W]` with sharpness `sigma` (pixels squared);
    /// differentiable with respect to `positions`.
    fn soft_silhouette(positions: FloatTensor<Self>, faces: IntTensor<Self>, height: usize, width: usize, sigma: f32) -> FloatTensor<Self>;
}
