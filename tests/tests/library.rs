//! The library entry point (`cloth2tex`): its example, and photo formats.

mod common;

use common::{assert_valid_gltf, rendered_pair, tmp};

#[test]
fn the_fit_pair_example_writes_a_garment() {
    let dir = tmp("example-fit-pair");
    let pair = rendered_pair(&dir, "skirt", 128);
    let out = dir.join("out");
    let p = |n: &str| pair.join(n).to_str().unwrap().to_string();
    let run = std::process::Command::new(common::example("fit_pair"))
        .args([p("front.png"), p("back.png"), "skirt".into(), out.to_str().unwrap().into(), "10".into()])
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert!(String::from_utf8_lossy(&run.stdout).contains("silhouette IoU"));
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["inpainting"]["method"], "pix2pixhd", "the embedded model is the default");
    assert!(report["iou"][0].as_f64().unwrap() > 0.8, "{}", report["iou"]);
    assert_valid_gltf(&out.join("garment.glb"));
    // A wrong call says how to call it.
    let bad = std::process::Command::new(common::example("fit_pair")).arg("x").output().unwrap();
    assert!(!bad.status.success() && String::from_utf8_lossy(&bad.stderr).contains("usage"));
}

#[test]
fn a_webp_pair_fits_like_its_png() {
    let dir = tmp("webp");
    let pair = rendered_pair(&dir, "skirt", 128);
    // The image crate writes lossless WebP: the same pixels as the PNGs.
    for side in ["front", "back"] {
        let img = image::open(pair.join(format!("{side}.png"))).unwrap().to_rgba8();
        img.save(pair.join(format!("{side}.webp"))).unwrap();
        let mask = image::GrayImage::from_fn(img.width(), img.height(), |x, y| image::Luma([if img.get_pixel(x, y)[3] > 127 { 255 } else { 0 }]));
        image::DynamicImage::ImageLuma8(mask).to_rgba8().save(pair.join(format!("{side}_mask.webp"))).unwrap();
    }
    let fit = |ext: &str, mask: bool| {
        let out = dir.join(format!("out-{ext}-{mask}"));
        let p = |n: String| pair.join(n).to_str().unwrap().to_string();
        let mut args = vec!["fit".to_string(), "--category".into(), "skirt".into(), "--steps".into(), "10".into(), "--texture-size".into(), "64".into()];
        args.extend(["--inpaint".into(), "none".into(), "--quiet".into(), "--out".into(), out.to_str().unwrap().into()]);
        for side in ["front", "back"] {
            args.extend([format!("--{side}"), p(format!("{side}.{ext}")), format!("--{side}-landmarks"), p(format!("{side}_landmarks.json"))]);
            if mask {
                args.extend([format!("--{side}-mask"), p(format!("{side}_mask.webp"))]);
            }
        }
        let o = std::process::Command::new(common::binary()).args(&args).output().unwrap();
        assert!(o.status.success(), "{ext}: {}", String::from_utf8_lossy(&o.stderr));
        std::fs::read(out.join("garment.obj")).unwrap()
    };
    let png = fit("png", false);
    assert_eq!(fit("webp", false), png, "a WebP pair fits exactly as its PNG");
    assert_eq!(fit("webp", true), png, "WebP masks read as the alpha they came from");
}
