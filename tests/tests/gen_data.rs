//! `cargo xtask gen-data` end to end: Python texture synthesis, catalog
//! renders (Blender where it is installed, else the built-in renderer),
//! Phase I coarse textures, manifest, resume and determinism.

mod common;

use std::process::Command;

use common::{blender_available, tmp, xtask};

fn xtask_run<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> std::process::Output {
    Command::new(xtask()).args(args).output().expect("run xtask")
}

#[test]
fn data_gen_python_unit_tests_pass() {
    let out = xtask_run(&["test-data-gen"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn gen_data_refuses_numbers_out_of_range_before_any_work() {
    let dir = tmp("gendata-ranges");
    let out = dir.join("set");
    let o = out.display().to_string();
    let refused = |extra: &[&str], needle: &str| {
        let mut args = vec!["gen-data", "--out", o.as_str(), "--categories", "tshirt", "--per-category", "1"];
        args.extend_from_slice(extra);
        let run = xtask_run(&args);
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success() && err.contains(needle), "{err}");
    };
    refused(&["--landmark-noise", "NaN"], "--landmark-noise");
    refused(&["--steps", "99999999"], "number of steps");
    refused(&["--jobs", "0"], "--jobs");
    assert!(!out.exists(), "nothing was written");
}

#[test]
fn gen_data_makes_a_complete_resumable_deterministic_set() {
    let renderer = if blender_available("the Blender path of gen-data (using --renderer builtin)") { "blender" } else { "builtin" };
    let dir = tmp("gendata");
    let out_a = dir.join("a");
    let args = |out: &std::path::Path, cats: &str| {
        vec![
            "gen-data".to_string(), "--out".into(), out.display().to_string(), "--categories".into(), cats.into(),
            "--per-category".into(), "1".into(), "--seed".into(), "7".into(), "--split".into(), "test".into(),
            "--renderer".into(), renderer.into(), "--steps".into(), "30".into(), "--texture-size".into(), "256".into(),
        ]
    };
    let run = |v: Vec<String>| xtask_run(&v);
    let out = run(args(&out_a, "tshirt,skirt"));
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let manifest = std::fs::read_to_string(out_a.join("manifest.jsonl")).unwrap();
    let lines: Vec<serde_json::Value> = manifest.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 2, "{manifest}");
    for line in &lines {
        assert_eq!(line["status"], "done");
        let sample = out_a.join(line["dir"].as_str().unwrap());
        for f in ["fine.png", "coarse.png", "observed_mask.png", "uv_mask.png", "front.jpg", "back.jpg", "front_mask.png", "back_mask.png", "meta.json"] {
            assert!(sample.join(f).is_file(), "{}: missing {f}", sample.display());
        }
        assert_eq!(line["look"], "studio", "{line}");
        let quality = line["studio"]["jpeg_quality"].as_u64().unwrap();
        assert!((70..=95).contains(&quality), "{line}");
        // The photo is a JPEG of the render size.
        let photo = image::open(sample.join("front.jpg")).unwrap().to_rgb8();
        assert_eq!(photo.dimensions(), (512, 512));
        let coarse = image::open(sample.join("coarse.png")).unwrap();
        assert_eq!(coarse.width(), 256);
        assert!(line["phase1_iou"][0].as_f64().unwrap() > 0.85, "{line}");
        assert!(line["texture"]["family"].is_string(), "{line}");
    }
    // A rerun skips what is done and leaves the manifest as it was.
    let again = run(args(&out_a, "tshirt,skirt"));
    assert!(again.status.success());
    assert!(String::from_utf8_lossy(&again.stdout).contains("0 done, 2 skipped"), "{}", String::from_utf8_lossy(&again.stdout));
    assert_eq!(std::fs::read_to_string(out_a.join("manifest.jsonl")).unwrap(), manifest);
    // The same seed makes the same texture and photos in another folder,
    // and `--look flat` the same texture with emission-only PNG renders.
    let out_b = dir.join("b");
    assert!(run(args(&out_b, "tshirt")).status.success());
    let file = |d: &std::path::Path, f: &str| std::fs::read(d.join("tshirt/tshirt-test-00000").join(f)).unwrap();
    assert_eq!(file(&out_a, "fine.png"), file(&out_b, "fine.png"), "same seed, same texture");
    if renderer == "builtin" {
        assert_eq!(file(&out_a, "front.jpg"), file(&out_b, "front.jpg"), "same seed, same photo");
    }
    let out_flat = dir.join("flat");
    let mut flat = args(&out_flat, "tshirt");
    flat.extend(["--look".to_string(), "flat".to_string()]);
    assert!(run(flat).status.success());
    assert_eq!(file(&out_a, "fine.png"), file(&out_flat, "fine.png"));
    let sample = out_flat.join("tshirt/tshirt-test-00000");
    assert!(sample.join("front.png").is_file() && !sample.join("front.jpg").exists());
    let meta: serde_json::Value = serde_json::from_slice(&file(&out_flat, "meta.json")).unwrap();
    assert_eq!((meta["look"].as_str(), meta["studio"].is_null()), (Some("flat"), true), "{meta}");
    // The set evaluates, and its report is a page too.
    let eval = dir.join("eval");
    let args = ["eval", "--data", out_a.to_str().unwrap(), "--out", eval.to_str().unwrap(), "--inpaint", "none,ns,pix2pixhd", "--methods", "phase1", "--delight", "--bounds"];
    let out = common::run(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // Each method as given and on the delit texture, but the shipped model delights itself.
    let report: serde_json::Value = serde_json::from_slice(&std::fs::read(eval.join("report.json")).unwrap()).unwrap();
    let mut methods: Vec<&str> = report["rows"].as_array().unwrap().iter().filter(|r| r["category"] == "all").map(|r| r["inpainting"].as_str().unwrap()).collect();
    methods.sort();
    assert_eq!(methods, ["none", "none+delight", "ns", "ns+delight", "pix2pixhd", "truth-in-holes", "truth-in-holes+delight"]);
    // `ns` changes only the holes, so the truth there can only score better.
    let samples = report["samples"].as_array().unwrap();
    let psnr = |m: &str| samples.iter().find(|r| r["inpainting"] == m).unwrap()["psnr"].as_f64().unwrap();
    assert!(psnr("truth-in-holes") >= psnr("ns"), "{} < {}", psnr("truth-in-holes"), psnr("ns"));
    assert!(psnr("truth-in-holes+delight") >= psnr("ns+delight"));
    assert!(eval.join("delight_tshirt.png").is_file(), "the delighting is pictured");
    let page = std::fs::read_to_string(eval.join("report.html")).unwrap();
    assert!(page.contains("<table>") && page.contains("grid_tshirt.png"), "{page}");
    common::check_page(&eval.join("report.html"), "table");
}

#[test]
fn blender_agrees_with_the_builtin_renderer() {
    if !blender_available("blender_agrees_with_the_builtin_renderer") {
        return;
    }
    for look in ["flat", "studio"] {
        let dir = tmp(&format!("check-renderers-{look}"));
        let out = xtask_run(&["check-renderers", "--out", dir.to_str().unwrap(), "--look", look]);
        assert!(out.status.success(), "{look}: {}\n{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    }
}
