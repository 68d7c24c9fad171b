//! Samples of a `cargo xtask gen-data` set: each finished sample's folder
//! holds the complete texture (`fine.png`), Phase I's coarse texture
//! (`coarse.png`), its observed texels (`observed_mask.png`) and the fitted
//! surface's normals (`normals.png`), and the UV panels (`uv_mask.png`);
//! `manifest.jsonl` lists them.

use std::path::{Path, PathBuf};

use image::{GrayImage, RgbImage, RgbaImage};

use crate::Coarse;

/// A finished sample: its folder and manifest entry.
pub struct SampleDir {
    /// The sample's folder.
    pub dir: PathBuf,
    /// Its line of `manifest.jsonl` (`id`, `category`, `dir`, `status`, ...).
    pub entry: serde_json::Value,
}

impl SampleDir {
    /// The sample's category.
    pub fn category(&self) -> &str {
        self.entry["category"].as_str().unwrap_or("?")
    }
}

/// The images of one sample.
pub struct Sample {
    /// Ground-truth texture.
    pub fine: RgbaImage,
    /// Phase I's texture.
    pub coarse: RgbaImage,
    /// Texels Phase I observed.
    pub observed: GrayImage,
    /// UV panels.
    pub panels: GrayImage,
    /// Normals of the fitted surface.
    pub normals: RgbImage,
}

fn open(path: &Path) -> Result<image::DynamicImage, String> {
    image::open(path).map_err(|e| format!("{}: cannot read ({e})", path.display()))
}

impl Sample {
    /// Reads the sample's images.
    pub fn load(dir: &Path) -> Result<Self, String> {
        let s = Sample {
            fine: open(&dir.join("fine.png"))?.to_rgba8(),
            coarse: open(&dir.join("coarse.png"))?.to_rgba8(),
            observed: open(&dir.join("observed_mask.png"))?.to_luma8(),
            panels: open(&dir.join("uv_mask.png"))?.to_luma8(),
            normals: load_normals(dir)?,
        };
        let size = s.fine.dimensions();
        if [s.coarse.dimensions(), s.observed.dimensions(), s.panels.dimensions(), s.normals.dimensions()].iter().any(|d| *d != size) {
            return Err(format!("{}: the textures and masks differ in size", dir.display()));
        }
        Ok(s)
    }

    /// Phase I's part of the sample.
    pub fn phase1(&self) -> Coarse<'_> {
        Coarse { texture: &self.coarse, observed: &self.observed, panels: &self.panels, normals: &self.normals }
    }
}

/// The sample in `dir`'s `normals.png`, with a hint for sets made before it.
pub fn load_normals(dir: &Path) -> Result<RgbImage, String> {
    Ok(open(&dir.join("normals.png")).map_err(|e| format!("{e}: the set predates the normal maps; make it again with `cargo xtask gen-data`"))?.to_rgb8())
}

/// The finished samples listed in `data/manifest.jsonl`.
pub fn samples(data: &Path) -> Result<Vec<SampleDir>, String> {
    let manifest = data.join("manifest.jsonl");
    let text = std::fs::read_to_string(&manifest).map_err(|e| format!("{}: cannot read ({e}); make the set with `cargo xtask gen-data`", manifest.display()))?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let entry: serde_json::Value = serde_json::from_str(line).map_err(|e| format!("{}: line {}: not JSON ({e})", manifest.display(), i + 1))?;
        if entry["status"] == "done" {
            let rel = entry["dir"].as_str().ok_or_else(|| format!("{}: line {}: no `dir`", manifest.display(), i + 1))?;
            out.push(SampleDir { dir: data.join(rel), entry });
        }
    }
    if out.is_empty() {
        return Err(format!("{}: no finished samples", manifest.display()));
    }
    Ok(out)
}
