//! Phase II of cloth2tex: completing the holes that Phase I leaves in a UV
//! texture, with the Pix2PixHD network or a classical baseline.

pub mod blend;
pub mod dataset;
mod diffusion;
pub mod network;

use std::sync::Arc;

use image::{GrayImage, RgbaImage};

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
}

/// Completes `texture`: texels inside `panels` (255) but outside `observed`
/// (255) are filled by `method`; observed texels are kept (Pix2PixHD also
/// replaces a one-texel band around the holes).
pub fn inpaint(texture: &RgbaImage, observed: &GrayImage, panels: &GrayImage, method: &Method) -> RgbaImage {
    match method {
        Method::None => texture.clone(),
        Method::Diffusion => diffuse(texture, observed, panels),
        Method::Pix2PixHd(model) => model.complete(texture, observed, panels),
    }
}
