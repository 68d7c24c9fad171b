//! Human bodies for virtual try-on: the MakeHuman base body (CC0, as
//! shipped in the `anny` package) mixed from its macro targets to a user's
//! measurements, named presets, users' own body files, and the landmarks
//! (neck, shoulders, waist, hips, crotch, arms, legs) found on any body
//! standing in an A-pose.
//!
//! ```
//! let body = cloth2tex_body::preset("female-m")?;
//! println!("chest {:.1} cm", body.measurements.chest_cm);
//! # Ok::<(), cloth2tex_body::Error>(())
//! ```

mod choose;
mod file;
mod landmarks;
mod matching;
mod model;
mod presets;
mod slices;

pub use choose::{choose, names_a_file, Chosen};
pub use file::from_file;
pub use landmarks::BodyLandmarks;
pub use matching::{matching, Match, MeasurementRequest, MATCH_TOLERANCE_CM, RANGES_CM};
pub use model::{Gender, Phenotype};
pub use presets::{preset, Preset, PRESETS};
pub use slices::{Measurements, Section};

use glam::Vec3;

/// Everything that can go wrong while making, reading or measuring a body.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A body file that cannot be read or used (named in the message).
    #[error("{0}")]
    File(String),
    /// A request that no body can meet (an unknown preset, a measurement out of range).
    #[error("{0}")]
    Request(String),
    /// The body's shape does not show a landmark.
    #[error("{0}")]
    Landmarks(String),
}

/// A triangle mesh of a body: metres, y up, front facing +z, feet on y = 0.
#[derive(Clone, Debug, Default)]
pub struct BodyMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Triangles, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
}

impl BodyMesh {
    /// Lowest and highest corner of the bounding box.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.positions.iter().fold((Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
    }

    /// Area-weighted vertex normals.
    pub fn vertex_normals(&self) -> Vec<Vec3> {
        let mut n = vec![Vec3::ZERO; self.positions.len()];
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| self.positions[i as usize]);
            let f = (b - a).cross(c - a);
            for &i in t {
                n[i as usize] += f;
            }
        }
        n.into_iter().map(|v| v.normalize_or_zero()).collect()
    }

    /// Moves the body so that its feet stand on y = 0, centred on x = 0 and z = 0 (its bounding box).
    pub fn stand_at_origin(&mut self) {
        let (lo, hi) = self.bounds();
        let shift = Vec3::new(-(lo.x + hi.x) * 0.5, -lo.y, -(lo.z + hi.z) * 0.5);
        for p in &mut self.positions {
            *p += shift;
        }
    }
}

/// A body ready to dress: its mesh, landmarks and measurements.
#[derive(Clone, Debug)]
pub struct Body {
    /// The preset's name, `custom` or the file's name.
    pub name: String,
    /// The mesh.
    pub mesh: BodyMesh,
    /// Where the garment's landmarks go.
    pub landmarks: BodyLandmarks,
    /// Height and girths, measured on the mesh.
    pub measurements: Measurements,
}

impl Body {
    /// A body from its mesh, its landmarks found on the mesh.
    pub fn new(name: &str, mesh: BodyMesh) -> Result<Self, Error> {
        let landmarks = BodyLandmarks::find(&mesh)?;
        let measurements = landmarks.measurements(&mesh);
        Ok(Body { name: name.into(), mesh, landmarks, measurements })
    }

    /// Centre of the torso's cross-section at height `y`, as (x, z).
    pub fn centre_at(&self, y: f32) -> Option<glam::Vec2> {
        slices::torso(&self.mesh, y).map(|s| s.centre())
    }
}
