//! The soft silhouette's saturation shortcut against the exact sum.

use cloth2tex_mesh::{BuildOptions, Panel, Template};
use cloth2tex_raster::ops::kernels::{saturated_interior, soft_silhouette_exact, soft_silhouette_forward};
use cloth2tex_raster::{OrthoCamera, Projection};

#[test]
fn saturation_shortcut_changes_coverage_by_less_than_six_percent() {
    let t = Template::builtin("tshirt", &BuildOptions::default()).unwrap();
    let (lo, hi) = t.mesh.bounds();
    for (size, sigma) in [(128usize, 1.0f32), (256, 1.0), (256, 4.0)] {
        let cam = OrthoCamera::framing(Panel::Front, lo, hi, size as u32, size as u32, 0.05);
        let pix: Vec<_> = t.mesh.positions.iter().map(|p| cam.project(*p)).collect();
        let fast = soft_silhouette_forward(&pix, &t.mesh.faces, size, size, sigma);
        let exact = soft_silhouette_exact(&pix, &t.mesh.faces, size, size, sigma);
        let worst = fast.iter().zip(&exact).map(|(a, b)| (a - b).abs()).fold(0.0, f32::max);
        let skipped = saturated_interior(&pix, &t.mesh.faces, size, size, 4).iter().filter(|s| **s).count();
        eprintln!("{size}px sigma {sigma}: {skipped} saturated pixels, worst difference {worst:.2e}");
        assert!(skipped > size * size / 10, "the shortcut should apply to the garment's interior");
        assert!(worst < 0.06, "{size}px sigma {sigma}: differs by {worst}");
    }
}
