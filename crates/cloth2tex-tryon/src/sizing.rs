//! How large the garment is cut for the body: a standard ease over the
//! body's girth, a letter size, or the garment's own measurements.

use cloth2tex_body::Body;
use cloth2tex_mesh::spec::Kind;
use serde::Serialize;

use crate::Error;

/// A letter size.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum GarmentSize {
    /// Small.
    S,
    /// Medium.
    M,
    /// Large.
    L,
    /// Extra large.
    XL,
}

impl GarmentSize {
    /// Parses `S`, `M`, `L` or `XL` (any case).
    pub fn parse(s: &str) -> Option<Self> {
        match s.to_ascii_uppercase().as_str() {
            "S" => Some(GarmentSize::S),
            "M" => Some(GarmentSize::M),
            "L" => Some(GarmentSize::L),
            "XL" => Some(GarmentSize::XL),
            _ => None,
        }
    }

    /// The garment's girth at its sizing line (cm): the chest of a top,
    /// the hips of trousers, shorts and skirts.
    pub fn girth_cm(self, kind: Kind) -> f32 {
        let step = match self {
            GarmentSize::S => 0.0,
            GarmentSize::M => 1.0,
            GarmentSize::L => 2.0,
            GarmentSize::XL => 3.0,
        };
        match kind {
            Kind::Top => 94.0 + 8.0 * step,
            Kind::Pants | Kind::Skirt => 96.0 + 8.0 * step,
        }
    }
}

/// What the user says of the garment's size; all `None`: the standard ease.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Sizing {
    /// A letter size.
    pub size: Option<GarmentSize>,
    /// The garment's chest girth (cm), for tops.
    pub chest_cm: Option<f32>,
    /// The garment's waist girth (cm), for trousers, shorts and skirts.
    pub waist_cm: Option<f32>,
    /// The garment's length from the top (cm).
    pub length_cm: Option<f32>,
}

/// Ease of a top's chest over the body's by default (10%: a regular fit).
pub const TOP_EASE: f32 = 0.10;
/// Ease of a bottom's hips over the body's by default.
pub const BOTTOM_EASE: f32 = 0.06;
/// Below this ratio of garment to body girth, a garment is refused.
pub const TOO_SMALL: f32 = 1.0;
/// Below this ratio, a garment is tight: a warning.
pub const TIGHT: f32 = 1.03;

/// The pattern's measurements the sizing reads (template units).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct PatternSize {
    /// Girth at the sizing line: a top's chest, a bottom's hips.
    pub girth: f32,
    /// Girth at the waist (bottoms).
    pub waist: f32,
    /// Length from the top to the lowest point.
    pub length: f32,
}

/// The sizes chosen: the scales across and down, and the girths.
#[derive(Clone, Debug, Serialize)]
pub struct Cut {
    /// Scale of the pattern across (x, and depth).
    pub across: f32,
    /// Scale of the pattern down (y).
    pub down: f32,
    /// The garment's girth at its sizing line (cm).
    pub garment_girth_cm: f32,
    /// The body's girth there (cm).
    pub body_girth_cm: f32,
    /// Warnings (a tight garment).
    pub warnings: Vec<String>,
}

/// The scales that cut `pattern` (of kind `kind`) for `body`.
pub fn cut(kind: Kind, pattern: &PatternSize, body: &Body, sizing: &Sizing) -> Result<Cut, Error> {
    let (line, body_girth) = match kind {
        Kind::Top => ("chest", body.measurements.chest_cm),
        Kind::Pants | Kind::Skirt => ("hips", body.measurements.hips_cm),
    };
    match (kind, sizing.chest_cm, sizing.waist_cm) {
        (Kind::Top, _, Some(_)) => return Err(Error::Template("a top is sized by its chest girth, not a waist".into())),
        (Kind::Pants | Kind::Skirt, Some(_), _) => {
            return Err(Error::Template("trousers, shorts and skirts are sized by their waist girth, not a chest".into()))
        }
        _ => {}
    }
    let ease = if kind == Kind::Top { TOP_EASE } else { BOTTOM_EASE };
    let cm = |v: f32| v * 100.0;
    let mut across = match (kind, sizing.chest_cm, sizing.waist_cm, sizing.size) {
        (Kind::Top, Some(c), _, _) => c / cm(pattern.girth),
        (Kind::Pants | Kind::Skirt, _, Some(w), _) => w / cm(pattern.waist),
        (_, _, _, Some(s)) => s.girth_cm(kind) / cm(pattern.girth),
        _ => body_girth * (1.0 + ease) / cm(pattern.girth),
    };
    if !across.is_finite() || across <= 0.0 {
        across = 1.0;
    }
    let down = sizing.length_cm.map_or(across, |l| l / cm(pattern.length));
    let garment_girth_cm = cm(pattern.girth) * across;
    let ratio = garment_girth_cm / body_girth;
    if ratio < TOO_SMALL {
        return Err(Error::TooSmall(format!(
            "the garment's {line} is {garment_girth_cm:.0} cm and the body's {body_girth:.0} cm: it would not go on (give a larger --garment-size)"
        )));
    }
    let mut warnings = Vec::new();
    if ratio < TIGHT {
        warnings.push(format!("tight: the garment's {line} is {garment_girth_cm:.0} cm on a {body_girth:.0} cm body"));
    }
    Ok(Cut { across, down, garment_girth_cm, body_girth_cm: body_girth, warnings })
}
