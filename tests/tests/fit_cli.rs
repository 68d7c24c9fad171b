//! `cloth2tex fit` and `cloth2tex render` end to end.

mod common;

use common::{assert_fails_with, assert_valid_gltf, run, shared, tmp};

fn report(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap()
}

#[test]
fn example_fit_writes_every_output() {
    let dir = tmp("example").join("out");
    // Measured: IoU 0.98 with 80 steps (0.987 with the default 150, 0.94 with 60).
    let out = run(&["fit", "--example", "tshirt", "--out", dir.to_str().unwrap(), "--steps", "80", "--quiet"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for f in [
        "garment.obj", "garment.mtl", "texture.png", "garment.glb", "observed_mask.png", "front_render.png", "back_render.png",
        "overlay.png", "report.json", "texture_coarse.png", "garment.usdz", "pattern.dxf", "pattern.svg", "pattern/front.png", "pattern/back.png",
    ] {
        assert!(dir.join(f).is_file(), "missing {f}");
    }
    let r = report(&dir);
    assert_eq!(r["inpainting"]["method"], "pix2pixhd", "the shipped model is the default");
    assert_eq!(r["inpainting"]["delit"], true, "the shipped model takes the photos' light out");
    for k in 0..2 {
        let iou = r["iou"][k].as_f64().unwrap();
        // The example is the template itself, posed: the fit must hug it.
        assert!(iou > 0.93, "IoU {iou}");
    }
    let render = image::open(dir.join("front_render.png")).unwrap();
    let input = image::open(dir.join("inputs/front.png")).unwrap();
    assert_eq!(render.width(), input.width(), "renders are at the input resolution");
    let (models, _) = tobj::load_obj(dir.join("garment.obj"), &tobj::GPU_LOAD_OPTIONS).unwrap();
    assert!(!models.is_empty());
    // The texture holds the photos' light: viewers are told not to light it again.
    let (doc, _, _) = gltf::import(dir.join("garment.glb")).unwrap();
    assert!(doc.materials().all(|m| m.unlit()) && doc.extensions_used().any(|e| e == "KHR_materials_unlit"));
    assert_valid_gltf(&dir.join("garment.glb"));
    common::assert_valid_usdz(&dir.join("garment.usdz"), &dir.join("garment.glb"));
    common::assert_valid_pattern(&dir, "tshirt");
    // Running again into the same folder replaces the earlier outputs.
    let again = run(&["fit", "--example", "tshirt", "--out", dir.to_str().unwrap(), "--steps", "2", "--quiet", "--inpaint", "none"]);
    assert!(again.status.success(), "{}", String::from_utf8_lossy(&again.stderr));
    assert_eq!(report(&dir)["losses"].as_array().unwrap().len(), 2);
    let (tex, coarse) = (image::open(dir.join("texture.png")).unwrap(), image::open(dir.join("texture_coarse.png")).unwrap());
    assert_eq!(tex.to_rgba8(), coarse.to_rgba8(), "`--inpaint none` keeps Phase I's texture");
}

/// Fits catalog pair `category/id` with its masks (and `extra` arguments)
/// into a fresh folder named `name`; none without `../shared`.
fn fit_catalog_pair(category: &str, id: &str, name: &str, extra: &[&str]) -> Option<std::path::PathBuf> {
    let pair = shared()?.join("catalog").join(category).join(id);
    let p = |f: &str| pair.join(f).to_string_lossy().into_owned();
    let dir = tmp(name).join("out");
    let (front, back, front_mask, back_mask) = (p("front.jpg"), p("back.jpg"), p("front_mask.png"), p("back_mask.png"));
    let mut args = vec!["fit", "--front", &front, "--back", &back, "--front-mask", &front_mask, "--back-mask", &back_mask];
    args.extend(["--category", category, "--out", dir.to_str().unwrap(), "--steps", "60", "--quiet"]);
    args.extend(extra);
    let out = run(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    Some(dir)
}

#[test]
fn catalog_pair_fits_with_its_masks_and_landmarks() {
    let Some(shared) = shared() else { return };
    let landmarks = |view: &str| shared.join(format!("catalog/skirt/skirt-00/{view}_landmarks.json")).to_string_lossy().into_owned();
    let (front, back) = (landmarks("front"), landmarks("back"));
    let Some(dir) = fit_catalog_pair("skirt", "skirt-00", "catalog", &["--front-landmarks", &front, "--back-landmarks", &back]) else { return };
    let r = report(&dir);
    // Measured 0.95 with 60 steps (0.96 with the default 150).
    assert!(r["iou"][0].as_f64().unwrap() > 0.92 && r["iou"][1].as_f64().unwrap() > 0.92, "{}", r["iou"]);
    assert!(r["landmark_error_px"][0].as_f64().unwrap() < 8.0);
    common::assert_valid_pattern(&dir, "skirt");
}

#[test]
fn a_hoodie_with_hanging_sleeves_gets_a_pattern_that_sews() {
    // Long sleeves hang close to the body: the slit under them is narrow
    // (with the default steps this pair's pieces are stretched as a whole).
    let Some(dir) = fit_catalog_pair("hoodie", "zipup-00", "hoodie-pattern", &["--inpaint", "none"]) else { return };
    assert!(report(&dir)["pattern"]["local_stretch"].is_boolean());
    common::assert_valid_pattern(&dir, "hoodie");
}

#[test]
fn optimised_texture_lowers_the_photometric_error() {
    let base = tmp("texopt");
    let fit = |method: &str| {
        let dir = base.join(method);
        let out = run(&[
            "fit", "--example", "skirt", "--out", dir.to_str().unwrap(), "--steps", "20", "--texture-size", "128",
            "--texture-method", method, "--texture-steps", "30", "--quiet",
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let r = report(&dir);
        (0..2).map(|k| r["photometric_error"][k].as_f64().unwrap()).sum::<f64>()
    };
    let (baked, optimised) = (fit("bake"), fit("optimize"));
    assert!(optimised < baked, "optimised {optimised} vs baked {baked}");
}

#[test]
fn bad_fit_input_fails_cleanly() {
    let dir = tmp("badfit");
    let out_dir = dir.join("out");
    let o = out_dir.to_str().unwrap();
    let missing = dir.join("missing.jpg");
    let m = missing.to_str().unwrap();
    assert_fails_with(&run(&["fit", "--front", m, "--back", m, "--category", "tshirt", "--out", o]), &["missing.jpg", "no such file"]);
    let text = dir.join("notes.png");
    std::fs::write(&text, "not an image").unwrap();
    let t = text.to_str().unwrap();
    assert_fails_with(&run(&["fit", "--front", t, "--back", t, "--category", "tshirt", "--out", o]), &["notes.png", "not a readable image"]);
    assert_fails_with(&run(&["fit", "--example", "cape", "--out", o]), &["unknown category `cape`"]);
    // A folder is named as one, and a template's file error is said once.
    let d = dir.to_str().unwrap();
    assert_fails_with(&run(&["fit", "--front", d, "--back", d, "--category", "tshirt", "--out", o]), &["badfit", "is a folder, not an image file"]);
    let obj = dir.join("nope.obj");
    let lm = dir.join("nope.json");
    let template = run(&["fit", "--front", m, "--back", m, "--template", obj.to_str().unwrap(), "--template-landmarks", lm.to_str().unwrap(), "--out", o]);
    let err = String::from_utf8_lossy(&template.stderr);
    assert!(!template.status.success() && err.contains("nope.obj") && err.matches("no such file").count() == 1, "{err}");
    // An unknown choice is refused by the parser, which lists the known ones.
    let magic = run(&["fit", "--example", "tshirt", "--out", o, "--inpaint", "magic"]);
    let err = String::from_utf8_lossy(&magic.stderr);
    assert!(!magic.status.success() && err.contains("invalid value 'magic'") && err.contains("pix2pixhd, ns, none"), "{err}");
    let model = dir.join("nomodel.safetensors");
    assert_fails_with(&run(&["fit", "--example", "tshirt", "--out", o, "--model", model.to_str().unwrap()]), &["nomodel.safetensors", "cannot read"]);
    assert!(!out_dir.exists(), "a failed run leaves no output folder");
}

#[test]
fn out_of_range_conflicting_or_misspelt_options_are_refused() {
    let dir = tmp("ranges");
    let out_dir = dir.join("out");
    let o = out_dir.to_str().unwrap();
    assert_fails_with(&run(&["fit", "--example", "tshirt", "--out", o, "--steps", "99999999999"]), &["number of steps", "0..=20000"]);
    assert_fails_with(&run(&["fit", "--example", "tshirt", "--out", o, "--texture-size", "100000"]), &["texture size", "16..=4096"]);
    // The argument parser's refusals: exit status 2, the option and the range on the first line.
    let refused = |args: &[&str], needles: &[&str]| {
        let out = run(args);
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        let first = err.lines().next().unwrap_or_default();
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(needles.iter().all(|n| first.contains(n)), "{first}");
    };
    refused(&["render", "--template", "tshirt", "--texture", "t.png", "--size", "100000", "--out", o], &["--size", "16..=8192"]);
    refused(&["render", "--template", "tshirt", "--texture", "t.png", "--blendshape", "sleeve_lower=NaN", "--out", o], &["--blendshape", "-1..=1"]);
    refused(&["batch", "m.csv", "--out", o, "--jobs", "0"], &["--jobs", "1..=256"]);
    refused(&["bench", "raster", "--runs", "0"], &["--runs", "1..=1000"]);
    refused(&["bench", "auto", "--catalog", o, "--jpeg", "0"], &["--jpeg", "1..=100"]);
    assert_fails_with(&run(&["bench", "fit", "--catalog", o, "--shrink", "2"]), &["--shrink is 2", "0.2..=1"]);
    // Conflicting or misspelt inputs.
    let (obj, lm) = (dir.join("mine.obj"), dir.join("mine.json"));
    let (obj, lm) = (obj.to_str().unwrap(), lm.to_str().unwrap());
    let args = ["fit", "--front", "f.jpg", "--back", "b.jpg", "--category", "tshirt", "--template", obj, "--template-landmarks", lm, "--out", o];
    assert_fails_with(&run(&args), &["category `tshirt`", "mine.obj", "not both"]);
    assert_fails_with(&run(&["fit", "--example", "tshirt", "--out", o, "--inpaint", "ns", "--keep-light"]), &["--keep-light", "pix2pixhd"]);
    let manifest = dir.join("items.csv");
    std::fs::write(&manifest, "front,back,categroy\nf.jpg,b.jpg,tshirt\n").unwrap();
    assert_fails_with(&run(&["batch", manifest.to_str().unwrap(), "--out", o]), &["items.csv", "line 2", "unknown field `categroy`"]);
    assert!(!out_dir.exists(), "a refused run leaves no output folder");
}

#[cfg(unix)]
#[test]
fn an_unwritable_output_folder_is_refused_before_the_fit() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tmp("readonly");
    let out_dir = dir.join("out");
    std::fs::create_dir_all(&out_dir).unwrap();
    std::fs::set_permissions(&out_dir, std::fs::Permissions::from_mode(0o555)).unwrap();
    if std::fs::write(out_dir.join("probe"), b"").is_ok() {
        eprintln!("SKIPPED: this user writes into read-only folders (root)");
        return;
    }
    assert_fails_with(&run(&["fit", "--example", "tshirt", "--out", out_dir.to_str().unwrap()]), &["out", "cannot write here"]);
    std::fs::set_permissions(&out_dir, std::fs::Permissions::from_mode(0o755)).unwrap();
    assert_eq!(std::fs::read_dir(&out_dir).unwrap().count(), 0, "nothing was written");
}

#[test]
fn render_writes_a_catalog_style_pair() {
    let dir = tmp("render");
    let tex = dir.join("tex.png");
    image::RgbaImage::from_pixel(64, 64, image::Rgba([10, 200, 30, 255])).save(&tex).unwrap();
    let out_dir = dir.join("pair");
    let out = run(&[
        "render", "--template", "trousers", "--texture", tex.to_str().unwrap(), "--random-pose", "3", "--size", "128", "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for f in ["front.png", "back.png", "front_landmarks.json", "back_landmarks.json", "uv_mask.png", "cameras.json", "garment.obj", "texture.png"] {
        assert!(out_dir.join(f).is_file(), "missing {f}");
    }
    let front = image::open(out_dir.join("front.png")).unwrap().to_rgba8();
    assert_eq!(front.dimensions(), (128, 128));
    let covered = front.pixels().filter(|p| p[3] > 127).count();
    assert!(covered > 1000 && front.get_pixel(0, 0)[3] == 0, "garment centred, background transparent");
    let cams: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out_dir.join("cameras.json")).unwrap()).unwrap();
    let w = cams["blendshapes"]["legs_apart"].as_f64().unwrap();
    assert!((0.1..=1.0).contains(&w), "random pose weights in [0.1, 1]: {w}");
    assert_eq!(cams["seed"].as_u64(), Some(3));
    let lm: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out_dir.join("front_landmarks.json")).unwrap()).unwrap();
    assert!(lm["shapes"].as_array().unwrap().iter().any(|s| s["label"] == "cc"));
}

#[test]
fn fit_help_lists_the_choices_and_ends_with_examples() {
    let help = run(&["fit", "--help"]);
    assert!(help.status.success());
    let text = String::from_utf8_lossy(&help.stdout);
    for choice in ["pix2pixhd", "ns", "none", "regional", "adam", "uniform", "bake", "optimize"] {
        assert!(text.contains(choice), "`{choice}` missing from fit --help");
    }
    let last: Vec<&str> = text.trim_end().lines().rev().take(3).collect();
    assert!(last.iter().all(|l| l.trim_start().starts_with("cloth2tex fit ")), "{last:?}");
}

#[test]
fn a_side_by_side_image_is_cut_in_two_and_fitted() {
    let dir = tmp("pair");
    let rendered = common::rendered_pair(&dir, "tshirt", 256);
    // Front and back on one white ground, as a listing shows them (no alpha: segmented).
    let side = |name: &str| image::open(rendered.join(name)).unwrap().to_rgba8();
    let (front, back) = (side("front.png"), side("back.png"));
    // The photos at the given corners of a white `w` x `h` ground.
    let join = |name: &str, w: u32, h: u32, at: &[(&image::RgbaImage, u32, u32)]| {
        let mut both = image::RgbImage::from_pixel(w, h, image::Rgb([255; 3]));
        for &(photo, x0, y0) in at {
            for (x, y, p) in photo.enumerate_pixels() {
                let a = p[3] as f32 / 255.0;
                both.put_pixel(x0 + x, y0 + y, image::Rgb(std::array::from_fn(|c| (p[c] as f32 * a + 255.0 * (1.0 - a)).round() as u8)));
            }
        }
        both.save(dir.join(name)).unwrap();
        dir.join(name)
    };
    let joined = join("both.png", 512, 256, &[(&front, 0, 0), (&back, 256, 0)]);
    // The back above the front, for the batch below.
    join("stacked.png", 256, 512, &[(&back, 0, 0), (&front, 0, 256)]);
    let out_dir = dir.join("out");
    let o = out_dir.to_str().unwrap();
    let fit = run(&["fit", "--pair", joined.to_str().unwrap(), "--category", "tshirt", "--out", o, "--steps", "80", "--inpaint", "none", "--quiet"]);
    assert!(fit.status.success(), "{}", String::from_utf8_lossy(&fit.stderr));
    let r = report(&out_dir);
    let cut = r["warnings"][0].as_str().unwrap();
    assert!(cut.contains("side by side, cut at column") && cut.contains("the front is the left one"), "{cut}");
    // Each photo is its half, cropped around its garment.
    let photo = image::open(out_dir.join("front_photo.jpg")).unwrap();
    assert!(photo.width() <= 256 && photo.height() < 256, "{:?}", (photo.width(), photo.height()));
    // Measured 0.989 / 0.989 with 80 steps, as for the two photos given apart
    // (0.993 with the default 150; 0.861 with 40, before the schedule's wide blurs are undone).
    assert!(r["iou"][0].as_f64().unwrap() > 0.95 && r["iou"][1].as_f64().unwrap() > 0.95, "{}", r["iou"]);
    // A batch manifest names it as `pair`; the back above the front is cut across.
    std::fs::write(dir.join("items.jsonl"), r#"{"id": "stacked", "pair": "stacked.png", "back_left": true, "category": "tshirt", "steps": 20}"#).unwrap();
    let batch_dir = dir.join("batch");
    let batch = run(&["batch", dir.join("items.jsonl").to_str().unwrap(), "--out", batch_dir.to_str().unwrap(), "--inpaint", "none"]);
    assert!(batch.status.success(), "{}", String::from_utf8_lossy(&batch.stderr));
    let cut = report(&batch_dir.join("stacked"))["warnings"][0].as_str().unwrap().to_string();
    assert!(cut.contains("one above the other, cut at row") && cut.contains("the front is the bottom one"), "{cut}");
    // One garment alone is refused, with nothing written.
    let single = dir.join("single.png");
    front.save(&single).unwrap();
    let refused = dir.join("refused");
    assert_fails_with(
        &run(&["fit", "--pair", single.to_str().unwrap(), "--category", "tshirt", "--out", refused.to_str().unwrap(), "--quiet"]),
        &["single.png", "one garment found, not two side by side or one above the other"],
    );
    assert!(!refused.exists(), "a refused pair leaves no output folder");
    // Nor is a listing with a third view cut.
    let three = join("three.png", 768, 256, &[(&front, 0, 0), (&back, 256, 0), (&front, 512, 0)]);
    assert_fails_with(
        &run(&["fit", "--pair", three.to_str().unwrap(), "--category", "tshirt", "--out", refused.to_str().unwrap(), "--quiet"]),
        &["three.png", "a third garment was found beside the two"],
    );
    assert!(!refused.exists(), "a refused pair leaves no output folder");
}

/// `--category auto` on a photo with no garment is refused as a fit with a
/// category is: the photo is read before any template is scored.
#[test]
fn auto_category_refuses_a_photo_without_a_garment_as_a_category_does() {
    let dir = tmp("auto-blank");
    let blank = dir.join("blank.png");
    image::RgbImage::from_pixel(256, 256, image::Rgb([255, 255, 255])).save(&blank).unwrap();
    let b = blank.to_str().unwrap();
    let errors: Vec<String> = ["auto", "tshirt"]
        .iter()
        .map(|category| {
            let out = run(&["fit", "--front", b, "--back", b, "--category", category, "--out", dir.join(category).to_str().unwrap(), "--quiet"]);
            assert_fails_with(&out, &["blank.png"]);
            assert!(!dir.join(category).exists(), "no folder is left");
            String::from_utf8_lossy(&out.stderr).into_owned()
        })
        .collect();
    assert_eq!(errors[0], errors[1]);
}
