//! One body from what a user types: a preset's name, `female` or `male`
//! with measurements, or a body file of their own.

use std::path::Path;

use crate::{from_file, matching, preset, Body, Error, Gender, Match, MeasurementRequest};

/// A chosen body and, where it was built to measurements, how close it came.
#[derive(Clone, Debug)]
pub struct Chosen {
    /// The body.
    pub body: Body,
    /// The match to the asked measurements (`female`/`male` only).
    pub matched: Option<Match>,
}

/// The body `spec` names: a preset (`female-m`), `female` or `male` built
/// to `request`, or a path to an `.obj`, `.glb` or `.gltf` file (its
/// landmarks from `landmarks` where given, else found on it).
pub fn choose(spec: &str, request: &MeasurementRequest, landmarks: Option<&Path>) -> Result<Chosen, Error> {
    let asked = *request != MeasurementRequest::default();
    if let Some(gender) = Gender::parse(spec) {
        let (body, m) = matching(gender, request)?;
        return Ok(Chosen { body, matched: Some(m) });
    }
    if asked {
        return Err(Error::Request(format!("measurements (--height, --chest, --waist, --hips) go with --body female or male, not with `{spec}`")));
    }
    let body = if names_a_file(spec) { from_file(Path::new(spec), landmarks)? } else { preset(spec)? };
    Ok(Chosen { body, matched: None })
}

/// Whether the body `spec` names a file (a path, or an `.obj`, `.glb` or
/// `.gltf` name) rather than a preset or a gender.
pub fn names_a_file(spec: &str) -> bool {
    [".obj", ".glb", ".gltf"].iter().any(|e| spec.to_ascii_lowercase().ends_with(e)) || spec.contains(['/', '\\'])
}
