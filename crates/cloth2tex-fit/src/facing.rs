//! The fitted surface's normals over the UV texture, each in the frame of
//! the photo that sees its texel most squarely (x to the image's right, y
//! up, z toward the camera). Studio light is set up around the camera, so
//! the shading a photo bakes into a texel is mostly a function of this
//! normal: Phase II reads it to take baked light out of the texture.

use cloth2tex_mesh::Mesh;
use cloth2tex_raster::{Projection, UvRaster};
use glam::Vec3;
use image::{Rgb, RgbImage};

use crate::bake::at;
use crate::report::Fit;

/// A normal's components in [-1, 1] as 8-bit channels (0 maps to 127.5).
pub fn encode_normal(n: Vec3) -> Rgb<u8> {
    Rgb(n.to_array().map(|c| ((c.clamp(-1.0, 1.0) + 1.0) * 127.5).round() as u8))
}

/// `mesh`'s normals at each texel of a `size` x `size` texture, in the
/// frame of whichever of the two view directions `towards` (unit vectors
/// from the scene toward each camera, along the depth axis) faces the texel
/// more ([`encode_normal`]; texels outside the panels hold the zero
/// vector). A camera looking along the depth axis sees the world's frame,
/// turned half a circle about the vertical for the back.
pub fn normal_map(mesh: &Mesh, towards: [Vec3; 2], size: u32) -> RgbImage {
    let uv = UvRaster::new(mesh, size);
    let normals = mesh.vertex_normals();
    RgbImage::from_fn(size, size, |x, y| {
        let Some(n) = at(&uv, mesh, &normals, (y * size + x) as usize) else { return encode_normal(Vec3::ZERO) };
        let n = n.normalize_or_zero();
        let t = if n.dot(towards[0]) >= n.dot(towards[1]) { towards[0] } else { towards[1] };
        encode_normal(Vec3::new(n.x * t.z, n.y, n.z * t.z))
    })
}

impl Fit {
    /// The fitted mesh's [`normal_map`] over the texture, for its two cameras.
    pub fn normal_map(&self) -> RgbImage {
        normal_map(&self.mesh, self.cameras.map(|c| c.toward_camera()), self.texture.width())
    }
}
