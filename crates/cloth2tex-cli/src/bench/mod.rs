//! `cloth2tex bench ...`: benchmarks that print measured figures.

mod category;
mod drape;
pub mod fit;
mod inpaint;
mod inpaint_real;
mod pair;
mod raster;
mod segment;
mod synthetic;

use std::time::Instant;

use anyhow::Result;
use clap::Subcommand;
use cloth2tex_mesh::{library, BuildOptions, Template};

/// Benchmarks.
#[derive(Subcommand)]
pub enum BenchCommand {
    /// Time building every built-in template (mesh, graph, blendshapes).
    Templates {
        /// Repetitions (1-1000); the median is reported.
        #[arg(long, default_value_t = 3, value_parser = crate::ranges::count(1, 1000))]
        runs: usize,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Fit every pair of a catalog folder (with its masks and landmarks) and print IoU per pair.
    Fit(CatalogArgs),
    /// Fit every pair of a catalog folder from the bare photos (automatic
    /// masks and landmarks) and score masks, landmarks and fits against the hand-made ones.
    Auto(CatalogArgs),
    /// Score automatic masks and the review checks on a catalog's own photos
    /// and on marketplace-style composites of its garments (frames, banners,
    /// price strips, logos, tinted and gradient grounds, shadows, JPEG).
    Segment {
        /// The catalog and its composites.
        #[command(flatten)]
        set: CompositeArgs,
        /// Keep each photo, true mask and automatic mask under this folder.
        #[arg(long)]
        keep: Option<std::path::PathBuf>,
        /// Score the masks only: no review (its automatic scaling takes about 3 s per pair).
        #[arg(long)]
        masks_only: bool,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Choose each catalog pair's template from the bare photos, as
    /// `fit --category auto` does, on the catalog and on marketplace-style
    /// composites of it: how often the kind is right, the confusion table.
    Category {
        /// The catalog and its composites.
        #[command(flatten)]
        set: CompositeArgs,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Join each catalog pair's front and back side by side into one image
    /// (as it is, and on marketplace-style backgrounds), cut it in two as
    /// `fit --pair` does, and score the cut and each half's automatic mask.
    Pair {
        /// The catalog and its composites.
        #[command(flatten)]
        set: CompositeArgs,
        /// Join the front above the back instead.
        #[arg(long)]
        stacked: bool,
        /// Keep each joined image under this folder, its cut drawn in red and the two photos in green.
        #[arg(long)]
        keep: Option<std::path::PathBuf>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Fit renders of random template variants with a known texture and score the recovered texture (SSIM, PSNR).
    Synthetic {
        /// Templates, comma separated, or `all`.
        #[arg(long, default_value = "all")]
        templates: String,
        /// Samples (seeds 0..N) per template (1-10000).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=10_000))]
        seeds: u64,
        /// Keep each sample's files (renders, known `texture.png`, `recovered.png`) under this folder.
        #[arg(long)]
        keep: Option<std::path::PathBuf>,
        /// Silhouette-matching steps.
        #[arg(long, default_value_t = cloth2tex_fit::FitConfig::default().steps)]
        steps: usize,
        /// Optimiser of silhouette matching (`regional`, `uniform`, `adam`).
        #[arg(long, default_value = "regional", value_parser = crate::optimizer_arg::parser())]
        optimizer: cloth2tex_fit::Optimizer,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Time each inpainting method on one texture with holes.
    Inpaint {
        /// Methods, comma separated.
        #[arg(long, value_enum, value_delimiter = ',', default_value = "ns,pix2pixhd")]
        methods: Vec<crate::inpaint_args::InpaintArg>,
        /// A Pix2PixHD model file (default: the shipped model, built in).
        #[arg(long, value_name = "FILE")]
        model: Option<std::path::PathBuf>,
        /// Side of the texture (pixels, 16-4096).
        #[arg(long, default_value_t = 512, value_parser = clap::value_parser!(u32).range(16..=4096))]
        size: u32,
        /// Repetitions (1-1000); the median is reported.
        #[arg(long, default_value_t = 3, value_parser = crate::ranges::count(1, 1000))]
        runs: usize,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Phase II on a catalog's real pairs: each pair fitted once, its coarse
    /// texture completed by `none`, `ns` and Pix2PixHD (the model's blend,
    /// and the paper's), the re-render PSNR against the photo inside the
    /// hand-made mask, and a picture grid per pair.
    InpaintReal {
        /// Catalog folder laid out as `<category>/<id>/{front,back}.jpg` + masks + landmarks.
        #[arg(long)]
        catalog: std::path::PathBuf,
        /// A Pix2PixHD model file (default: the shipped model, built in).
        #[arg(long, value_name = "FILE")]
        model: Option<std::path::PathBuf>,
        /// Folder for the grids (`grid_<category>_<id>.png`).
        #[arg(long)]
        out: std::path::PathBuf,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Drape every template on every preset body: steps, seconds,
    /// penetration, stretch, crossings (targets: 2 mm, 5%, 0), and the cost
    /// per vertex and substep.
    Drape {
        /// Templates, comma separated, or `all`.
        #[arg(long, default_value = "all")]
        templates: String,
        /// Preset bodies, comma separated, or `all`.
        #[arg(long, default_value = "all")]
        bodies: String,
        /// Vertices of each template, comma separated (each count a run of
        /// its own: how the cost grows with the vertex count).
        #[arg(long, value_delimiter = ',', default_value = "8000")]
        vertices: Vec<usize>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Time the differentiable raster ops and the renderer on a 16k-face template.
    Raster {
        /// Repetitions (1-1000); the median is reported.
        #[arg(long, default_value_t = 5, value_parser = crate::ranges::count(1, 1000))]
        runs: usize,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
}

/// A catalog folder and the marketplace-style composites made of it.
#[derive(clap::Args)]
pub struct CompositeArgs {
    /// Catalog folder laid out as `<category>/<id>/{front,back}.jpg` + masks.
    #[arg(long)]
    catalog: std::path::PathBuf,
    /// Composites per pair (0-1000; the background kinds in turn).
    #[arg(long, default_value_t = 6, value_parser = crate::ranges::count(0, 1000))]
    per_pair: usize,
    /// Seed of the composites.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

/// Arguments of the catalog benchmarks.
#[derive(clap::Args)]
pub struct CatalogArgs {
    /// Catalog folder laid out as `<category>/<id>/{front,back}.jpg` + masks + landmarks.
    #[arg(long)]
    catalog: std::path::PathBuf,
    /// Silhouette-matching steps.
    #[arg(long, default_value_t = cloth2tex_fit::FitConfig::default().steps)]
    steps: usize,
    /// Optimiser of silhouette matching (`regional`, `uniform`, `adam`).
    #[arg(long, default_value = "regional", value_parser = crate::optimizer_arg::parser())]
    optimizer: cloth2tex_fit::Optimizer,
    /// Working resolution of silhouette matching (pixels).
    #[arg(long, default_value_t = cloth2tex_fit::FitConfig::default().work_size)]
    work_size: u32,
    /// Turn each pair's photos, masks and landmarks by this many degrees
    /// first (the front clockwise, the back anticlockwise): leaning photos.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    tilt: f32,
    /// Fit leaning photos as they are (no levelling).
    #[arg(long)]
    keep_tilt: bool,
    /// Scale each pair's photos, masks and landmarks by this factor first
    /// (0.2-1; after any turn): small shop photos.
    #[arg(long, default_value_t = 1.0)]
    shrink: f32,
    /// Re-encode each pair's photos as JPEG at this quality first (after
    /// any turn and scaling): compressed shop photos.
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=100))]
    jpeg: Option<u8>,
    /// Also write each fit's outputs under this folder.
    #[arg(long)]
    out: Option<std::path::PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

/// The median of `v` (the upper one of an even count).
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
        BenchCommand::Fit(args) => catalog(args, false),
        BenchCommand::Auto(args) => catalog(args, true),
        BenchCommand::Synthetic { templates, seeds, keep, steps, optimizer, json } => {
            let names = list(&templates, || library::names().iter().map(|n| n.to_string()).collect());
            let scratch = keep.clone().unwrap_or_else(|| std::env::temp_dir().join(format!("cloth2tex-bench-synthetic-{}", std::process::id())));
            let config = cloth2tex_fit::FitConfig { steps, optimizer, ..Default::default() };
            let rows = synthetic::run(&names, seeds, &config, &scratch, |r| {
                if !json {
                    println!(
                        "{:<12} seed {:<3} IoU {:.3} {:.3}  landmarks {:.1} px  aspect {:.2}  texture SSIM {:.3}  PSNR {:5.2} dB  observed {:3.0}%  {:5.1} s",
                        r.template,
                        r.seed,
                        r.iou[0],
                        r.iou[1],
                        r.landmark_error_px[0].unwrap_or(f32::NAN),
                        r.aspect,
                        r.ssim,
                        r.psnr,
                        100.0 * r.observed_fraction,
                        r.seconds
                    );
                }
            });
            if keep.is_none() {
                std::fs::remove_dir_all(&scratch).ok();
            }
            let rows = rows?;
            let n = rows.len().max(1) as f64;
            let (ssim, psnr) = (rows.iter().map(|r| r.ssim).sum::<f64>() / n, rows.iter().map(|r| r.psnr).sum::<f64>() / n);
            if json {
                println!("{}", serde_json::json!({"samples": rows, "mean_ssim": ssim, "mean_psnr": psnr}));
            } else {
                println!("mean over {} samples: SSIM {ssim:.3} (target 0.85), PSNR {psnr:.2} dB (target 24)", rows.len());
            }
            Ok(())
        }
        BenchCommand::Segment { set, keep, masks_only, json } => {
            let rows = segment::run(&set.catalog, set.per_pair, set.seed, keep.as_deref(), !masks_only, |r| {
                if !json {
                    let flag = if r.review { format!("REVIEW: {}", r.reasons.join("; ")) } else { "ok".into() };
                    println!("{:<28} {:<26} mask IoU {:.3} {:.3}  {:.2} s  {flag}", r.pair, r.kind, r.mask_iou[0], r.mask_iou[1], r.seconds);
                }
            })?;
            let sets = [("catalog", segment::summary(rows.iter().filter(|r| r.kind == "catalog"))), ("composite", segment::summary(rows.iter().filter(|r| r.kind != "catalog")))];
            if json {
                println!("{}", serde_json::json!({"rows": rows, "catalog": sets[0].1, "composite": sets[1].1}));
            } else {
                for (name, s) in &sets {
                    println!(
                        "{name}: {} pairs, mask IoU mean {:.3} min {:.3} (target 0.95 mean on composites); {} photos below 0.8, {} of them flagged; \
                         {} of {} right pairs (both >= 0.9) flagged; {:.2} s per pair (target 1 s)",
                        s.pairs, s.mean_mask_iou, s.min_mask_iou, s.wrong, s.wrong_flagged, s.right_flagged, s.right, s.mean_seconds
                    );
                }
            }
            Ok(())
        }
        BenchCommand::Category { set, json } => {
            let rows = category::run(&set.catalog, set.per_pair, set.seed, |r| {
                if !json {
                    let flag = match (r.right, r.review) {
                        (true, false) => "ok",
                        (true, true) => "ok, flagged",
                        (false, true) => "WRONG, flagged",
                        (false, false) => "WRONG",
                    };
                    println!("{:<28} {:<26} {:<11} -> {:<11} {:.3} vs {:.3}  {:.2} s  {flag}", r.pair, r.kind, r.truth, r.chosen, r.scores[0], r.scores[1], r.seconds);
                }
            })?;
            let sets = [("catalog", category::summary(rows.iter().filter(|r| r.kind == "catalog"))), ("composite", category::summary(rows.iter().filter(|r| r.kind != "catalog")))];
            if json {
                println!("{}", serde_json::json!({"rows": rows, "catalog": sets[0].1, "composite": sets[1].1}));
            } else {
                for (name, s) in &sets {
                    println!(
                        "{name}: {} of {} pairs of the right kind ({:.1}%, target 95%); {} wrong without review (target 0); {} right but flagged; {:.2} s per choice",
                        s.right,
                        s.pairs,
                        100.0 * s.right as f64 / s.pairs.max(1) as f64,
                        s.wrong_unflagged,
                        s.right_flagged,
                        s.mean_seconds
                    );
                    for (truth, chosen) in &s.confusion {
                        println!("  {truth:<11} -> {}", chosen.iter().map(|(c, n)| format!("{c} {n}")).collect::<Vec<_>>().join(", "));
                    }
                }
            }
            Ok(())
        }
        BenchCommand::Pair { set, stacked, keep, json } => {
            let rows = pair::run(&set.catalog, set.per_pair, set.seed, stacked, keep.as_deref(), |r| {
                if !json {
                    let cut = match &r.cut {
                        Ok(c) => format!("cut at {c:>4}, {:>4} pixels misplaced, mask IoU {:.3} {:.3}", r.misplaced, r.mask_iou[0], r.mask_iou[1]),
                        Err(e) => format!("refused: {e}"),
                    };
                    println!("{:<28} {:<26} {cut}  {:.2} s", r.pair, r.kind, r.seconds);
                }
            })?;
            let (others, rows): (Vec<pair::Row>, Vec<pair::Row>) = rows.into_iter().partition(|r| r.views != 2);
            let right = rows.iter().filter(|r| r.cut.is_ok() && r.misplaced == 0).count();
            let refused = rows.iter().filter(|r| r.cut.is_err()).count();
            let cut: Vec<&pair::Row> = rows.iter().filter(|r| r.cut.is_ok()).collect();
            let mean_iou = cut.iter().map(|r| (r.mask_iou[0] + r.mask_iou[1]) / 2.0).sum::<f32>() / cut.len().max(1) as f32;
            let seconds = rows.iter().map(|r| r.seconds).sum::<f64>() / rows.len().max(1) as f64;
            let refusals = [1, 3].map(|views| pair::Refusals::of(&others, views));
            if json {
                println!(
                    "{}",
                    serde_json::json!({"rows": rows, "right": right, "refused": refused, "mean_mask_iou": mean_iou, "mean_seconds": seconds,
                        "others": others, "refusals": refusals})
                );
            } else {
                println!(
                    "{} images: {right} cut with every garment pixel on its side, {refused} refused, {} cut wrong; \
                     halves' mask IoU {mean_iou:.3} (images cut); {seconds:.2} s per cut",
                    rows.len(),
                    rows.len() - right - refused
                );
                for (r, what) in refusals.iter().zip(["photos of one garment", "images of three views"]) {
                    println!("{} {what}: {} refused, {} cut (wrong); {:.2} s each", r.images, r.images - r.cut, r.cut, r.mean_seconds);
                }
            }
            Ok(())
        }
        BenchCommand::Inpaint { methods, model, size, runs, json } => {
            let rows = inpaint::run(&methods, model.as_deref(), size, runs)?;
            if json {
                let map: serde_json::Map<String, serde_json::Value> = rows.iter().map(|(k, v)| (format!("{k}_{size}_ms"), (*v).into())).collect();
                println!("{}", serde_json::Value::Object(map));
            } else {
                for (k, v) in &rows {
                    println!("{k:<10} {v:8.1} ms per {size}x{size} texture (median of {runs}; target 1000 ms)");
                }
            }
            Ok(())
        }
        BenchCommand::InpaintReal { catalog, model, out, json } => {
            let method = crate::inpaint_args::InpaintArg::Pix2PixHd.method(model.as_deref())?;
            let cloth2tex_inpaint::Method::Pix2PixHd(network) = method else { unreachable!("asked for Pix2PixHD") };
            let rows = inpaint_real::run(&catalog, &network, &out, |r| {
                if !json {
                    let cells: Vec<String> = r.psnr.iter().map(|(m, p)| format!("{m} {p:.2} dB")).collect();
                    println!("{:<28} {}", r.pair, cells.join("  "));
                }
            })?;
            let names: Vec<String> = rows.first().map(|r| r.psnr.iter().map(|(m, _)| m.clone()).collect()).unwrap_or_default();
            let means: Vec<(String, f64)> =
                names.iter().enumerate().map(|(k, m)| (m.clone(), rows.iter().map(|r| r.psnr[k].1).sum::<f64>() / rows.len().max(1) as f64)).collect();
            if json {
                println!("{}", serde_json::json!({"pairs": rows, "mean_psnr": means}));
            } else {
                let cells: Vec<String> = means.iter().map(|(m, p)| format!("{m} {p:.3} dB")).collect();
                println!("mean re-render PSNR inside the masks over {} pairs: {}", rows.len(), cells.join("; "));
            }
            Ok(())
        }
        BenchCommand::Drape { templates, bodies, vertices, json } => {
            let names = list(&templates, || library::names().iter().map(|n| n.to_string()).collect());
            let bodies = list(&bodies, || cloth2tex::BODY_PRESETS.iter().map(|p| p.name.to_string()).collect());
            let mut rows = Vec::new();
            for &v in &vertices {
                if !(500..=100_000).contains(&v) {
                    anyhow::bail!("--vertices {v}: a template has 500-100000 vertices");
                }
                rows.extend(drape::run(&names, &bodies, v, |r| {
                    if !json {
                        let flag = if r.review.is_empty() { "ok".to_string() } else { format!("REVIEW: {}", r.review.join("; ")) };
                        println!(
                            "{:<12} {:<9} {:>6} v {:>5} steps {:>5.1} s  inside {:>4.1} mm  stretch {:>4.1}% p95 {:>4.1}%  crossings {:>3}  {:>5.3} us/vertex/step  {flag}",
                            r.template, r.body, r.vertices, r.steps, r.seconds, r.penetration_mm, r.stretch_median_pct, r.stretch_p95_pct, r.crossings, r.us_per_vertex_step
                        );
                    }
                })?);
            }
            let worst = |f: &dyn Fn(&drape::Row) -> f32| rows.iter().map(f).fold(0.0f32, f32::max);
            let (inside, p95) = (worst(&|r| r.penetration_mm), worst(&|r| r.stretch_p95_pct));
            let crossings: usize = rows.iter().map(|r| r.crossings).sum();
            let passed = rows.iter().filter(|r| r.review.is_empty()).count();
            let seconds = median(rows.iter().map(|r| r.seconds).collect());
            if json {
                println!(
                    "{}",
                    serde_json::json!({"rows": rows, "worst_penetration_mm": inside, "worst_stretch_p95_pct": p95, "crossings": crossings, "passed": passed, "median_seconds": seconds})
                );
            } else {
                println!(
                    "{passed} of {} drapes passed; worst: {inside:.1} mm inside (target 2), stretch p95 {p95:.1}% (target 5), {crossings} crossings in all (target 0); median {seconds:.1} s per drape",
                    rows.len()
                );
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

/// The comma-separated names of `arg`, or `all()` for `all`.
fn list(arg: &str, all: impl FnOnce() -> Vec<String>) -> Vec<String> {
    if arg == "all" {
        all()
    } else {
        arg.split(',').map(|s| s.trim().to_string()).collect()
    }
}

/// Runs `bench fit` (`auto` false) or `bench auto` and prints the figures.
fn catalog(args: CatalogArgs, auto: bool) -> Result<()> {
    let json = args.json;
    let opt = |e: Option<f32>, digits: usize| e.map_or("-".to_string(), |v| format!("{v:.digits$}"));
    if !(-cloth2tex_fit::MAX_TILT..=cloth2tex_fit::MAX_TILT).contains(&args.tilt) {
        anyhow::bail!("--tilt is {}: it must lie within {} degrees either way", args.tilt, cloth2tex_fit::MAX_TILT);
    }
    if !(0.2..=1.0).contains(&args.shrink) {
        anyhow::bail!("--shrink is {}: it must lie within 0.2..=1", args.shrink);
    }
    let config =
        cloth2tex_fit::FitConfig { steps: args.steps, work_size: args.work_size, optimizer: args.optimizer, level: !args.keep_tilt, ..Default::default() };
    let distortion = fit::Distortion { tilt: args.tilt, shrink: args.shrink, jpeg: args.jpeg };
    let rows = fit::run(&args.catalog, &config, auto, &distortion, args.out.as_deref(), |r| {
        if json {
            return;
        }
        let masks = r.mask_iou.map_or(String::new(), |m| format!("  mask IoU {:.3} {:.3}", m[0], m[1]));
        let tilt = if r.tilt_degrees == [0.0; 2] { String::new() } else { format!("  levelled {:+.1} {:+.1} deg", r.tilt_degrees[0], r.tilt_degrees[1]) };
        println!(
            "{:<28} IoU front {:.3} back {:.3}  landmarks {:>5} {:>5} px ({}% {}% of width){masks}{tilt}  {:5.1} s",
            r.pair,
            r.iou[0],
            r.iou[1],
            opt(r.landmark_error_px[0], 1),
            opt(r.landmark_error_px[1], 1),
            opt(r.landmark_error_pct[0], 1),
            opt(r.landmark_error_pct[1], 1),
            r.seconds + r.auto_seconds
        );
    })?;
    let n = rows.len().max(1) as f32;
    let mean = |f: &dyn Fn(&fit::PairFigures) -> f32| rows.iter().map(f).sum::<f32>() / n;
    let iou = [mean(&|r| r.iou[0]), mean(&|r| r.iou[1])];
    let lm_pct = mean(&|r| (r.landmark_error_pct[0].unwrap_or(0.0) + r.landmark_error_pct[1].unwrap_or(0.0)) / 2.0);
    let secs = mean(&|r| r.seconds as f32);
    let auto_secs = mean(&|r| r.auto_seconds as f32);
    let mask_iou = [mean(&|r| r.mask_iou.map_or(0.0, |m| m[0])), mean(&|r| r.mask_iou.map_or(0.0, |m| m[1]))];
    if json {
        let mut doc = serde_json::json!({"pairs": rows, "mean_iou_front": iou[0], "mean_iou_back": iou[1],
            "mean_landmark_error_pct": lm_pct, "mean_seconds": secs});
        if auto {
            doc["mean_mask_iou"] = serde_json::json!((mask_iou[0] + mask_iou[1]) / 2.0);
            doc["mean_auto_seconds"] = serde_json::json!(auto_secs);
        }
        println!("{doc}");
    } else if auto {
        println!(
            "mean over {} pairs: automatic mask IoU {:.3} (target 0.97); landmark error {lm_pct:.2}% of the width (target 3%); \
             fit IoU front {:.3}, back {:.3} (target 0.95); automatic inputs {auto_secs:.2} s per pair (target 1 s); fit {secs:.1} s",
            rows.len(),
            (mask_iou[0] + mask_iou[1]) / 2.0,
            iou[0],
            iou[1]
        );
    } else {
        println!(
            "mean over {} pairs: IoU front {:.3}, back {:.3} (target 0.96); landmark error {lm_pct:.2}% of the width; {secs:.1} s per fit",
            rows.len(),
            iou[0],
            iou[1]
        );
    }
    Ok(())
}

/// Fits every pair of a catalog folder with its masks and landmarks (the
/// default configuration) and returns the figures per pair as JSON.
pub fn real_pairs(root: &std::path::Path) -> Result<serde_json::Value> {
    let rows = fit::run(root, &cloth2tex_fit::FitConfig::default(), false, &fit::Distortion::default(), None, |r| eprintln!("{}: IoU {:.3} {:.3}", r.pair, r.iou[0], r.iou[1]))?;
    Ok(serde_json::to_value(rows)?)
}
