//! Gradient checks of every differentiable input of every op against
//! central finite differences (f32 throughout: the tolerances below are
//! stated per check), plus coverage and backend-agreement checks.

use burn::tensor::{Device, Int, Tensor, TensorData};
use cloth2tex_test_support::{random, values};
use cloth2tex_raster::{interpolate, rasterize, soft_silhouette, texture, Raster};

const H: usize = 16;
const W: usize = 18;

fn plain() -> Device {
    Device::flex()
}

fn tracked() -> Device {
    Device::flex().autodiff()
}

fn tensor<const D: usize>(v: &[f32], shape: [usize; D], d: &Device) -> Tensor<D> {
    Tensor::from_data(TensorData::new(v.to_vec(), shape), d)
}

fn ints(v: &[i64], shape: [usize; 2], d: &Device) -> Tensor<2, Int> {
    Tensor::from_data(TensorData::new(v.to_vec(), shape), d)
}

/// Three triangles in pixel space: two overlap at different depths.
fn scene() -> (Vec<f32>, Vec<i64>) {
    let pos = vec![
        2.13, 1.71, 0.5, 14.37, 3.29, 0.4, 5.61, 13.83, 0.6, // face 0
        9.42, 6.18, 0.2, 16.77, 12.56, 0.3, 7.88, 14.91, 0.25, // face 1, in front of face 0
        11.3, 0.9, 0.9, 17.2, 1.6, 0.9, 16.1, 7.3, 0.9, // face 2
    ];
    (pos, (0..9).collect())
}

/// Compares autodiff's gradient of `sum(w * f(x))` with central differences.
/// `same_raster` lets a check skip coordinates whose perturbation changes
/// which face covers a pixel (the function jumps there).
fn check<const D: usize>(
    name: &str,
    x0: &[f32],
    shape: [usize; D],
    eps: f32,
    tol: f32,
    f: impl Fn(Tensor<D>) -> Tensor<1>,
    same_raster: impl Fn(&[f32], &[f32]) -> bool,
) {
    let n_out = f(tensor(x0, shape, &plain())).dims()[0];
    let w = random(n_out, 7, -1.0, 1.0);
    let loss = |x: &[f32]| -> f64 {
        values(f(tensor(x, shape, &plain()))).iter().zip(&w).map(|(a, b)| (*a as f64) * (*b as f64)).sum()
    };
    let x = tensor(x0, shape, &tracked()).require_grad();
    let out = f(x.clone());
    let total = (out * tensor(&w, [n_out], &tracked())).sum();
    let grads = total.backward();
    let analytic = values(x.grad(&grads).expect("gradient"));
    let (mut checked, mut worst) = (0, 0f32);
    for j in 0..x0.len() {
        let (mut plus, mut minus) = (x0.to_vec(), x0.to_vec());
        plus[j] += eps;
        minus[j] -= eps;
        if !same_raster(&plus, &minus) {
            continue;
        }
        let numeric = ((loss(&plus) - loss(&minus)) / (2.0 * eps as f64)) as f32;
        let err = (analytic[j] - numeric).abs() / (1.0 + numeric.abs().max(analytic[j].abs()));
        worst = worst.max(err);
        assert!(err < tol, "{name}: coordinate {j}: autodiff {} vs finite differences {numeric}", analytic[j]);
        checked += 1;
    }
    assert!(checked * 4 >= x0.len() * 3, "{name}: only {checked} of {} coordinates checked", x0.len());
    eprintln!("{name}: {checked} coordinates, worst relative error {worst:.2e}");
}

fn flat<const D: usize>(t: Tensor<D>) -> Tensor<1> {
    let n: usize = t.dims().iter().product();
    t.reshape([n])
}

fn face_ids(pos: &[f32]) -> Vec<i64> {
    let (_, faces) = scene();
    let r = rasterize(tensor(pos, [9, 3], &plain()), ints(&faces, [3, 3], &plain()), H, W);
    r.face_ids.into_data().convert::<i64>().try_to_vec::<i64>().unwrap()
}

#[test]
fn barycentrics_gradient_matches_finite_differences() {
    let (pos, faces) = scene();
    let f = |p: Tensor<2>| {
        let faces = ints(&faces, [3, 3], &p.device());
        flat(rasterize(p, faces, H, W).bary)
    };
    // f32 with eps = 5e-3 px: relative error below 1e-2.
    check("bary/positions", &pos, [9, 3], 5e-3, 1e-2, f, |a, b| face_ids(a) == face_ids(b));
}

fn fixed_raster(d: &Device) -> Raster {
    let (pos, faces) = scene();
    rasterize(tensor(&pos, [9, 3], d), ints(&faces, [3, 3], d), H, W)
}

#[test]
fn interpolate_gradients_match_finite_differences() {
    let attr = random(9 * 2, 3, -1.0, 1.0);
    let faces: Vec<i64> = (0..9).collect();
    let f = |a: Tensor<2>| {
        let r = fixed_raster(&a.device());
        flat(interpolate(a.clone(), ints(&faces, [3, 3], &a.device()), &r))
    };
    // Linear in the attributes: exact up to f32 rounding.
    check("interpolate/attributes", &attr, [9, 2], 1e-2, 1e-3, f, |_, _| true);

    let bary0 = values(fixed_raster(&plain()).bary);
    let g = |b: Tensor<3>| {
        let d = b.device();
        let mut r = fixed_raster(&d);
        r.bary = b;
        flat(interpolate(tensor(&attr, [9, 2], &d), ints(&faces, [3, 3], &d), &r))
    };
    check("interpolate/bary", &bary0, [H, W, 3], 1e-2, 1e-3, g, |_, _| true);
}

#[test]
fn texture_gradients_match_finite_differences() {
    let (th, tw) = (5, 7);
    let tex = random(th * tw * 3, 11, 0.0, 1.0);
    let uv = random(6 * 4 * 2, 12, 0.05, 0.95);
    let f = |t: Tensor<3>| flat(texture(t.clone(), tensor(&uv, [6, 4, 2], &t.device())));
    check("texture/texels", &tex, [th, tw, 3], 1e-2, 1e-3, f, |_, _| true);
    // Bilinear is piecewise smooth in uv: eps 1e-4 (7e-4 texels) rarely
    // straddles a texel centre; relative error below 1e-2.
    let g = |u: Tensor<3>| flat(texture(tensor(&tex, [th, tw, 3], &u.device()), u));
    check("texture/uv", &uv, [6, 4, 2], 1e-4, 1e-2, g, |_, _| true);
}

#[test]
fn soft_silhouette_gradient_matches_finite_differences_near_edges() {
    let (pos, faces) = scene();
    for sigma in [0.5, 2.0] {
        let f = |p: Tensor<2>| {
            let faces = ints(&faces, [3, 3], &p.device());
            flat(soft_silhouette(p, faces, H, W, sigma))
        };
        // Every pixel within the cut-off of an edge contributes. The signed
        // d^2 has a kink where a pixel centre crosses an edge, so the step
        // must stay small (2e-3 px); f32: relative error below 2e-2.
        check(&format!("soft_silhouette(sigma {sigma})/positions"), &pos, [9, 3], 2e-3, 2e-2, f, |_, _| true);
    }
}

#[test]
fn textured_render_gradient_flows_to_positions() {
    // rasterize -> interpolate UVs -> texture, end to end.
    let (pos, faces) = scene();
    let uv = random(9 * 2, 5, 0.1, 0.9);
    let tex = random(8 * 8 * 3, 6, 0.0, 1.0);
    let f = |p: Tensor<2>| {
        let d = p.device();
        let r = rasterize(p, ints(&faces, [3, 3], &d), H, W);
        let uvs = interpolate(tensor(&uv, [9, 2], &d), ints(&faces, [3, 3], &d), &r);
        flat(texture(tensor(&tex, [8, 8, 3], &d), uvs) * r.mask().unsqueeze_dim::<3>(2))
    };
    check("render/positions", &pos, [9, 3], 2e-3, 3e-2, f, |a, b| face_ids(a) == face_ids(b));
}

#[test]
fn coverage_of_a_known_triangle_equals_its_area() {
    // Right triangle with legs 12 x 10 px: area 60 px^2.
    let pos = [2.2, 3.1, 0.0, 14.2, 3.1, 0.0, 2.2, 13.1, 0.0];
    let d = plain();
    let p = tensor(&pos, [3, 3], &d);
    let faces = ints(&[0, 1, 2], [1, 3], &d);
    let hard: f32 = values(rasterize(p.clone(), faces.clone(), H, W).mask()).iter().sum();
    // Pixel-centre sampling: within one perimeter's worth of half pixels.
    assert!((hard - 60.0).abs() <= 0.5 * (12.0 + 10.0 + 15.7), "hard coverage {hard}");
    for sigma in [0.1, 0.5] {
        let soft: f32 = values(soft_silhouette(p.clone(), faces.clone(), H, W, sigma)).iter().sum();
        // The sigmoid profile is symmetric about each straight edge, so the
        // soft area matches the true area, plus what spills round the corners
        // (the exterior angles sum to 2 pi: about pi * sigma * ln 2, bounded
        // here by 2 pi sigma), within 2% for pixel sampling.
        let bound = 0.02 * 60.0 + 2.0 * std::f32::consts::PI * sigma;
        assert!((soft - 60.0).abs() < bound, "soft coverage {soft} at sigma {sigma}");
    }
}

#[test]
fn ndarray_and_flex_agree() {
    let (pos, faces) = scene();
    let run = |d: Device| {
        let p = tensor(&pos, [9, 3], &d);
        let f = ints(&faces, [3, 3], &d);
        let r = rasterize(p.clone(), f.clone(), H, W);
        let uv = interpolate(tensor(&random(18, 1, 0.0, 1.0), [9, 2], &d), f.clone(), &r);
        let colour = texture(tensor(&random(48, 2, 0.0, 1.0), [4, 4, 3], &d), uv);
        let sil = soft_silhouette(p, f, H, W, 1.0);
        (values(r.bary), values(colour), values(sil))
    };
    #[allow(deprecated)]
    let (a, b) = (run(Device::flex()), run(Device::ndarray()));
    for (x, y) in [(a.0, b.0), (a.1, b.1), (a.2, b.2)] {
        assert_eq!(x.len(), y.len());
        assert!(x.iter().zip(&y).all(|(p, q)| (p - q).abs() < 1e-6));
    }
}
