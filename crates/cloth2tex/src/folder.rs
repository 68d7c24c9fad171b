//! A garment's output folder: every file of the fit, `report.html` and
//! `report.json` last.

use std::path::Path;

use crate::staging::staged;
use crate::{Error, Garment};

impl Garment {
    /// Writes every output into the folder `dir`, all at once: nothing of
    /// it is left half-written on failure (see [`staged`]).
    pub fn save(&self, dir: impl AsRef<Path>) -> Result<(), Error> {
        staged(dir.as_ref(), |stage| self.write_into(stage))
    }

    /// Writes every output into the existing folder `dir`, file by file:
    /// `garment.glb`, `garment.obj` (+ `.mtl`), `texture.png`,
    /// `texture_coarse.png`, `observed_mask.png`, `provenance.png`,
    /// `front_photo.jpg`, `back_photo.jpg`, `front_render.png`,
    /// `back_render.png`, `overlay.png` (+ `overlay_thumb.jpg`),
    /// `turntable.gif`, `front_mask.png`, `back_mask.png`,
    /// `front_landmarks.json`, `back_landmarks.json`, `report.json` and
    /// `report.html`.
    pub fn write_into(&self, dir: &Path) -> Result<(), Error> {
        // The turntable (16 renders, 16 palettes) is written beside the rest.
        let (turntable, files) = rayon::join(
            || crate::turntable::write_gif(&dir.join("turntable.gif"), crate::turntable::views(&self.fit.mesh, &self.fit.texture)),
            || self.write_files(dir),
        );
        turntable?;
        files?;
        let glb = dir.join("garment.glb");
        let glb = if self.page.viewer_js.is_some() { std::fs::read(&glb).map_err(|e| Error::write(&glb, e))? } else { Vec::new() };
        let path = dir.join("report.html");
        std::fs::write(&path, crate::page::garment_page(self, &glb)).map_err(|e| Error::write(&path, e))?;
        // The report last: a folder with a report.json is a finished one.
        let path = dir.join("report.json");
        let text = serde_json::to_string_pretty(&self.report_json()).expect("JSON values serialise");
        std::fs::write(&path, text).map_err(|e| Error::write(&path, e))
    }
}
