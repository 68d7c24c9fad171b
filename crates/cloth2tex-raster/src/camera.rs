//! Orthographic front and back cameras.
//!
//! Convention (used everywhere in cloth2tex): world y is up; the front camera
//! sits on +z looking down -z, the back camera on -z looking down +z. Image x
//! runs to the right, image y down, pixel centres at half-integers. So world
//! +x is image right in the front view and image left in the back view.
//! Depth is the distance in front of the camera plane: smaller is nearer.

use cloth2tex_mesh::Panel;
use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

/// An orthographic camera looking at the garment from the front or back.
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

    /// Image x, image y (pixels) and depth (metres) of a world point.
    pub fn project(&self, p: Vec3) -> Vec3 {
        let (sx, depth) = match self.view {
            Panel::Front => (1.0, -p.z),
            Panel::Back => (-1.0, p.z),
        };
        Vec3::new(
            0.5 * self.width as f32 + sx * (p.x - self.centre.x) * self.scale,
            0.5 * self.height as f32 - (p.y - self.centre.y) * self.scale,
            depth,
        )
    }

    /// Unit vector from the scene toward the camera.
    pub fn toward_camera(&self) -> Vec3 {
        match self.view {
            Panel::Front => Vec3::Z,
            Panel::Back => Vec3::NEG_Z,
        }
    }
}
