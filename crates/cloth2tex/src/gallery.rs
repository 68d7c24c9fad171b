//! `index.html` of a batch output folder: every item found there, what
//! needs a human look first.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::html::{escape, href, open, CLOSE};
use crate::Error;

/// Folder (inside the batch folder) of the failure records of items.
const FAILURES: &str = ".failures";

/// Shortest time between two rewrites of the page while items finish.
const REWRITE_EVERY: Duration = Duration::from_secs(1);

/// One item on the page.
#[derive(Clone, Debug)]
enum Row {
    /// Fitted: its IoU per view, seconds and review reasons.
    Done { iou: [f64; 2], seconds: f64, review: Vec<String> },
    /// Failed, with the error.
    Failed(String),
}

/// The gallery of a batch folder: its items (every sub-folder holding a
/// `report.json`, and every recorded failure not fitted since), kept in
/// memory and written as `index.html`.
pub struct Gallery {
    dir: PathBuf,
    rows: BTreeMap<String, Row>,
    written: Option<Instant>,
}

impl Gallery {
    /// The gallery of what the folder `dir` holds (items of earlier runs and
    /// of other shards included).
    pub fn scan(dir: &Path) -> Self {
        let mut rows = BTreeMap::new();
        for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
            let id = entry.file_name().to_string_lossy().into_owned();
            if let Some(row) = done_row(&entry.path()) {
                rows.insert(id, row);
            }
        }
        for entry in std::fs::read_dir(dir.join(FAILURES)).into_iter().flatten().flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            if let (Some(id), Ok(error)) = (name.strip_suffix(".txt"), std::fs::read_to_string(entry.path())) {
                rows.entry(id.to_string()).or_insert(Row::Failed(error));
            }
        }
        Gallery { dir: dir.to_path_buf(), rows, written: None }
    }

    /// Item `id` was fitted: its folder's report is read, any failure
    /// record of it removed.
    pub fn done(&mut self, id: &str) {
        let _ = std::fs::remove_file(self.failure_path(id));
        if let Some(row) = done_row(&self.dir.join(id)) {
            self.rows.insert(id.to_string(), row);
        }
    }

    /// Item `id` failed with `error`: recorded in the folder, so that later
    /// runs and other shards show it too.
    pub fn failed(&mut self, id: &str, error: &str) {
        let path = self.failure_path(id);
        if std::fs::create_dir_all(self.dir.join(FAILURES)).is_ok() {
            let _ = std::fs::write(&path, error);
        }
        self.rows.insert(id.to_string(), Row::Failed(error.to_string()));
    }

    fn failure_path(&self, id: &str) -> PathBuf {
        self.dir.join(FAILURES).join(format!("{id}.txt"))
    }

    /// Writes `index.html` if it was not written in the last second
    /// (`force`: in any case).
    pub fn write(&mut self, force: bool) -> Result<(), Error> {
        if !force && self.written.is_some_and(|t| t.elapsed() < REWRITE_EVERY) {
            return Ok(());
        }
        let path = self.dir.join("index.html");
        // Written beside and renamed, so that a reader never sees half a page.
        let partial = self.dir.join(".index.html.partial");
        std::fs::write(&partial, self.page()).map_err(|e| Error::write(&partial, e))?;
        std::fs::rename(&partial, &path).map_err(|e| Error::write(&path, e))?;
        self.written = Some(Instant::now());
        Ok(())
    }

    /// The page: failed items first, then the fitted ones, lowest IoU first.
    pub fn page(&self) -> String {
        let mut order: Vec<(&String, &Row)> = self.rows.iter().collect();
        let key = |r: &Row| match r {
            Row::Failed(_) => f64::NEG_INFINITY,
            Row::Done { iou, .. } => iou[0].min(iou[1]),
        };
        order.sort_by(|a, b| key(a.1).total_cmp(&key(b.1)).then(a.0.cmp(b.0)));
        let failed = order.iter().filter(|(_, r)| matches!(r, Row::Failed(_))).count();
        let review = order.iter().filter(|(_, r)| matches!(r, Row::Done { review, .. } if !review.is_empty())).count();
        let mut p = open("cloth2tex batch", "");
        p += &format!(
            "<h1>Batch</h1>\n<p>{} items: {} fitted, {failed} failed, {review} need a look. Failed items first, then the lowest IoU.</p>\n",
            order.len(),
            order.len() - failed
        );
        p += "<table>\n<tr><th>item</th><th>overlay</th><th>turntable</th><th>status</th><th>IoU front</th><th>IoU back</th><th>seconds</th><th>notes</th></tr>\n";
        for (id, row) in order {
            let link = href(&format!("{id}/report.html"));
            let img = |file: &str, w: u32| format!("<img src=\"{}\" width=\"{w}\" loading=\"lazy\" alt=\"{}\">", href(&format!("{id}/{file}")), escape(file));
            p += &match row {
                Row::Failed(e) => format!(
                    "<tr class=\"failed\"><td>{}</td><td></td><td></td><td>failed</td><td>-</td><td>-</td><td>-</td><td class=\"error\">{}</td></tr>\n",
                    escape(id),
                    escape(e)
                ),
                Row::Done { iou, seconds, review } => format!(
                    "<tr><td><a href=\"{link}\">{}</a></td><td><a href=\"{link}\">{}</a></td><td>{}</td><td>{}</td><td>{:.3}</td><td>{:.3}</td><td>{seconds:.1}</td><td class=\"error\">{}</td></tr>\n",
                    escape(id),
                    img("overlay_thumb.jpg", 192),
                    img("turntable.gif", 96),
                    if review.is_empty() { "done" } else { "review" },
                    iou[0],
                    iou[1],
                    escape(&review.join("; "))
                ),
            };
        }
        p + "</table>\n" + CLOSE
    }
}

/// The row of a fitted item's folder, from its `report.json`.
fn done_row(folder: &Path) -> Option<Row> {
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(folder.join("report.json")).ok()?).ok()?;
    let iou = [v["iou"][0].as_f64()?, v["iou"][1].as_f64()?];
    let stages: f64 = v["stages"].as_array().map_or(0.0, |s| s.iter().filter_map(|s| s["seconds"].as_f64()).sum());
    let seconds = stages + v["inpainting"]["seconds"].as_f64().unwrap_or(0.0);
    let review = v["review_reasons"].as_array().map_or(Vec::new(), |r| r.iter().filter_map(|x| x.as_str().map(String::from)).collect());
    Some(Row::Done { iou, seconds, review })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_thousand_items_make_a_light_page_failures_first() {
        let dir = std::env::temp_dir().join(format!("cloth2tex-gallery-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        for i in 0..1000 {
            let item = dir.join(format!("item {i:04}"));
            std::fs::create_dir_all(&item).unwrap();
            let iou = 0.9 + (i % 97) as f64 / 1000.0;
            std::fs::write(item.join("report.json"), format!(r#"{{"iou": [{iou}, 0.99], "stages": [{{"seconds": 2.0}}], "review_reasons": []}}"#)).unwrap();
        }
        let mut g = Gallery::scan(&dir);
        g.failed("broken", &"a very long error ".repeat(200));
        g.write(true).unwrap();
        let page = std::fs::read_to_string(dir.join("index.html")).unwrap();
        // Thumbnails by reference, loaded as they scroll into view: about 1 kB a row.
        assert!(page.len() < 1_500_000, "{} bytes", page.len());
        assert_eq!(page.matches("loading=\"lazy\"").count(), 2000);
        let (broken, worst, best) = (page.find(">broken<").unwrap(), page.find(">item 0000<").unwrap(), page.find(">item 0096<").unwrap());
        assert!(broken < worst && worst < best, "failed first, then the lowest IoU");
        // A later scan finds the failure again; a fit of it clears it.
        let mut again = Gallery::scan(&dir);
        assert!(again.page().contains(">broken<"));
        std::fs::create_dir_all(dir.join("broken")).unwrap();
        std::fs::write(dir.join("broken/report.json"), r#"{"iou": [0.95, 0.95], "stages": []}"#).unwrap();
        again.done("broken");
        assert!(!dir.join(FAILURES).join("broken.txt").exists() && !again.page().contains("failed</td>"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
