//! Named landmark vertices, one set per view (labels are image left/right).

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::mesh::Panel;
use crate::Error;

/// Landmark label -> vertex index, per view.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Landmarks {
    /// As seen by the front camera.
    pub front: BTreeMap<String, u32>,
    /// As seen by the back camera.
    pub back: BTreeMap<String, u32>,
}

impl Landmarks {
    /// The set of one view.
    pub fn view(&self, panel: Panel) -> &BTreeMap<String, u32> {
        match panel {
            Panel::Front => &self.front,
            Panel::Back => &self.back,
        }
    }

    /// Mutable set of one view.
    pub fn view_mut(&mut self, panel: Panel) -> &mut BTreeMap<String, u32> {
        match panel {
            Panel::Front => &mut self.front,
            Panel::Back => &mut self.back,
        }
    }

    /// Reads a landmark JSON (`{"front": {label: index}, "back": {...}}`) and
    /// checks every index against `vertex_count`.
    pub fn load(path: &Path, vertex_count: usize) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let lm: Landmarks = serde_json::from_str(&text)
            .map_err(|e| Error::Landmarks(format!("{}: {e}", path.display())))?;
        for panel in Panel::BOTH {
            for (label, &v) in lm.view(panel) {
                if v as usize >= vertex_count {
                    return Err(Error::Landmarks(format!(
                        "{}: {} landmark `{label}` names vertex {v}, but the mesh has {vertex_count} vertices",
                        path.display(),
                        panel.name()
                    )));
                }
            }
        }
        Ok(lm)
    }

    /// Writes the landmark JSON.
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        let text = serde_json::to_string_pretty(self).expect("landmarks serialise");
        std::fs::write(path, text).map_err(|e| Error::io(path, e))
    }

    /// Total number of landmarks over both views.
    pub fn count(&self) -> usize {
        self.front.len() + self.back.len()
    }
}

/// Suggests landmarks for a foreign mesh by transferring those of a
/// reference template: both meshes are normalised to their (x, y) bounding
/// boxes, and each landmark goes to the nearest vertex whose normal does not
/// face away from that view's camera. A starting point for a person to check
/// (the UV layout picture shows where they landed).
pub fn transfer(reference: &crate::Mesh, reference_landmarks: &Landmarks, target: &crate::Mesh) -> Landmarks {
    let norm = |m: &crate::Mesh| {
        let (lo, hi) = m.bounds();
        move |p: glam::Vec3| (p.truncate() - lo.truncate()) / (hi - lo).truncate().max(glam::Vec2::splat(1e-9))
    };
    let (nr, nt) = (norm(reference), norm(target));
    let normals = target.vertex_normals();
    let mut out = Landmarks::default();
    for panel in Panel::BOTH {
        let facing = if panel == Panel::Front { 1.0 } else { -1.0 };
        for (label, &v) in reference_landmarks.view(panel) {
            let goal = nr(reference.positions[v as usize]);
            let best = (0..target.vertex_count())
                .filter(|&i| normals[i].z * facing > -0.3)
                .min_by(|&a, &b| {
                    let d = |i: usize| nt(target.positions[i]).distance_squared(goal);
                    d(a).total_cmp(&d(b))
                });
            if let Some(b) = best {
                out.view_mut(panel).insert(label.clone(), b as u32);
            }
        }
    }
    out
}
