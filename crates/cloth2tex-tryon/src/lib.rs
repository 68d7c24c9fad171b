//! Virtual try-on: a garment template cut to a body's size, posed and
//! placed on it, then draped by the cloth simulation (`cloth2tex-cloth`),
//! with the checks a drape is judged by.
//!
//! ```no_run
//! let template = cloth2tex_mesh::Template::builtin("tshirt", &Default::default())?;
//! let body = cloth2tex_body::preset("female-m")?;
//! let drape = cloth2tex_tryon::drape(&template, None, [1.0, 1.0], &body, &Default::default(), &mut |_, _, _| {})?;
//! println!("deepest into the body: {:.1} mm", drape.checks.deepest_penetration_m * 1000.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod placement;
mod sizing;
mod wrap;

pub use placement::{place, sleeve_pose, Placed};
pub use sizing::{cut, Cut, GarmentSize, PatternSize, Sizing, BOTTOM_EASE, TIGHT, TOO_SMALL, TOP_EASE};

use std::time::Instant;

use cloth2tex_body::Body;
use cloth2tex_cloth::{check, simulate, Checks, Cloth, Collider, Material, Outcome, Settings};
use cloth2tex_mesh::spec::{param, Kind};
use cloth2tex_mesh::{Panel, Template};
use glam::Vec3;
use serde::Serialize;

/// Everything that can stop a drape.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The garment is too small for the body.
    #[error("{0}")]
    TooSmall(String),
    /// The template cannot be placed (a missing landmark, a wrong kind).
    #[error("{0}")]
    Template(String),
    /// The simulation failed.
    #[error("{0}")]
    Simulation(String),
}

/// How to drape.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct DrapeOptions {
    /// How large the garment is cut.
    pub sizing: Sizing,
    /// The fabric.
    pub material: Material,
    /// The time stepping.
    pub settings: Settings,
}

/// Grid spacing of the body's distance field (metres).
const FIELD_CELL: f32 = 0.008;

/// A draped garment and its figures.
#[derive(Clone, Debug, Serialize)]
pub struct Drape {
    /// Final positions, one per template vertex.
    #[serde(skip)]
    pub positions: Vec<Vec3>,
    /// Where it started.
    #[serde(skip)]
    pub start: Vec<Vec3>,
    /// The rest state: the flat pattern at its cut size.
    #[serde(skip)]
    pub rest: Vec<Vec3>,
    /// The particles a belt held (indices; `report.json` gives their count as `pinned`).
    #[serde(rename = "pinned", serialize_with = "count")]
    pub pinned_vertices: Vec<usize>,
    /// Blendshape weights set to the body's pose.
    pub pose: Vec<(String, f32)>,
    /// The garment's cut: scales and girths.
    pub cut: Cut,
    /// How the simulation ended.
    pub outcome: Outcome,
    /// The drape's checks.
    pub checks: Checks,
    /// Wall-clock seconds of the simulation (placement included).
    pub seconds: f64,
    /// Reasons a person should look at it (empty: every check passed).
    pub review: Vec<String>,
}

/// Serialises a list as its length.
fn count<S: serde::Serializer>(items: &[usize], serializer: S) -> Result<S::Ok, S::Error> {
    serializer.serialize_u64(items.len() as u64)
}

/// Deepest the garment may lie in the body and pass (metres).
pub const MAX_PENETRATION: f32 = 0.002;
/// Largest 95th-percentile stretch that passes.
pub const MAX_STRETCH_P95: f32 = 0.05;

/// What a template's pattern measures (template units).
pub fn pattern_size(template: &Template, kind: Kind) -> PatternSize {
    let (lo, hi) = template.mesh.bounds();
    let shape = &template.shape;
    let length = param(shape, "length").unwrap_or(hi.y - lo.y);
    let from = |name: &str| param(shape, name).ok().map(|v| 4.0 * v);
    let girth_at = |y: f32| 2.0 * front_width(template, y);
    let mid = 0.5 * (lo.y + hi.y);
    match kind {
        Kind::Top => {
            PatternSize { girth: from("armpit_x").unwrap_or_else(|| girth_at(mid)), waist: from("waist_half").unwrap_or_else(|| girth_at(mid)), length }
        }
        Kind::Pants | Kind::Skirt => PatternSize {
            girth: from("hip_half").unwrap_or_else(|| girth_at(hi.y - 0.2 * (hi.y - lo.y))),
            waist: from("waist_half").unwrap_or_else(|| girth_at(hi.y - 0.01)),
            length,
        },
    }
}

/// The x-extent of the front panel's vertices within 1 cm of height `y`.
fn front_width(template: &Template, y: f32) -> f32 {
    let mut front = vec![false; template.mesh.vertex_count()];
    for (f, p) in template.face_panels.iter().enumerate() {
        if *p == Panel::Front {
            template.mesh.faces[f].iter().for_each(|&v| front[v as usize] = true);
        }
    }
    let xs = template.mesh.positions.iter().zip(&front).filter(|(p, f)| **f && (p.y - y).abs() < 0.01).map(|(p, _)| p.x);
    let (lo, hi) = xs.fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)));
    if hi > lo {
        hi - lo
    } else {
        0.0
    }
}

/// A kind of garment in words.
fn kind_name(kind: Kind) -> &'static str {
    match kind {
        Kind::Top => "a top",
        Kind::Pants => "trousers",
        Kind::Skirt => "a skirt",
    }
}

/// Drapes `template` (of `kind`; `None`: its built-in category's) on
/// `body`. `proportions` stretch the pattern across and down before it is
/// cut to size (a fitted garment's proportions; `[1, 1]` for the
/// template's own). `progress` hears (substep, most substeps, fastest speed).
pub fn drape(
    template: &Template,
    kind: Option<Kind>,
    proportions: [f32; 2],
    body: &Body,
    options: &DrapeOptions,
    progress: &mut dyn FnMut(usize, usize, f32),
) -> Result<Drape, Error> {
    let start_time = Instant::now();
    let builtin = cloth2tex_mesh::library::spec(&template.name).ok().map(|s| s.kind);
    let kind = match (kind, builtin) {
        (Some(asked), Some(own)) if asked != own => {
            return Err(Error::Template(format!("{} is cut as {} and cannot drape as {}", template.name, kind_name(own), kind_name(asked))))
        }
        (Some(k), _) | (None, Some(k)) => k,
        (None, None) => return Err(Error::Template(format!("{}: not a built-in category: say whether it is a top, pants or a skirt", template.name))),
    };
    let mut pattern = pattern_size(template, kind);
    pattern.girth *= proportions[0];
    pattern.waist *= proportions[0];
    pattern.length *= proportions[1];
    let cut = cut(kind, &pattern, body, &options.sizing)?;
    let collider = Collider::new(&body.mesh.positions, &body.mesh.triangles, FIELD_CELL);
    let pose = match kind {
        Kind::Top => sleeve_pose(template, param(&template.shape, "sleeve_angle").unwrap_or(45.0), body.landmarks.arm_angle_deg),
        Kind::Pants | Kind::Skirt => Vec::new(),
    };
    let (across, down) = (cut.across * proportions[0], cut.down * proportions[1]);
    let placed = place(template, kind, pose, across, down, body, &collider, options.material.thickness)?;
    let mut cloth = Cloth::new(placed.start.clone(), template.mesh.faces.clone(), &placed.rest, options.material.density);
    for &i in &placed.pinned {
        cloth.pin(i);
    }
    let max = options.settings.max_steps;
    let outcome = simulate(&mut cloth, &collider, &options.material, &options.settings, &mut |s, v| progress(s, max, v));
    if outcome.blew_up {
        return Err(Error::Simulation(format!("{}: the simulation blew up after {} steps", template.name, outcome.steps)));
    }
    let checks = check(&cloth, &collider);
    let mut review = cut.warnings.clone();
    if checks.deepest_penetration_m > MAX_PENETRATION {
        review.push(format!("{:.1} mm inside the body", checks.deepest_penetration_m * 1000.0));
    }
    if checks.stretch_p95 > MAX_STRETCH_P95 {
        review.push(format!("stretched {:.1}% (95th percentile)", checks.stretch_p95 * 100.0));
    }
    if checks.crossings > 0 {
        review.push(format!("{} edges pass through the garment", checks.crossings));
    }
    if !outcome.settled {
        review.push(format!("still moving after {} steps", outcome.steps));
    }
    Ok(Drape {
        positions: cloth.positions,
        start: placed.start,
        rest: placed.rest,
        pinned_vertices: placed.pinned,
        pose: placed.pose,
        cut,
        outcome,
        checks,
        seconds: start_time.elapsed().as_secs_f64(),
        review,
    })
}
