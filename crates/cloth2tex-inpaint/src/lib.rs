//! Phase II of cloth2tex: completing the holes that Phase I leaves in a UV
//! texture. Classical methods here; the learned Pix2PixHD inpainter is the
//! subject of its own issue.

mod diffusion;

use image::{GrayImage, RgbaImage};

pub use diffusion::diffuse;

/// An inpainting method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Keep the texture as Phase I left it.
    None,
    /// UV-constrained diffusion: unobserved texels take the smooth
    /// (harmonic) continuation of the observed ones, inside the panels only.
    Diffusion,
}

impl Method {
    /// The method's name on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Method::None => "none",
            Method::Diffusion => "ns",
        }
    }
}

/// Completes `texture`: texels inside `panels` (255) but outside `observed`
/// (255) are filled by `method`; observed texels are kept.
pub fn inpaint(texture: &RgbaImage, observed: &GrayImage, panels: &GrayImage, method: Method) -> RgbaImage {
    match method {
        Method::None => texture.clone(),
        Method::Diffusion => diffuse(texture, observed, panels),
    }
}
