//! Template specs: the readable TOML files under `templates/`, one per
//! garment category, and the shape parameters they declare.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::Error;

/// The family of pattern a category is cut from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// Body panel with sleeves (or armholes when `sleeve_length` is 0).
    Top,
    /// Waist, two legs, crotch.
    Pants,
    /// Waist and a hem, sewn at the sides.
    Skirt,
}

/// One shape parameter: its default and the range random poses sample from.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct ParamRange {
    /// Value used when none is given.
    pub default: f32,
    /// Smallest allowed value.
    pub min: f32,
    /// Largest allowed value.
    pub max: f32,
}

/// A garment category, as read from `templates/<name>.toml`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TemplateSpec {
    /// Category name (the file stem).
    pub name: String,
    /// Pattern family.
    pub kind: Kind,
    /// One line for people.
    pub description: String,
    /// Optional construction features, such as `hood`.
    #[serde(default)]
    pub features: Vec<String>,
    /// Landmark labels this category carries in both views.
    pub landmarks: Vec<String>,
    /// Extra labels of the front view only (such as a polo's collar points).
    #[serde(default)]
    pub front_landmarks: Vec<String>,
    /// Shape parameters (metres, degrees for angles).
    pub params: BTreeMap<String, ParamRange>,
}

/// Concrete values for every shape parameter of a spec.
pub type Shape = BTreeMap<String, f32>;

impl TemplateSpec {
    /// Parses a spec from TOML text; `origin` names the source in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, Error> {
        let spec: TemplateSpec = toml::from_str(text)
            .map_err(|e| Error::Spec(format!("{origin}: {}", e.message())))?;
        for (name, r) in &spec.params {
            if !(r.min <= r.default && r.default <= r.max) {
                return Err(Error::Spec(format!(
                    "{origin}: parameter `{name}` default {} is outside [{}, {}]",
                    r.default, r.min, r.max
                )));
            }
        }
        Ok(spec)
    }

    /// Landmark labels of one view.
    pub fn view_landmarks(&self, panel: crate::Panel) -> impl Iterator<Item = &String> {
        let extra = if panel == crate::Panel::Front { &self.front_landmarks[..] } else { &[] };
        self.landmarks.iter().chain(extra)
    }

    /// Whether the spec lists a construction feature.
    pub fn has_feature(&self, feature: &str) -> bool {
        self.features.iter().any(|f| f == feature)
    }

    /// Every parameter at its default.
    pub fn default_shape(&self) -> Shape {
        self.params.iter().map(|(k, r)| (k.clone(), r.default)).collect()
    }

    /// Every parameter drawn uniformly from its range, deterministically from `seed`.
    pub fn random_shape(&self, seed: u64) -> Shape {
        let mut rng = SplitMix64(seed);
        self.params.iter().map(|(k, r)| (k.clone(), r.min + (r.max - r.min) * rng.next_f32())).collect()
    }

    /// The default shape with `overrides` applied, each checked against its range.
    pub fn shape_with(&self, overrides: &Shape) -> Result<Shape, Error> {
        let mut shape = self.default_shape();
        for (name, value) in overrides {
            let r = self.params.get(name).ok_or_else(|| {
                Error::Spec(format!("{}: unknown shape parameter `{name}`", self.name))
            })?;
            if !(r.min..=r.max).contains(value) {
                return Err(Error::Spec(format!(
                    "{}: parameter `{name}` = {value} is outside [{}, {}]",
                    self.name, r.min, r.max
                )));
            }
            shape.insert(name.clone(), *value);
        }
        Ok(shape)
    }
}

/// Reads a named parameter from a shape, with a clear error if it is missing.
pub fn param(shape: &Shape, name: &str) -> Result<f32, Error> {
    shape
        .get(name)
        .copied()
        .ok_or_else(|| Error::Spec(format!("missing shape parameter `{name}`")))
}

/// A small, fast, seedable generator (SplitMix64) for reproducible draws.
#[derive(Clone, Debug)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }
}
