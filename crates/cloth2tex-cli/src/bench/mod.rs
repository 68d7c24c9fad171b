//! `cloth2tex bench ...`: benchmarks that print measured figures.

mod fit;
mod raster;

use std::time::Instant;

use anyhow::Result;
use clap::Subcommand;
use cloth2tex_mesh::{library, BuildOptions, Template};

/// Benchmarks.
#[derive(Subcommand)]
pub enum BenchCommand {
    /// Time building every built-in template (mesh, graph, blendshapes).
    Templates {
        /// Repetitions; the median is reported.
        #[arg(long, default_value_t = 3)]
        runs: usize,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Fit every pair of a catalog folder (with its masks and landmarks) and print IoU per pair.
    Fit {
        /// Catalog folder laid out as `<category>/<id>/{front,back}.jpg` + masks + landmarks.
        #[arg(long, default_value = "../shared/catalog")]
        catalog: std::path::PathBuf,
        /// Silhouette-matching steps.
        #[arg(long, default_value_t = cloth2tex_fit::FitConfig::default().steps)]
        steps: usize,
        /// Also write each fit's outputs under this folder.
        #[arg(long)]
        out: Option<std::path::PathBuf>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Time the differentiable raster ops and the renderer on a 16k-face template.
    Raster {
        /// Repetitions; the median is reported.
        #[arg(long, default_value_t = 5)]
        runs: usize,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Runs a benchmark.
pub fn run(cmd: BenchCommand) -> Result<()> {
    match cmd {
        BenchCommand::Templates { runs, json } => {
            let opts = BuildOptions::default();
            let mut per = Vec::new();
            for name in library::names() {
                let mut times = Vec::new();
                for _ in 0..runs.max(1) {
                    let start = Instant::now();
                    Template::builtin(name, &opts)?;
                    times.push(start.elapsed().as_secs_f64() * 1e3);
                }
                per.push((name, median(times)));
            }
            let total: f64 = per.iter().map(|(_, t)| t).sum();
            if json {
                let map: serde_json::Map<String, serde_json::Value> =
                    per.iter().map(|(n, t)| (format!("{n}_ms"), (*t).into())).collect();
                println!("{}", serde_json::json!({ "templates": map, "total_ms": total }));
            } else {
                for (n, t) in &per {
                    println!("{n:<12} {t:8.1} ms");
                }
                println!("{:<12} {total:8.1} ms (target: under 2000 ms, release build)", "total");
            }
            Ok(())
        }
        BenchCommand::Fit { catalog, steps, out, json } => {
            let rows = fit::run(&catalog, steps, out.as_deref(), |r| {
                if !json {
                    let lm = |e: Option<f32>| e.map_or("-".to_string(), |v| format!("{v:.1}"));
                    println!(
                        "{:<28} IoU front {:.3} back {:.3}  landmarks {:>5} {:>5} px  {:5.1} s",
                        r.pair, r.iou[0], r.iou[1], lm(r.landmark_error_px[0]), lm(r.landmark_error_px[1]), r.seconds
                    );
                }
            })?;
            let n = rows.len().max(1) as f32;
            let mean = |k: usize| rows.iter().map(|r| r.iou[k]).sum::<f32>() / n;
            let secs = rows.iter().map(|r| r.seconds).sum::<f64>() / n as f64;
            if json {
                println!("{}", serde_json::json!({"pairs": rows, "mean_iou_front": mean(0), "mean_iou_back": mean(1), "mean_seconds": secs}));
            } else {
                println!("mean over {} pairs: IoU front {:.3}, back {:.3} (target 0.96); {secs:.1} s per fit", rows.len(), mean(0), mean(1));
            }
            Ok(())
        }
        BenchCommand::Raster { runs, json } => {
            let figures = raster::run(runs)?;
            if json {
                let map: serde_json::Map<String, serde_json::Value> =
                    figures.rows.iter().map(|(k, v)| (k.to_string(), (*v).into())).collect();
                println!("{}", serde_json::Value::Object(map));
            } else {
                println!("{} faces, Flex backend, sigma {} px^2, median of {runs} runs:", figures.faces, raster::SIGMA);
                for (k, v) in &figures.rows {
                    println!("{k:<32} {v:8.2} ms");
                }
            }
            Ok(())
        }
    }
}
