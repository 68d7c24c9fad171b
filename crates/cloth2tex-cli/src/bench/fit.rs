//! `cloth2tex bench fit`: Phase I on every pair of a catalog folder laid
//! out like `../shared/catalog` (`<category>/<id>/front.jpg`, masks, landmarks).

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use cloth2tex_fit::{FitConfig, Fitter, View};
use cloth2tex_mesh::{library, BuildOptions, Template};
use serde::Serialize;

use crate::fit_cmd::write_outputs;

/// Figures of one pair.
#[derive(Serialize)]
pub struct PairFigures {
    /// `<category>/<id>`.
    pub pair: String,
    /// Template used.
    pub template: String,
    /// Silhouette IoU, front and back.
    pub iou: [f32; 2],
    /// Mean landmark error (pixels), front and back.
    pub landmark_error_px: [Option<f32>; 2],
    /// Seconds for the whole fit.
    pub seconds: f64,
}

/// The pairs of a catalog folder: (category, pair folder), sorted.
pub fn catalog_pairs(root: &Path) -> Result<Vec<(String, PathBuf)>> {
    let mut out = Vec::new();
    for cat in std::fs::read_dir(root).with_context(|| format!("{}: cannot read the catalog", root.display()))? {
        let cat = cat?.path();
        if !cat.is_dir() {
            continue;
        }
        for pair in std::fs::read_dir(&cat)? {
            let pair = pair?.path();
            if pair.join("front.jpg").is_file() {
                out.push((cat.file_name().unwrap().to_string_lossy().into_owned(), pair));
            }
        }
    }
    out.sort();
    Ok(out)
}

/// Fits every pair; `out` receives each fit's outputs when given.
pub fn run(root: &Path, steps: usize, out: Option<&Path>, mut each: impl FnMut(&PairFigures)) -> Result<Vec<PairFigures>> {
    let fitter = Fitter::new(FitConfig { steps, ..Default::default() });
    let mut rows = Vec::new();
    for (category, dir) in catalog_pairs(root)? {
        let spec = library::spec(&category)?;
        let template = Template::builtin(&spec.name, &BuildOptions::default())?;
        let mut quiet = |_m: String| {};
        let view = |side: &str, warn: &mut dyn FnMut(String)| {
            View::load(
                &dir.join(format!("{side}.jpg")),
                Some(&dir.join(format!("{side}_mask.png"))),
                Some(&dir.join(format!("{side}_landmarks.json"))),
                warn,
            )
        };
        let (front, back) = (view("front", &mut quiet)?, view("back", &mut quiet)?);
        let start = Instant::now();
        let fit = fitter.fit(&template, &front, &back, &mut |_| {})?;
        let pair = format!("{category}/{}", dir.file_name().unwrap().to_string_lossy());
        if let Some(o) = out {
            let d = o.join(&pair);
            std::fs::create_dir_all(&d)?;
            write_outputs(&d, &fit, &front, &back)?;
        }
        let row = PairFigures {
            pair,
            template: spec.name.clone(),
            iou: fit.report.iou,
            landmark_error_px: fit.report.landmark_error_px,
            seconds: start.elapsed().as_secs_f64(),
        };
        each(&row);
        rows.push(row);
    }
    Ok(rows)
}
