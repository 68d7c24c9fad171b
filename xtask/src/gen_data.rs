//! `cargo xtask gen-data`: synthetic Phase II training pairs. Per sample: a
//! template variant drawn from the seed, a complete texture synthesised by
//! `data-gen/synth_texture.py` on its UV layout, front and back catalog
//! renders (Blender via `data-gen/render_blender.py`, or the built-in
//! renderer), and Phase I on those renders for the defective coarse texture.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use cloth2tex_fit::write_labelme;
use cloth2tex_fit::{FitConfig, Fitter, TextureSize, View};
use cloth2tex_mesh::spec::SplitMix64;
use cloth2tex_mesh::{library, Panel};
use cloth2tex_queue::{run_queue, take_shard};
use cloth2tex_synthetic::look::as_photo;
use cloth2tex_synthetic::{Scene, StudioLook};
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;

use crate::python::{blender, data_gen_dir, render_blender, run_checked, venv_python};

/// Arguments of `cargo xtask gen-data`.
#[derive(clap::Args)]
pub struct GenDataArgs {
    /// Output folder: `<category>/<id>/` per sample and `manifest.jsonl`.
    #[arg(long)]
    out: PathBuf,
    /// Categories, comma separated, or `all`.
    #[arg(long, default_value = "all")]
    categories: String,
    /// Samples per category (1-100000).
    #[arg(long, default_value_t = 10, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=100_000))]
    per_category: usize,
    /// Seed: the same seed gives the same variants, textures and renders.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Split; each split draws from its own seed stream, so splits never share samples.
    #[arg(long, value_enum, default_value_t = Split::Train)]
    split: Split,
    /// Renderer of the catalog images.
    #[arg(long, value_enum, default_value_t = Renderer::Blender)]
    renderer: Renderer,
    /// Look of the catalog images: `studio` (lights, soft shadows,
    /// wrinkles, camera jitter, JPEG) or `flat` (emission only, PNG).
    #[arg(long, value_enum, default_value_t = Look::Studio)]
    look: Look,
    /// This machine's part, `I/N` with 1 <= I <= N (samples I, I+N, ...).
    #[arg(long, value_parser = cloth2tex_queue::parse_shard)]
    shard: Option<(usize, usize)>,
    /// Samples made at once (1-256).
    #[arg(long, default_value_t = 1, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=256))]
    jobs: usize,
    /// Side of the textures (pixels, 16-4096); renders are 512x512.
    #[arg(long, default_value_t = 512)]
    texture_size: u32,
    /// Silhouette-matching steps of Phase I (0-20000).
    #[arg(long, default_value_t = FitConfig::default().steps)]
    steps: usize,
    /// Optimiser of Phase I's silhouette matching (`regional`, `uniform`, `adam`).
    #[arg(long, default_value = "regional")]
    optimizer: cloth2tex_fit::Optimizer,
    /// Landmark noise (pixels, standard deviation) added to the projected
    /// template landmarks, the size of hand-placement errors (0-64).
    #[arg(long, default_value_t = 4.0)]
    landmark_noise: f32,
    /// Local ControlNet (canny) model folder for texture synthesis; without
    /// it the procedural families are used.
    #[arg(long)]
    controlnet: Option<PathBuf>,
}

/// Data split.
#[derive(Clone, Copy, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Split {
    /// Training.
    Train,
    /// Validation.
    Val,
    /// Test.
    Test,
}

/// Renderer of the catalog images.
#[derive(Clone, Copy, PartialEq, clap::ValueEnum)]
pub enum Renderer {
    /// Blender (Cycles, CPU, emission only).
    Blender,
    /// The project's own renderer.
    Builtin,
}

/// Look of the catalog images.
#[derive(Clone, Copy, PartialEq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Look {
    /// Studio lights, wrinkles, camera jitter, JPEG (`cloth2tex_synthetic::look`).
    Studio,
    /// Emission only, the exact framing, PNG.
    Flat,
}

/// One sample to make.
struct Job {
    category: String,
    id: String,
    seed: u64,
}

/// Seconds spent per part of one sample.
#[derive(Default, Clone, Copy)]
struct Timings {
    texture: f64,
    render: f64,
    phase1: f64,
}

/// The sample's seed: a hash of the run seed, the split, the category and the index.
fn sample_seed(seed: u64, split: Split, category: &str, index: usize) -> u64 {
    let mut h = SplitMix64(seed ^ (split as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    for b in category.bytes() {
        h = SplitMix64(h.next_u64() ^ b as u64);
    }
    SplitMix64(h.next_u64() ^ index as u64).next_u64()
}

/// Makes one sample in `dir` (a staging folder).
fn make_sample(job: &Job, args: &GenDataArgs, python: &Path, dir: &Path) -> Result<(serde_json::Value, Timings)> {
    let mut t = Timings::default();
    let look = (args.look == Look::Studio).then(|| StudioLook::draw(job.seed));
    let scene = match &look {
        Some(l) => Scene::new_in_studio(&job.category, &[], Some(job.seed), 512, l)?,
        None => Scene::new(&job.category, &[], Some(job.seed), 512)?,
    };
    scene.write_layout(dir, args.texture_size)?;

    let start = Instant::now();
    let script = data_gen_dir().join("synth_texture.py");
    let mut synth = Command::new(python);
    synth.arg(&script).arg("--uv-mask").arg(dir.join("uv_mask.png")).arg("--out").arg(dir.join("texture.png"));
    synth.args(["--seed", &job.seed.to_string(), "--family", "random", "--size", &args.texture_size.to_string()]);
    synth.arg("--meta").arg(dir.join("texture_meta.json"));
    if let Some(c) = &args.controlnet {
        synth.arg("--controlnet").arg(c);
    }
    run_checked(&mut synth, "texture synthesis")?;
    std::fs::copy(dir.join("texture.png"), dir.join("fine.png"))?;
    t.texture = start.elapsed().as_secs_f64();

    let start = Instant::now();
    let fine = image::open(dir.join("fine.png")).context("fine.png")?.to_rgba8();
    let renders = match args.renderer {
        Renderer::Builtin => scene.render(&fine),
        Renderer::Blender => {
            // Antialiased edges, as in real photos; shading needs more samples.
            render_blender(dir, &dir.join("fine.png"), dir, if look.is_some() { 32 } else { 8 })?;
            let read = |side: &str| -> Result<image::RgbaImage> {
                Ok(image::open(dir.join(format!("{side}.png"))).with_context(|| format!("Blender's {side}.png"))?.to_rgba8())
            };
            [read("front")?, read("back")?]
        }
    };
    let photo = |side: &str| dir.join(format!("{side}.{}", if look.is_some() { "jpg" } else { "png" }));
    for (render, panel) in renders.iter().zip(Panel::BOTH) {
        let side = panel.name();
        match &look {
            Some(l) => {
                let (jpeg, mask) = as_photo(render, l);
                std::fs::write(photo(side), jpeg)?;
                mask.save(dir.join(format!("{side}_mask.png")))?;
                if args.renderer == Renderer::Blender {
                    std::fs::remove_file(dir.join(format!("{side}.png")))?;
                }
            }
            // Blender has written the flat look's PNGs already.
            None if args.renderer == Renderer::Builtin => render.save(photo(side))?,
            None => {}
        }
    }
    t.render = start.elapsed().as_secs_f64();

    // Phase I as on a real pair: mask from alpha, landmarks with the noise of hand placement.
    let start = Instant::now();
    let mut rng = SplitMix64(job.seed ^ 0x1A4D);
    let mut quiet = |_m: String| {};
    let mut views = Vec::new();
    for panel in Panel::BOTH {
        let side = panel.name();
        let lm_path = dir.join(format!("{side}_landmarks.json"));
        let exact = cloth2tex_fit::read_labelme(&lm_path, 512, 512, &mut quiet)?;
        let noisy = exact.into_iter().map(|(l, p)| (l, (p + glam::Vec2::new(gauss(&mut rng), gauss(&mut rng)) * args.landmark_noise).clamp(glam::Vec2::ZERO, glam::Vec2::splat(512.0)))).collect();
        let noisy_path = dir.join(format!("{side}_landmarks_noisy.json"));
        write_labelme(&noisy_path, &noisy, &format!("{side}.png"), 512, 512)?;
        let mask = look.is_some().then(|| dir.join(format!("{side}_mask.png")));
        views.push(View::load(&photo(side), mask.as_deref(), Some(&noisy_path), &mut quiet)?);
    }
    let config = FitConfig { steps: args.steps, texture_size: TextureSize::Fixed(args.texture_size), optimizer: args.optimizer, ..Default::default() };
    let fit = Fitter::new(config).fit(&scene.template, &views[0], &views[1], &mut |_| {})?;
    fit.texture.save(dir.join("coarse.png"))?;
    fit.observed.save(dir.join("observed_mask.png"))?;
    fit.normal_map().save(dir.join("normals.png"))?;
    t.phase1 = start.elapsed().as_secs_f64();

    let texture_meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("texture_meta.json")).unwrap_or_else(|_| "{}".into()))?;
    let meta = json!({
        "id": job.id, "category": job.category, "split": args.split, "seed": job.seed,
        "template": scene.pose.template, "shape": scene.pose.shape, "blendshapes": scene.pose.blendshapes,
        "texture": texture_meta,
        "renderer": if args.renderer == Renderer::Blender { "blender" } else { "builtin" },
        "look": args.look, "studio": look,
        "landmark_noise_px": args.landmark_noise, "phase1_optimizer": args.optimizer, "phase1_steps": args.steps, "phase1_iou": fit.report.iou, "observed_fraction": fit.report.observed_fraction,
        "seconds": {"texture": t.texture, "render": t.render, "phase1": t.phase1},
    });
    std::fs::write(dir.join("meta.json"), serde_json::to_string_pretty(&meta)?)?;
    Ok((meta, t))
}

/// A standard normal draw (Box-Muller).
fn gauss(rng: &mut SplitMix64) -> f32 {
    let (u, v) = (rng.next_f32().max(1e-7), rng.next_f32());
    (-2.0 * u.ln()).sqrt() * (std::f32::consts::TAU * v).cos()
}

/// Runs `cargo xtask gen-data`.
pub fn run(args: GenDataArgs) -> Result<()> {
    // Numbers are checked before any work.
    FitConfig { steps: args.steps, texture_size: TextureSize::Fixed(args.texture_size), ..Default::default() }.check()?;
    if !(args.landmark_noise.is_finite() && (0.0..=64.0).contains(&args.landmark_noise)) {
        anyhow::bail!("--landmark-noise is {}: it must lie in 0-64 pixels", args.landmark_noise);
    }
    let names: Vec<String> = if args.categories == "all" {
        library::names().iter().map(|s| s.to_string()).collect()
    } else {
        let list: Vec<String> = args.categories.split(',').map(|s| s.trim().to_string()).collect();
        for c in &list {
            library::spec(c)?;
        }
        list
    };
    let split = match args.split {
        Split::Train => "train",
        Split::Val => "val",
        Split::Test => "test",
    };
    let jobs: Vec<Job> = names
        .iter()
        .flat_map(|c| (0..args.per_category).map(move |k| (c, k)))
        .map(|(c, k)| Job { category: c.clone(), id: format!("{c}-{split}-{k:05}"), seed: sample_seed(args.seed, args.split, c, k) })
        .collect();
    let jobs = take_shard(jobs, args.shard);
    if args.renderer == Renderer::Blender {
        blender()?;
    }
    let python = venv_python()?;
    std::fs::create_dir_all(&args.out).with_context(|| format!("{}: cannot create", args.out.display()))?;

    let bar = ProgressBar::new(jobs.len() as u64).with_style(
        ProgressStyle::with_template("{prefix:>8} [{bar:30}] {pos}/{len} {msg} ({elapsed}, eta {eta})").expect("style").progress_chars("=> "),
    );
    bar.set_prefix("gen-data");
    let start = Instant::now();
    let made = AtomicUsize::new(0);
    let make = |job: &Job| {
        let dir = args.out.join(&job.category).join(&job.id);
        if dir.join("meta.json").is_file() {
            return (job.id.clone(), "skipped", Timings::default());
        }
        match make_staged(job, &args, &python, &dir) {
            Ok(t) => (job.id.clone(), "done", t),
            Err(e) => {
                let err = e.chain().map(|c| c.to_string()).collect::<Vec<_>>().join(": ");
                let _ = std::fs::create_dir_all(&dir);
                let _ = std::fs::write(dir.join("error.json"), json!({"id": job.id, "category": job.category, "error": err}).to_string());
                (job.id.clone(), "failed", Timings::default())
            }
        }
    };
    let outcomes = run_queue(&jobs, args.jobs, make, |(_, status, _): &(String, &'static str, Timings)| {
        if *status == "done" {
            made.fetch_add(1, Ordering::SeqCst);
        }
        let per_min = made.load(Ordering::SeqCst) as f64 / start.elapsed().as_secs_f64().max(1e-9) * 60.0;
        bar.set_message(format!("{per_min:.1} samples/min"));
        bar.inc(1);
    });
    bar.finish();
    let manifest = write_manifest(&args.out)?;
    let count = |s: &str| outcomes.iter().filter(|o| o.1 == s).count();
    let done: Vec<&Timings> = outcomes.iter().filter(|o| o.1 == "done").map(|o| &o.2).collect();
    let mean = |f: &dyn Fn(&Timings) -> f64| done.iter().map(|t| f(t)).sum::<f64>() / done.len().max(1) as f64;
    let per_sample = if done.is_empty() {
        String::new()
    } else {
        format!("; per sample: texture {:.1} s, render {:.1} s, Phase I {:.1} s", mean(&|t| t.texture), mean(&|t| t.render), mean(&|t| t.phase1))
    };
    println!(
        "{} done, {} skipped, {} failed in {:.0} s{per_sample}; manifest {}",
        count("done"),
        count("skipped"),
        count("failed"),
        start.elapsed().as_secs_f64(),
        manifest.display()
    );
    if count("failed") > 0 {
        for (id, _, _) in outcomes.iter().filter(|o| o.1 == "failed") {
            eprintln!("failed: {id} (see its error.json)");
        }
        bail!("{} samples failed", count("failed"));
    }
    Ok(())
}

/// Makes a sample in a staging folder and moves it into `dir` when complete.
fn make_staged(job: &Job, args: &GenDataArgs, python: &Path, dir: &Path) -> Result<Timings> {
    let parent = dir.parent().expect("sample folders have a parent");
    std::fs::create_dir_all(parent)?;
    let stage = parent.join(format!(".{}.partial", job.id));
    let _ = std::fs::remove_dir_all(&stage);
    std::fs::create_dir_all(&stage)?;
    let result = make_sample(job, args, python, &stage);
    match result {
        Ok((_, t)) => {
            let _ = std::fs::remove_dir_all(dir);
            std::fs::rename(&stage, dir).with_context(|| format!("{}: cannot move into place", dir.display()))?;
            Ok(t)
        }
        Err(e) => {
            let _ = std::fs::remove_dir_all(&stage);
            Err(e)
        }
    }
}

/// Rewrites `out/manifest.jsonl` from every sample folder's `meta.json`
/// (and `error.json` for failures), sorted by category and id.
fn write_manifest(out: &Path) -> Result<PathBuf> {
    let mut lines = Vec::new();
    for cat in std::fs::read_dir(out)?.flatten().filter(|e| e.path().is_dir()) {
        for sample in std::fs::read_dir(cat.path())?.flatten().filter(|e| e.path().is_dir()) {
            let p = sample.path();
            if p.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.')) {
                continue;
            }
            let rel = p.strip_prefix(out).unwrap_or(&p).to_string_lossy().into_owned();
            if let Ok(text) = std::fs::read_to_string(p.join("meta.json")) {
                let mut v: serde_json::Value = serde_json::from_str(&text)?;
                v["status"] = json!("done");
                v["dir"] = json!(rel);
                lines.push(v);
            } else if let Ok(text) = std::fs::read_to_string(p.join("error.json")) {
                let mut v: serde_json::Value = serde_json::from_str(&text)?;
                v["status"] = json!("failed");
                v["dir"] = json!(rel);
                lines.push(v);
            }
        }
    }
    lines.sort_by_key(|v| (v["category"].as_str().unwrap_or("").to_string(), v["id"].as_str().unwrap_or("").to_string()));
    let path = out.join("manifest.jsonl");
    let text: String = lines.iter().map(|v| format!("{v}\n")).collect();
    std::fs::write(&path, text).with_context(|| format!("{}: cannot write", path.display()))?;
    Ok(path)
}
