//! The MakeHuman body model as shipped in `data/bodies.bin` (made by
//! `data-gen/make_bodies.py`): the base skin and the macro targets of young
//! adults, mixed as MakeHuman mixes them (each macro value weighs the two
//! targets on either side of it).

use std::sync::OnceLock;

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::BodyMesh;

/// One i16 step of a stored target offset (metres); as in `make_bodies.py`.
const TARGET_UNIT: f32 = 5e-5;

/// The model data, built into the binary.
static DATA: &[u8] = include_bytes!("../data/bodies.bin");

/// Female or male: which macro targets a body mixes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Gender {
    /// MakeHuman's gender 0.
    Female,
    /// MakeHuman's gender 1.
    Male,
}

impl Gender {
    /// Lower-case name, as in target names and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Gender::Female => "female",
            Gender::Male => "male",
        }
    }

    /// Parses `female` or `male`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "female" => Some(Gender::Female),
            "male" => Some(Gender::Male),
            _ => None,
        }
    }
}

/// A young adult's macro values, each in [0, 1] (0.5 is average), as in MakeHuman.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Phenotype {
    /// Which gender's targets.
    pub gender: Gender,
    /// Muscularity.
    pub muscle: f32,
    /// Weight (body fat).
    pub weight: f32,
    /// Height.
    pub height: f32,
}

struct Model {
    base: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    targets: Vec<(String, Vec<Vec3>)>,
}

fn model() -> &'static Model {
    static MODEL: OnceLock<Model> = OnceLock::new();
    MODEL.get_or_init(|| parse(DATA).expect("the built-in body data is valid"))
}

struct Reader<'a>(&'a [u8]);

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Option<&[u8]> {
        if self.0.len() < n {
            return None;
        }
        let (head, rest) = self.0.split_at(n);
        self.0 = rest;
        Some(head)
    }
    fn u32(&mut self) -> Option<u32> {
        self.take(4).map(|b| u32::from_le_bytes(b.try_into().unwrap()))
    }
    fn f32(&mut self) -> Option<f32> {
        self.take(4).map(|b| f32::from_le_bytes(b.try_into().unwrap()))
    }
    fn i16(&mut self) -> Option<i16> {
        self.take(2).map(|b| i16::from_le_bytes(b.try_into().unwrap()))
    }
}

fn parse(data: &[u8]) -> Option<Model> {
    let mut r = Reader(data);
    if r.take(8)? != b"C2TBODY1" {
        return None;
    }
    let (nv, nt) = (r.u32()? as usize, r.u32()? as usize);
    let base = (0..nv).map(|_| Some(Vec3::new(r.f32()?, r.f32()?, r.f32()?))).collect::<Option<Vec<_>>>()?;
    let triangles = (0..nt).map(|_| Some([r.u32()?, r.u32()?, r.u32()?])).collect::<Option<Vec<_>>>()?;
    let count = r.u32()? as usize;
    let mut targets = Vec::with_capacity(count);
    for _ in 0..count {
        let len = u16::from_le_bytes(r.take(2)?.try_into().ok()?) as usize;
        let name = String::from_utf8(r.take(len)?.to_vec()).ok()?;
        let q = |r: &mut Reader| Some(r.i16()? as f32 * TARGET_UNIT);
        let offsets = (0..nv).map(|_| Some(Vec3::new(q(&mut r)?, q(&mut r)?, q(&mut r)?))).collect::<Option<Vec<_>>>()?;
        targets.push((name, offsets));
    }
    Some(Model { base, triangles, targets })
}

/// The two targets on either side of `value` in a three-stop macro
/// (`min`, `average`, `max` at 0, 0.5, 1) and their weights.
fn three_stops<'a>(value: f32, stops: [&'a str; 3]) -> [(&'a str, f32); 2] {
    let v = value.clamp(0.0, 1.0);
    if v < 0.5 {
        [(stops[0], (0.5 - v) * 2.0), (stops[1], v * 2.0)]
    } else {
        [(stops[1], (1.0 - v) * 2.0), (stops[2], (v - 0.5) * 2.0)]
    }
}

/// The weighted macro targets of a phenotype, by name.
fn weights(p: &Phenotype) -> Vec<(String, f32)> {
    let g = p.gender.name();
    let mut out = vec![(format!("race-{g}"), 1.0)];
    let (up, down) = ((p.height - 0.5).max(0.0) * 2.0, (0.5 - p.height).max(0.0) * 2.0);
    for (m, wm) in three_stops(p.muscle, ["minmuscle", "averagemuscle", "maxmuscle"]) {
        for (w, ww) in three_stops(p.weight, ["minweight", "averageweight", "maxweight"]) {
            let base = wm * ww;
            out.push((format!("universal-{g}-young-{m}-{w}"), base));
            out.push((format!("height/{g}-young-{m}-{w}-maxheight"), base * up));
            out.push((format!("height/{g}-young-{m}-{w}-minheight"), base * down));
        }
    }
    out.retain(|(_, w)| *w > 0.0);
    out
}

impl Phenotype {
    /// An average young adult of `gender`.
    pub fn average(gender: Gender) -> Self {
        Phenotype { gender, muscle: 0.5, weight: 0.5, height: 0.5 }
    }

    /// The body mesh of this phenotype, standing on y = 0 at the origin.
    pub fn mesh(&self) -> BodyMesh {
        let m = model();
        let mut positions = m.base.clone();
        for (name, w) in weights(self) {
            let (_, offsets) = m.targets.iter().find(|(n, _)| *n == name).expect("every macro target is built in");
            for (p, o) in positions.iter_mut().zip(offsets) {
                *p += *o * w;
            }
        }
        let mut mesh = BodyMesh { positions, triangles: m.triangles.clone() };
        mesh.stand_at_origin();
        mesh
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_data_parses_and_every_weight_names_a_target() {
        let m = model();
        assert_eq!(m.base.len(), 13380);
        assert_eq!(m.triangles.len(), 26756);
        assert!(m.triangles.iter().flatten().all(|&i| (i as usize) < m.base.len()));
        for gender in [Gender::Female, Gender::Male] {
            for v in [0.0, 0.3, 0.5, 0.8, 1.0] {
                let p = Phenotype { gender, muscle: v, weight: 1.0 - v, height: v };
                let w = weights(&p);
                assert!(w.iter().all(|(n, _)| m.targets.iter().any(|(t, _)| t == n)), "{w:?}");
                // The universal targets' weights sum to one, as in MakeHuman.
                let sum: f32 = w.iter().filter(|(n, _)| n.starts_with("universal")).map(|(_, w)| w).sum();
                assert!((sum - 1.0).abs() < 1e-5);
            }
        }
    }

    #[test]
    fn taller_phenotypes_are_taller() {
        let height = |h: f32| {
            let (lo, hi) = Phenotype { height: h, ..Phenotype::average(Gender::Male) }.mesh().bounds();
            hi.y - lo.y
        };
        let (short, mid, tall) = (height(0.0), height(0.5), height(1.0));
        assert!(short < mid - 0.1 && mid < tall - 0.1, "{short} {mid} {tall}");
        assert!((1.5..2.0).contains(&mid), "an average man is {mid} m tall");
    }
}
