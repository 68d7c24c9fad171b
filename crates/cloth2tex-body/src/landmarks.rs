//! Landmarks of a body standing in an A-pose, found from its horizontal
//! cross-sections, or read from a JSON file.
//!
//! From the feet up: below the crotch the legs are two pieces; the crotch
//! is the first cut whose torso crosses the middle plane. The arms hang
//! apart from the torso until the armpit, the first cut above the waist
//! with no piece beside the torso. The waist is the torso's narrowest
//! girth between crotch and armpit, the hips its widest below the waist,
//! the chest its widest in the band just below the armpit, and the neck its
//! narrowest between the shoulders and the head.

use std::path::Path;

use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

use crate::slices::{sections, torso, Measurements, Section};
use crate::{BodyMesh, Error};

/// Where a garment's landmarks go on a body (metres, the body's frame).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyLandmarks {
    /// Height of the crotch.
    pub crotch_y: f32,
    /// Height of the hips' widest girth.
    pub hips_y: f32,
    /// Height of the natural waist.
    pub waist_y: f32,
    /// Height of the chest (bust) girth.
    pub chest_y: f32,
    /// Height of the armpits.
    pub armpit_y: f32,
    /// Height of the neck's narrowest girth.
    pub neck_y: f32,
    /// Top of the head.
    pub top_y: f32,
    /// Centre of the torso at the chest, as (x, z).
    pub chest_centre: [f32; 2],
    /// The outer point of each shoulder (left is +x).
    pub shoulders: [[f32; 3]; 2],
    /// How far the arms hang below the horizontal (degrees).
    pub arm_angle_deg: f32,
    /// How far each leg's centre lies from the middle at the knee (metres).
    pub knee_x: f32,
}

/// Fraction of the height between two cuts of the scan.
const STEP: f32 = 0.004;

/// Shortest girth of a piece that counts as an arm beside the torso (metres).
const LIMB_GIRTH: f32 = 0.05;

impl BodyLandmarks {
    /// Finds the landmarks of a body standing in an A-pose on y = 0.
    pub fn find(mesh: &BodyMesh) -> Result<Self, Error> {
        let (lo, hi) = mesh.bounds();
        let height = hi.y - lo.y;
        if !(0.5..=2.6).contains(&height) {
            return Err(Error::Landmarks(format!("the body is {height:.2} m tall: give a body in metres, standing on its feet with y up (0.5 to 2.6 m)")));
        }
        let level = |t: f32| lo.y + t * height;
        let cuts: Vec<(f32, Vec<Section>)> =
            (0..).map(|i| 0.3 + i as f32 * STEP).take_while(|t| *t < 0.97).map(|t| (level(t), sections(mesh, level(t)))).collect();
        let torso_of = |s: &[Section]| s.iter().filter(|s| s.spans_middle()).max_by(|a, b| a.girth().total_cmp(&b.girth())).cloned();
        let missing =
            |what: &str| Error::Landmarks(format!("no {what} found: the body must stand in an A-pose, arms apart from the torso, y up and facing +z"));
        let crotch = cuts.iter().position(|(_, s)| torso_of(s).is_some()).ok_or_else(|| missing("crotch"))?;
        let crotch_y = cuts[crotch].0;
        // Arms are pieces beside the torso, left and right of it.
        let beside = |s: &[Section]| {
            let Some(t) = torso_of(s) else { return 0 };
            let (tl, th) = t.x_range();
            s.iter().filter(|p| p.girth() > LIMB_GIRTH && (p.x_range().1 < tl || p.x_range().0 > th)).count()
        };
        let start = cuts.iter().position(|(y, _)| *y > crotch_y + 0.15 * height).ok_or_else(|| missing("waist"))?;
        let arms_from = cuts[start..].iter().position(|(_, s)| beside(s) >= 2).map(|i| i + start).ok_or_else(|| missing("arm"))?;
        let armpit = cuts[arms_from..].iter().position(|(_, s)| beside(s) == 0).map(|i| i + arms_from).ok_or_else(|| missing("armpit"))?;
        let armpit_y = cuts[armpit].0;
        let girth = |i: usize| torso_of(&cuts[i].1).map_or(f32::NAN, |s| s.girth());
        let pick = |range: std::ops::Range<usize>, widest: bool| {
            range.filter(|&i| girth(i).is_finite()).max_by(|&a, &b| if widest { girth(a).total_cmp(&girth(b)) } else { girth(b).total_cmp(&girth(a)) })
        };
        let band = |from: f32, to: f32| {
            let first = cuts.iter().position(|(y, _)| *y >= from).unwrap_or(cuts.len());
            let last = cuts.iter().position(|(y, _)| *y > to).unwrap_or(cuts.len());
            first..last.max(first)
        };
        let waist = pick(band(crotch_y + 0.1 * height, armpit_y - 0.1 * height), false).ok_or_else(|| missing("waist"))?;
        let hips = pick(band(crotch_y + 0.04 * height, cuts[waist].0), true).ok_or_else(|| missing("hips"))?;
        // The chest is cut below the armpit, where the arms still hang apart.
        let chest = pick(band(armpit_y - 0.06 * height, cuts[armpit - 1].0), true).ok_or_else(|| missing("chest"))?;
        let neck = pick(band(armpit_y + 0.04 * height, hi.y - 0.1 * height), false).ok_or_else(|| missing("neck"))?;
        let chest_centre = torso_of(&cuts[chest].1).map(|s| s.centre()).unwrap_or(Vec2::ZERO);
        let shoulders = shoulder_points(mesh, armpit_y, cuts[neck].0);
        let arm_angle_deg = arm_angle(&cuts[start..armpit], &torso_of);
        let knee = level(0.28);
        let legs = sections(mesh, knee);
        let knee_x = legs.iter().filter(|s| s.girth() > 0.15).map(|s| s.centre().x.abs()).fold(0.0, f32::max);
        Ok(BodyLandmarks {
            crotch_y,
            hips_y: cuts[hips].0,
            waist_y: cuts[waist].0,
            chest_y: cuts[chest].0,
            armpit_y,
            neck_y: cuts[neck].0,
            top_y: hi.y,
            chest_centre: chest_centre.to_array(),
            shoulders,
            arm_angle_deg,
            knee_x,
        })
    }

    /// Reads landmarks given in a JSON file (the fields of this struct).
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::File(format!("{}: {e}", path.display())))?;
        let marks: Self = serde_json::from_str(&text).map_err(|e| Error::File(format!("{}: not a body landmark file ({e})", path.display())))?;
        let heights = [marks.crotch_y, marks.hips_y, marks.waist_y, marks.chest_y, marks.armpit_y, marks.neck_y, marks.top_y];
        if heights.iter().any(|h| !h.is_finite()) || heights.windows(2).any(|w| w[0] >= w[1]) {
            return Err(Error::File(format!(
                "{}: the heights must rise from crotch_y through hips_y, waist_y, chest_y, armpit_y and neck_y to top_y (metres)",
                path.display()
            )));
        }
        Ok(marks)
    }

    /// Height and girths at these landmarks.
    pub fn measurements(&self, mesh: &BodyMesh) -> Measurements {
        let g = |y: f32| torso(mesh, y).map_or(0.0, |s| s.girth()) * 100.0;
        let (lo, hi) = mesh.bounds();
        Measurements { height_cm: (hi.y - lo.y) * 100.0, chest_cm: g(self.chest_y), waist_cm: g(self.waist_y), hips_cm: g(self.hips_y) }
    }

    /// The outer point of the left (`+x`) or right shoulder.
    pub fn shoulder(&self, left: bool) -> Vec3 {
        Vec3::from_array(self.shoulders[if left { 0 } else { 1 }])
    }
}

/// The outermost top of each shoulder: over the torso's cuts between the
/// armpit and the neck, the highest point at 90% of the widest reach.
fn shoulder_points(mesh: &BodyMesh, armpit_y: f32, neck_y: f32) -> [[f32; 3]; 2] {
    let mut best = [[0.0f32; 3]; 2];
    for (k, sign) in [1.0f32, -1.0].into_iter().enumerate() {
        let levels: Vec<(f32, f32, f32)> = (0..24)
            .map(|i| armpit_y + (neck_y - armpit_y) * i as f32 / 24.0)
            .filter_map(|y| {
                let s = torso(mesh, y)?;
                let p = s.points.iter().max_by(|a, b| (a.x * sign).total_cmp(&(b.x * sign)))?;
                Some((y, p.x, p.y))
            })
            .collect();
        let reach = levels.iter().map(|l| l.1 * sign).fold(0.0, f32::max);
        if let Some(l) = levels.iter().filter(|l| l.1 * sign >= 0.9 * reach).max_by(|a, b| a.0.total_cmp(&b.0)) {
            best[k] = [l.1, l.0, l.2];
        }
    }
    best
}

/// The angle below horizontal of the line through the arms' centres, cut by cut.
fn arm_angle(cuts: &[(f32, Vec<Section>)], torso_of: &dyn Fn(&[Section]) -> Option<Section>) -> f32 {
    let mut pts: Vec<(f32, f32)> = Vec::new();
    for (y, s) in cuts {
        let Some(t) = torso_of(s) else { continue };
        let th = t.x_range().1;
        // The left arm: the piece nearest beside the torso on +x.
        if let Some(arm) = s.iter().filter(|p| p.girth() > LIMB_GIRTH && p.x_range().0 > th).min_by(|a, b| a.centre().x.total_cmp(&b.centre().x)) {
            pts.push((arm.centre().x, *y));
        }
    }
    if pts.len() < 3 {
        return 45.0;
    }
    let n = pts.len() as f32;
    let (mx, my) = (pts.iter().map(|p| p.0).sum::<f32>() / n, pts.iter().map(|p| p.1).sum::<f32>() / n);
    let (sxy, syy) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + (p.0 - mx) * (p.1 - my), b + (p.1 - my) * (p.1 - my)));
    // x as a function of y: dx/dy; the arm goes down and out.
    let dxdy = sxy / syy.max(1e-9);
    (1.0f32).atan2(dxdy.abs()).to_degrees()
}
