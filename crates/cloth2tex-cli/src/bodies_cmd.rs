//! `cloth2tex bodies`: the built-in bodies and their measurements.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Subcommand;
use cloth2tex::{body_picture, body_preset, BODY_PRESETS, BODY_RANGES_CM};

/// Subcommands of `cloth2tex bodies`.
#[derive(Subcommand)]
pub enum BodiesCommand {
    /// The preset bodies with their measurements, and the ranges `--body female|male` accepts.
    List {
        /// Also write a front picture of each preset (`<name>.png`) into this folder.
        #[arg(long, value_name = "DIR")]
        pictures: Option<PathBuf>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
}

/// Runs `cloth2tex bodies ...`.
pub fn run(cmd: BodiesCommand) -> Result<()> {
    let BodiesCommand::List { pictures, json } = cmd;
    if let Some(dir) = &pictures {
        std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create folder", dir.display()))?;
    }
    let mut rows = Vec::new();
    if !json {
        println!("{:<10} {:<20} {:>7} {:>7} {:>7} {:>7}", "preset", "", "height", "chest", "waist", "hips");
    }
    for p in &BODY_PRESETS {
        let body = body_preset(p.name)?;
        let m = body.measurements;
        if let Some(dir) = &pictures {
            let path = dir.join(format!("{}.png", p.name));
            body_picture(&body).save(&path).with_context(|| format!("{}: cannot write", path.display()))?;
        }
        if !json {
            println!("{:<10} {:<20} {:>4.0} cm {:>4.0} cm {:>4.0} cm {:>4.0} cm", p.name, p.description, m.height_cm, m.chest_cm, m.waist_cm, m.hips_cm);
        }
        rows.push(serde_json::json!({"name": p.name, "description": p.description, "measurements": m}));
    }
    let ranges: Vec<_> = BODY_RANGES_CM.iter().map(|(n, lo, hi)| serde_json::json!({"measurement": n, "min_cm": lo, "max_cm": hi})).collect();
    if json {
        println!("{}", serde_json::json!({"presets": rows, "ranges": ranges}));
    } else {
        let spans: Vec<String> = BODY_RANGES_CM.iter().map(|(n, lo, hi)| format!("{n} {lo:.0}-{hi:.0}")).collect();
        println!("--body female|male takes --height --chest --waist --hips in cm: {}", spans.join(", "));
    }
    Ok(())
}
