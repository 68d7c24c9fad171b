//! Seeded mutation fuzzing of the loaders that take outside bytes: photos
//! and masks, labelme JSON, OBJ templates and their landmark JSON, batch
//! manifests, inpainting model files. Every mutated file must give a result or an error, never a
//! panic. Each loader prints how many cases ran.

mod common;

use std::path::{Path, PathBuf};

use cloth2tex_mesh::spec::SplitMix64;
use image::{Rgb, RgbImage, Rgba, RgbaImage};

/// Cases per loader.
const CASES: usize = 200;

/// `n` mutations of `bytes` drawn from `seed`: bit flips, overwritten bytes,
/// truncations, inserted and repeated spans, one to four of them per case.
fn mutations(bytes: &[u8], seed: u64, n: usize) -> Vec<Vec<u8>> {
    let mut rng = SplitMix64(seed);
    let mut below = |k: usize| (rng.next_f32() * k as f32) as usize % k.max(1);
    (0..n)
        .map(|_| {
            let mut b = bytes.to_vec();
            for _ in 0..1 + below(4) {
                let at = below(b.len());
                match below(5) {
                    0 if !b.is_empty() => b[at] ^= 1 << below(8),
                    1 if !b.is_empty() => b[at] = [0, 0xFF, b'"', b'-', b'9'][below(5)],
                    2 => b.truncate(at),
                    3 => {
                        let junk: Vec<u8> = (0..1 + below(16)).map(|_| below(256) as u8).collect();
                        b.splice(at..at, junk);
                    }
                    _ => {
                        let end = (at + 1 + below(64)).min(b.len());
                        let span = b[at..end].to_vec();
                        b.splice(at..at, span);
                    }
                }
            }
            b
        })
        .collect()
}

/// Writes each mutation of `bytes` to `dir/name` and runs `load` on it,
/// catching panics; asserts there were none.
fn no_panics(dir: &Path, name: &str, bytes: &[u8], seed: u64, load: impl Fn(&Path)) {
    let path = dir.join(name);
    let mut panics = Vec::new();
    for (i, case) in mutations(bytes, seed, CASES).iter().enumerate() {
        std::fs::write(&path, case).unwrap();
        if std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| load(&path))).is_err() {
            let kept = dir.join(format!("panic-{i}-{name}"));
            std::fs::copy(&path, &kept).unwrap();
            panics.push(kept);
        }
    }
    eprintln!("fuzz {name}: {CASES} cases, {} panics", panics.len());
    assert!(panics.is_empty(), "{name}: panics on {panics:?}");
}

fn encoded(img: &image::DynamicImage, format: image::ImageFormat) -> Vec<u8> {
    let mut out = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut out), format).unwrap();
    out
}

#[test]
fn image_and_landmark_loaders_never_panic() {
    use cloth2tex_fit::{read_labelme, View};
    let dir = common::tmp("fuzz-images");
    let photo = RgbImage::from_fn(64, 64, |x, y| if (16..48).contains(&x) && (12..52).contains(&y) { Rgb([30, 60, 200]) } else { Rgb([250; 3]) });
    let cutout = RgbaImage::from_fn(64, 64, |x, y| Rgba([30, 60, 200, if (16..48).contains(&x) && (12..52).contains(&y) { 255 } else { 0 }]));
    let load = |p: &Path| drop(View::load(p, None, None, &mut |_| {}));
    no_panics(&dir, "photo.jpg", &encoded(&photo.clone().into(), image::ImageFormat::Jpeg), 1, load);
    no_panics(&dir, "cutout.png", &encoded(&cutout.into(), image::ImageFormat::Png), 2, load);
    let good: PathBuf = dir.join("good.png");
    photo.save(&good).unwrap();
    let mask = image::GrayImage::from_fn(64, 64, |x, y| image::Luma([if (16..48).contains(&x) && (12..52).contains(&y) { 255 } else { 0 }]));
    no_panics(&dir, "mask.png", &encoded(&mask.into(), image::ImageFormat::Png), 3, |p| drop(View::load(&good, Some(p), None, &mut |_| {})));
    let labelme = r#"{"version": "4.6.0", "shapes": [{"label": "lso", "points": [[20.5, 14.0]], "shape_type": "point"}, {"label": "rso", "points": [[44, 14]]}], "imageHeight": 64, "imageWidth": 64}"#;
    no_panics(&dir, "landmarks.json", labelme.as_bytes(), 4, |p| drop(read_labelme(p, 64, 64, &mut |_| {})));
}

#[test]
fn template_loaders_never_panic() {
    use cloth2tex_mesh::landmarks::Landmarks;
    let dir = common::tmp("fuzz-templates");
    let obj = "# a quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0.1\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n";
    no_panics(&dir, "garment.obj", obj.as_bytes(), 5, |p| drop(cloth2tex_mesh::io::obj::read(p)));
    let landmarks = r#"{"front": {"lso": 0, "rso": 1}, "back": {"lso": 2}}"#;
    no_panics(&dir, "template_landmarks.json", landmarks.as_bytes(), 6, |p| drop(Landmarks::load(p, 4)));
}

#[test]
fn manifests_never_panic_the_batch() {
    let dir = common::tmp("fuzz-manifests");
    let out = dir.join("out");
    // The binary's exit status 101 is a panic; the photos do not exist, so
    // every item that parses fails fast.
    let batch = |p: &Path| {
        let o = common::run(&["batch", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.code() != Some(101) && !err.contains("panicked"), "{err}");
    };
    let csv = "id,front,back,category,steps,texture_size\na,a/f.jpg,a/b.jpg,tshirt,10,64\nb,b/f.jpg,b/b.jpg,skirt,,\n";
    let jsonl = "{\"id\": \"a\", \"front\": \"f.jpg\", \"back\": \"b.jpg\", \"category\": \"tshirt\", \"steps\": 10}\n{\"front\": \"g.jpg\", \"back\": \"h.jpg\", \"category\": \"skirt\"}\n";
    no_panics(&dir, "items.csv", csv.as_bytes(), 7, batch);
    no_panics(&dir, "items.jsonl", jsonl.as_bytes(), 8, batch);
}

#[test]
fn model_files_never_panic() {
    use cloth2tex_inpaint::network::generator::{Generator, GeneratorConfig};
    use cloth2tex_inpaint::Pix2PixHd;
    let dir = common::tmp("fuzz-models");
    let (config, device) = (GeneratorConfig { channels: 4, downsamplings: 2, blocks: 1, normals: true }, burn::tensor::Device::flex());
    let path = dir.join("small.safetensors");
    Pix2PixHd::new(Generator::new(&config, &device), config, 2, 64, device).save(&path).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    // The header (its length, then JSON with the metadata and the tensors'
    // shapes and offsets) is where a model file says what to allocate.
    let header = 8 + u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize;
    let cases: Vec<u8> = bytes[..header].to_vec();
    let tail = bytes[header..].to_vec();
    no_panics(&dir, "model.safetensors", &cases, 9, |p| {
        let mut b = std::fs::read(p).unwrap();
        b.extend_from_slice(&tail);
        std::fs::write(p, b).unwrap();
        drop(Pix2PixHd::load(p));
    });
}
