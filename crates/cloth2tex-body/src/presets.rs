//! Named bodies for quick use: `female-s` ... `male-l`.

use crate::model::{Gender, Phenotype};
use crate::{Body, Error};

/// A named body: a phenotype of the built-in model.
#[derive(Clone, Copy, Debug)]
pub struct Preset {
    /// Its name on the command line.
    pub name: &'static str,
    /// One line for people.
    pub description: &'static str,
    /// The macro values it is built from.
    pub phenotype: Phenotype,
}

const fn body(gender: Gender, muscle: f32, weight: f32, height: f32) -> Phenotype {
    Phenotype { gender, muscle, weight, height }
}

/// The built-in presets, smallest first per gender.
pub const PRESETS: [Preset; 6] = [
    Preset { name: "female-s", description: "slim woman", phenotype: body(Gender::Female, 0.45, 0.3, 0.5) },
    Preset { name: "female-m", description: "average woman", phenotype: body(Gender::Female, 0.5, 0.5, 0.6) },
    Preset { name: "female-l", description: "fuller woman", phenotype: body(Gender::Female, 0.5, 0.8, 0.6) },
    Preset { name: "male-s", description: "slim, shorter man", phenotype: body(Gender::Male, 0.45, 0.3, 0.45) },
    Preset { name: "male-m", description: "average man", phenotype: body(Gender::Male, 0.5, 0.5, 0.5) },
    Preset { name: "male-l", description: "fuller, taller man", phenotype: body(Gender::Male, 0.55, 0.8, 0.6) },
];

/// The preset body `name`.
pub fn preset(name: &str) -> Result<Body, Error> {
    let p = PRESETS.iter().find(|p| p.name == name).ok_or_else(|| {
        let known: Vec<&str> = PRESETS.iter().map(|p| p.name).collect();
        Error::Request(format!("unknown body `{name}` (presets: {}; or female, male with measurements; or a .obj/.glb file)", known.join(", ")))
    })?;
    Body::new(p.name, p.phenotype.mesh())
}
