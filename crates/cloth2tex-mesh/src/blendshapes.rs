//! Blendshapes: per-vertex offsets for the poses a garment takes in photos
//! (sleeves raised, lowered, swung forward; legs apart or together; hems
//! flared; a hood fallen back over the shoulders), derived from the
//! pattern's rig.

use glam::{Quat, Vec2, Vec3};
use serde::Serialize;

use crate::outline::Rig;

/// A named blendshape: offsets at full weight.
#[derive(Clone, Debug, Serialize)]
pub struct Blendshape {
    /// Name, such as `sleeve_raise`.
    pub name: String,
    /// Offset per vertex (metres) at weight 1.
    pub offsets: Vec<Vec3>,
    /// A fold: a turn so large that only weights near 0 and 1 give a
    /// garment (between them the offsets squash it). Random poses leave a
    /// fold at 0.
    pub fold: bool,
}

/// Name of the blendshape that lets a hood fall back over the shoulders.
pub const HOOD_DOWN: &str = "hood_down";

/// How far a fallen hood turns about its fold line (degrees).
const HOOD_TURN_DEG: f32 = 165.0;

/// Gap between a fallen hood and the back it lies on (metres).
const HOOD_GAP: f32 = 0.006;

/// Offsets that turn everything above `fold_y` back about the line at that
/// height behind the back surface, so that it hangs over the back: a
/// smooth bend over the first 3 cm, then a rigid turn.
fn hood_down(positions: &[Vec3], fold_y: f32) -> Vec<Vec3> {
    let near_fold = positions.iter().filter(|p| (p.y - fold_y).abs() < 0.02);
    let back = near_fold.map(|p| p.z).fold(0.0f32, f32::min) - HOOD_GAP;
    let pivot = Vec3::new(0.0, fold_y, back);
    positions
        .iter()
        .map(|&p| {
            let w = smoothstep(fold_y, fold_y + 0.03, p.y);
            if w <= 0.0 {
                return Vec3::ZERO;
            }
            let q = Quat::from_axis_angle(Vec3::X, -HOOD_TURN_DEG.to_radians() * w);
            pivot + q * (p - pivot) - p
        })
        .collect()
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Offsets from rotating each side of the garment about its own pivot by
/// `angle * weight(p)`; `axis(side)` gives the rotation axis for side +1 / -1.
fn hinge(
    positions: &[Vec3],
    pivot: Vec2,
    weight: impl Fn(Vec3, f32) -> f32,
    axis: impl Fn(f32) -> Vec3,
    angle: f32,
) -> Vec<Vec3> {
    positions
        .iter()
        .map(|&p| {
            let side = if p.x >= 0.0 { 1.0 } else { -1.0 };
            let w = weight(p, side);
            if w <= 0.0 {
                return Vec3::ZERO;
            }
            let c = Vec3::new(side * pivot.x, pivot.y, 0.0);
            let q = Quat::from_axis_angle(axis(side), angle * w);
            c + q * (p - c) - p
        })
        .collect()
}

/// Builds the blendshapes of a rig for the given rest positions.
pub fn build(rig: &Rig, positions: &[Vec3], sleeve_angle_deg: f32) -> Vec<Blendshape> {
    let shape = |name: &str, offsets: Vec<Vec3>| Blendshape { name: name.into(), offsets, fold: false };
    match *rig {
        Rig::Sleeves { shoulder, armpit, cuff_inner, hood_fold } => {
            // A sleeve point lies past the armhole line (shoulder -> armpit) and
            // on the shoulder's side of the underarm seam (armpit -> cuff).
            let side_of = |a: Vec2, b: Vec2, toward: Vec2| {
                let n = (b - a).perp().normalize();
                let n = if n.dot(toward - a) < 0.0 { -n } else { n };
                move |q: Vec2| (q - a).dot(n)
            };
            let past_armhole = side_of(shoulder, armpit, cuff_inner);
            let above_underarm = side_of(armpit, cuff_inner, shoulder);
            let sleeve = move |p: Vec3, side: f32| {
                let q = Vec2::new(p.x * side, p.y);
                smoothstep(-0.015, 0.015, past_armhole(q)) * smoothstep(-0.01, 0.01, above_underarm(q))
            };
            let z = |side: f32| Vec3::new(0.0, 0.0, side);
            // Sleeve direction is roughly (cos a, -sin a); forward swing turns it toward +z.
            let a = sleeve_angle_deg.to_radians();
            let forward = move |side: f32| Vec3::new(side * a.cos(), -a.sin(), 0.0).cross(Vec3::Z).normalize();
            let lower = (80.0 - sleeve_angle_deg).clamp(4.0, 15.0).to_radians();
            let mut shapes = vec![
                shape("sleeve_raise", hinge(positions, shoulder, sleeve, z, 25f32.to_radians())),
                shape("sleeve_lower", hinge(positions, shoulder, sleeve, z, -lower)),
                shape("sleeve_forward", hinge(positions, shoulder, sleeve, forward, -30f32.to_radians())),
            ];
            if let Some(fold_y) = hood_fold {
                shapes.push(Blendshape { fold: true, ..shape(HOOD_DOWN, hood_down(positions, fold_y)) });
            }
            shapes
        }
        Rig::Legs { crotch, hip } => {
            let pivot = Vec2::new(0.5 * hip.x, crotch.y);
            let leg = move |p: Vec3, _side: f32| smoothstep(crotch.y + 0.02, crotch.y - 0.08, p.y);
            let z = |side: f32| Vec3::new(0.0, 0.0, side);
            vec![
                shape("legs_apart", hinge(positions, pivot, leg, z, 7f32.to_radians())),
                shape("legs_together", hinge(positions, pivot, leg, z, -3f32.to_radians())),
            ]
        }
        Rig::Hem { top_y, bottom_y } => {
            let flare = |amount: f32| {
                positions
                    .iter()
                    .map(|&p| {
                        let t = smoothstep(top_y, bottom_y, p.y) * amount;
                        Vec3::new(p.x * t, 0.0, p.z * t * 0.5)
                    })
                    .collect()
            };
            vec![shape("hem_flare", flare(0.25)), shape("hem_narrow", flare(-0.12))]
        }
    }
}
