//! The Pix2PixHD pieces: shapes, the untrained generator's identity start,
//! SafeTensors round trip, and that a few L1 steps fit one sample.

use std::sync::Arc;

use burn::optim::{AdamConfig, GradientsParams};
use burn::prelude::*;
use cloth2tex_inpaint::blend::WHOLE;
use cloth2tex_inpaint::delight::delight;
use cloth2tex_inpaint::network::discriminator::{Discriminator, DiscriminatorConfig};
use cloth2tex_inpaint::network::features::NetworkInput;
use cloth2tex_inpaint::network::generator::{Generator, GeneratorConfig, BASE_INPUTS};
use cloth2tex_inpaint::{Coarse, Method, Pix2PixHd};
use image::{GrayImage, Luma, Rgb, RgbImage, Rgba, RgbaImage};

const SMALL: GeneratorConfig = GeneratorConfig { channels: 4, downsamplings: 2, blocks: 1, normals: true };

/// Phase I's images of one sample.
struct Fixture(RgbaImage, GrayImage, GrayImage, RgbImage);

impl Fixture {
    fn coarse(&self) -> Coarse<'_> {
        Coarse { texture: &self.0, observed: &self.1, panels: &self.2, normals: &self.3 }
    }
}

/// A 24 x 20 texture with stripes, a panel with a margin and a hole in it,
/// on a surface whose normal turns from left to right.
fn sample() -> Fixture {
    let (w, h) = (24, 20);
    let panels = GrayImage::from_fn(w, h, |x, y| Luma([if (2..22).contains(&x) && (2..18).contains(&y) { 255 } else { 0 }]));
    let observed = GrayImage::from_fn(w, h, |x, y| {
        Luma([if panels.get_pixel(x, y)[0] > 0 && !((8..12).contains(&x) && (8..12).contains(&y)) { 255 } else { 0 }])
    });
    let texture = RgbaImage::from_fn(w, h, |x, y| {
        let on = observed.get_pixel(x, y)[0] > 0;
        let v = if (x / 3) % 2 == 0 { 220 } else { 40 };
        if on {
            Rgba([v, 100, 255 - v, 255])
        } else {
            Rgba([0, 0, 0, if panels.get_pixel(x, y)[0] > 0 { 255 } else { 0 }])
        }
    });
    let normals = RgbImage::from_fn(w, h, |x, _| Rgb([(x * 10) as u8, 128, 200]));
    Fixture(texture, observed, panels, normals)
}

#[test]
fn untrained_generator_returns_its_prefilled_input() {
    let device = Device::flex();
    let s = sample();
    let model = Pix2PixHd::new(Generator::new(&SMALL, &device), SMALL, 1, 256, device);
    let out = model.predict(s.coarse());
    let input = model.input(s.coarse());
    assert_eq!(input.size, (20, 24), "already multiples of 4");
    for (x, y, q) in out.enumerate_pixels() {
        if s.2.get_pixel(x, y)[0] > 0 {
            let e = input.prefilled.get_pixel(x, y);
            assert!((0..3).all(|c| (q[c] as i32 - e[c] as i32).abs() <= 1), "({x}, {y}): {q:?} vs {e:?}");
        }
    }
}

#[test]
fn textures_above_the_training_size_get_the_full_size_prefill_plus_a_scaled_correction() {
    let device = Device::flex();
    let s = sample();
    // Trained at 12: the 24 x 20 texture runs through the network at 12 x 10.
    let mut model = Pix2PixHd::new(Generator::new(&SMALL, &device), SMALL, 1, 12, device);
    let full = model.input(s.coarse()).prefilled;
    let out = model.predict(s.coarse());
    assert_eq!(out.dimensions(), (24, 20));
    // The untrained network's correction is zero: the full-size prefill comes back exactly.
    for (x, y, q) in out.enumerate_pixels() {
        let e = full.get_pixel(x, y);
        assert!((0..3).all(|c| q[c] == e[c]), "({x}, {y}): {q:?} vs {e:?}");
    }
    model.resolution = 256;
    assert_eq!(model.predict(s.coarse()).dimensions(), (24, 20));
}

#[test]
fn sides_are_padded_to_the_stride_and_cropped_back() {
    let device = Device::flex();
    let s = sample();
    let cfg = GeneratorConfig { downsamplings: 3, ..SMALL };
    let model = Pix2PixHd::new(Generator::new(&cfg, &device), cfg, 1, 256, device);
    assert_eq!(NetworkInput::new(s.coarse(), &cfg).size, (24, 24));
    assert_eq!(model.complete(s.coarse()).dimensions(), (24, 20));
}

#[test]
fn discriminator_gives_features_per_layer_and_scale() {
    let device = Device::flex();
    let d = Discriminator::new(&DiscriminatorConfig { input: SMALL.inputs() + 3, channels: 4, layers: 3, scales: 2 }, &device);
    let out = d.forward(Tensor::zeros([1, SMALL.inputs() + 3, 64, 64], &device));
    assert_eq!(out.len(), 2);
    assert_eq!(out[0].len(), 5, "stem, 3 layers, score map");
    assert_eq!(out[0].last().unwrap().dims()[1], 1, "one score channel");
    assert!(out[1][0].dims()[2] < out[0][0].dims()[2], "the second scale sees a half-size input");
}

/// A generator after a few L1 steps towards the truth (so its head is not zero).
fn trained(steps: usize) -> (Pix2PixHd, Vec<f32>) {
    let device = Device::flex().autodiff();
    device.seed(7);
    let s = sample();
    let mut g = Generator::new(&SMALL, &device);
    let input = NetworkInput::new(s.coarse(), &SMALL).tensor(&device);
    let truth = Tensor::<4>::ones([1, 3, 20, 24], &device) * 0.5;
    let mut opt = AdamConfig::new().init();
    let mut losses = Vec::new();
    for _ in 0..steps {
        let loss = (g.forward(input.clone()) - truth.clone()).abs().mean();
        losses.push(loss.clone().into_scalar::<f32>());
        let grads = GradientsParams::from_grads(loss.backward(), &g);
        g = opt.step(1e-2, g, grads);
    }
    (Pix2PixHd::new(g.valid(), SMALL, 2, 200, Device::flex()), losses)
}

#[test]
fn a_few_l1_steps_fit_one_sample() {
    let (_, losses) = trained(30);
    // Measured: 0.635 -> 0.405. Only the zero-initialised head gets a
    // gradient at first, so the early steps are slow; a broken backward
    // would leave the loss where it started.
    assert!(losses[29] < 0.8 * losses[0], "L1 {} -> {}", losses[0], losses[29]);
}

#[test]
fn model_round_trips_through_safetensors() {
    let (mut model, _) = trained(3);
    model.delight = true;
    let dir = std::env::temp_dir().join(format!("cloth2tex-inpaint-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("m.safetensors");
    model.save(&path).unwrap();
    let back = Pix2PixHd::load(&path).unwrap();
    assert_eq!((back.config, back.band, back.resolution, back.delight), (SMALL, 2, 200, true));
    let s = sample();
    assert_eq!(model.predict(s.coarse()), back.predict(s.coarse()));
    assert_ne!(model.predict(s.coarse()), NetworkInput::new(s.coarse(), &SMALL).prefilled, "trained output differs from the input");
    // Nonsense in the metadata (a training resolution of 0) is refused at loading.
    let device = Device::flex();
    Pix2PixHd::new(Generator::new(&SMALL, &device), SMALL, 2, 0, device).save(&path).unwrap();
    let err = Pix2PixHd::load(&path).err().expect("resolution 0 fails").to_string();
    assert!(err.contains("m.safetensors") && err.contains("training resolution 0"), "{err}");
    std::fs::write(&path, b"not a model").unwrap();
    let err = Pix2PixHd::load(&path).err().expect("a bad file fails").to_string();
    assert!(err.contains("m.safetensors") && err.contains("not a SafeTensors file"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_normals_are_three_more_input_channels_that_change_the_output() {
    let s = sample();
    let input = NetworkInput::new(s.coarse(), &SMALL);
    let plain = GeneratorConfig { normals: false, ..SMALL };
    assert_eq!((input.channels, NetworkInput::new(s.coarse(), &plain).channels), (BASE_INPUTS + 3, BASE_INPUTS));
    // Channel 6 holds the normals' x in [-1, 1]: 10 per texel in 8 bits, inside the panels.
    let (plane, at) = (20 * 24, |x: usize, y: usize| y * 24 + x);
    assert!((input.values[BASE_INPUTS * plane + at(5, 5)] - (50.0 / 127.5 - 1.0)).abs() < 1e-6);
    assert_eq!(input.values[BASE_INPUTS * plane + at(0, 0)], 0.0, "zero outside the panels");
    let (model, _) = trained(3);
    let mut flat = sample();
    flat.3 = RgbImage::from_pixel(24, 20, Rgb([128, 128, 255]));
    assert_ne!(model.predict(s.coarse()), model.predict(flat.coarse()), "a trained generator reads the normals");
}

#[test]
fn a_model_that_delights_gives_its_network_the_texture_with_the_light_taken_out() {
    let device = Device::flex();
    let mut s = sample();
    // Light falling off to the right, where the surface turns away.
    for (x, _, p) in s.0.enumerate_pixels_mut() {
        let f = 1.0 - x as f32 / 40.0;
        (0..3).for_each(|c| p[c] = (p[c] as f32 * f).round() as u8);
    }
    let mut model = Pix2PixHd::new(Generator::new(&SMALL, &device), SMALL, WHOLE, 256, device);
    assert!(!model.delight, "a new model keeps the light");
    let lit = model.complete(s.coarse());
    model.delight = true;
    assert!(Method::Pix2PixHd(Arc::new(model.clone())).delights());
    let delit = model.complete(s.coarse());
    let (expected, shading) = delight(s.coarse());
    assert!(shading.is_some(), "enough texels to fit the shading");
    // The untrained generator returns its input: the whole blend shows what it was given.
    let mut changed = 0;
    for (x, y, p) in delit.enumerate_pixels().filter(|(x, y, _)| s.1.get_pixel(*x, *y)[0] > 0) {
        let e = expected.get_pixel(x, y);
        assert!((0..3).all(|c| (p[c] as i32 - e[c] as i32).abs() <= 1), "({x}, {y}): {p:?} vs {e:?}");
        changed += (p != lit.get_pixel(x, y)) as usize;
    }
    assert!(changed > 100, "{changed} observed texels changed by the delighting");
}

#[test]
fn model_files_without_the_normals_flag_read_as_generators_without_normals() {
    let old: GeneratorConfig = serde_json::from_str(r#"{"channels":16,"downsamplings":3,"blocks":3}"#).unwrap();
    assert_eq!((old.normals, old.inputs()), (false, BASE_INPUTS));
}

#[test]
fn a_generator_without_normals_completes_a_texture_whose_normals_were_left_empty() {
    let device = Device::flex();
    let plain = GeneratorConfig { normals: false, ..SMALL };
    let mut s = sample();
    s.3 = RgbImage::new(0, 0);
    // At the training size, and above it (run at 12 and scaled up).
    for resolution in [256, 12] {
        let model = Pix2PixHd::new(Generator::new(&plain, &Device::flex()), plain, 1, resolution, Device::flex());
        assert!(!Method::Pix2PixHd(Arc::new(model.clone())).reads_normals());
        assert_eq!(model.complete(s.coarse()).dimensions(), (24, 20));
    }
    let reads = Pix2PixHd::new(Generator::new(&SMALL, &device), SMALL, 1, 256, device);
    assert!(Method::Pix2PixHd(Arc::new(reads)).reads_normals() && !Method::Diffusion.reads_normals());
}
