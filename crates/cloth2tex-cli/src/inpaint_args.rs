//! Choosing the inpainting method on the command line (`fit`, `batch`, `eval`).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use cloth2tex_inpaint::{inpaint, Method, Pix2PixHd};
use image::{GrayImage, RgbaImage};

/// The shipped Pix2PixHD model, in the repository.
pub const DEFAULT_MODEL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/inpaint.safetensors");

/// The method called `name` (`pix2pixhd`, `ns`, `none`); `pix2pixhd` loads `model`.
pub fn method(name: &str, model: &Path) -> Result<Method> {
    Ok(match name {
        "none" => Method::None,
        "ns" => Method::Diffusion,
        "pix2pixhd" => {
            let m = Pix2PixHd::load(model).with_context(|| "loading the Pix2PixHD model (or pick another method with --inpaint ns|none)")?;
            Method::Pix2PixHd(Arc::new(m))
        }
        other => bail!("unknown inpainting method `{other}` (pix2pixhd, ns, none)"),
    })
}

/// Phase II options of `fit` and `batch`.
#[derive(clap::Args, Clone)]
pub struct InpaintArgs {
    /// How the texels no photo saw are filled: `pix2pixhd` (the trained
    /// network), `ns` (UV-constrained diffusion) or `none`.
    #[arg(long, default_value = "pix2pixhd")]
    pub inpaint: String,
    /// The Pix2PixHD model file.
    #[arg(long, default_value = DEFAULT_MODEL)]
    pub model: PathBuf,
}

impl InpaintArgs {
    /// The chosen method, its model loaded.
    pub fn method(&self) -> Result<Method> {
        method(&self.inpaint, &self.model)
    }
}

/// The UV panels of a recovered texture: its opaque texels.
pub fn panels(texture: &RgbaImage) -> GrayImage {
    GrayImage::from_fn(texture.width(), texture.height(), |x, y| image::Luma([if texture.get_pixel(x, y)[3] > 0 { 255 } else { 0 }]))
}

/// Completes a Phase I texture; returns it and the seconds taken.
pub fn complete(texture: &RgbaImage, observed: &GrayImage, method: &Method) -> (RgbaImage, f64) {
    let start = Instant::now();
    let done = inpaint(texture, observed, &panels(texture), method);
    (done, start.elapsed().as_secs_f64())
}
