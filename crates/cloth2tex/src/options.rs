//! What a caller chooses: the fit's configuration and the inpainting.

use std::path::Path;
use std::sync::{Arc, OnceLock};

use cloth2tex_fit::FitConfig;
use cloth2tex_inpaint::{Method, Pix2PixHd};

use crate::Error;

/// The shipped Pix2PixHD model file, embedded in the library.
const SHIPPED_MODEL: &[u8] = include_bytes!("../inpaint.safetensors");

/// The shipped Pix2PixHD model (see `models/README.md`), loaded once.
pub fn shipped_model() -> Result<Arc<Pix2PixHd>, Error> {
    static MODEL: OnceLock<Result<Arc<Pix2PixHd>, String>> = OnceLock::new();
    let loaded = MODEL.get_or_init(|| {
        Pix2PixHd::from_bytes(SHIPPED_MODEL.to_vec(), Path::new("the shipped inpainting model")).map(Arc::new).map_err(|e| e.to_string())
    });
    loaded.clone().map_err(Error::Output)
}

/// How Phase II completes the texels no photo saw.
#[derive(Clone, Default)]
pub enum Inpaint {
    /// The shipped Pix2PixHD model (the default).
    #[default]
    Pix2PixHd,
    /// A Pix2PixHD model of your own (see [`Inpaint::model_file`]).
    Model(Arc<Pix2PixHd>),
    /// UV-constrained diffusion: the smooth continuation of the observed texels.
    Diffusion,
    /// None: the texture stays as Phase I left it (holes transparent).
    None,
}

impl Inpaint {
    /// A Pix2PixHD model file of your own (trained with `cargo run -p train`).
    pub fn model_file(path: impl AsRef<Path>) -> Result<Self, Error> {
        Ok(Inpaint::Model(Arc::new(Pix2PixHd::load(path.as_ref())?)))
    }

    /// The same choice with the photos' light kept in the texture: a
    /// Pix2PixHD model that delights ([`Pix2PixHd::delight`], as the
    /// shipped one does) is told not to. The other methods keep it anyway.
    pub fn keeping_light(self) -> Result<Self, Error> {
        Ok(match self {
            Inpaint::Pix2PixHd | Inpaint::Model(_) => {
                let Method::Pix2PixHd(model) = self.method()? else { unreachable!("a Pix2PixHD choice") };
                let mut model = (*model).clone();
                model.delight = false;
                Inpaint::Model(Arc::new(model))
            }
            other => other,
        })
    }

    /// The method, its model loaded.
    pub fn method(&self) -> Result<Method, Error> {
        Ok(match self {
            Inpaint::Pix2PixHd => Method::Pix2PixHd(shipped_model()?),
            Inpaint::Model(m) => Method::Pix2PixHd(m.clone()),
            Inpaint::Diffusion => Method::Diffusion,
            Inpaint::None => Method::None,
        })
    }
}

/// Options of [`crate::Garment::fit`].
#[derive(Clone, Default)]
pub struct Options {
    /// Phase I: steps, texture size, optimiser, weights.
    pub fit: FitConfig,
    /// Phase II.
    pub inpaint: Inpaint,
}
