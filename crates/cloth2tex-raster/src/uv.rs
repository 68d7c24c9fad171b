//! The UV layout rasterised: which texels of a square texture a mesh's
//! panels use, and the face and barycentrics of each (where on the surface
//! it lies).

use cloth2tex_mesh::Mesh;
use glam::Vec3;
use image::{GrayImage, Luma};

use crate::plain::raster_hard_bary;

/// Which texels the UV panels use, and where on the surface each one lies.
pub struct UvRaster {
    /// Texture size.
    pub size: u32,
    /// Face per texel (-1 outside the panels).
    pub face: Vec<i64>,
    /// Barycentrics per texel.
    pub bary: Vec<f32>,
}

impl UvRaster {
    /// Rasterises the mesh's UV layout at `size` x `size`.
    pub fn new(mesh: &Mesh, size: u32) -> Self {
        let s = size as f32;
        let uvp: Vec<Vec3> = mesh.uvs.iter().map(|uv| Vec3::new(uv.x * s, (1.0 - uv.y) * s, 0.0)).collect();
        let (face, bary) = raster_hard_bary(&uvp, &mesh.face_uvs, size as usize, size as usize);
        UvRaster { size, face, bary }
    }

    /// The mask of texels the panels use.
    pub fn used(&self) -> GrayImage {
        GrayImage::from_fn(self.size, self.size, |x, y| Luma([if self.face[(y * self.size + x) as usize] >= 0 { 255 } else { 0 }]))
    }
}
