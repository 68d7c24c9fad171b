//! How to fit: the energy weights, the optimiser, the texture method and
//! the sizes and step counts, with the ranges they are checked against.

use serde::Serialize;

use crate::error::FitError;
use crate::texture_size::TextureSize;

/// Energy weights (the paper's): silhouette, landmarks, and ARAP / normal
/// consistency cosine-decayed from their start to their end value.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Weights {
    /// Silhouette IoU loss.
    pub silhouette: f32,
    /// Landmark distance (squared, in pixels of a 512-pixel image).
    pub landmarks: f32,
    /// ARAP at the start.
    pub arap: f32,
    /// ARAP at the end.
    pub arap_end: f32,
    /// Normal consistency at the start.
    pub normal: f32,
    /// Normal consistency at the end.
    pub normal_end: f32,
}

impl Default for Weights {
    /// The paper's weights, except that ARAP stays at 50 instead of
    /// decaying to 5: with less, the surface slides inside the silhouette
    /// and the recovered texture is smeared (synthetic pairs: SSIM 0.59 vs 0.51).
    fn default() -> Self {
        Weights { silhouette: 50.0, landmarks: 0.01, arap: 50.0, arap_end: 50.0, normal: 10.0, normal_end: 1.0 }
    }
}

/// How to fit.
#[derive(Clone, Debug, Serialize)]
pub struct FitConfig {
    /// Longer side of the working images for silhouette matching (pixels).
    pub work_size: u32,
    /// Adam steps of silhouette matching.
    pub steps: usize,
    /// Soft-silhouette sharpness at working resolution (pixels squared),
    /// annealed from the first value to the second.
    pub sigma: (f32, f32),
    /// Side of the recovered UV texture: fixed, or chosen from the photos.
    pub texture_size: TextureSize,
    /// Energy weights.
    pub weights: Weights,
    /// How the texture is recovered.
    pub texture: TextureMethod,
    /// The optimiser of silhouette matching.
    pub optimizer: Optimizer,
    /// Whether photos whose garment leans are turned upright first
    /// (see [`crate::View::levelled`]).
    pub level: bool,
}

/// The optimiser of silhouette matching; they trade silhouette fit on
/// real photos against texture fidelity (README, Benchmarks).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Optimizer {
    /// Adam, one step scale per parameter (learning rate 0.002): the
    /// tightest silhouettes on real photos, but the surface wobbles inside
    /// the silhouette and smears the texture.
    Adam,
    /// Adam with one step scale for all rotations and one for all
    /// translations, the largest (learning rate 0.005): nodes with tiny
    /// gradients take tiny steps, so textures come out undistorted; slow to
    /// reach far mask pixels.
    Uniform,
    /// As `Uniform`, with one step scale per region of the graph (8 regions,
    /// learning rate 0.005): each region (a sleeve, a hood, a leg) moves at
    /// its own pace. Silhouettes nearly as tight as `Adam`, textures nearly
    /// as clean as `Uniform`.
    #[default]
    Regional,
}

impl std::str::FromStr for Optimizer {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "adam" => Ok(Optimizer::Adam),
            "uniform" => Ok(Optimizer::Uniform),
            "regional" => Ok(Optimizer::Regional),
            other => Err(format!("unknown optimiser `{other}` (regional, uniform, adam)")),
        }
    }
}

/// Texture recovery method.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum TextureMethod {
    /// Direct projection from the view that sees each texel best.
    Bake,
    /// The paper's image-based optimisation (L1 + total variation), started
    /// from the baked texture, for this many Adam steps.
    Optimize(usize),
}

/// Valid range of [`FitConfig::work_size`].
pub const WORK_SIZES: std::ops::RangeInclusive<u32> = 32..=2048;
/// Valid range of [`FitConfig::steps`] and of the steps of [`TextureMethod::Optimize`].
pub const STEPS: std::ops::RangeInclusive<usize> = 0..=20_000;
/// Valid range of [`FitConfig::texture_size`].
pub const TEXTURE_SIZES: std::ops::RangeInclusive<u32> = 16..=4096;

impl FitConfig {
    /// Checks every number against its stated range (finite, positive
    /// sigmas and non-negative weights), before any work starts.
    pub fn check(&self) -> Result<(), FitError> {
        let out = |what: &str, value: String, range: String| Err(FitError::Input(format!("{what} is {value}: it must lie in {range}")));
        if !WORK_SIZES.contains(&self.work_size) {
            return out("the working size", self.work_size.to_string(), format!("{WORK_SIZES:?}"));
        }
        if !STEPS.contains(&self.steps) {
            return out("the number of steps", self.steps.to_string(), format!("{STEPS:?}"));
        }
        if let TextureMethod::Optimize(n) = self.texture {
            if !STEPS.contains(&n) {
                return out("the number of texture steps", n.to_string(), format!("{STEPS:?}"));
            }
        }
        if let TextureSize::Fixed(n) = self.texture_size {
            if !TEXTURE_SIZES.contains(&n) {
                return out("the texture size", n.to_string(), format!("{TEXTURE_SIZES:?} or auto"));
            }
        }
        let (a, b) = self.sigma;
        if !(a.is_finite() && b.is_finite() && a > 0.0 && b > 0.0) {
            return out("sigma", format!("({a}, {b})"), "finite positive numbers".into());
        }
        let w = &self.weights;
        for (name, v) in [("silhouette", w.silhouette), ("landmarks", w.landmarks), ("arap", w.arap), ("arap_end", w.arap_end), ("normal", w.normal), ("normal_end", w.normal_end)] {
            if !(v.is_finite() && v >= 0.0) {
                return out(&format!("the {name} weight"), v.to_string(), "finite numbers >= 0".into());
            }
        }
        Ok(())
    }
}

impl Default for FitConfig {
    fn default() -> Self {
        FitConfig {
            work_size: 256,
            steps: 150,
            sigma: (8.0, 0.2),
            texture_size: TextureSize::Auto,
            weights: Weights::default(),
            texture: TextureMethod::Bake,
            optimizer: Optimizer::Regional,
            level: true,
        }
    }
}
