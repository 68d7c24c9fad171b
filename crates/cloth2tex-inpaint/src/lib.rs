//! Phase II of cloth2tex: completing the holes that Phase I leaves in a UV
//! texture, with the Pix2PixHD network or a classical baseline.

pub mod blend;
pub mod dataset;
pub mod delight;
mod diffusion;
pub mod network;

use std::sync::Arc;

use image::{GrayImage, RgbImage, RgbaImage};

pub use diffusion::diffuse;
pub use network::model::{ModelError, Pix2PixHd};

/// An inpainting method.
#[derive(Clone)]
pub enum Method {
    /// Keep the texture as Phase I left it.
    None,
    /// UV-constrained diffusion: unobserved texels take the smooth
    /// (harmonic) continuation of the observed ones, inside the panels only.
    Diffusion,
    /// The trained Pix2PixHD generator, blended into the residual mask.
    Pix2PixHd(Arc<Pix2PixHd>),
}

impl Method {
    /// The method's name on the command line and in reports.
    pub fn name(&self) -> &'static str {
        match self {
            Method::None => "none",
            Method::Diffusion => "ns",
            Method::Pix2PixHd(_) => "pix2pixhd",
        }
    }

    /// Whether the method reads [`Coarse::normals`] (a model trained with them).
    pub fn reads_normals(&self) -> bool {
        matches!(self, Method::Pix2PixHd(model) if model.config.normals || model.delight)
    }

    /// Whether the method takes baked light out of the texture itself (a
    /// model trained on delit textures, [`delight`]).
    pub fn delights(&self) -> bool {
        matches!(self, Method::Pix2PixHd(model) if model.delight)
    }
}

/// Phase I's result as Phase II reads it; the images have one size, but
/// the normals may be left empty (0 x 0) for a method that does not read
/// them ([`Method::reads_normals`]), since making them costs a UV raster.
#[derive(Clone, Copy)]
pub struct Coarse<'a> {
    /// The recovered texture.
    pub texture: &'a RgbaImage,
    /// Its observed texels (255).
    pub observed: &'a GrayImage,
    /// The UV panels (255).
    pub panels: &'a GrayImage,
    /// The fitted surface's normals per texel, in the frame of the camera
    /// facing it (`cloth2tex_fit::Fit::normal_map`).
    pub normals: &'a RgbImage,
}

/// Completes Phase I's texture: texels inside the panels but outside the
/// observed ones are filled by `method`; observed texels are kept (Pix2PixHD
/// also replaces the band its model names around the holes, or every texel).
pub fn inpaint(coarse: Coarse, method: &Method) -> RgbaImage {
    match method {
        Method::None => coarse.texture.clone(),
        Method::Diffusion => diffuse(coarse.texture, coarse.observed, coarse.panels),
        Method::Pix2PixHd(model) => model.complete(coarse),
    }
}
