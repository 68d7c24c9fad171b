//! `cloth2tex bench synthetic`: Phase I on catalog-style renders of random
//! template variants with a known texture; the recovered texture is compared
//! with the known one inside the observed texels (SSIM, PSNR).

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use cloth2tex_fit::{FitConfig, Fitter, TextureSize, View};
use cloth2tex_metrics::{psnr_masked, ssim_masked};
use serde::Serialize;

use cloth2tex_eval::compose;

use cloth2tex_synthetic::{pattern_texture, Scene};

/// Figures of one synthetic sample.
#[derive(Serialize)]
pub struct SampleFigures {
    /// Template name.
    pub template: String,
    /// Seed of the pose, shape and texture.
    pub seed: u64,
    /// Silhouette IoU, front and back.
    pub iou: [f32; 2],
    /// SSIM of the recovered texture inside the observed texels.
    pub ssim: f64,
    /// PSNR (dB) of the recovered texture inside the observed texels.
    pub psnr: f64,
    /// Height-to-width stretch chosen by automatic scaling (the truth is 1).
    pub aspect: f32,
    /// Mean landmark error (pixels), front and back.
    pub landmark_error_px: [Option<f32>; 2],
    /// Share of the panels' texels observed.
    pub observed_fraction: f32,
    /// Seconds for the fit.
    pub seconds: f64,
}

/// Side of the known and the recovered textures.
const TEXTURE_SIZE: u32 = 512;

/// Renders, fits and scores `seeds` samples of each template in `names`;
/// work files go to `scratch`.
pub fn run(names: &[String], seeds: u64, config: &FitConfig, scratch: &Path, mut each: impl FnMut(&SampleFigures)) -> Result<Vec<SampleFigures>> {
    let fitter = Fitter::new(FitConfig { texture_size: TextureSize::Fixed(TEXTURE_SIZE), ..config.clone() });
    let mut rows = Vec::new();
    for name in names {
        for seed in 0..seeds {
            let dir = scratch.join(format!("{name}-{seed}"));
            std::fs::create_dir_all(&dir).with_context(|| format!("{}: cannot create", dir.display()))?;
            // The fit starts from the variant's rest pose: the known texture
            // lives on that variant's UV layout.
            let scene = Scene::new(name, &[], Some(seed), 512)?;
            let known = pattern_texture(TEXTURE_SIZE, seed);
            scene.write_pair(&dir, &known)?;
            let mut quiet = |_m: String| {};
            let view = |side: &str, warn: &mut dyn FnMut(String)| {
                View::load(&dir.join(format!("{side}.png")), None, Some(&dir.join(format!("{side}_landmarks.json"))), warn)
            };
            let (front, back) = (view("front", &mut quiet)?, view("back", &mut quiet)?);
            let start = Instant::now();
            let fit = fitter.fit(&scene.template, &front, &back, &mut |_| {})?;
            let seconds = start.elapsed().as_secs_f64();
            let (a, b) = (compose(&fit.texture, [255; 3]), compose(&known, [255; 3]));
            fit.texture.save(dir.join("recovered.png"))?;
            fit.observed.save(dir.join("observed_mask.png"))?;
            let row = SampleFigures {
                template: name.clone(),
                seed,
                iou: fit.report.iou,
                ssim: ssim_masked(&a, &b, &fit.observed),
                psnr: psnr_masked(&a, &b, &fit.observed),
                aspect: fit.report.aspect,
                landmark_error_px: fit.report.landmark_error_px,
                observed_fraction: fit.report.observed_fraction,
                seconds,
            };
            each(&row);
            rows.push(row);
        }
    }
    Ok(rows)
}
