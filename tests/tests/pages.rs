//! The HTML pages (`report.html` per garment, `index.html` per batch),
//! opened in headless Chromium where it is installed.

mod common;

use common::{check_page, coloured_share, node_modules, run, tmp};

#[test]
fn a_garment_page_shows_photos_texture_provenance_and_a_turntable() {
    // A folder name that needs escaping in links.
    let dir = tmp("page").join("my \"shirt\" é");
    let o = dir.to_str().unwrap();
    let out = run(&["fit", "--example", "tshirt", "--out", o, "--steps", "20", "--texture-size", "128", "--quiet"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let page = std::fs::read_to_string(dir.join("report.html")).unwrap();
    for part in ["front_photo.jpg", "provenance.png", "turntable.gif", "overlay.png", "silhouette IoU", "pix2pixhd", "cloth2tex fit --example tshirt"] {
        assert!(page.contains(part), "report.html lacks {part}");
    }
    let frames = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(std::fs::File::open(dir.join("turntable.gif")).unwrap())).unwrap();
    let frames = image::AnimationDecoder::into_frames(frames).collect_frames().unwrap();
    assert_eq!(frames.len(), 16, "a turn of 16 views");
    // The front and the side view differ: it turns.
    assert_ne!(frames[0].buffer(), frames[4].buffer());
    let Some((_, turntable)) = check_page(&dir.join("report.html"), "img[alt=turntable]") else { return };
    // The example's patterned garment shows in the turntable on the page. The
    // screenshot catches whichever view is showing: measured 5% coloured
    // pixels edge-on, 35% from the front; a blank region has none.
    assert!(coloured_share(&turntable) > 0.03, "turntable region {:.3} coloured", coloured_share(&turntable));
}

#[test]
fn with_model_viewer_the_page_draws_the_garment_in_3d() {
    let Some(js) = node_modules().map(|m| m.join("@google/model-viewer/dist/model-viewer.min.js")).filter(|p| p.is_file()) else {
        eprintln!("SKIPPED: @google/model-viewer not installed (npm install @google/model-viewer)");
        return;
    };
    let dir = tmp("viewer").join("out");
    let o = dir.to_str().unwrap();
    let out = run(&["fit", "--example", "tshirt", "--out", o, "--steps", "10", "--texture-size", "128", "--quiet", "--viewer-js", js.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let Some((found, view)) = check_page(&dir.join("report.html"), "model-viewer") else { return };
    assert_eq!(found["viewer"], true, "model-viewer loaded garment.glb");
    assert!(coloured_share(&view) > 0.05, "the 3D view is {:.3} coloured", coloured_share(&view));
}

#[test]
fn a_batch_gallery_lists_failures_first_and_links_every_item() {
    let dir = tmp("gallery");
    let pair = common::rendered_pair(&dir, "skirt", 128);
    let manifest = dir.join("items.jsonl");
    let good = r#"{"id": "good one", "front": "pair/front.png", "back": "pair/back.png", "category": "skirt", "steps": 5, "texture_size": 64}"#;
    let bad = r#"{"id": "bad <one>", "front": "pair/nope.png", "back": "pair/back.png", "category": "skirt"}"#;
    std::fs::write(&manifest, [good, bad].join("\n")).unwrap();
    assert!(pair.join("front.png").is_file());
    let out_dir = dir.join("out");
    let o = out_dir.to_str().unwrap();
    let first = run(&["batch", manifest.to_str().unwrap(), "--out", o, "--inpaint", "ns"]);
    assert!(!first.status.success(), "one item fails");
    let page = std::fs::read_to_string(out_dir.join("index.html")).unwrap();
    let (failed, done) = (page.find("bad &lt;one&gt;").expect("the failed item, escaped"), page.find("good%20one/report.html").expect("a link to the item"));
    assert!(failed < done, "failed items first");
    assert!(page.contains("nope.png"), "the error is shown");
    // A later run with only the good item keeps the failure of the earlier one on the page.
    std::fs::write(&manifest, good).unwrap();
    assert!(run(&["batch", manifest.to_str().unwrap(), "--out", o]).status.success());
    assert!(std::fs::read_to_string(out_dir.join("index.html")).unwrap().contains("bad &lt;one&gt;"));
    let Some((_, thumb)) = check_page(&out_dir.join("index.html"), "img[alt=\"overlay_thumb.jpg\"]") else { return };
    assert!(thumb.width() > 100, "the thumbnail shows");
    check_page(&out_dir.join("good one/report.html"), "img[alt=turntable]");
}
