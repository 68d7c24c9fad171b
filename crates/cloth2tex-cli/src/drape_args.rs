//! The body and garment-size flags of `drape` and `fit --drape`, and the
//! simulation's progress bar.

use std::path::PathBuf;

use anyhow::{bail, Result};
use cloth2tex::{ChosenBody, DrapeOptions, GarmentSize, MeasurementRequest, Sizing};
use indicatif::{ProgressBar, ProgressStyle};

/// How the body is built and the garment cut.
#[derive(clap::Args, Clone, Default, PartialEq)]
pub struct DrapeArgs {
    /// Height of the body (cm), with `--body female` or `male`.
    #[arg(long, value_name = "CM")]
    pub height: Option<f32>,
    /// Chest (bust) girth of the body (cm), with `--body female` or `male`.
    #[arg(long, value_name = "CM")]
    pub chest: Option<f32>,
    /// Waist girth of the body (cm), with `--body female` or `male`.
    #[arg(long, value_name = "CM")]
    pub waist: Option<f32>,
    /// Hip girth of the body (cm), with `--body female` or `male`.
    #[arg(long, value_name = "CM")]
    pub hips: Option<f32>,
    /// Landmarks of your own body file (JSON with the fields of
    /// `report.json`'s `body.landmarks`); without it they are found on the mesh.
    #[arg(long, value_name = "FILE")]
    pub body_landmarks: Option<PathBuf>,
    /// Letter size of the garment: S, M, L or XL (default: a standard ease
    /// over the body, 10% at a top's chest, 6% at a bottom's hips).
    #[arg(long, value_name = "SIZE", value_parser = parse_size)]
    pub garment_size: Option<GarmentSize>,
    /// The garment's chest girth (cm, tops): overrides --garment-size.
    #[arg(long, value_name = "CM")]
    pub garment_chest: Option<f32>,
    /// The garment's waist girth (cm, trousers, shorts and skirts): overrides --garment-size.
    #[arg(long, value_name = "CM")]
    pub garment_waist: Option<f32>,
    /// The garment's length from its top (cm).
    #[arg(long, value_name = "CM")]
    pub garment_length: Option<f32>,
}

fn parse_size(s: &str) -> Result<GarmentSize, String> {
    GarmentSize::parse(s).ok_or_else(|| format!("`{s}` is not a garment size (S, M, L or XL)"))
}

/// Plausible garment measurements (cm): (flag, least, most).
const GARMENT_RANGES_CM: [(&str, f32, f32); 3] = [("--garment-chest", 60.0, 200.0), ("--garment-waist", 50.0, 200.0), ("--garment-length", 20.0, 200.0)];

impl DrapeArgs {
    /// The body `spec` names (a preset, `female`/`male` with the
    /// measurements, or a body file).
    pub fn body(&self, spec: &str) -> Result<ChosenBody> {
        let request = MeasurementRequest { height_cm: self.height, chest_cm: self.chest, waist_cm: self.waist, hips_cm: self.hips };
        Ok(cloth2tex::choose_body(spec, &request, self.body_landmarks.as_deref())?)
    }

    /// The drape's options: the default fabric and time stepping, cut as asked.
    pub fn options(&self) -> Result<DrapeOptions> {
        let given = [self.garment_chest, self.garment_waist, self.garment_length];
        for ((flag, lo, hi), v) in GARMENT_RANGES_CM.iter().zip(given) {
            if let Some(v) = v.filter(|v| !(lo..=hi).contains(&v)) {
                bail!("{flag} {v}: a garment measurement lies within {lo}-{hi} cm");
            }
        }
        let sizing = Sizing { size: self.garment_size, chest_cm: self.garment_chest, waist_cm: self.garment_waist, length_cm: self.garment_length };
        Ok(DrapeOptions { sizing, ..Default::default() })
    }
}

/// Runs `simulate` with a progress bar of its substeps (none when `quiet`).
pub fn with_progress<T>(quiet: bool, simulate: impl FnOnce(&mut dyn FnMut(usize, usize, f32)) -> Result<T, cloth2tex::Error>) -> Result<T> {
    let style = ProgressStyle::with_template("{prefix:>11} [{bar:30}] {pos}/{len} {msg}").expect("style").progress_chars("=> ");
    let bar = (!quiet).then(|| ProgressBar::new(0).with_style(style).with_prefix("drape"));
    let result = simulate(&mut |step, most, speed| {
        if let Some(b) = &bar {
            b.set_length(most as u64);
            b.set_position(step as u64);
            b.set_message(format!("{:.1} cm/s", speed * 100.0));
        }
    });
    if let Some(b) = bar {
        b.finish();
    }
    Ok(result?)
}

/// One line on the terminal about a finished try-on.
pub fn summary(tryon: &cloth2tex::TryOn) -> String {
    let (d, c) = (&tryon.drape, &tryon.drape.checks);
    let review = if d.review.is_empty() { String::new() } else { format!("; REVIEW: {}", d.review.join("; ")) };
    format!(
        "draped {} on {} in {:.1} s ({} steps): {:.1} mm deepest into the body, stretch p95 {:.1}%, {} crossings{review}",
        tryon.name,
        tryon.body.body.name,
        d.seconds,
        d.outcome.steps,
        c.deepest_penetration_m * 1000.0,
        c.stretch_p95 * 100.0,
        c.crossings
    )
}
