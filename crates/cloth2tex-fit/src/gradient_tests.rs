//! The hand-written gradients of silhouette matching against central finite
//! differences (in f64 where the energy allows, f32 otherwise).

use cloth2tex_mesh::{BuildOptions, Panel, Template};
use cloth2tex_raster::{OrthoCamera, Projection};
use glam::{Mat3, Vec2, Vec3};
use image::{GrayImage, Luma};

use crate::config::Weights;
use crate::deform::{Deformer, Pose, PoseGradient};
use crate::rotation::Rotation;
use crate::silhouette::{energy, Masks, ViewTarget};

/// A small pseudo-random number in [-1, 1) from `i` and `seed` (a hash, so
/// that every run draws the same).
fn noise(i: usize, seed: u64) -> f32 {
    let mut x = (i as u64 ^ seed.rotate_left(17)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    x ^= x >> 29;
    x = x.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x ^= x >> 32;
    (x % 2_000_000) as f32 / 1_000_000.0 - 1.0
}

/// The directional derivative of `f` at `x` along `dir` by central differences.
fn along(f: &dyn Fn(&[f32]) -> f32, x: &[f32], dir: &[f32], h: f32) -> f32 {
    let at = |s: f32| f(&x.iter().zip(dir).map(|(a, d)| a + s * d).collect::<Vec<_>>());
    (at(h) - at(-h)) / (2.0 * h)
}

/// Checks `grad` of `f` at `x` along three seeded random directions.
fn check_directions(f: &dyn Fn(&[f32]) -> f32, x: &[f32], grad: &[f32], h: f32, tolerance: f32, what: &str) {
    for seed in 1..=3 {
        let dir: Vec<f32> = (0..x.len()).map(|i| noise(i, seed)).collect();
        let analytic: f32 = grad.iter().zip(&dir).map(|(g, d)| g * d).sum();
        let numeric = along(f, x, &dir, h);
        let err = (analytic - numeric).abs() / numeric.abs().max(1e-3);
        assert!(err < tolerance, "{what}, direction {seed}: analytic {analytic} vs finite differences {numeric}");
    }
}

#[test]
fn rotation_derivatives_match_finite_differences() {
    for omega in [Vec3::ZERO, Vec3::new(3e-3, -1e-3, 2e-3), Vec3::new(0.3, -0.2, 0.5), Vec3::new(-1.2, 0.4, 0.1)] {
        let r = Rotation::new(omega);
        assert!((r.matrix * r.matrix.transpose()).abs_diff_eq(Mat3::IDENTITY, 1e-5), "{omega} is not a rotation");
        for (k, d) in r.derivatives.iter().enumerate() {
            let h = 1e-3;
            let e = Vec3::AXES[k] * h;
            let numeric = (Rotation::new(omega + e).matrix - Rotation::new(omega - e).matrix) * (0.5 / h);
            assert!(d.abs_diff_eq(numeric, 2e-3), "omega {omega}, k {k}: {d} vs {numeric}");
        }
    }
}

#[test]
fn rotations_match_quaternions() {
    for omega in [Vec3::new(0.3, -0.2, 0.5), Vec3::ZERO, Vec3::new(-1.2, 0.4, 0.1), Vec3::new(0.0, 4e-3, 0.0)] {
        let q = if omega.length() > 0.0 { glam::Quat::from_axis_angle(omega.normalize(), omega.length()) } else { glam::Quat::IDENTITY };
        let v = Vec3::new(0.7, -0.1, 0.4);
        assert!((Rotation::new(omega).matrix * v).distance(q * v) < 1e-6, "{omega}");
    }
}

fn skirt() -> Template {
    Template::builtin("skirt", &BuildOptions { vertices: 600, ..Default::default() }).unwrap()
}

/// Seeded parameters of a gentle pose: rotations up to 0.2 rad, translations up to 2 cm.
fn gentle(n: usize, seed: u64) -> Vec<f32> {
    (0..6 * n).map(|i| noise(i, seed) * if i < 3 * n { 0.2 } else { 0.02 }).collect()
}

#[test]
fn the_graph_energies_have_their_gradients() {
    let t = skirt();
    let d = Deformer::new(&t);
    let x = gentle(d.node_count, 7);
    // A fixed linear function of the deformed vertices checks the deformation's backward pass.
    let weights: Vec<Vec3> = (0..t.mesh.vertex_count()).map(|i| Vec3::new(noise(i, 11), noise(i, 12), noise(i, 13))).collect();
    let linear = |p: &[f32]| d.deform(&Pose::new(p)).iter().zip(&weights).map(|(v, w)| v.dot(*w)).sum::<f32>();
    let mut g = PoseGradient::zeros(d.node_count);
    d.deform_backward(&weights, &mut g);
    check_directions(&linear, &x, &g.flat(&Pose::new(&x)), 1e-3, 1e-2, "deformation");

    let arap = |p: &[f32]| d.arap(&Pose::new(p), 1e3, &mut PoseGradient::zeros(d.node_count));
    let mut g = PoseGradient::zeros(d.node_count);
    d.arap(&Pose::new(&x), 1e3, &mut g);
    check_directions(&arap, &x, &g.flat(&Pose::new(&x)), 1e-3, 1e-2, "ARAP");

    let normals = |p: &[f32]| {
        let verts = d.deform(&Pose::new(p));
        d.normal_consistency(&verts, 1e2, &mut vec![Vec3::ZERO; verts.len()])
    };
    let pose = Pose::new(&x);
    let verts = d.deform(&pose);
    let mut dverts = vec![Vec3::ZERO; verts.len()];
    d.normal_consistency(&verts, 1e2, &mut dverts);
    let mut g = PoseGradient::zeros(d.node_count);
    d.deform_backward(&dverts, &mut g);
    check_directions(&normals, &x, &g.flat(&pose), 1e-3, 2e-2, "normal consistency");
}

#[test]
fn zero_parameters_keep_the_template_and_cost_nothing() {
    let t = skirt();
    let d = Deformer::new(&t);
    let zeros = vec![0.0; 6 * d.node_count];
    let rest = d.deform(&Pose::new(&zeros));
    assert!(rest.iter().zip(&t.mesh.positions).all(|(a, b)| a.distance(*b) < 1e-5));
    assert!(d.arap(&Pose::new(&zeros), 1.0, &mut PoseGradient::zeros(d.node_count)) < 1e-10);
    // A rigid shift of every node costs no ARAP either.
    let shift: Vec<f32> = (0..6 * d.node_count).map(|i| if i < 3 * d.node_count { 0.0 } else { 0.1 }).collect();
    assert!(d.arap(&Pose::new(&shift), 1.0, &mut PoseGradient::zeros(d.node_count)) < 1e-8);
    // The inflated template is smooth: neighbouring normals agree.
    let nc = d.normal_consistency(&rest, 1.0, &mut vec![Vec3::ZERO; rest.len()]);
    assert!(nc < 0.05, "normal consistency at rest {nc}");
}

#[test]
fn the_whole_energy_has_its_gradient() {
    // The skirt, scaled into a 96-pixel frame, against an ellipse a little
    // off it, with two landmarks; a wide sigma, so that the soft silhouette
    // is smooth at the finite differences' scale.
    let t = skirt();
    let d = Deformer::new(&t);
    let (lo, hi) = t.mesh.bounds();
    let camera = OrthoCamera::framing(Panel::Front, lo, hi, 96, 96, 0.15);
    let mask = GrayImage::from_fn(96, 96, |x, y| {
        let (u, v) = ((x as f32 - 50.0) / 36.0, (y as f32 - 46.0) / 40.0);
        Luma([if u * u + v * v < 1.0 { 255 } else { 0 }])
    });
    let landmarks = vec![(0, camera.project(t.mesh.positions[0]).truncate() + Vec2::new(3.0, -2.0)), (5, Vec2::new(20.0, 30.0))];
    let view = ViewTarget { camera, mask, landmarks };
    let views = [(&view, Masks::new(&view.mask))];
    let x = gentle(d.node_count, 3).iter().map(|v| v * 0.25).collect::<Vec<_>>();
    let weights = Weights { landmarks: 1.0, ..Weights::default() };
    for sigma in [2.0, 6.0] {
        let f = |p: &[f32]| energy(&d, &t.mesh.faces, &views, p, sigma, (50.0, 5.0), &weights).0;
        let (_, g) = energy(&d, &t.mesh.faces, &views, &x, sigma, (50.0, 5.0), &weights);
        check_directions(&f, &x, &g, 2e-3, 5e-2, &format!("energy at sigma {sigma}"));
    }
}
