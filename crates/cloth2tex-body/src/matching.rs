//! The built-in body whose measurements match a user's best: a search over
//! the model's muscle, weight and height, scaled to the asked height.

use serde::Serialize;

use crate::model::{Gender, Phenotype};
use crate::slices::{torso, Measurements};
use crate::{Body, BodyLandmarks, BodyMesh, Error};

/// What a user asks of a body (centimetres; `None` where not given).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct MeasurementRequest {
    /// Standing height.
    pub height_cm: Option<f32>,
    /// Chest (bust) girth.
    pub chest_cm: Option<f32>,
    /// Natural waist girth.
    pub waist_cm: Option<f32>,
    /// Hip girth.
    pub hips_cm: Option<f32>,
}

/// The range each measurement may take, in centimetres: (name, lowest, highest).
pub const RANGES_CM: [(&str, f32, f32); 4] = [("height", 140.0, 210.0), ("chest", 70.0, 150.0), ("waist", 55.0, 140.0), ("hips", 75.0, 155.0)];

/// How close a body built to measurements came.
#[derive(Clone, Debug)]
pub struct Match {
    /// What the body built measures.
    pub built: Measurements,
    /// The model's macro values it was built from.
    pub phenotype: Phenotype,
    /// The uniform scale applied after mixing (to reach the asked height).
    pub scale: f32,
    /// What was asked.
    pub requested: MeasurementRequest,
}

/// Farthest a built body's measurement may lie from the asked one and
/// count as met (cm): the built-in model's bodies reach asked
/// measurements in its ranges within this (see the tests).
pub const MATCH_TOLERANCE_CM: f32 = 4.0;

impl Match {
    /// One line per asked measurement the body missed by more than
    /// [`MATCH_TOLERANCE_CM`] (empty: every one was met).
    pub fn misses(&self) -> Vec<String> {
        self.residuals()
            .into_iter()
            .filter(|(_, asked, got)| (asked - got).abs() > MATCH_TOLERANCE_CM)
            .map(|(name, asked, got)| format!("the body's {name} is {got:.0} cm, not the {asked:.0} cm asked (no body of the model comes closer)"))
            .collect()
    }

    /// Each asked measurement with what the body measures: (name, asked, got) in cm.
    pub fn residuals(&self) -> Vec<(&'static str, f32, f32)> {
        let (r, m) = (&self.requested, &self.built);
        [("height", r.height_cm, m.height_cm), ("chest", r.chest_cm, m.chest_cm), ("waist", r.waist_cm, m.waist_cm), ("hips", r.hips_cm, m.hips_cm)]
            .into_iter()
            .filter_map(|(n, a, g)| a.map(|a| (n, a, g)))
            .collect()
    }
}

impl MeasurementRequest {
    fn values(&self) -> [Option<f32>; 4] {
        [self.height_cm, self.chest_cm, self.waist_cm, self.hips_cm]
    }

    /// Refuses a measurement outside [`RANGES_CM`].
    pub fn check(&self) -> Result<(), Error> {
        for (v, (name, lo, hi)) in self.values().into_iter().zip(RANGES_CM) {
            if let Some(v) = v {
                if !(lo..=hi).contains(&v) || !v.is_finite() {
                    return Err(Error::Request(format!("--{name} {v} cm is out of range ({lo}-{hi} cm)")));
                }
            }
        }
        Ok(())
    }
}

/// Girths (cm) at fixed fractions of the height of `mesh`, and its height (cm).
fn quick_measure(mesh: &BodyMesh, fractions: [f32; 3]) -> Measurements {
    let (lo, hi) = mesh.bounds();
    let h = hi.y - lo.y;
    let g = |t: f32| torso(mesh, lo.y + t * h).map_or(0.0, |s| s.girth()) * 100.0;
    Measurements { height_cm: h * 100.0, chest_cm: g(fractions[0]), waist_cm: g(fractions[1]), hips_cm: g(fractions[2]) }
}

/// The scale that brings `m` to the asked height (1 when none is asked).
fn height_scale(m: &Measurements, r: &MeasurementRequest) -> f32 {
    r.height_cm.map_or(1.0, |h| h / m.height_cm)
}

/// Squared relative error of the girths asked for, after scaling by `s`.
fn cost(m: &Measurements, r: &MeasurementRequest, s: f32) -> f32 {
    let pairs = [(r.chest_cm, m.chest_cm), (r.waist_cm, m.waist_cm), (r.hips_cm, m.hips_cm)];
    let girths: f32 = pairs.iter().filter_map(|(a, g)| a.map(|a| (g * s / a - 1.0).powi(2))).sum();
    // Without an asked height, the model's height is matched too.
    girths + r.height_cm.map_or(0.0, |h| 0.25 * (m.height_cm / h - 1.0).powi(2))
}

fn scaled(mut mesh: BodyMesh, s: f32) -> BodyMesh {
    for p in &mut mesh.positions {
        *p *= s;
    }
    mesh
}

/// The body of `gender` that matches `request` best, and how close it came.
pub fn matching(gender: Gender, request: &MeasurementRequest) -> Result<(Body, Match), Error> {
    request.check()?;
    let average = Phenotype::average(gender).mesh();
    let marks = BodyLandmarks::find(&average)?;
    let (lo, hi) = average.bounds();
    let frac = |y: f32| (y - lo.y) / (hi.y - lo.y);
    let fractions = [frac(marks.chest_y), frac(marks.waist_y), frac(marks.hips_y)];
    let eval = |p: &Phenotype| {
        let m = quick_measure(&p.mesh(), fractions);
        let s = height_scale(&m, request);
        cost(&m, request, s)
    };
    // A coarse grid, then coordinate steps that halve.
    let mut best = Phenotype::average(gender);
    let mut best_cost = eval(&best);
    let stops = [0.0, 0.25, 0.5, 0.75, 1.0];
    for &muscle in &stops {
        for &weight in &stops {
            for &height in &stops {
                let p = Phenotype { gender, muscle, weight, height };
                let c = eval(&p);
                if c < best_cost {
                    (best, best_cost) = (p, c);
                }
            }
        }
    }
    let mut step = 0.125;
    while step > 0.01 {
        let mut moved = false;
        for axis in 0..3 {
            for dir in [-1.0, 1.0] {
                let mut p = best;
                let v = match axis {
                    0 => &mut p.muscle,
                    1 => &mut p.weight,
                    _ => &mut p.height,
                };
                *v = (*v + dir * step).clamp(0.0, 1.0);
                let c = eval(&p);
                if c < best_cost {
                    (best, best_cost, moved) = (p, c, true);
                }
            }
        }
        if !moved {
            step *= 0.5;
        }
    }
    let mesh = best.mesh();
    let m = quick_measure(&mesh, fractions);
    let scale = height_scale(&m, request);
    let body = Body::new("custom", scaled(mesh, scale))?;
    let built = body.measurements;
    Ok((body, Match { built, phenotype: best, scale, requested: *request }))
}
