//! The kernels' shortcuts must not change their results: the barycentrics
//! found during the z-buffer scan equal those computed afterwards per pixel;
//! texture lookups that copy the previous pixel's colour (runs at one UV)
//! equal lookups of each pixel alone; a flat texture gives exactly no UV
//! gradient (so later backward passes can skip those pixels).

use cloth2tex_mesh::spec::SplitMix64;
use cloth2tex_mesh::{BuildOptions, Panel, Template};
use cloth2tex_raster::ops::kernels;
use cloth2tex_raster::{OrthoCamera, Projection};
use glam::Vec3;

#[test]
fn scan_barycentrics_match_the_per_pixel_ones() {
    let t = Template::builtin("tshirt", &BuildOptions::default()).unwrap();
    let (lo, hi) = t.mesh.bounds();
    for (panel, size) in [(Panel::Front, 96), (Panel::Back, 131)] {
        let cam = OrthoCamera::framing(panel, lo, hi, size, size, 0.05);
        let pix: Vec<Vec3> = t.mesh.positions.iter().map(|&p| cam.project(p)).collect();
        let (face, _) = kernels::raster_hard(&pix, &t.mesh.faces, size as usize, size as usize);
        let (scan_face, scan_bary) = kernels::raster_hard_bary(&pix, &t.mesh.faces, size as usize, size as usize);
        assert_eq!(face, scan_face, "{panel:?}: face ids");
        assert!(face.iter().filter(|&&f| f >= 0).count() > (size * size / 5) as usize, "{panel:?}: the garment covers the image");
        let bary = kernels::bary_forward(&pix, &t.mesh.faces, &face, size as usize);
        for (i, (a, b)) in scan_bary.iter().zip(&bary).enumerate() {
            assert!((a - b).abs() < 1e-5, "{panel:?}: barycentric {i}: {a} vs {b}");
        }
    }
}

#[test]
fn runs_of_one_uv_sample_like_single_lookups() {
    let mut r = SplitMix64(5);
    let tex: Vec<f32> = (0..7 * 5 * 3).map(|_| r.next_f32()).collect();
    // Runs of repeated UVs (as on background) between distinct ones.
    let mut uv = Vec::new();
    for k in 0..40 {
        let at = [r.next_f32() * 1.2 - 0.1, r.next_f32() * 1.2 - 0.1];
        for _ in 0..1 + k % 4 {
            uv.extend_from_slice(&at);
        }
    }
    uv.extend_from_slice(&[0.0; 2 * 3000]);
    let all = kernels::texture_forward(&tex, 7, 5, 3, &uv);
    for (i, at) in uv.chunks_exact(2).enumerate() {
        let one = kernels::texture_forward(&tex, 7, 5, 3, at);
        assert_eq!(&all[3 * i..3 * i + 3], &one[..], "pixel {i}");
    }
}

#[test]
fn a_flat_texture_has_no_uv_gradient() {
    let mut r = SplitMix64(9);
    let tex = vec![0.7f32; 16 * 16 * 3];
    let uv: Vec<f32> = (0..2 * 500).map(|_| r.next_f32()).collect();
    let grad: Vec<f32> = (0..3 * 500).map(|_| r.next_f32() * 2.0 - 1.0).collect();
    let (g_tex, g_uv) = kernels::texture_backward(&tex, 16, 16, 3, &uv, &grad);
    assert!(g_uv.iter().all(|&g| g == 0.0), "UV gradient of a flat texture");
    let (total, expected): (f32, f32) = (g_tex.iter().sum(), grad.iter().sum());
    assert!((total - expected).abs() < 1e-3, "texture gradient sums to the output gradient: {total} vs {expected}");
}
