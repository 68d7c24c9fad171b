//! The ops check their inputs where they enter: a wrong shape or an index
//! out of range panics with a message that names the op, the argument and
//! both shapes, instead of being misread by the kernels.

use burn::tensor::{Device, Int, Tensor, TensorData};
use cloth2tex_raster::{interpolate, rasterize, soft_silhouette, texture};

fn floats<const D: usize>(values: Vec<f32>, shape: [usize; D]) -> Tensor<D> {
    Tensor::from_data(TensorData::new(values, shape), &Device::default())
}

fn ints(values: Vec<i64>, rows: usize) -> Tensor<2, Int> {
    Tensor::from_data(TensorData::new(values, [rows, 3]), &Device::default())
}

/// One triangle in a 4x4 image: positions `[3, 3]`, faces `[1, 3]`.
fn triangle() -> (Tensor<2>, Tensor<2, Int>) {
    (floats(vec![0.5, 0.5, 1.0, 3.5, 0.5, 1.0, 0.5, 3.5, 1.0], [3, 3]), ints(vec![0, 1, 2], 1))
}

/// The panic message of `f` (which must panic).
fn message(f: impl FnOnce()) -> String {
    let payload = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).expect_err("the call must panic");
    payload.downcast_ref::<String>().cloned().or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_default()
}

#[test]
fn well_formed_inputs_pass() {
    let (p, f) = triangle();
    let raster = rasterize(p.clone(), f.clone(), 4, 4);
    assert_eq!(interpolate(p.clone(), f.clone(), &raster).dims(), [4, 4, 3]);
    assert_eq!(texture(floats(vec![0.5; 2 * 2 * 4], [2, 2, 4]), floats(vec![0.5; 32], [4, 4, 2])).dims(), [4, 4, 4]);
    assert_eq!(soft_silhouette(p, f, 4, 4, 1.0).dims(), [4, 4]);
}

#[test]
fn positions_of_two_columns_are_refused() {
    let (_, f) = triangle();
    let m = message(|| {
        rasterize(floats(vec![0.5, 0.5, 3.5, 0.5, 0.5, 3.5], [3, 2]), f.clone(), 4, 4);
    });
    assert_eq!(m, "rasterize: `positions` must be [V, 3] (pixel x, pixel y, depth), got [3, 2]");
    let m = message(|| {
        soft_silhouette(floats(vec![0.0; 6], [3, 2]), f, 4, 4, 1.0);
    });
    assert!(m.starts_with("soft_silhouette: `positions` must be [V, 3]"), "{m}");
}

#[test]
fn face_indices_out_of_range_are_refused() {
    let (p, _) = triangle();
    let m = message(|| {
        rasterize(p.clone(), ints(vec![0, 1, 3], 1), 4, 4);
    });
    assert_eq!(m, "rasterize: `faces` must index the 3 rows of `positions` (0..3), found indices 0..=3");
    let m = message(|| {
        rasterize(p, ints(vec![-1, 1, 2], 1), 4, 4);
    });
    assert!(m.contains("found indices -1..=2"), "{m}");
}

#[test]
fn interpolation_needs_one_attribute_row_per_raster_face() {
    let (p, f) = triangle();
    let raster = rasterize(p, f, 4, 4);
    let uv = floats(vec![0.0, 0.0, 1.0, 0.0, 0.0, 1.0], [3, 2]);
    let m = message(|| {
        interpolate(uv.clone(), ints(vec![0, 1, 2, 0, 1, 2], 2), &raster);
    });
    assert_eq!(m, "interpolate: `attribute_faces` must have one row per face of the raster ([1, 3]), got [2, 3]");
    let m = message(|| {
        interpolate(uv, ints(vec![0, 1, 5], 1), &raster);
    });
    assert_eq!(m, "interpolate: `attribute_faces` must index the 3 rows of `attributes` (0..3), found indices 0..=5");
}

#[test]
fn textures_and_uvs_of_the_wrong_shape_are_refused() {
    let uv = floats(vec![0.5; 32], [4, 4, 2]);
    let m = message(|| {
        texture(floats(vec![0.5; 2 * 2 * 5], [2, 2, 5]), uv.clone());
    });
    assert_eq!(m, "texture: `texture` must be [TH, TW, C] with C in 1..=4 channels, got [2, 2, 5]");
    let m = message(|| {
        texture(floats(vec![0.5; 12], [2, 2, 3]), floats(vec![0.5; 48], [4, 4, 3]));
    });
    assert_eq!(m, "texture: `uv` must be [H, W, 2] (u, v per pixel), got [4, 4, 3]");
}

#[test]
fn empty_images_and_bad_sigmas_are_refused() {
    let (p, f) = triangle();
    let m = message(|| {
        rasterize(p.clone(), f.clone(), 0, 4);
    });
    assert_eq!(m, "rasterize: the image must be at least 1x1 pixels, got 0x4");
    let m = message(|| {
        soft_silhouette(p, f, 4, 4, 0.0);
    });
    assert_eq!(m, "soft_silhouette: `sigma` must be a positive number of squared pixels, got 0");
}
