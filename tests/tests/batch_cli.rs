//! `cloth2tex batch` and fits from bare photos (automatic masks and landmarks).

mod common;

use common::{json, rendered_pair, run, shared, tmp};

#[test]
fn batch_continues_past_failures_skips_done_items_and_shards() {
    let dir = tmp("batch");
    rendered_pair(&dir, "skirt", 128);
    let manifest = dir.join("items.jsonl");
    std::fs::write(
        &manifest,
        [
            r#"{"id": "good", "front": "pair/front.png", "back": "pair/back.png", "category": "skirt", "front_landmarks": "pair/front_landmarks.json", "back_landmarks": "pair/back_landmarks.json", "steps": 10, "texture_size": 64}"#,
            r#"{"id": "broken", "front": "pair/nope.png", "back": "pair/back.png", "category": "skirt", "steps": 10}"#,
        ]
        .join("\n"),
    )
    .unwrap();
    let out_dir = dir.join("out");
    let o = out_dir.to_str().unwrap();
    let first = run(&["batch", manifest.to_str().unwrap(), "--out", o, "--jobs", "2"]);
    assert!(!first.status.success(), "a failed item makes the exit non-zero");
    let summary = json(&out_dir.join("summary.json"));
    assert_eq!(summary[0]["id"], "good");
    assert_eq!(summary[0]["status"], "done");
    assert!(summary[0]["iou"][0].as_f64().unwrap() > 0.8, "{}", summary[0]);
    assert_eq!(summary[1]["status"], "failed");
    assert!(summary[1]["error"].as_str().unwrap().contains("nope.png"), "{}", summary[1]);
    assert!(out_dir.join("good/garment.glb").is_file() && !out_dir.join("broken").exists());
    common::assert_valid_gltf(&out_dir.join("good/garment.glb"));
    // A rerun skips what is done; a shard takes every N-th item.
    let again = run(&["batch", manifest.to_str().unwrap(), "--out", o, "--shard", "1/2"]);
    assert!(again.status.success(), "{}", String::from_utf8_lossy(&again.stderr));
    let summary = json(&out_dir.join("summary.json"));
    assert_eq!(summary.as_array().unwrap().len(), 1);
    assert_eq!(summary[0]["status"], "skipped");
    let bad_shard = run(&["batch", manifest.to_str().unwrap(), "--out", o, "--shard", "3/2"]);
    assert!(!bad_shard.status.success() && String::from_utf8_lossy(&bad_shard.stderr).contains("3/2"));
}

#[test]
fn an_item_another_run_holds_is_left_to_it_and_a_dead_runs_lock_is_taken_over() {
    let dir = tmp("locks");
    let manifest = dir.join("items.jsonl");
    std::fs::write(&manifest, r#"{"id": "held", "front": "nope.png", "back": "nope.png", "category": "skirt"}"#).unwrap();
    let out_dir = dir.join("out");
    std::fs::create_dir_all(&out_dir).unwrap();
    let host = std::fs::read_to_string("/etc/hostname").map(|h| h.trim().to_string()).unwrap_or_default();
    let lock = out_dir.join(".held.lock");
    let status = |pid: u32| {
        std::fs::write(&lock, format!("{host} {pid}")).unwrap();
        run(&["batch", manifest.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]);
        json(&out_dir.join("summary.json"))[0]["status"].as_str().unwrap().to_string()
    };
    // Process 1 lives: its lock stands and the item is left to it.
    assert_eq!(status(1), "locked");
    assert!(lock.exists());
    // A process that is gone (pids stay below 2^22 on Linux): its lock is taken over, the item tried and the lock removed.
    if std::path::Path::new("/proc/self").exists() {
        assert_eq!(status(4_294_967_290), "failed");
        assert!(!lock.exists());
    } else {
        eprintln!("SKIPPED the stale-lock half: no /proc to look processes up in");
    }
}

/// Every file under `dir` (relative path -> bytes), `report.json` without
/// its timings (`stages`, `inpainting.seconds`), which differ from run to run.
fn files(dir: &std::path::Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    let mut out = std::collections::BTreeMap::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().path()) {
            if e.is_dir() {
                todo.push(e);
                continue;
            }
            let name = e.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
            // The pages show timings and the command line (its output folder).
            if name.ends_with(".html") {
                continue;
            }
            let mut bytes = std::fs::read(&e).unwrap();
            if name.ends_with("report.json") {
                let mut v = json(&e);
                v.as_object_mut().unwrap().remove("stages");
                v["inpainting"].as_object_mut().map(|i| i.remove("seconds"));
                bytes = v.to_string().into_bytes();
            }
            out.insert(name, bytes);
        }
    }
    out
}

#[test]
fn a_batch_killed_at_any_point_resumes_to_the_same_files() {
    let dir = tmp("killed");
    rendered_pair(&dir, "shorts", 96);
    let manifest = dir.join("items.csv");
    let row = |id: &str| format!("{id},pair/front.png,pair/back.png,shorts,pair/front_landmarks.json,pair/back_landmarks.json,8,32\n");
    std::fs::write(&manifest, format!("id,front,back,category,front_landmarks,back_landmarks,steps,texture_size\n{}{}{}", row("a"), row("b"), row("c"))).unwrap();
    let batch = |out: &std::path::Path| {
        let mut c = std::process::Command::new(common::binary());
        c.args(["batch", manifest.to_str().unwrap(), "--out", out.to_str().unwrap(), "--inpaint", "ns"]);
        c.stdout(std::process::Stdio::null()).stderr(std::process::Stdio::null());
        c
    };
    // The uninterrupted run, and how long it takes.
    let reference = dir.join("reference");
    let start = std::time::Instant::now();
    assert!(batch(&reference).status().unwrap().success());
    let whole = start.elapsed().as_secs_f32();
    // Killed (SIGKILL) at seeded random points, rerun each time.
    let out_dir = dir.join("out");
    let mut rng = cloth2tex_mesh::spec::SplitMix64(17);
    let mut cut_short = 0;
    for _ in 0..4 {
        let mut child = batch(&out_dir).spawn().unwrap();
        std::thread::sleep(std::time::Duration::from_secs_f32(0.1 + 0.9 * whole * rng.next_f32()));
        let _ = child.kill();
        child.wait().unwrap();
        cut_short += usize::from(["a", "b", "c"].iter().any(|id| !out_dir.join(id).join("report.json").exists()));
    }
    assert!(cut_short > 0, "no kill landed before the batch finished");
    assert!(batch(&out_dir).status().unwrap().success(), "the last rerun finishes");
    let (want, got) = (files(&reference), files(&out_dir));
    let items = |f: &std::collections::BTreeMap<String, Vec<u8>>| f.iter().filter(|(k, _)| k.contains('/')).map(|(k, v)| (k.clone(), v.clone())).collect::<Vec<_>>();
    assert_eq!(items(&got).len(), items(&want).len(), "{:?}", got.keys().collect::<Vec<_>>());
    for ((k, v), (k2, v2)) in items(&got).iter().zip(&items(&want)) {
        assert!(k == k2 && v == v2, "{k} differs from the uninterrupted run's");
    }
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().chain(std::fs::read_dir(&out_dir).unwrap()).map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).filter(|n| n.contains(".partial-") || n.ends_with(".lock")).collect();
    assert!(left.is_empty(), "left behind: {left:?}");
}

#[test]
fn csv_manifest_paths_are_relative_to_it() {
    let dir = tmp("batchcsv");
    std::fs::write(dir.join("m.csv"), "id,front,back,category\nx,a.jpg,b.jpg,tshirt\n").unwrap();
    let out = run(&["batch", dir.join("m.csv").to_str().unwrap(), "--out", dir.join("o").to_str().unwrap()]);
    assert!(!out.status.success());
    let summary = json(&dir.join("o/summary.json"));
    let err = summary[0]["error"].as_str().unwrap();
    assert!(err.contains(&dir.join("a.jpg").display().to_string()) && err.contains("no such file"), "{err}");
    std::fs::write(dir.join("empty.csv"), "id,front,back,category\n").unwrap();
    let empty = dir.join("empty.csv");
    common::assert_fails_with(&run(&["batch", empty.to_str().unwrap(), "--out", dir.join("o2").to_str().unwrap()]), &["empty.csv", "no items"]);
    // `pair` stands for both photos: with one of them, or with neither, the manifest is refused.
    for (rows, needle) in [("id,front,pair,category\nx,a.jpg,ab.jpg,tshirt\n", "`pair` stands for `front` and `back`"), ("id,front,category\nx,a.jpg,tshirt\n", "give `front` and `back`, or `pair`")] {
        std::fs::write(dir.join("views.csv"), rows).unwrap();
        common::assert_fails_with(&run(&["batch", dir.join("views.csv").to_str().unwrap(), "--out", dir.join("o3").to_str().unwrap()]), &["views.csv", "item 1", needle]);
    }
}

#[test]
fn bare_catalog_photos_fit_with_automatic_masks_and_landmarks() {
    let Some(shared) = shared() else { return };
    let pair = shared.join("catalog/tshirt/tshirt-00");
    let p = |f: &str| pair.join(f).to_string_lossy().into_owned();
    let dir = tmp("bare").join("out");
    let out = run(&["fit", "--front", &p("front.jpg"), "--back", &p("back.jpg"), "--category", "tshirt", "--out", dir.to_str().unwrap(), "--steps", "60", "--quiet"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let r = json(&dir.join("report.json"));
    assert_eq!(r["masks"], serde_json::json!(["auto", "auto"]));
    // The fitted silhouette against the hand-made mask the fit never saw.
    let render = image::open(dir.join("front_render.png")).unwrap().to_rgba8();
    let hand = image::open(pair.join("front_mask.png")).unwrap().to_luma8();
    let iou = cloth2tex_metrics::iou(render.pixels().map(|p| p[3] > 127), hand.pixels().map(|p| p[0] > 127));
    assert!(iou > 0.9, "IoU {iou}");
    // Detected landmarks land near the hand-placed ones (5% of the width).
    let detected = json(&dir.join("front_landmarks.json"));
    let hand_lm = json(&pair.join("front_landmarks.json"));
    let find = |doc: &serde_json::Value, label: &str| {
        doc["shapes"].as_array().unwrap().iter().find(|s| s["label"] == label).map(|s| (s["points"][0][0].as_f64().unwrap(), s["points"][0][1].as_f64().unwrap()))
    };
    for label in ["lso", "rso", "lh", "rh"] {
        let (a, b) = (find(&detected, label).unwrap(), find(&hand_lm, label).unwrap());
        let d = ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt();
        assert!(d < 0.05 * render.width() as f64, "{label}: {d:.1} px off");
    }
}

/// Items without a category get the template their photos show
/// (`--category auto`): the choice and every score in the report.
#[test]
fn items_without_a_category_get_the_template_their_photos_show() {
    let dir = tmp("batch-auto");
    let mut lines = Vec::new();
    for (truth, category) in [("trousers", ""), ("tshirt", "\"category\": \"auto\", ")] {
        std::fs::create_dir_all(dir.join(truth)).unwrap();
        let pair = rendered_pair(&dir.join(truth), truth, 256);
        let p = |side: &str| pair.join(side).to_string_lossy().into_owned();
        lines.push(format!(r#"{{"id": "{truth}", "front": "{}", "back": "{}", {category}"steps": 10, "texture_size": 64}}"#, p("front.png"), p("back.png")));
    }
    let manifest = dir.join("items.jsonl");
    std::fs::write(&manifest, lines.join("\n")).unwrap();
    let out_dir = dir.join("out");
    let out = run(&["batch", manifest.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for truth in ["trousers", "tshirt"] {
        let r = json(&out_dir.join(truth).join("report.json"));
        assert_eq!(r["template"], truth, "{}", r["category"]);
        assert_eq!(r["category"]["chosen"], truth);
        let scores = r["category"]["scores"].as_array().unwrap();
        assert!(scores.windows(2).all(|w| w[0]["score"].as_f64() >= w[1]["score"].as_f64()), "best first");
        assert_eq!(r["stages"][0]["name"], "category");
    }
    // Legs seen: only trousers and shorts compete; none seen: no trousers.
    let trousers = json(&out_dir.join("trousers/report.json"));
    assert_eq!(trousers["category"]["scores"].as_array().unwrap().len(), 2, "{}", trousers["category"]["scores"]);
    let tshirt = json(&out_dir.join("tshirt/report.json"));
    assert!(tshirt["category"]["scores"].as_array().unwrap().iter().all(|s| s["template"] != "trousers"));
}
