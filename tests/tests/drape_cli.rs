//! `cloth2tex drape`, `fit --drape`, `bodies list` and a manifest's `body`
//! column end to end, and the bad input they refuse.

mod common;

use std::path::Path;

use common::{assert_fails_with, assert_valid_gltf, json, rendered_pair, run, tmp};

fn ok(out: &std::process::Output) {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

/// The UV coordinates (`vt` lines) of an OBJ file.
fn uv_lines(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path).unwrap().lines().filter(|l| l.starts_with("vt ")).map(String::from).collect()
}

/// The vertices (`v` lines) of an OBJ file.
fn vertices(path: &Path) -> Vec<[f64; 3]> {
    let text = std::fs::read_to_string(path).unwrap();
    let row = |l: &str| -> [f64; 3] {
        let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
        [v[0], v[1], v[2]]
    };
    text.lines().filter_map(|l| l.strip_prefix("v ")).map(row).collect()
}

#[test]
fn a_fitted_garment_drapes_on_a_preset_within_the_targets_and_again_bit_for_bit() {
    let dir = tmp("drape");
    let fit = dir.join("fit");
    let f = fit.to_str().unwrap();
    ok(&run(&["fit", "--example", "tshirt", "--steps", "40", "--inpaint", "none", "--out", f, "--drape", "female-m", "--quiet"]));
    let tryon = fit.join("tryon");
    for file in [
        "tryon.glb",
        "garment_draped.glb",
        "garment_draped.obj",
        "garment_draped.mtl",
        "texture.png",
        "front_render.png",
        "back_render.png",
        "turntable.gif",
        "tryon.html",
        "report.json",
        "tryon.usdz",
        "garment_draped.usdz",
    ] {
        assert!(tryon.join(file).is_file(), "missing {file}");
    }
    let r = json(&tryon.join("report.json"));
    let checks = &r["drape"]["checks"];
    assert!(checks["deepest_penetration_m"].as_f64().unwrap() <= 0.002, "{checks}");
    assert!(checks["stretch_p95"].as_f64().unwrap() <= 0.05, "{checks}");
    assert_eq!(checks["crossings"], 0);
    assert_eq!(r["drape"]["outcome"]["settled"], true, "{}", r["drape"]["outcome"]);
    assert_eq!(r["review"]["review"], false, "{}", r["review"]);
    assert_eq!(r["body"]["name"], "female-m");
    // Texture and UVs are the fit's, unchanged.
    assert_eq!(image::open(tryon.join("texture.png")).unwrap().to_rgba8(), image::open(fit.join("texture.png")).unwrap().to_rgba8());
    assert_eq!(uv_lines(&tryon.join("garment_draped.obj")), uv_lines(&fit.join("garment.obj")));
    assert_valid_gltf(&tryon.join("tryon.glb"));
    assert_valid_gltf(&tryon.join("garment_draped.glb"));
    common::assert_valid_usdz(&tryon.join("tryon.usdz"), &tryon.join("tryon.glb"));
    common::assert_valid_usdz(&tryon.join("garment_draped.usdz"), &tryon.join("garment_draped.glb"));
    let (doc, _, _) = gltf::import(tryon.join("tryon.glb")).unwrap();
    assert_eq!(doc.meshes().count(), 2, "the body and the garment");
    // `drape` on the folder gives the same garment, bit for bit on a rerun
    // (and within a millimetre of `fit --drape`, which starts from the fit
    // in memory rather than `garment.obj`'s rounded digits).
    let drape_into = |name: &str| {
        let again = dir.join(name);
        let out = run(&["drape", f, "--body", "female-m", "--out", again.to_str().unwrap()]);
        ok(&out);
        assert!(String::from_utf8_lossy(&out.stdout).contains("draped tshirt on female-m"), "{}", String::from_utf8_lossy(&out.stdout));
        again
    };
    let (again, twice) = (drape_into("again"), drape_into("twice"));
    let obj = |d: &Path| std::fs::read(d.join("garment_draped.obj")).unwrap();
    assert!(obj(&again) == obj(&twice), "two runs of `drape` differ");
    let (ours, fitted) = (vertices(&again.join("garment_draped.obj")), vertices(&tryon.join("garment_draped.obj")));
    let apart = ours.iter().zip(&fitted).map(|(a, b)| (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()).fold(0.0, f64::max);
    assert!(apart < 1e-3, "`drape` and `fit --drape` are {apart} m apart");
    let html = std::fs::read_to_string(again.join("tryon.html")).unwrap();
    assert!(html.contains("front_render.png") && html.contains("drape"), "the page shows the renders and the command");
}

#[test]
fn bad_bodies_and_sizes_are_refused_in_one_line_and_leave_no_folder() {
    let dir = tmp("drape-bad");
    let fit = dir.join("fit");
    let f = fit.to_str().unwrap();
    ok(&run(&["fit", "--example", "skirt", "--steps", "5", "--texture-size", "64", "--inpaint", "none", "--out", f, "--quiet"]));
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let drape = |extra: &[&str]| {
        let mut args = vec!["drape", f, "--out", o, "--quiet"];
        args.extend_from_slice(extra);
        let r = run(&args);
        assert!(!out.exists(), "a refused drape leaves no folder ({extra:?})");
        r
    };
    assert_fails_with(&drape(&["--body", "female-xx"]), &["female-xx", "female-m"]);
    assert_fails_with(&drape(&["--body", "female", "--height", "300"]), &["height", "300"]);
    assert_fails_with(&drape(&["--body", "female-m", "--height", "170"]), &["female or male"]);
    assert_fails_with(&drape(&["--body", "female-m", "--garment-chest", "100"]), &["chest"]);
    let corrupt = dir.join("corrupt.glb");
    std::fs::write(&corrupt, b"glTF not really").unwrap();
    assert_fails_with(&drape(&["--body", corrupt.to_str().unwrap()]), &["corrupt.glb"]);
    // A 1.7 m box: a body file that reads, but shows no landmark.
    let block = dir.join("block.obj");
    let (p, t) = box_obj();
    std::fs::write(&block, p + &t).unwrap();
    assert_fails_with(&drape(&["--body", block.to_str().unwrap()]), &["block.obj", "--body-landmarks"]);
    let missing = dir.join("no-fit");
    let r = run(&["drape", missing.to_str().unwrap(), "--body", "female-m", "--out", o]);
    assert_fails_with(&r, &["no-fit", "report.json"]);
}

/// A 0.4 x 1.7 x 0.3 m box as OBJ text: vertex lines and face lines.
fn box_obj() -> (String, String) {
    let mut v = String::new();
    for i in 0..8 {
        v += &format!("v {} {} {}\n", if i & 1 == 0 { -0.2 } else { 0.2 }, if i & 2 == 0 { 0.0 } else { 1.7 }, if i & 4 == 0 { -0.15 } else { 0.15 });
    }
    let quads = [[1, 3, 4, 2], [5, 6, 8, 7], [1, 2, 6, 5], [3, 7, 8, 4], [1, 5, 7, 3], [2, 4, 8, 6]];
    let f = quads.iter().map(|q| format!("f {} {} {}\nf {} {} {}\n", q[0], q[1], q[2], q[0], q[2], q[3])).collect();
    (v, f)
}

#[test]
fn bodies_list_shows_every_preset_with_its_measurements() {
    let out = run(&["bodies", "list", "--json"]);
    ok(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let presets = v["presets"].as_array().unwrap();
    assert_eq!(presets.len(), 6);
    for p in presets {
        let m = &p["measurements"];
        let h = m["height_cm"].as_f64().unwrap();
        assert!((145.0..200.0).contains(&h), "{p}");
        assert!(m["waist_cm"].as_f64().unwrap() < m["hips_cm"].as_f64().unwrap(), "{p}");
    }
    let pictures = tmp("bodies").join("pictures");
    ok(&run(&["bodies", "list", "--pictures", pictures.to_str().unwrap()]));
    let img = image::open(pictures.join("male-l.png")).unwrap().to_rgba8();
    assert!(img.pixels().any(|p| p[0] != 255), "the picture shows the body");
}

#[test]
fn a_manifest_item_with_a_body_is_fitted_and_draped() {
    let dir = tmp("batch-drape");
    rendered_pair(&dir, "tshirt", 192);
    let manifest = dir.join("items.csv");
    std::fs::write(
        &manifest,
        "id,front,back,category,front_landmarks,back_landmarks,steps,texture_size,body\n\
         shirt,pair/front.png,pair/back.png,tshirt,pair/front_landmarks.json,pair/back_landmarks.json,20,64,male-m\n",
    )
    .unwrap();
    let out = dir.join("out");
    ok(&run(&["batch", manifest.to_str().unwrap(), "--out", out.to_str().unwrap(), "--inpaint", "none"]));
    let r = json(&out.join("shirt/tryon/report.json"));
    assert_eq!(r["body"]["name"], "male-m");
    assert!(out.join("shirt/tryon/tryon.glb").is_file() && out.join("shirt/garment.glb").is_file());
}
