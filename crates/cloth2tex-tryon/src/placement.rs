//! Putting a garment on a body before it drapes: its pose blendshapes set
//! to the body's (sleeves to the arms' angle, legs to the legs' spread),
//! cut to size, hung by its neck from the shoulders (tops) or by its
//! waistband at the waist (trousers, shorts, skirts), and lifted out of the
//! body where it started inside.

use cloth2tex_body::Body;
use cloth2tex_cloth::Collider;
use cloth2tex_mesh::spec::Kind;
use cloth2tex_mesh::{Panel, Template};
use glam::Vec3;

use crate::wrap::{wrap, DepthMaps};
use crate::Error;

/// A garment placed on a body, ready to drape.
#[derive(Clone, Debug)]
pub struct Placed {
    /// Start positions.
    pub start: Vec<Vec3>,
    /// The flat pattern at its cut size (the cloth's rest state).
    pub rest: Vec<Vec3>,
    /// Particles held where they start (a waistband's belt).
    pub pinned: Vec<usize>,
    /// Blendshape weights set to the body's pose.
    pub pose: Vec<(String, f32)>,
}

/// How far below the waist the waistband of trousers and skirts sits, as
/// a share of the way down to the hips.
const WAISTBAND_DROP: f32 = 0.3;
/// Depth of the band at the top of a bottom that a belt holds (metres).
const BELT: f32 = 0.015;
/// Grid spacing of the body's depth maps (metres).
const DEPTH_CELL: f32 = 0.005;
/// How far past the body's outline a panel still clears it (metres).
const WRAP_REACH: f32 = 0.02;
/// How far a wrapped panel stands off the body (metres).
const WRAP_GAP: f32 = 0.012;

/// The weights of the template's pose blendshapes that turn its sleeves
/// to `arm_deg` below the horizontal (`sleeve_deg` is the pattern's).
pub fn sleeve_pose(template: &Template, sleeve_deg: f32, arm_deg: f32) -> Vec<(String, f32)> {
    let has = |n: &str| template.blendshapes.iter().any(|b| b.name == n);
    let lower = (80.0 - sleeve_deg).clamp(4.0, 15.0);
    let turn = arm_deg - sleeve_deg;
    if turn > 0.0 && has("sleeve_lower") {
        vec![("sleeve_lower".into(), (turn / lower).min(1.0))]
    } else if turn < 0.0 && has("sleeve_raise") {
        vec![("sleeve_raise".into(), (-turn / 25.0).min(1.0))]
    } else {
        Vec::new()
    }
}

/// Places `template` (posed by `pose`), scaled by `across` and `down`, on `body`.
pub fn place(
    template: &Template,
    kind: Kind,
    pose: Vec<(String, f32)>,
    across: f32,
    down: f32,
    body: &Body,
    collider: &Collider,
    clearance: f32,
) -> Result<Placed, Error> {
    let posed = template.posed(&pose).map_err(|e| Error::Template(e.to_string()))?;
    let scale = |p: Vec3| Vec3::new(p.x * across, p.y * down, p.z * across);
    let mut start: Vec<Vec3> = posed.positions.iter().map(|&p| scale(p)).collect();
    let rest: Vec<Vec3> = template.mesh.positions.iter().map(|p| Vec3::new(p.x * across, p.y * down, 0.0)).collect();
    let marks = &body.landmarks;
    let top_y = start.iter().map(|p| p.y).fold(f32::NEG_INFINITY, f32::max);
    let (shift, centre_y) = match kind {
        Kind::Top => {
            let neck = neck_points(template, &start)?;
            let x0 = 0.5 * (neck[0].x.abs() + neck[1].x.abs());
            let rest_y = shoulder_height(body, x0);
            let anchor = 0.5 * (neck[0].y + neck[1].y);
            (rest_y + 2.0 * clearance - anchor, marks.armpit_y - 0.05)
        }
        Kind::Pants | Kind::Skirt => {
            let band = marks.waist_y - WAISTBAND_DROP * (marks.waist_y - marks.hips_y);
            (band - top_y, marks.hips_y)
        }
    };
    let centre = body.centre_at(centre_y).unwrap_or_default();
    let offset = Vec3::new(centre.x, shift, centre.y);
    for p in &mut start {
        *p += offset;
    }
    let maps = DepthMaps::new(&body.mesh.positions, &body.mesh.triangles, DEPTH_CELL, WRAP_REACH);
    wrap(&mut start, &panel_sides(template), &template.mesh.vertex_neighbours(), &maps, offset.z, WRAP_GAP);
    lift_out(&mut start, collider, 2.0 * clearance);
    let pinned = match kind {
        Kind::Top => Vec::new(),
        Kind::Pants | Kind::Skirt => {
            let top = top_y + shift;
            (0..start.len()).filter(|&i| start[i].y > top - BELT).collect()
        }
    };
    Ok(Placed { start, rest, pinned, pose })
}

/// +1 for a vertex of the front panel only, -1 of the back only, 0 on a
/// seam between them.
fn panel_sides(template: &Template) -> Vec<f32> {
    let mut seen = vec![[false; 2]; template.mesh.vertex_count()];
    for (face, panel) in template.mesh.faces.iter().zip(&template.face_panels) {
        let k = if *panel == Panel::Front { 0 } else { 1 };
        face.iter().for_each(|&v| seen[v as usize][k] = true);
    }
    seen.iter()
        .map(|s| match s {
            [true, false] => 1.0,
            [false, true] => -1.0,
            _ => 0.0,
        })
        .collect()
}

/// The front view's neck landmarks of a top (`ln`, `rn`) at `positions`.
fn neck_points(template: &Template, positions: &[Vec3]) -> Result<[Vec3; 2], Error> {
    let view = template.landmarks.view(Panel::Front);
    let get = |label: &str| {
        view.get(label)
            .map(|&v| positions[v as usize])
            .ok_or_else(|| Error::Template(format!("{}: a top needs its neck landmarks `ln` and `rn` (front view); is it a top?", template.name)))
    };
    Ok([get("ln")?, get("rn")?])
}

/// The height of the top of the shoulders at `x` from the middle: the
/// highest point of the body there below the neck.
fn shoulder_height(body: &Body, x: f32) -> f32 {
    let marks = &body.landmarks;
    body.mesh
        .positions
        .iter()
        .filter(|p| (p.x.abs() - x).abs() < 0.015 && p.y < marks.neck_y)
        .map(|p| p.y)
        .fold(f32::NEG_INFINITY, f32::max)
        .max(marks.shoulders[0][1])
}

/// Moves every point that lies inside the body, or nearer it than
/// `gap`, out along the body's normal to `gap` from its surface.
fn lift_out(points: &mut [Vec3], collider: &Collider, gap: f32) {
    for p in points {
        // The distance field tells the many points well clear of the body at once.
        if collider.distance(*p).0 > gap + 0.01 {
            continue;
        }
        if let Some((q, n, d)) = collider.closest(*p, 0.25) {
            if d < gap {
                *p = q + n * gap;
            }
        }
    }
}
