//! `cloth2tex bench category`: how often `--category auto` picks a template
//! of the right kind, on a catalog's bare photos and on marketplace-style
//! composites of them, with the confusion table.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use cloth2tex::{choose_category, FitConfig, View};
use cloth2tex_mesh::library;
use image::DynamicImage;
use serde::Serialize;

use super::segment::{for_each_pair, PairSet};

/// The choice on one photo pair.
#[derive(Serialize)]
pub struct Row {
    /// `<category>/<id>`.
    pub pair: String,
    /// `catalog` or the composite's background kind.
    pub kind: String,
    /// The template of the pair's category.
    pub truth: String,
    /// The template chosen (empty where the segmentation refused).
    pub chosen: String,
    /// Whether it is of the right kind ([`library::alike`]).
    pub right: bool,
    /// Whether the choice asks for review (a close call), or the photos were refused.
    pub review: bool,
    /// The best score and the runner-up of another kind's.
    pub scores: [f32; 2],
    /// Seconds of the choice (the photos' segmentation not included).
    pub seconds: f64,
    /// Every template's score, best first.
    pub every: Vec<cloth2tex::TemplateScore>,
}

/// Chooses the template of every pair of both sets from the bare photos.
pub fn run(root: &Path, per_pair: usize, seed: u64, mut each: impl FnMut(&Row)) -> Result<Vec<Row>> {
    let config = FitConfig::default();
    let mut rows = Vec::new();
    for_each_pair(root, per_pair, seed, |set: PairSet| {
        let truth = library::spec(set.category)?.name;
        let views: Result<Vec<View>, _> = set.sides.iter().map(|p| View::from_image(DynamicImage::ImageRgb8(p.image.clone()), &p.name, None, &mut |_| {})).collect();
        let start = Instant::now();
        let row = match views {
            Ok(v) => {
                let c = choose_category(&v[0], &v[1], &config);
                let runner = c.scores.iter().find(|s| !library::alike(&s.template, &c.chosen)).map_or(0.0, |s| s.score);
                let right = library::alike(&truth, &c.chosen);
                Row { pair: set.pair.into(), kind: set.kind, truth, right, review: c.close_call.is_some(), scores: [c.scores[0].score, runner], chosen: c.chosen, seconds: start.elapsed().as_secs_f64(), every: c.scores }
            }
            Err(_) => Row { pair: set.pair.into(), kind: set.kind, truth, chosen: String::new(), right: false, review: true, scores: [0.0; 2], seconds: 0.0, every: Vec::new() },
        };
        each(&row);
        rows.push(row);
        Ok(())
    })?;
    Ok(rows)
}

/// Figures of one set.
#[derive(Serialize)]
pub struct Summary {
    /// Pairs in the set.
    pub pairs: usize,
    /// ... given a template of the right kind.
    pub right: usize,
    /// ... given one of a wrong kind without review (target: none).
    pub wrong_unflagged: usize,
    /// ... of the right kind but flagged anyway.
    pub right_flagged: usize,
    /// Mean seconds of a choice.
    pub mean_seconds: f64,
    /// Pairs by their category's template, then by the template chosen.
    pub confusion: BTreeMap<String, BTreeMap<String, usize>>,
}

/// The summary of `rows`.
pub fn summary<'a>(rows: impl Iterator<Item = &'a Row>) -> Summary {
    let rows: Vec<&Row> = rows.collect();
    let mut confusion: BTreeMap<String, BTreeMap<String, usize>> = BTreeMap::new();
    for r in &rows {
        let chosen = if r.chosen.is_empty() { "(refused)".to_string() } else { r.chosen.clone() };
        *confusion.entry(r.truth.clone()).or_default().entry(chosen).or_default() += 1;
    }
    Summary {
        pairs: rows.len(),
        right: rows.iter().filter(|r| r.right).count(),
        wrong_unflagged: rows.iter().filter(|r| !r.right && !r.review).count(),
        right_flagged: rows.iter().filter(|r| r.right && r.review).count(),
        mean_seconds: rows.iter().map(|r| r.seconds).sum::<f64>() / rows.len().max(1) as f64,
        confusion,
    }
}
