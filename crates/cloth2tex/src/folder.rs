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
    /// `garment.usdz`, `pattern.dxf`, `pattern.svg` (+ `pattern/*.png`),
    /// `texture_coarse.png`, `observed_mask.png`, `provenance.png`,
    /// `front_photo.jpg`, `back_photo.jpg`, `front_render.png`,
    /// `back_render.png`, `overlay.png` (+ `overlay_thumb.jpg`),
    /// `turntable.gif`, `front_mask.png`, `back_mask.png`,
    /// `front_landmarks.json`, `back_landmarks.json`, `report.json` and
    /// `report.html`.
    pub fn write_into(&self, dir: &Path) -> Result<(), Error> {
        let views = || crate::turntable::views(&self.fit.mesh, &self.fit.texture);
        finish_folder(dir, views, || self.write_files(dir), &self.page, ("garment.glb", "report.html"), |glb| crate::page::garment_page(self, glb), || self.report_json())
    }
}

/// The common end of an output folder: the turntable of the `views` drawn
/// and written beside `files`, then the page `html.1` (with the GLB `html.0` inline
/// when the page has a 3D viewer) and, last, `report.json` (made then, so
/// it sees what the files computed): a folder with a report is a finished one.
pub(crate) fn finish_folder(
    dir: &Path,
    views: impl FnOnce() -> Vec<image::RgbaImage> + Send,
    files: impl FnOnce() -> Result<(), Error> + Send,
    page: &crate::Page,
    html: (&str, &str),
    make_page: impl FnOnce(&[u8]) -> String,
    report: impl FnOnce() -> serde_json::Value,
) -> Result<(), Error> {
    // The turntable (16 renders, 16 palettes) is written beside the rest.
    let (turntable, files) = rayon::join(|| crate::turntable::write_gif(&dir.join("turntable.gif"), views()), files);
    turntable?;
    files?;
    let glb = dir.join(html.0);
    let glb = if page.viewer_js.is_some() { std::fs::read(&glb).map_err(|e| Error::write(&glb, e))? } else { Vec::new() };
    let path = dir.join(html.1);
    std::fs::write(&path, make_page(&glb)).map_err(|e| Error::write(&path, e))?;
    let path = dir.join("report.json");
    let text = serde_json::to_string_pretty(&report()).expect("JSON values serialise");
    std::fs::write(&path, text).map_err(|e| Error::write(&path, e))
}
