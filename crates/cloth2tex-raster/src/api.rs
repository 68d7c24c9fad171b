//! The differentiable primitives on user tensors. Each runs on whatever
//! device its inputs live on (Flex, NdArray, their `.autodiff()` versions).

use burn::backend::Dispatch;
use burn::tensor::{Device, Int, Tensor, TensorData};

use crate::check;
use crate::ops::RasterBackend;

/// Mesh faces (`[u32; 3]` vertex or UV indices) as the `[F, 3]` int tensor
/// the ops take.
pub fn faces_tensor(faces: &[[u32; 3]], device: &Device) -> Tensor<2, Int> {
    let flat: Vec<i64> = faces.iter().flatten().map(|&i| i as i64).collect();
    Tensor::from_data(TensorData::new(flat, [faces.len(), 3]), device)
}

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
///
/// # Panics
/// With a message naming the argument, the expected and the actual shape,
/// when `positions` is not `[V, 3]`, `faces` not `[F, 3]` with indices in
/// `0..V`, or the image empty.
pub fn rasterize(positions: Tensor<2>, faces: Tensor<2, Int>, height: usize, width: usize) -> Raster {
    check::mesh("rasterize", &positions, &faces, height, width);
    let (face_ids, bary) =
        <Dispatch as RasterBackend>::rasterize(positions.clone().into_dispatch(), faces.clone().into_dispatch(), height, width);
    let (face_ids, bary) = (Tensor::<2, Int>::from_dispatch(face_ids), Tensor::<3>::from_dispatch(bary));
    Raster { face_ids, bary, positions, faces }
}

/// Interpolates `attributes` (`[A, C]`, indexed per face corner by
/// `attribute_faces` `[F, 3]`: the mesh faces for per-vertex attributes, the
/// UV faces for UVs) over a raster -> `[H, W, C]` (zero on background).
///
/// # Panics
/// With a message naming the argument, when `attribute_faces` is not one
/// `[F, 3]` row per face of the raster with indices in `0..A`, or
/// `attributes` has no channel.
pub fn interpolate(attributes: Tensor<2>, attribute_faces: Tensor<2, Int>, raster: &Raster) -> Tensor<3> {
    check::attributes(&attributes, &attribute_faces, raster.faces.dims()[0]);
    Tensor::from_dispatch(<Dispatch as RasterBackend>::interpolate(
        attributes.into_dispatch(),
        raster.bary.clone().into_dispatch(),
        attribute_faces.into_dispatch(),
        raster.face_ids.clone().into_dispatch(),
    ))
}

/// Bilinear lookup of `texture` (`[TH, TW, C]`, row 0 at v = 1) at `uv`
/// (`[H, W, 2]`), clamped at the borders -> `[H, W, C]`.
///
/// # Panics
/// With a message naming the argument, when `texture` is not `[TH, TW, C]`
/// with C in 1..=4 or `uv` not `[H, W, 2]`.
pub fn texture(texture: Tensor<3>, uv: Tensor<3>) -> Tensor<3> {
    check::texture(&texture, &uv);
    Tensor::from_dispatch(<Dispatch as RasterBackend>::texture(texture.into_dispatch(), uv.into_dispatch()))
}

/// SoftRas silhouette (`[H, W]`, values in [0, 1)): each face covers a pixel
/// with probability `sigmoid(+-d^2 / sigma)` (`d` the distance to its border in
/// pixels, + inside), combined as `1 - prod(1 - D)`.
///
/// # Panics
/// As [`rasterize`], and when `sigma` is not a positive number.
pub fn soft_silhouette(positions: Tensor<2>, faces: Tensor<2, Int>, height: usize, width: usize, sigma: f32) -> Tensor<2> {
    check::mesh("soft_silhouette", &positions, &faces, height, width);
    assert!(sigma > 0.0 && sigma.is_finite(), "soft_silhouette: `sigma` must be a positive number of squared pixels, got {sigma}");
    Tensor::from_dispatch(<Dispatch as RasterBackend>::soft_silhouette(
        positions.into_dispatch(),
        faces.into_dispatch(),
        height,
        width,
        sigma,
    ))
}
