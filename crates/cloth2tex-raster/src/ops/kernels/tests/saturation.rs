//! The soft silhouette's saturation shortcut against the exact sum.
//!
//! Pixels deep inside the hard silhouette are set to coverage 1 without
//! visiting faces. The exact sum is below 1 there only where SoftRas shows
//! the mesh's own internal edges (a pixel on the edge between two faces gets
//! D = 0.5 from each: coverage 0.75 at tiny sigma), so the shortcut's error
//! is measured against that of the widest sensible window (the whole
//! cut-off): the pixels the narrower window adds must be saturated as well
//! as the interior is (within half a percent where the interior is better).

use cloth2tex_mesh::{BuildOptions, Panel, Template};
use crate::ops::kernels::soft_silhouette::{saturated_interior, saturation_radius, soft_cutoff, soft_silhouette_exact, soft_silhouette_forward};
use crate::{OrthoCamera, Projection};

/// Mean `1 - exact` over the pixels `pick` selects, and their count.
fn shortcut_error(exact: &[f32], pick: impl Fn(usize) -> bool) -> (f64, usize) {
    let errs: Vec<f64> = (0..exact.len()).filter(|&i| pick(i)).map(|i| 1.0 - exact[i] as f64).collect();
    (errs.iter().sum::<f64>() / errs.len().max(1) as f64, errs.len())
}

#[test]
fn saturation_shortcut_adds_no_error_beyond_the_meshes_internal_edges() {
    let size = 256;
    for name in ["tshirt", "jacket"] {
        let t = Template::builtin(name, &BuildOptions::default()).unwrap();
        let (lo, hi) = t.mesh.bounds();
        let cam = OrthoCamera::framing(Panel::Front, lo, hi, size as u32, size as u32, 0.05);
        let pix: Vec<_> = t.mesh.positions.iter().map(|p| cam.project(*p)).collect();
        // The fit anneals sigma from 8 to 0.2 at 256 pixels.
        for sigma in [0.2f32, 1.0, 4.0, 8.0] {
            let exact = soft_silhouette_exact(&pix, &t.mesh.faces, size, size, sigma);
            let fast = soft_silhouette_forward(&pix, &t.mesh.faces, size, size, sigma);
            let skip = saturated_interior(&pix, &t.mesh.faces, size, size, saturation_radius(sigma));
            let wide = saturated_interior(&pix, &t.mesh.faces, size, size, soft_cutoff(sigma).ceil() as usize + 1);
            for (i, (&f, &e)) in fast.iter().zip(&exact).enumerate() {
                let want = if skip[i] { 1.0 } else { e };
                assert!((f - want).abs() < 1e-5, "{name} sigma {sigma}: pixel {i} is {f}, not {want}");
            }
            let (wide_err, wide_n) = shortcut_error(&exact, |i| wide[i]);
            let (added_err, added_n) = shortcut_error(&exact, |i| skip[i] && !wide[i]);
            eprintln!("{name} sigma {sigma}: whole cut-off skips {wide_n} (mean error {wide_err:.2e}), the window adds {added_n} ({added_err:.2e})");
            assert!(wide.iter().zip(&skip).all(|(w, s)| !w || *s), "{name} sigma {sigma}: the window skips less");
            assert!(wide_n + added_n > size * size / 4, "{name} sigma {sigma}: the shortcut should cover the interior");
            assert!(added_err <= (1.5 * wide_err).max(5e-3), "{name} sigma {sigma}: added pixels' error {added_err} vs {wide_err}");
        }
    }
}
