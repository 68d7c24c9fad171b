//! A trained inpainting generator: SafeTensors file in, completed texture
//! out. The generator's shape travels in the file's metadata (key
//! `generator`), so a model file is self-describing.

use std::path::{Path, PathBuf};

use burn::prelude::*;
use burn::store::{ModuleSnapshot, SafetensorsStore};
use image::{GrayImage, RgbaImage};

use super::features::{to_image, NetworkInput};
use super::generator::{Generator, GeneratorConfig};
use crate::blend::{blend, residual_mask};

/// Metadata key of the generator's shape.
const CONFIG_KEY: &str = "generator";

/// Metadata key of the residual mask's band width.
const BAND_KEY: &str = "band";

/// Why a model could not be loaded or saved.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The file could not be read or written.
    #[error("{path}: {message}")]
    File {
        /// The model file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

fn error(path: &Path, message: impl ToString) -> ModelError {
    ModelError::File { path: path.to_path_buf(), message: message.to_string() }
}

/// The `__metadata__` table of a SafeTensors file.
fn metadata(path: &Path) -> Result<serde_json::Value, ModelError> {
    let bytes = std::fs::read(path).map_err(|e| error(path, format!("cannot read: {e}")))?;
    let n = bytes.get(..8).map(|b| u64::from_le_bytes(b.try_into().expect("8 bytes")) as usize).ok_or_else(|| error(path, "not a SafeTensors file (too short)"))?;
    let header = bytes.get(8..8 + n).ok_or_else(|| error(path, "not a SafeTensors file (truncated header)"))?;
    let v: serde_json::Value = serde_json::from_slice(header).map_err(|e| error(path, format!("not a SafeTensors file ({e})")))?;
    Ok(v["__metadata__"].clone())
}

/// A generator ready for inference.
pub struct Pix2PixHd {
    /// The network.
    pub generator: Generator,
    /// Its shape.
    pub config: GeneratorConfig,
    /// Width (texels) of the band around the holes that its output also replaces.
    pub band: u32,
    device: Device,
}

impl Pix2PixHd {
    /// Wraps a generator (for instance one being trained).
    pub fn new(generator: Generator, config: GeneratorConfig, band: u32, device: Device) -> Self {
        Pix2PixHd { generator, config, band, device }
    }

    /// Loads a model saved by [`Pix2PixHd::save`] onto the Flex CPU backend.
    pub fn load(path: &Path) -> Result<Self, ModelError> {
        let meta = metadata(path)?;
        let text = meta[CONFIG_KEY].as_str().ok_or_else(|| error(path, format!("no `{CONFIG_KEY}` metadata: not a cloth2tex inpainting model")))?;
        let config: GeneratorConfig = serde_json::from_str(text).map_err(|e| error(path, format!("bad `{CONFIG_KEY}` metadata: {e}")))?;
        let band = meta[BAND_KEY].as_str().and_then(|b| b.parse().ok()).ok_or_else(|| error(path, format!("no `{BAND_KEY}` metadata")))?;
        let device = Device::flex();
        let mut generator = Generator::new(&config, &device);
        let mut store = SafetensorsStore::from_file(path);
        generator.load_from(&mut store).map_err(|e| error(path, format!("weights do not fit the generator: {e:?}")))?;
        Ok(Pix2PixHd { generator, config, band, device })
    }

    /// Saves the generator's weights and shape as SafeTensors.
    pub fn save(&self, path: &Path) -> Result<(), ModelError> {
        let config = serde_json::to_string(&self.config).expect("config serialises");
        let mut store = SafetensorsStore::from_file(path).metadata(CONFIG_KEY, config).metadata(BAND_KEY, self.band.to_string()).overwrite(true);
        self.generator.save_into(&mut store).map_err(|e| error(path, format!("cannot write: {e:?}")))
    }

    /// The stride the input sides must be multiples of.
    pub fn multiple(&self) -> usize {
        1 << self.config.downsamplings
    }

    /// The raw network output for `texture` (before blending).
    pub fn predict(&self, texture: &RgbaImage, observed: &GrayImage, panels: &GrayImage) -> RgbaImage {
        self.predict_input(&NetworkInput::new(texture, observed, panels, self.multiple()))
    }

    /// The raw network output for an input already built (built with [`Pix2PixHd::multiple`]).
    pub fn predict_input(&self, input: &NetworkInput) -> RgbaImage {
        let out = self.generator.forward(input.tensor(&self.device));
        let values = out.into_data().convert::<f32>().try_to_vec::<f32>().expect("f32 output");
        to_image(&values, input.size, input.prefilled.width(), input.prefilled.height())
    }

    /// Completes `texture`: the network's output blended into the residual
    /// mask (holes and the band around them), then bilateral-filtered there.
    /// (Set `band` first to try another width.)
    pub fn complete(&self, texture: &RgbaImage, observed: &GrayImage, panels: &GrayImage) -> RgbaImage {
        let out = self.predict(texture, observed, panels);
        blend(texture, &out, &residual_mask(observed, panels, self.band), panels)
    }
}
