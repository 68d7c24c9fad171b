//! Hostile photos and masks: each is refused with a message naming the
//! file and the problem, or read as it displays, never silently wrong.

use std::path::Path;

use cloth2tex_fit::{jpeg_is_whole, View};
use cloth2tex_test_support::tmp;
use image::{GrayImage, Luma, Rgb, RgbImage};

/// A blue garment-like block on white, `w` x `h`.
fn photo(w: u32, h: u32) -> RgbImage {
    RgbImage::from_fn(w, h, |x, y| if (w / 4..3 * w / 4).contains(&x) && (h / 5..4 * h / 5).contains(&y) { Rgb([30, 60, 200]) } else { Rgb([250; 3]) })
}

fn jpeg(img: &RgbImage) -> Vec<u8> {
    let mut out = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut out), image::ImageFormat::Jpeg).unwrap();
    out
}

fn load_error(path: &Path, mask: Option<&Path>) -> String {
    View::load(path, mask, None, &mut |_| {}).unwrap_err().to_string()
}

#[test]
fn a_truncated_jpeg_is_refused_and_a_whole_one_read() {
    let d = tmp("truncated");
    let bytes = jpeg(&photo(96, 96));
    assert!(jpeg_is_whole(&bytes));
    let whole = d.join("whole.jpg");
    std::fs::write(&whole, &bytes).unwrap();
    assert_eq!(View::load(&whole, None, None, &mut |_| {}).unwrap().image.dimensions(), (96, 96));
    let cut = d.join("cut.jpg");
    std::fs::write(&cut, &bytes[..bytes.len() * 6 / 10]).unwrap();
    let e = load_error(&cut, None);
    assert!(e.contains("cut.jpg") && e.contains("truncated"), "{e}");
}

#[test]
fn photos_too_small_or_too_large_and_specks_are_refused() {
    let d = tmp("sizes");
    let tiny = d.join("tiny.png");
    photo(3, 3).save(&tiny).unwrap();
    let e = load_error(&tiny, None);
    assert!(e.contains("tiny.png") && e.contains("3x3") && e.contains("at least 32x32"), "{e}");
    // A JPEG whose header claims 6000 x 6000 (36 megapixels): refused before decoding.
    let mut big = jpeg(&photo(16, 16));
    let sof = big.windows(2).position(|m| m == [0xFF, 0xC0]).expect("baseline JPEG");
    big[sof + 5..sof + 9].copy_from_slice(&[0x17, 0x70, 0x17, 0x70]);
    let huge = d.join("huge.jpg");
    std::fs::write(&huge, &big).unwrap();
    let e = load_error(&huge, None);
    assert!(e.contains("huge.jpg") && e.contains("6000x6000") && e.contains("16 megapixels"), "{e}");
    // A one-pixel mask.
    let (p, m) = (d.join("p.png"), d.join("m.png"));
    photo(64, 64).save(&p).unwrap();
    GrayImage::from_fn(64, 64, |x, y| Luma([if (x, y) == (30, 30) { 255 } else { 0 }])).save(&m).unwrap();
    let e = load_error(&p, Some(&m));
    assert!(e.contains("m.png") && e.contains("only 1 pixels"), "{e}");
}

#[test]
fn an_exif_orientation_is_applied_and_said() {
    let d = tmp("exif");
    let bytes = jpeg(&photo(80, 48));
    // An APP1 Exif segment (big-endian TIFF) with one entry: Orientation
    // (0x0112, SHORT) = 6, "rotate 90 clockwise to display".
    let tiff: &[u8] = &[b'M', b'M', 0, 42, 0, 0, 0, 8, 0, 1, 0x01, 0x12, 0, 3, 0, 0, 0, 1, 0, 6, 0, 0, 0, 0, 0, 0];
    let mut app1 = vec![0xFF, 0xE1];
    let len = (2 + 6 + tiff.len()) as u16;
    app1.extend(len.to_be_bytes());
    app1.extend(b"Exif\0\0");
    app1.extend(tiff);
    let mut tagged = bytes[..2].to_vec();
    tagged.extend(app1);
    tagged.extend(&bytes[2..]);
    let path = d.join("phone.jpg");
    std::fs::write(&path, tagged).unwrap();
    let mut said = Vec::new();
    let view = View::load(&path, None, None, &mut |m| said.push(m)).unwrap();
    assert_eq!(view.image.dimensions(), (48, 80), "read as it displays");
    assert!(said.iter().any(|m| m.contains("phone.jpg") && m.contains("EXIF orientation")), "{said:?}");
}

#[test]
fn out_of_range_settings_are_refused() {
    use cloth2tex_fit::{FitConfig, TextureMethod, TextureSize};
    assert!(FitConfig::default().check().is_ok());
    let bad = [
        FitConfig { steps: 99_999_999_999, ..FitConfig::default() },
        FitConfig { texture_size: TextureSize::Fixed(100_000), ..FitConfig::default() },
        FitConfig { work_size: 4, ..FitConfig::default() },
        FitConfig { texture: TextureMethod::Optimize(1 << 40), ..FitConfig::default() },
        FitConfig { sigma: (f32::NAN, 0.2), ..FitConfig::default() },
        FitConfig { weights: cloth2tex_fit::Weights { arap: f32::INFINITY, ..Default::default() }, ..FitConfig::default() },
    ];
    for (config, what) in bad.iter().zip(["number of steps", "texture size", "working size", "texture steps", "sigma", "arap weight"]) {
        let e = config.check().unwrap_err().to_string();
        assert!(e.contains(what) && e.contains("must lie in"), "{e}");
    }
}
