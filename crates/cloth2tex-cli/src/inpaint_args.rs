//! Choosing the inpainting method on the command line (`fit`, `batch`,
//! `eval`, `bench inpaint`).

use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use cloth2tex::Inpaint;
use cloth2tex_inpaint::Method;

/// The inpainting methods.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum InpaintArg {
    /// The trained Pix2PixHD network (the shipped model unless --model).
    #[value(name = "pix2pixhd")]
    Pix2PixHd,
    /// UV-constrained diffusion (classical inpainting).
    Ns,
    /// None: holes stay transparent.
    None,
}

impl InpaintArg {
    /// The library's choice, `model` (a Pix2PixHD file) loaded where given.
    pub fn inpaint(self, model: Option<&Path>) -> Result<Inpaint> {
        Ok(match (self, model) {
            (InpaintArg::Pix2PixHd, Some(m)) => Inpaint::model_file(m)?,
            (InpaintArg::Pix2PixHd, None) => Inpaint::Pix2PixHd,
            (InpaintArg::Ns, _) => Inpaint::Diffusion,
            (InpaintArg::None, _) => Inpaint::None,
        })
    }

    /// The method, its model loaded.
    pub fn method(self, model: Option<&Path>) -> Result<Method> {
        Ok(self.inpaint(model)?.method()?)
    }
}

/// Phase II options of `fit` and `batch`.
#[derive(clap::Args, Clone)]
pub struct InpaintArgs {
    /// How the texels no photo saw are filled.
    #[arg(long, value_enum, default_value_t = InpaintArg::Pix2PixHd)]
    pub inpaint: InpaintArg,
    /// A Pix2PixHD model file of your own (default: the shipped model, built in).
    #[arg(long, value_name = "FILE")]
    pub model: Option<PathBuf>,
    /// Keep the photos' light in the texture: the network does not take
    /// out the shading it reads from the fitted surface (the shipped model
    /// does by default; see docs/method.md, Phase II).
    #[arg(long)]
    pub keep_light: bool,
}

impl InpaintArgs {
    /// The library's choice, its model loaded.
    pub fn inpaint(&self) -> Result<Inpaint> {
        if self.model.is_some() && self.inpaint != InpaintArg::Pix2PixHd {
            bail!("--model is a Pix2PixHD model: it goes with --inpaint pix2pixhd");
        }
        if self.keep_light && self.inpaint != InpaintArg::Pix2PixHd {
            bail!("--keep-light goes with --inpaint pix2pixhd: `ns` and `none` keep the light anyway");
        }
        let inpaint = self.inpaint.inpaint(self.model.as_deref())?;
        Ok(if self.keep_light { inpaint.keeping_light()? } else { inpaint })
    }
}
