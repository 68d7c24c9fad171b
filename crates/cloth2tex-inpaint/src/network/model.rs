//! A trained inpainting generator: SafeTensors file in, completed texture
//! out. The generator's shape travels in the file's metadata (key
//! `generator`), so a model file is self-describing.

use std::path::{Path, PathBuf};

use burn::prelude::*;
use burn::store::{ModuleSnapshot, SafetensorsStore};
use image::imageops::{self, FilterType};
use image::{GrayImage, Rgb, Rgb32FImage, RgbImage, RgbaImage};

use super::features::{to_image, NetworkInput};
use super::generator::{Generator, GeneratorConfig};
use crate::blend::{apply, WHOLE};
use crate::delight::delight;
use crate::{diffuse, Coarse};

/// Metadata key of the generator's shape.
const CONFIG_KEY: &str = "generator";

/// Metadata key of the residual mask's band width.
const BAND_KEY: &str = "band";

/// Metadata key of the texture side the network was trained at.
const RESOLUTION_KEY: &str = "resolution";

/// Metadata key of whether the model delights its input ("true"; absent
/// in model files from before it: "false").
const DELIGHT_KEY: &str = "delight";

/// Training texture side assumed for model files without [`RESOLUTION_KEY`].
pub const DEFAULT_RESOLUTION: u32 = 256;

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

/// The `__metadata__` table of the SafeTensors file `bytes` (named `path` in messages).
fn metadata(bytes: &[u8], path: &Path) -> Result<serde_json::Value, ModelError> {
    let n = bytes.get(..8).map(|b| u64::from_le_bytes(b.try_into().expect("8 bytes")) as usize).ok_or_else(|| error(path, "not a SafeTensors file (too short)"))?;
    let header = bytes.get(8..8 + n).ok_or_else(|| error(path, "not a SafeTensors file (truncated header)"))?;
    let v: serde_json::Value = serde_json::from_slice(header).map_err(|e| error(path, format!("not a SafeTensors file ({e})")))?;
    Ok(v["__metadata__"].clone())
}

/// A generator ready for inference.
#[derive(Clone)]
pub struct Pix2PixHd {
    /// The network.
    pub generator: Generator,
    /// Its shape.
    pub config: GeneratorConfig,
    /// Width (texels) of the band around the holes that its output also
    /// replaces, or [`WHOLE`].
    pub band: u32,
    /// Texture side it was trained at: larger textures are completed at
    /// this size and the network's correction is scaled up.
    pub resolution: u32,
    /// Whether [`Pix2PixHd::complete`] takes the baked light out of the
    /// texture first ([`crate::delight`]), as for the textures the model
    /// was trained on. False from [`Pix2PixHd::new`]; may be switched off
    /// to keep the photos' light.
    pub delight: bool,
    device: Device,
}

impl Pix2PixHd {
    /// Wraps a generator (for instance one being trained).
    pub fn new(generator: Generator, config: GeneratorConfig, band: u32, resolution: u32, device: Device) -> Self {
        Pix2PixHd { generator, config, band, resolution, delight: false, device }
    }

    /// Loads a model saved by [`Pix2PixHd::save`] onto the Flex CPU backend.
    pub fn load(path: &Path) -> Result<Self, ModelError> {
        let bytes = std::fs::read(path).map_err(|e| error(path, format!("cannot read: {e}")))?;
        Self::from_bytes(bytes, path)
    }

    /// Loads a model from the bytes of a model file (named `path` in
    /// messages) onto the Flex CPU backend.
    pub fn from_bytes(bytes: Vec<u8>, path: &Path) -> Result<Self, ModelError> {
        let meta = metadata(&bytes, path)?;
        let text = meta[CONFIG_KEY].as_str().ok_or_else(|| error(path, format!("no `{CONFIG_KEY}` metadata: not a cloth2tex inpainting model")))?;
        let config: GeneratorConfig = serde_json::from_str(text).map_err(|e| error(path, format!("bad `{CONFIG_KEY}` metadata: {e}")))?;
        let band = meta[BAND_KEY].as_str().and_then(|b| b.parse().ok()).ok_or_else(|| error(path, format!("no `{BAND_KEY}` metadata")))?;
        let resolution = meta[RESOLUTION_KEY].as_str().and_then(|r| r.parse().ok()).unwrap_or(DEFAULT_RESOLUTION);
        let delight = meta[DELIGHT_KEY].as_str() == Some("true");
        // Nonsense in the metadata is refused before it sizes tensors or images.
        config.check().map_err(|e| error(path, e))?;
        let multiple = 1u32 << config.downsamplings;
        if !(multiple..=8192).contains(&resolution) || (band > 256 && band != WHOLE) {
            return Err(error(path, format!("training resolution {resolution} or band {band} out of range ({multiple}-8192, 0-256 or {WHOLE})")));
        }
        let device = Device::flex();
        let mut generator = Generator::new(&config, &device);
        let mut store = SafetensorsStore::from_bytes(Some(bytes));
        generator.load_from(&mut store).map_err(|e| error(path, format!("weights do not fit the generator: {e:?}")))?;
        Ok(Pix2PixHd { generator, config, band, resolution, delight, device })
    }

    /// Saves the generator's weights and shape as SafeTensors.
    pub fn save(&self, path: &Path) -> Result<(), ModelError> {
        let config = serde_json::to_string(&self.config).expect("config serialises");
        let mut store = SafetensorsStore::from_file(path)
            .metadata(CONFIG_KEY, config)
            .metadata(BAND_KEY, self.band.to_string())
            .metadata(RESOLUTION_KEY, self.resolution.to_string())
            .metadata(DELIGHT_KEY, self.delight.to_string())
            .overwrite(true);
        self.generator.save_into(&mut store).map_err(|e| error(path, format!("cannot write: {e:?}")))
    }

    /// The stride the input sides must be multiples of.
    pub fn multiple(&self) -> usize {
        1 << self.config.downsamplings
    }

    /// The raw network output for `coarse` as given (before blending; a
    /// model that delights expects it delit, as [`Pix2PixHd::complete`]
    /// gives it). A texture
    /// larger than [`Pix2PixHd::resolution`] is pre-filled at full size, run
    /// through the network at the training size, and the network's
    /// correction (output minus input) is scaled up bilinearly and added:
    /// the scale the network learnt, and a quarter of the work at 512.
    pub fn predict(&self, coarse: Coarse) -> RgbaImage {
        let (w, h) = coarse.texture.dimensions();
        let scale = self.resolution as f32 / w.max(h) as f32;
        if scale >= 1.0 {
            return self.predict_input(&self.input(coarse));
        }
        // Only the full-size pre-fill is needed here, not a full-size network input.
        let prefilled = diffuse(coarse.texture, coarse.observed, coarse.panels);
        let (sw, sh) = (((w as f32 * scale).round() as u32).max(1), ((h as f32 * scale).round() as u32).max(1));
        let shrink = |m: &GrayImage| cloth2tex_segment::morphology::resized(m, sw, sh);
        let (small_panels, small_observed) = (shrink(coarse.panels), shrink(coarse.observed));
        let small_texture = imageops::resize(&prefilled, sw, sh, FilterType::Triangle);
        let small_normals = if self.config.normals { imageops::resize(coarse.normals, sw, sh, FilterType::Triangle) } else { RgbImage::new(0, 0) };
        let small = self.input(Coarse { texture: &small_texture, observed: &small_observed, panels: &small_panels, normals: &small_normals });
        let out = self.forward(&small);
        let plane = small.size.0 * small.size.1;
        let correction = Rgb32FImage::from_fn(sw, sh, |x, y| {
            let i = y as usize * small.size.1 + x as usize;
            let inside = small_panels.get_pixel(x, y)[0] > 127;
            Rgb(std::array::from_fn(|c| if inside { (out[c * plane + i] - small.values[c * plane + i]) * 127.5 } else { 0.0 }))
        });
        let correction = imageops::resize(&correction, w, h, FilterType::Triangle);
        let mut done = prefilled;
        for (p, d) in done.pixels_mut().zip(correction.pixels()) {
            (0..3).for_each(|c| p[c] = (p[c] as f32 + d[c]).round().clamp(0.0, 255.0) as u8);
            p[3] = 255;
        }
        done
    }

    /// The network's input for `coarse`.
    pub fn input(&self, coarse: Coarse) -> NetworkInput {
        NetworkInput::new(coarse, &self.config)
    }

    /// The raw network output for an input already built (by [`Pix2PixHd::input`]).
    pub fn predict_input(&self, input: &NetworkInput) -> RgbaImage {
        to_image(&self.forward(input), input.size, input.prefilled.width(), input.prefilled.height())
    }

    /// The generator's output values `[3, H', W']` in [-1, 1].
    fn forward(&self, input: &NetworkInput) -> Vec<f32> {
        let out = self.generator.forward(input.tensor(&self.device));
        out.into_data().convert::<f32>().try_to_vec::<f32>().expect("f32 output")
    }

    /// Completes `texture`: the network's output blended into the residual
    /// mask (holes and the band around them), then bilateral-filtered there;
    /// or, for band [`WHOLE`], on every panel texel. (Set `band` first to
    /// try another.)
    /// A model that delights ([`Pix2PixHd::delight`]) takes the light out
    /// of the texture first, observed texels included.
    pub fn complete(&self, coarse: Coarse) -> RgbaImage {
        let delit = self.delight.then(|| delight(coarse).0);
        let coarse = match &delit {
            Some(texture) => Coarse { texture, ..coarse },
            None => coarse,
        };
        let out = self.predict(coarse);
        apply(coarse.texture, &out, coarse.observed, coarse.panels, self.band)
    }
}
