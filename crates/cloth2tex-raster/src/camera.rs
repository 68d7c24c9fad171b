//! Orthographic and perspective cameras looking at the garment from the
//! front or the back.
//!
//! Convention (used everywhere in cloth2tex): world y is up; the front camera
//! sits on +z looking down -z, the back camera on -z looking down +z. Image x
//! runs to the right, image y down, pixel centres at half-integers. So world
//! +x is image right in the front view and image left in the back view.
//! Depth is the distance in front of the camera: smaller is nearer.

use burn::tensor::{Tensor, TensorData};
use cloth2tex_mesh::Panel;
use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

/// What every camera offers: points and tensors of points to pixels.
pub trait Projection {
    /// Image x, image y (pixels) and depth of a world point.
    fn project(&self, p: Vec3) -> Vec3;
    /// `[V, 3]` world positions to `[V, 3]` (pixel x, pixel y, depth), differentiably.
    fn project_tensor(&self, positions: Tensor<2>) -> Tensor<2>;
    /// Image size (width, height).
    fn size(&self) -> (u32, u32);
    /// Unit vector from the scene toward the camera.
    fn toward_camera(&self) -> Vec3;
}

fn side_signs(view: Panel) -> (f32, f32) {
    // (image x per world x, depth per world z)
    match view {
        Panel::Front => (1.0, -1.0),
        Panel::Back => (-1.0, 1.0),
    }
}

fn view_axis(view: Panel) -> Vec3 {
    match view {
        Panel::Front => Vec3::Z,
        Panel::Back => Vec3::NEG_Z,
    }
}

/// `positions * diag(scale) + offset`, row-wise.
fn affine(positions: Tensor<2>, scale: [f32; 3], offset: [f32; 3]) -> Tensor<2> {
    let device = positions.device();
    let m = Tensor::<2>::from_data(
        TensorData::new(vec![scale[0], 0.0, 0.0, 0.0, scale[1], 0.0, 0.0, 0.0, scale[2]], [3, 3]),
        &device,
    );
    let b = Tensor::<2>::from_data(TensorData::new(offset.to_vec(), [1, 3]), &device);
    positions.matmul(m) + b
}

/// An orthographic camera.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct OrthoCamera {
    /// Which side it looks from.
    pub view: Panel,
    /// World (x, y) at the image centre.
    pub centre: Vec2,
    /// Pixels per metre.
    pub scale: f32,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
}

impl OrthoCamera {
    /// A camera that frames the (x, y) box `lo..hi` centred in a `width` x
    /// `height` image, leaving `margin` (a fraction of the image) on each side.
    pub fn framing(view: Panel, lo: Vec3, hi: Vec3, width: u32, height: u32, margin: f32) -> Self {
        let size = (hi - lo).truncate().max(Vec2::splat(1e-6));
        let usable = Vec2::new(width as f32, height as f32) * (1.0 - 2.0 * margin);
        let scale = (usable.x / size.x).min(usable.y / size.y);
        OrthoCamera { view, centre: ((lo + hi) * 0.5).truncate(), scale, width, height }
    }

    /// The same framing seen from the other side.
    pub fn flipped(&self) -> Self {
        let view = match self.view {
            Panel::Front => Panel::Back,
            Panel::Back => Panel::Front,
        };
        OrthoCamera { view, ..*self }
    }
}

impl Projection for OrthoCamera {
    fn project(&self, p: Vec3) -> Vec3 {
        let (sx, sz) = side_signs(self.view);
        Vec3::new(
            0.5 * self.width as f32 + sx * (p.x - self.centre.x) * self.scale,
            0.5 * self.height as f32 - (p.y - self.centre.y) * self.scale,
            sz * p.z,
        )
    }

    fn project_tensor(&self, positions: Tensor<2>) -> Tensor<2> {
        let (sx, sz) = side_signs(self.view);
        let s = self.scale;
        affine(
            positions,
            [sx * s, -s, sz],
            [0.5 * self.width as f32 - sx * s * self.centre.x, 0.5 * self.height as f32 + s * self.centre.y, 0.0],
        )
    }

    fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    fn toward_camera(&self) -> Vec3 {
        view_axis(self.view)
    }
}

/// A pinhole camera on the view axis through `centre`, `distance` metres
/// from the plane z = 0, looking at it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PerspectiveCamera {
    /// Which side it looks from.
    pub view: Panel,
    /// World (x, y) at the image centre.
    pub centre: Vec2,
    /// Distance from the plane z = 0 (metres).
    pub distance: f32,
    /// Focal length in pixels.
    pub focal: f32,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
}

impl Projection for PerspectiveCamera {
    fn project(&self, p: Vec3) -> Vec3 {
        let (sx, sz) = side_signs(self.view);
        let depth = self.distance + sz * p.z;
        Vec3::new(
            0.5 * self.width as f32 + sx * self.focal * (p.x - self.centre.x) / depth,
            0.5 * self.height as f32 - self.focal * (p.y - self.centre.y) / depth,
            depth,
        )
    }

    fn project_tensor(&self, positions: Tensor<2>) -> Tensor<2> {
        let (sx, sz) = side_signs(self.view);
        let n = positions.dims()[0];
        // Camera frame: (sx (x - cx), -(y - cy), distance + sz z).
        let cam = affine(positions, [sx, -1.0, sz], [-sx * self.centre.x, self.centre.y, self.distance]);
        let depth = cam.clone().slice([0..n, 2..3]);
        let xy = cam.slice([0..n, 0..2]) / depth.clone() * self.focal;
        let half = Tensor::<2>::from_data(
            TensorData::new(vec![0.5 * self.width as f32, 0.5 * self.height as f32], [1, 2]),
            &xy.device(),
        );
        Tensor::cat(vec![xy + half, depth], 1)
    }

    fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    fn toward_camera(&self) -> Vec3 {
        view_axis(self.view)
    }
}
