//! Named landmark vertices, one set per view (labels are image left/right).

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::mesh::Panel;
use crate::Error;

/// Labels of the landmark vocabulary (`docs/landmarks.md`).
pub const VOCABULARY: &[&str] = &[
    "ln", "rn", "mn", "lmn", "rmn", "lln", "rln", "lso", "rso", "lsi", "rsi", "leo", "lei", "reo", "rei", "lpo", "lpi", "rpo",
    "rpi", "lm", "rm", "lh", "rh", "lw", "mw", "rw", "cc", "llo", "lli", "rli", "rlo", "ll", "ml", "rl",
];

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
/// boxes, and each landmark of a view goes to the nearest vertex of the
/// target's faces on that view's panel (`target_panels`, one per face),
/// on a UV border where the reference landmark is on one. A
/// starting point for a person to check: the UV layout picture shows where
/// they landed.
pub fn transfer(
    reference: &crate::Mesh,
    reference_landmarks: &Landmarks,
    target: &crate::Mesh,
    target_panels: &[Panel],
) -> Landmarks {
    let norm = |m: &crate::Mesh| {
        let (lo, hi) = m.bounds();
        move |p: glam::Vec3| (p.truncate() - lo.truncate()) / (hi - lo).truncate().max(glam::Vec2::splat(1e-9))
    };
    let (nr, nt) = (norm(reference), norm(target));
    // Landmarks on a panel border (most are) stay on a border.
    let (ref_border, target_border) =
        (crate::topology::uv_border_vertices(reference), crate::topology::uv_border_vertices(target));
    let mut out = Landmarks::default();
    for panel in Panel::BOTH {
        let mut candidates: Vec<u32> = target
            .faces
            .iter()
            .zip(target_panels)
            .filter(|(_, p)| **p == panel)
            .flat_map(|(f, _)| f.iter().copied())
            .collect();
        candidates.sort_unstable();
        candidates.dedup();
        for (label, &v) in reference_landmarks.view(panel) {
            let goal = nr(reference.positions[v as usize]);
            let d = |i: u32| nt(target.positions[i as usize]).distance_squared(goal);
            let on_border = ref_border[v as usize];
            let pool = candidates.iter().copied().filter(|&i| !on_border || target_border[i as usize]);
            if let Some(best) = pool.min_by(|&a, &b| d(a).total_cmp(&d(b))) {
                out.view_mut(panel).insert(label.clone(), best);
            }
        }
    }
    out
}
