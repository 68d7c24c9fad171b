//! `cloth2tex templates ...` end to end.

mod common;

use common::{assert_fails_with, run, shared, tmp};

#[test]
fn list_prints_a_table_and_json() {
    let out = run(&["templates", "list", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = rows.as_array().unwrap();
    assert!(rows.len() >= 12);
    for r in rows {
        for key in ["name", "vertices", "faces", "nodes", "landmarks", "blendshapes"] {
            assert!(r.get(key).is_some(), "missing {key} in {r}");
        }
        let v = r["vertices"].as_u64().unwrap();
        assert!((6000..=10000).contains(&v));
        assert_eq!(r["nodes"].as_u64().unwrap(), v / 20);
    }
    let table = run(&["templates", "list"]);
    let text = String::from_utf8_lossy(&table.stdout);
    assert!(text.lines().next().unwrap().contains("blendshapes"));
    assert!(text.contains("hoodie") && text.contains("trousers"));
}

#[test]
fn export_obj_writes_mesh_pictures_and_landmarks() {
    let dir = tmp("export-obj").join("tshirt");
    let out = run(&["templates", "export", "tshirt", "--out", dir.to_str().unwrap(), "--vertices", "4000"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for f in ["garment.obj", "garment.mtl", "texture.png", "landmarks.json", "uv_layout.png", "preview.png"] {
        assert!(dir.join(f).is_file(), "missing {f}");
    }
    let (models, _) = tobj::load_obj(dir.join("garment.obj"), &tobj::GPU_LOAD_OPTIONS).unwrap();
    let n = models[0].mesh.positions.len() / 3;
    assert!(n > 3800, "tobj reads {n} vertices");
    let preview = image::open(dir.join("preview.png")).unwrap();
    assert_eq!(preview.width(), 2 * preview.height(), "front and back side by side");
    // The preview shows a garment: some pixels are not background.
    let drawn = preview.to_rgba8().pixels().filter(|p| p.0 != [255, 255, 255, 255]).count();
    assert!(drawn > 10_000);
    // No staging folder is left behind.
    let leftovers: Vec<_> = std::fs::read_dir(dir.parent().unwrap())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("partial"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn export_glb_has_morph_targets() {
    let dir = tmp("export-glb");
    let out = run(&["templates", "export", "shorts", "--out", dir.to_str().unwrap(), "--format", "glb"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (doc, _, images) = gltf::import(dir.join("garment.glb")).unwrap();
    let prim = doc.meshes().next().unwrap().primitives().next().unwrap();
    assert_eq!(prim.morph_targets().count(), 2);
    assert_eq!(images.len(), 1);
    common::assert_valid_gltf(&dir.join("garment.glb"));
}

#[test]
fn bad_input_fails_with_one_clear_line() {
    let dir = tmp("bad");
    assert_fails_with(&run(&["templates", "export", "cape", "--out", dir.to_str().unwrap()]), &["unknown category `cape`"]);
    // A file where the output folder should be.
    let file = dir.join("afile");
    std::fs::write(&file, "x").unwrap();
    assert_fails_with(&run(&["templates", "export", "skirt", "--out", file.to_str().unwrap()]), &["afile", "not a folder"]);
    // An output folder inside a file cannot be created.
    let inside = file.join("out");
    assert_fails_with(&run(&["templates", "export", "skirt", "--out", inside.to_str().unwrap()]), &["afile"]);
    let broken = dir.join("broken.obj");
    std::fs::write(&broken, "v 0 0 0\nf 1 2 3\n").unwrap();
    let lm = dir.join("lm.json");
    std::fs::write(&lm, r#"{"front": {}, "back": {}}"#).unwrap();
    let out = run(&["templates", "export", "--obj", broken.to_str().unwrap(), "--landmarks", lm.to_str().unwrap(), "--out", dir.join("o").to_str().unwrap()]);
    assert_fails_with(&out, &["broken.obj"]);
    assert!(!dir.join("o").exists(), "nothing half-written");
}

#[test]
fn foreign_template_exports_with_suggested_landmarks() {
    let Some(shared) = shared() else { return };
    let obj = shared.join("templates-foreign/tshirt_artist.obj");
    let dir = tmp("foreign");
    let lm = dir.join("landmarks.json");
    let out = run(&["templates", "suggest-landmarks", "--obj", obj.to_str().unwrap(), "--like", "tshirt", "--out", lm.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let parsed: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&lm).unwrap()).unwrap();
    assert!(parsed["front"]["lso"].is_u64() && parsed["back"]["rso"].is_u64());
    let out_dir = dir.join("export");
    let out = run(&["templates", "export", "--obj", obj.to_str().unwrap(), "--landmarks", lm.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("8523 vertices"));
    // A landmark naming a vertex that does not exist.
    std::fs::write(&lm, r#"{"front": {"lso": 9000000}, "back": {}}"#).unwrap();
    let out = run(&["templates", "export", "--obj", obj.to_str().unwrap(), "--landmarks", lm.to_str().unwrap(), "--out", dir.join("x").to_str().unwrap()]);
    assert_fails_with(&out, &["landmarks.json", "9000000"]);
}

#[test]
fn bench_templates_prints_figures() {
    let out = run(&["bench", "templates", "--runs", "1", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["total_ms"].as_f64().unwrap() > 0.0);
    assert!(v["templates"]["hoodie_ms"].as_f64().is_some());
}

#[test]
fn bench_raster_prints_the_four_figures() {
    let out = run(&["bench", "raster", "--runs", "1", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["soft_silhouette_256_fwd_bwd_ms", "soft_silhouette_512_fwd_bwd_ms", "raster_texture_512_fwd_bwd_ms", "render_512_ms"] {
        assert!(v[key].as_f64().is_some_and(|ms| ms > 0.0), "missing {key} in {v}");
    }
}

#[test]
fn landmarks_picture_and_labelme_file_cover_every_label() {
    let dir = tmp("landmarks");
    let (png, json) = (dir.join("polo.png"), dir.join("polo.json"));
    let out = run(&["templates", "landmarks", "polo", "--out", png.to_str().unwrap(), "--labelme", json.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let picture = image::open(&png).unwrap();
    assert_eq!((picture.width(), picture.height()), (1024, 512), "front and back side by side");
    // The labelme file is one the fit reads back: the polo's front labels, placket included.
    let mut warnings = Vec::new();
    let labels = cloth2tex_fit::read_labelme(&json, 512, 512, &mut |w| warnings.push(w)).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    for l in ["lso", "rso", "lmn", "rln", "lh", "rh"] {
        assert!(labels.contains_key(l), "{l} missing from {labels:?}");
    }
    // Image left is image left: `lso` sits left of `rso` on the front.
    assert!(labels["lso"].x < labels["rso"].x);
    assert_fails_with(&run(&["templates", "landmarks", "kilt", "--out", png.to_str().unwrap()]), &["kilt"]);
}

#[test]
fn bench_inpaint_real_scores_each_method_on_a_catalog_pair_and_draws_the_grid() {
    let dir = tmp("inpaint-real");
    let tex = dir.join("tex.png");
    image::RgbaImage::from_fn(64, 64, |x, y| image::Rgba([if (x / 8 + y / 8) % 2 == 0 { 200 } else { 60 }, 90, 140, 255])).save(&tex).unwrap();
    let render = dir.join("render");
    let out = run(&["render", "--template", "skirt", "--texture", tex.to_str().unwrap(), "--size", "128", "--studio", "4", "--out", render.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // A catalog pair as the catalog folders hold them: JPEG photos, mask files, labelme landmarks.
    let pair = dir.join("catalog/skirt/p-00");
    std::fs::create_dir_all(&pair).unwrap();
    for side in ["front", "back"] {
        let rgba = image::open(render.join(format!("{side}.png"))).unwrap().to_rgba8();
        let photo = image::RgbImage::from_fn(128, 128, |x, y| {
            let p = rgba.get_pixel(x, y);
            let a = p[3] as u32;
            image::Rgb(std::array::from_fn(|c| ((p[c] as u32 * a + 255 * (255 - a)) / 255) as u8))
        });
        photo.save(pair.join(format!("{side}.jpg"))).unwrap();
        image::GrayImage::from_fn(128, 128, |x, y| image::Luma([if rgba.get_pixel(x, y)[3] > 127 { 255 } else { 0 }])).save(pair.join(format!("{side}_mask.png"))).unwrap();
        std::fs::copy(render.join(format!("{side}_landmarks.json")), pair.join(format!("{side}_landmarks.json"))).unwrap();
    }
    let grids = dir.join("grids");
    let out = run(&["bench", "inpaint-real", "--catalog", dir.join("catalog").to_str().unwrap(), "--out", grids.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let pairs = v["pairs"].as_array().unwrap();
    assert_eq!(pairs.len(), 1);
    let psnr = pairs[0]["psnr"].as_array().unwrap();
    let names: Vec<&str> = psnr.iter().map(|m| m[0].as_str().unwrap()).collect();
    assert_eq!(&names[..2], ["none", "ns"]);
    assert!(names[2].starts_with("pix2pixhd"), "{names:?}");
    // Every method re-renders the photo closely, none exactly (JPEG, edges).
    for m in psnr {
        let db = m[1].as_f64().unwrap();
        assert!((12.0..60.0).contains(&db), "{m}");
    }
    for f in ["grid.jpg", "grid_skirt_p-00.png"] {
        let img = image::open(grids.join(f)).unwrap();
        assert!(img.width() > 4 * 160 && img.height() > 100, "{f}: {:?}", (img.width(), img.height()));
    }
}
