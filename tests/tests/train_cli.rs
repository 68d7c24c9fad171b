//! `cargo run -p train`: a tiny run on a hand-made set (log, model,
//! sample grids, resume, determinism), and bad input.

mod common;

use std::path::Path;
use std::process::Command;
use std::sync::OnceLock;

use common::{assert_fails_with, tmp};
use image::{GrayImage, Luma, Rgb, RgbImage, Rgba, RgbaImage};

fn train_binary() -> &'static Path {
    static BIN: OnceLock<std::path::PathBuf> = OnceLock::new();
    BIN.get_or_init(|| common::build("train"))
}

/// A set of `n` 32x32 samples laid out as `cargo xtask gen-data` writes them:
/// stripes with a square hole that Phase I "missed".
fn write_set(root: &Path, n: usize) {
    let mut manifest = String::new();
    for k in 0..n {
        let id = format!("stripes-train-{k:05}");
        let dir = root.join("stripes").join(&id);
        std::fs::create_dir_all(&dir).unwrap();
        let panels = GrayImage::from_fn(32, 32, |x, y| Luma([if (2..30).contains(&x) && (2..30).contains(&y) { 255 } else { 0 }]));
        let hole = |x: u32, y: u32| (10 + k as u32..16 + k as u32).contains(&x) && (12..18).contains(&y);
        let observed = GrayImage::from_fn(32, 32, |x, y| Luma([if panels.get_pixel(x, y)[0] > 0 && !hole(x, y) { 255 } else { 0 }]));
        let fine = RgbaImage::from_fn(32, 32, |x, y| if (x + y + k as u32) / 4 % 2 == 0 { Rgba([230, 60, 40, 255]) } else { Rgba([30, 60, 200, 255]) });
        let mut coarse = fine.clone();
        for (x, y, p) in coarse.enumerate_pixels_mut() {
            if observed.get_pixel(x, y)[0] == 0 {
                *p = Rgba([0, 0, 0, if panels.get_pixel(x, y)[0] > 0 { 255 } else { 0 }]);
            }
        }
        fine.save(dir.join("fine.png")).unwrap();
        coarse.save(dir.join("coarse.png")).unwrap();
        observed.save(dir.join("observed_mask.png")).unwrap();
        panels.save(dir.join("uv_mask.png")).unwrap();
        RgbImage::from_fn(32, 32, |x, _| Rgb([(x * 8) as u8, 128, 220])).save(dir.join("normals.png")).unwrap();
        manifest += &format!("{{\"id\":\"{id}\",\"category\":\"stripes\",\"dir\":\"stripes/{id}\",\"status\":\"done\"}}\n");
    }
    std::fs::write(root.join("manifest.jsonl"), manifest).unwrap();
}

fn train(data: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let small = ["--channels", "4", "--downsamplings", "2", "--blocks", "1", "--d-channels", "4", "--seed", "3"];
    Command::new(train_binary()).arg("--data").arg(data).arg("--out").arg(out).args(small).args(extra).output().expect("run train")
}

fn log_rows(out: &Path) -> Vec<String> {
    std::fs::read_to_string(out.join("log.csv")).unwrap().lines().map(str::to_string).collect()
}

#[test]
fn tiny_run_writes_model_log_grids_and_resumes() {
    let root = tmp("train");
    write_set(&root.join("data"), 6);
    let run = root.join("run");
    let out = train(&root.join("data"), &run, &["--epochs", "2", "--decay-epochs", "2"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("5 training and 1 validation samples"), "a tenth held out: {stdout}");
    let rows = log_rows(&run);
    assert_eq!(rows.len(), 3, "header and one row per epoch: {rows:?}");
    assert!(rows[0].starts_with("epoch,lr,loss_d") && rows[0].ends_with("whole_ssim,whole_psnr,loss_ssim"), "{}", rows[0]);
    let whole: f64 = rows[1].rsplit(',').nth(2).unwrap().parse().unwrap();
    assert!((0.0..=1.0).contains(&whole), "the whole-texture blend's SSIM every epoch: {}", rows[1]);
    let second: Vec<&str> = rows[2].split(',').collect();
    assert_eq!(second[1].parse::<f64>().unwrap(), 1e-4, "linear decay over the last two epochs: half the rate in the last");
    for f in ["model.safetensors", "samples/epoch_001.png", "samples/epoch_002.png", "checkpoint/state.json", "checkpoint/optim_generator.bin"] {
        assert!(run.join(f).is_file(), "{f} missing");
    }
    let model = std::fs::read(run.join("model.safetensors")).unwrap();
    assert!(String::from_utf8_lossy(&model).contains("\"generator\""), "the shape travels in the metadata");

    // Resume: one more epoch appends one row.
    let out = train(&root.join("data"), &run, &["--epochs", "3", "--decay-epochs", "1", "--resume"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("resuming after epoch 2"));
    assert_eq!(log_rows(&run).len(), 4);

    // Band selection on a validation set only: the training set is not read.
    let picked = root.join("picked");
    let mut args = vec!["--val".to_string(), root.join("data").display().to_string(), "--select-band".into()];
    args.push(run.join("model.safetensors").display().to_string());
    let out = train(&root.join("absent"), &picked, &args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("0 training and 6 validation samples"));
    let meta = String::from_utf8_lossy(&std::fs::read(picked.join("model.safetensors")).unwrap()).to_string();
    assert!(meta.contains("\"band\"") && meta.contains("\"resolution\":\"32\""), "band and training size in the metadata");

    // Same seed, same first epoch.
    let again = root.join("again");
    let out = train(&root.join("data"), &again, &["--epochs", "2", "--decay-epochs", "2"]);
    assert!(out.status.success());
    let cols = |r: &str| r.split(',').take(10).map(str::to_string).collect::<Vec<_>>();
    assert_eq!(cols(&log_rows(&again)[1]), cols(&rows[1]), "losses and validation scores repeat with the seed");

    // --resolution trains on the samples scaled down, and says so in the model.
    let small = root.join("small");
    let out = train(&root.join("data"), &small, &["--epochs", "1", "--decay-epochs", "1", "--resolution", "16"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let meta = String::from_utf8_lossy(&std::fs::read(small.join("model.safetensors")).unwrap()).to_string();
    assert!(meta.contains("\"resolution\":\"16\""), "trained at 16");
    let grid = image::open(small.join("samples/epoch_001.png")).unwrap();
    assert_eq!(grid.width(), 3 * 16 + 16, "the grid shows 16-texel samples (coarse | completed | truth)");

    assert_eq!(rows[1].rsplit(',').next(), Some("0.0"), "no SSIM term without --ssim: {}", rows[1]);

    // L1 and SSIM alone run no discriminator; --no-normals makes a six-channel generator.
    let plain = root.join("plain");
    let out = train(&root.join("data"), &plain, &["--epochs", "1", "--decay-epochs", "1", "--adversarial", "0", "--ssim", "1", "--no-normals"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let row = cols(&log_rows(&plain)[1]);
    assert_eq!((row[2].as_str(), row[3].as_str(), row[4].as_str()), ("0.0", "0.0", "0.0"), "no adversarial terms: {row:?}");
    assert!(row[5].parse::<f64>().unwrap() > 0.0, "an L1 term: {row:?}");
    let ssim_term: f64 = log_rows(&plain)[1].rsplit(',').next().unwrap().parse().unwrap();
    assert!(ssim_term > 0.0 && ssim_term <= 2.0, "one minus the training SSIM, logged: {ssim_term}");
    let meta = String::from_utf8_lossy(&std::fs::read(plain.join("model.safetensors")).unwrap()).to_string();
    assert!(meta.contains("\\\"normals\\\":false") && String::from_utf8_lossy(&std::fs::read(small.join("model.safetensors")).unwrap()).contains("\\\"normals\\\":true"), "{meta:.300}");
    std::fs::remove_dir_all(&root).ok();
}

#[test]
fn missing_set_is_a_one_line_error() {
    let root = tmp("train-bad");
    let out = train(&root.join("nothing"), &root.join("run"), &[]);
    assert_fails_with(&out, &["manifest.jsonl", "cannot read"]);
    // Numbers out of range are refused before the set is read.
    let bare = |extra: &[&str]| Command::new(train_binary()).arg("--data").arg(root.join("nothing")).arg("--out").arg(root.join("run")).args(extra).output().unwrap();
    assert_fails_with(&bare(&["--channels", "1000"]), &["generator shape", "channels 1000"]);
    assert_fails_with(&bare(&["--lr", "NaN"]), &["--lr"]);
    std::fs::remove_dir_all(&root).ok();
}
