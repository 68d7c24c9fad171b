//! The differentiable primitives on user tensors. Each runs on whatever
//! device its inputs live on (Flex, NdArray, their `.autodiff()` versions).

use burn::backend::Dispatch;
use burn::tensor::{Int, Tensor};

use crate::ops::RasterBackend;

/// The result of [`rasterize`].
#[derive(Clone, Debug)]
pub struct Raster {
    /// Visible face per pixel, `[H, W]`; -1 where no face covers the pixel.
    pub face_ids: Tensor<2, Int>,
    /// Barycentric coordinates of each pixel centre in its face, `[H, W, 3]`
    /// (zero on background); differentiable with respect to positions.
    pub bary: Tensor<3>,
    positions: Tensor<2>,
    faces: Tensor<2, Int>,
}

impl Raster {
    /// 1 where a face covers the pixel, else 0, `[H, W]`.
    pub fn mask(&self) -> Tensor<2> {
        self.face_ids.clone().greater_equal_elem(0).float()
    }

    /// Depth of the visible surface per pixel, `[H, W]` (0 on background;
    /// see `mask`), interpolated from the vertices: differentiable.
    pub fn depth(&self) -> Tensor<2> {
        let [h, w, _] = self.bary.dims();
        interpolate(self.positions.clone(), self.faces.clone(), self).slice([0..h, 0..w, 2..3]).reshape([h, w])
    }
}

/// Rasterises `faces` (`[F, 3]`) of vertices at `positions` (`[V, 3]`:
/// pixel x, pixel y, depth, as a camera's `project_tensor` gives them) into
/// a `height` x `width` image with a z-buffer.
pub fn rasterize(positions: Tensor<2>, faces: Tensor<2, Int>, height: usize, width: usize) -> Raster {
    let (face_ids, bary) =
        <Dispatch as RasterBackend>::raster(positions.clone().into_dispatch(), faces.clone().into_dispatch(), height, width);
    let (face_ids, bary) = (Tensor::<2, Int>::from_dispatch(face_ids), Tensor::<3>::from_dispatch(bary));
    Raster { face_ids, bary, positions, faces }
}

/// Interpolates `attributes` (`[A, C]`, indexed per face corner by
/// `attribute_faces` `[F, 3]`: the mesh faces for per-vertex attributes, the
/// UV faces for UVs) over a raster -> `[H, W, C]` (zero on background).
pub fn interpolate(attributes: Tensor<2>, attribute_faces: Tensor<2, Int>, raster: &Raster) -> Tensor<3> {
    Tensor::from_dispatch(<Dispatch as RasterBackend>::raster_interpolate(
        attributes.into_dispatch(),
        raster.bary.clone().into_dispatch(),
        attribute_faces.into_dispatch(),
        raster.face_ids.clone().into_dispatch(),
    ))
}

/// Bilinear lookup of `texture` (`[TH, TW, C]`, row 0 at v = 1) at `uv`
/// (`[H, W, 2]`), clamped at the borders -> `[H, W, C]`.
pub fn texture(texture: Tensor<3>, uv: Tensor<3>) -> Tensor<3> {
    Tensor::from_dispatch(<Dispatch as RasterBackend>::raster_texture(texture.into_dispatch(), uv.into_dispatch()))
}

/// SoftRas silhouette (`[H, W]`, values in [0, 1)): each face covers a pixel
/// with probability `sigmoid(+-d^2 / sigma)` (`d` the distance to its border in
/// pixels, + inside), combined as `1 - prod(1 - D)`.
pub fn soft_silhouette(positions: Tensor<2>, faces: Tensor<2, Int>, height: usize, width: usize, sigma: f32) -> Tensor<2> {
    Tensor::from_dispatch(<Dispatch as RasterBackend>::raster_soft_silhouette(
        positions.into_dispatch(),
        faces.into_dispatch(),
        height,
        width,
        sigma,
    ))
}
