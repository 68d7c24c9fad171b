//! The kernels' shortcuts must not change their results: the barycentrics
//! found during the z-buffer scan equal those computed afterwards per pixel;
//! texture lookups that copy the previous pixel's colour (runs at one UV)
//! equal lookups of each pixel alone; a flat texture gives exactly no UV
//! gradient (so later backward passes can skip those pixels); the texture
//! gradient summed from per-thread accumulators equals a plain scatter;
//! pixel spans found by integer rounding equal those of `ceil` / `floor`;
//! the summed-area table that skips faces whose whole box is left out
//! agrees with counting the box's pixels; the coverage raster covers the
//! pixels the z-buffer scan gives a face.

use cloth2tex_mesh::spec::SplitMix64;
use cloth2tex_mesh::{BuildOptions, Panel, Template};
use crate::ops::kernels;
use crate::{OrthoCamera, Projection};
use glam::{Vec2, Vec3};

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
        let bary = kernels::raster::bary_forward(&pix, &t.mesh.faces, &face, size as usize);
        for (i, (a, b)) in scan_bary.iter().zip(&bary).enumerate() {
            assert!((a - b).abs() < 1e-5, "{panel:?}: barycentric {i}: {a} vs {b}");
        }
    }
}

#[test]
fn coverage_is_where_the_scan_finds_a_face() {
    let t = Template::builtin("hoodie", &BuildOptions::default()).unwrap();
    let (lo, hi) = t.mesh.bounds();
    // Framed with a negative margin, the garment runs off every side.
    for (panel, (w, h), margin) in [(Panel::Front, (101, 256), 0.06), (Panel::Back, (200, 77), -0.1)] {
        let cam = OrthoCamera::framing(panel, lo, hi, w, h, margin);
        let pix: Vec<Vec3> = t.mesh.positions.iter().map(|&p| cam.project(p)).collect();
        let (face, _) = kernels::raster_hard(&pix, &t.mesh.faces, h as usize, w as usize);
        let covered = kernels::raster_coverage(&pix, &t.mesh.faces, h as usize, w as usize);
        let scanned: Vec<bool> = face.iter().map(|&f| f >= 0).collect();
        assert_eq!(covered, scanned, "{panel:?}");
        assert!(covered.iter().filter(|&&c| c).count() > (w * h / 5) as usize, "{panel:?}: the garment covers the image");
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

#[test]
fn texture_gradient_of_thread_accumulators_equals_a_plain_scatter() {
    let (tw, th, c) = (37, 23, 3);
    let mut r = SplitMix64(11);
    let tex: Vec<f32> = (0..tw * th * c).map(|_| r.next_f32()).collect();
    let n = 20_000;
    // UVs a little beyond the borders (clamped), a third of the pixels
    // without gradient (as background under a mask).
    let uv: Vec<f32> = (0..2 * n).map(|_| r.next_f32() * 1.1 - 0.05).collect();
    let grad: Vec<f32> = (0..c * n).map(|i| if (i / c) % 3 == 0 { 0.0 } else { r.next_f32() * 2.0 - 1.0 }).collect();
    let (g_tex, _) = kernels::texture_backward(&tex, tw, th, c, &uv, &grad);
    let mut plain = vec![0f32; tex.len()];
    for i in 0..n {
        let s = kernels::Bilinear::at(Vec2::new(uv[2 * i], uv[2 * i + 1]), tw, th);
        for (&t, w) in s.texels.iter().zip(s.weights()) {
            for ch in 0..c {
                plain[t * c + ch] += w * grad[c * i + ch];
            }
        }
    }
    assert!(g_tex.iter().filter(|&&g| g != 0.0).count() > tex.len() * 9 / 10, "the pixels reach almost every texel");
    for (i, (a, b)) in g_tex.iter().zip(&plain).enumerate() {
        assert!((a - b).abs() < 1e-4 * (1.0 + b.abs()), "texel value {i}: {a} vs {b}");
    }
}

#[test]
fn pixel_spans_round_like_ceil_and_floor() {
    let mut r = SplitMix64(13);
    let mut values: Vec<f32> = (0..5000).map(|_| r.next_f32() * 80.0 - 20.0).collect();
    values.extend([-0.5, 0.0, 0.5, 1.5, 2.0, 59.5, 60.0, 63.5]);
    for lo in values {
        let hi = lo + r.next_f32() * 10.0;
        let first = (lo - 0.5).ceil().max(0.0) as i64;
        let last = ((hi - 0.5).floor() as i64).min(59);
        assert_eq!(kernels::centre_span(lo, hi, 60), (first, last), "span of [{lo}, {hi}]");
    }
}

#[test]
fn boxes_left_out_agree_with_their_pixels() {
    let mut r = SplitMix64(9);
    let (w, h) = (23, 17);
    // A mask that is mostly left out, with scattered holes.
    let mask: Vec<bool> = (0..w * h).map(|_| r.next_f32() < 0.97).collect();
    let skip = kernels::soft_silhouette::Skip::new(&mask, w);
    let mut seen = [0usize; 2];
    for _ in 0..2000 {
        let (a, b) = ((r.next_f32() * w as f32) as usize, (r.next_f32() * w as f32) as usize);
        let (c, d) = ((r.next_f32() * h as f32) as usize, (r.next_f32() * h as f32) as usize);
        let (x0, x1, y0, y1) = (a.min(b), a.max(b), c.min(d), c.max(d));
        let brute = (y0..=y1).all(|y| (x0..=x1).all(|x| mask[y * w + x]));
        assert_eq!(skip.all((x0, x1, y0, y1)), brute, "box {x0}..={x1} x {y0}..={y1}");
        seen[usize::from(brute)] += 1;
    }
    assert!(seen.iter().all(|&n| n > 100), "both answers drawn: {seen:?}");
    assert!(!kernels::soft_silhouette::Skip::new(&[], w).all((0, 0, 0, 0)), "an empty mask leaves nothing out");
}
