//! `cloth2tex batch`: `fit` over a manifest of photo pairs (CSV or JSONL),
//! past failures, skipping items already done, sharded across machines.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use clap::Args;
use cloth2tex::staging::{chain, staged, unwinding};
use cloth2tex::{body_names_a_file, choose_body, ChosenBody, DrapeOptions, FitConfig, Gallery, Garment, Inpaint, Options, Page, Photo, Template, TextureSize};
use cloth2tex_queue::{run_queue, take_shard};
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};

use crate::fit_cmd::{load_template, AUTO};
use crate::inpaint_args::InpaintArgs;
use crate::page_args::PageArgs;
use crate::item_lock::ItemLock;

/// Arguments of `cloth2tex batch`.
#[derive(Args)]
pub struct BatchArgs {
    /// Manifest: `.csv` with a header row, or `.jsonl` (one JSON object per
    /// line). Fields as `fit`'s flags: `front` and `back` (or `pair`, with
    /// an optional `back_left`), `category` (empty, absent or `auto`: the
    /// photos choose the template, as `fit --category auto`) or `template` +
    /// `template_landmarks`, optional `id`, `front_mask`, `back_mask`,
    /// `front_landmarks`, `back_landmarks`, `texture_size`, `steps`, and
    /// `body` (a preset or a body file: the garment is also draped on it,
    /// into the item's `tryon/`). Paths are relative to the manifest.
    manifest: PathBuf,
    /// Output folder: one sub-folder per item, and `summary.json`.
    #[arg(long)]
    out: PathBuf,
    /// Items fitted at once (1-256).
    #[arg(long, default_value_t = 1, value_parser = crate::ranges::count(1, 256))]
    jobs: usize,
    /// This machine's part of the manifest, `I/N` with I in 1..=N (items I, I+N, ...).
    #[arg(long, value_parser = cloth2tex_queue::parse_shard)]
    shard: Option<(usize, usize)>,
    /// Phase II: inpainting.
    #[command(flatten)]
    inpaint: InpaintArgs,
    /// The HTML pages.
    #[command(flatten)]
    page: PageArgs,
}

/// One manifest line (an unknown field, a misspelt column, is an error).
#[derive(Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct Item {
    id: Option<String>,
    front: Option<PathBuf>,
    back: Option<PathBuf>,
    pair: Option<PathBuf>,
    back_left: Option<bool>,
    category: Option<String>,
    front_mask: Option<PathBuf>,
    back_mask: Option<PathBuf>,
    front_landmarks: Option<PathBuf>,
    back_landmarks: Option<PathBuf>,
    template: Option<PathBuf>,
    template_landmarks: Option<PathBuf>,
    texture_size: Option<u32>,
    steps: Option<usize>,
    body: Option<String>,
}

/// What happened to one item, as written to `summary.json`.
#[derive(Serialize)]
struct Outcome {
    id: String,
    status: &'static str,
    iou: Option<[f32; 2]>,
    seconds: f64,
    error: Option<String>,
    /// Why the fit needs a human look (empty: it does not).
    review: Vec<String>,
    /// The fit's warnings (reading the inputs included).
    warnings: Vec<String>,
}

/// Reads the manifest's items (line numbers start at 1, after a CSV header).
fn read_manifest(path: &Path) -> Result<Vec<Item>> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read the manifest", path.display()))?;
    let ext = path.extension().map(|e| e.to_string_lossy().to_lowercase()).unwrap_or_default();
    let mut items: Vec<Item> = match ext.as_str() {
        "csv" => csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes())
            .deserialize()
            .enumerate()
            .map(|(i, r)| r.with_context(|| format!("{}: line {}: bad item", path.display(), i + 2)))
            .collect::<Result<_>>()?,
        "jsonl" | "json" | "ndjson" => text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty())
            .map(|(i, l)| serde_json::from_str(l).with_context(|| format!("{}: line {}: bad item", path.display(), i + 1)))
            .collect::<Result<_>>()?,
        _ => bail!("{}: a manifest is a .csv or .jsonl file", path.display()),
    };
    if items.is_empty() {
        bail!("{}: the manifest has no items (CSV: a header row, then one row per item; JSONL: one object per line)", path.display());
    }
    let base = path.parent().unwrap_or(Path::new("."));
    let mut seen = std::collections::BTreeSet::new();
    for (n, item) in items.iter_mut().enumerate() {
        let id = item.id.clone().filter(|s| !s.is_empty()).unwrap_or_else(|| format!("item-{:05}", n + 1));
        if id.contains(['/', '\\']) || id.starts_with('.') || !seen.insert(id.clone()) {
            bail!("{}: item {}: id `{id}` is repeated or not a plain folder name", path.display(), n + 1);
        }
        item.id = Some(id);
        let per_view = [&item.front, &item.back, &item.front_mask, &item.back_mask, &item.front_landmarks, &item.back_landmarks];
        match (&item.pair, &item.front, &item.back) {
            (Some(_), ..) if per_view.iter().any(|p| p.is_some()) => {
                bail!("{}: item {}: `pair` stands for `front` and `back` and takes no masks or landmarks", path.display(), n + 1)
            }
            (None, Some(_), Some(_)) if item.back_left.is_some() => bail!("{}: item {}: `back_left` goes with `pair`", path.display(), n + 1),
            (None, f, b) if f.is_none() || b.is_none() => bail!("{}: item {}: give `front` and `back`, or `pair`", path.display(), n + 1),
            _ => {}
        }
        if item.template.is_none() && item.category.as_deref().is_none_or(str::is_empty) {
            item.category = Some(AUTO.into());
        }
        if let Some(body) = item.body.as_mut().filter(|b| body_names_a_file(b)) {
            *body = base.join(&*body).to_string_lossy().into_owned();
        }
        for p in [&mut item.front, &mut item.back, &mut item.pair, &mut item.front_mask, &mut item.back_mask, &mut item.front_landmarks, &mut item.back_landmarks, &mut item.template, &mut item.template_landmarks]
            .into_iter()
            .flatten()
        {
            *p = base.join(&*p);
        }
    }
    Ok(items)
}

/// The bodies of a run, each built once and shared by every item that names it.
#[derive(Default)]
struct Bodies(Mutex<HashMap<String, Arc<ChosenBody>>>);

impl Bodies {
    /// The body `spec` names, built on first use.
    fn of(&self, spec: &str) -> Result<Arc<ChosenBody>> {
        let mut built = self.0.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some(body) = built.get(spec) {
            return Ok(body.clone());
        }
        let body = Arc::new(choose_body(spec, &Default::default(), None)?);
        built.insert(spec.to_string(), body.clone());
        Ok(body)
    }
}

/// The templates of a run, each built once (about a quarter of a second)
/// and shared by every item that names it.
#[derive(Default)]
struct Templates(Mutex<HashMap<(Option<String>, Option<PathBuf>, Option<PathBuf>), Option<Arc<Template>>>>);

impl Templates {
    /// The template `item` names, built on first use; none where the
    /// photos choose it (`auto`).
    fn of(&self, item: &Item) -> Result<Option<Arc<Template>>> {
        let key = (item.category.clone(), item.template.clone(), item.template_landmarks.clone());
        // An item's panic is its own failure: the templates built stay good.
        let mut built = self.0.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some(template) = built.get(&key) {
            return Ok(template.clone());
        }
        let template = load_template(key.0.as_deref(), key.1.as_deref(), key.2.as_deref())?.map(Arc::new);
        built.insert(key, template.clone());
        Ok(template)
    }
}

/// Fits one item into `out/<id>`; an item whose `report.json` exists is
/// skipped, one that another run is fitting (its lock) is left to it.
fn process(item: &Item, shared: &Shared, out: &Path, inpaint: &Inpaint, page: &Page) -> Outcome {
    let id = item.id.clone().expect("ids are set when reading");
    let dir = out.join(&id);
    let start = Instant::now();
    let outcome = |status, iou, error, (review, warnings)| Outcome { id: id.clone(), status, iou, seconds: start.elapsed().as_secs_f64(), error, review, warnings };
    let _lock = match ItemLock::take(out, &id) {
        Ok(lock) => lock,
        Err(path) => {
            let why = format!("another run is fitting it (lock {}; delete it if no run is)", path.display());
            return outcome("locked", None, Some(why), Default::default());
        }
    };
    if let Some((iou, notes)) = std::fs::read_to_string(dir.join("report.json")).ok().and_then(|t| done_figures(&t)) {
        return outcome("skipped", Some(iou), None, notes);
    }
    let result = unwinding(&dir, || -> Result<([f32; 2], Notes)> {
        let template = shared.templates.of(item)?;
        let body = item.body.as_deref().map(|b| shared.bodies.of(b)).transpose()?;
        let d = FitConfig::default();
        let fit = FitConfig { steps: item.steps.unwrap_or(d.steps), texture_size: item.texture_size.map_or(d.texture_size, TextureSize::Fixed), ..d };
        let [front, back] = match (&item.pair, &item.front, &item.back) {
            (Some(pair), ..) => cloth2tex::photos_side_by_side(pair, item.back_left.unwrap_or(false))?,
            (None, Some(front), Some(back)) => [
                Photo::open(front).with_files(item.front_mask.as_deref(), item.front_landmarks.as_deref()),
                Photo::open(back).with_files(item.back_mask.as_deref(), item.back_landmarks.as_deref()),
            ],
            _ => unreachable!("items are checked when the manifest is read"),
        };
        let options = Options { fit, inpaint: inpaint.clone() };
        let mut garment = match &template {
            Some(t) => Garment::fit_with_events(t, &front, &back, &options, &mut |_| {})?,
            None => Garment::fit_auto(&front, &back, &options, &mut |_| {})?,
        };
        garment.page = page.clone();
        let mut review = garment.fit.report.review.reasons.clone();
        let tryon = match &body {
            Some(body) => {
                let mut tryon = garment.drape(body, &DrapeOptions::default(), &mut |_, _, _| {})?;
                tryon.page = page.clone();
                review.extend(tryon.drape.review.iter().map(|r| format!("drape: {r}")));
                Some(tryon)
            }
            None => None,
        };
        staged(&dir, |stage| -> Result<()> {
            garment.write_into(stage)?;
            if let Some(tryon) = &tryon {
                let tryon_dir = stage.join("tryon");
                std::fs::create_dir_all(&tryon_dir)?;
                tryon.write_into(&tryon_dir)?;
            }
            Ok(())
        })?;
        Ok((garment.fit.report.iou, (review, garment.fit.report.warnings.clone())))
    });
    match result {
        Ok((iou, notes)) => outcome("done", Some(iou), None, notes),
        Err(e) => outcome("failed", None, Some(chain(&*e)), Default::default()),
    }
}

/// What the items of a run share: templates and bodies, each built once.
#[derive(Default)]
struct Shared {
    templates: Templates,
    bodies: Bodies,
}

/// A finished item's review reasons and warnings.
type Notes = (Vec<String>, Vec<String>);

/// The IoU, review reasons and warnings of a finished item's report.
fn done_figures(report: &str) -> Option<([f32; 2], Notes)> {
    let v: serde_json::Value = serde_json::from_str(report).ok()?;
    let iou = v.get("iou")?;
    let strings = |key: &str| v.get(key).and_then(|r| r.as_array()).map_or(Vec::new(), |r| r.iter().filter_map(|x| x.as_str().map(String::from)).collect());
    Some(([iou.get(0)?.as_f64()? as f32, iou.get(1)?.as_f64()? as f32], (strings("review_reasons"), strings("warnings"))))
}

/// Runs `cloth2tex batch`.
pub fn run(args: BatchArgs) -> Result<()> {
    let all = read_manifest(&args.manifest)?;
    let items = take_shard(all, args.shard);
    std::fs::create_dir_all(&args.out).with_context(|| format!("{}: cannot create folder", args.out.display()))?;
    let bar = ProgressBar::new(items.len() as u64)
        .with_style(ProgressStyle::with_template("{prefix:>11} [{bar:30}] {pos}/{len} {msg} ({elapsed}, eta {eta})").expect("style").progress_chars("=> "))
        .with_prefix("batch");
    let inpaint = args.inpaint.inpaint()?;
    let page = args.page.page();
    // The gallery covers every item of the folder, and follows the run.
    let gallery = std::sync::Mutex::new(Gallery::scan(&args.out));
    let shared = Shared::default();
    let outcomes = run_queue(&items, args.jobs, |item| process(item, &shared, &args.out, &inpaint, &page), |o: &Outcome| {
        bar.set_message(format!("{} {}", o.id, o.status));
        bar.inc(1);
        let mut g = gallery.lock().expect("no gallery update panicked");
        match (o.status, &o.error) {
            ("done" | "skipped", _) => g.done(&o.id),
            ("failed", Some(e)) => g.failed(&o.id, e),
            _ => {}
        }
        if let Err(e) = g.write(false) {
            bar.println(format!("warning: {e}"));
        }
    });
    bar.finish();
    gallery.into_inner().expect("no gallery update panicked").write(true)?;
    let summary = args.out.join("summary.json");
    std::fs::write(&summary, serde_json::to_string_pretty(&outcomes)?).with_context(|| format!("{}: cannot write", summary.display()))?;
    print_table(&outcomes);
    println!("wrote {} and {}", summary.display(), args.out.join("index.html").display());
    let failed = outcomes.iter().filter(|o| o.status == "failed").count();
    if failed > 0 {
        bail!("{failed} of {} items failed (see {})", outcomes.len(), summary.display());
    }
    Ok(())
}

fn print_table(outcomes: &[Outcome]) {
    println!("{:<24} {:<8} {:>9} {:>9} {:>8}  error or review", "item", "status", "IoU front", "IoU back", "seconds");
    for o in outcomes {
        let iou = |k: usize| o.iou.map_or("-".into(), |i| format!("{:.3}", i[k]));
        let mut note = o.error.clone().unwrap_or_else(|| if o.review.is_empty() { String::new() } else { format!("REVIEW: {}", o.review.join("; ")) });
        if !o.warnings.is_empty() {
            note = format!("{note} ({} warnings in summary.json)", o.warnings.len()).trim_start().to_string();
        }
        println!("{:<24} {:<8} {:>9} {:>9} {:>8.1}  {note}", o.id, o.status, iou(0), iou(1), o.seconds);
    }
    let count = |s: &str| outcomes.iter().filter(|o| o.status == s).count();
    let review = outcomes.iter().filter(|o| !o.review.is_empty()).count();
    println!("{} done, {} skipped, {} failed, {} locked by another run; {review} need review", count("done"), count("skipped"), count("failed"), count("locked"));
}
