//! A mesh's hard silhouette drawn once, on a grid finer than the working
//! pixels, as runs of covered samples per grid row; then scored against a
//! mask for any camera that differs from the one it was drawn with by a
//! scale and a shift, without drawing it again. Automatic scaling scores
//! thousands of such cameras per view: a raster each was most of its time.

use cloth2tex_raster::plain::raster_coverage;
use glam::{Vec2, Vec3};
use image::GrayImage;

/// Grid samples per pixel of the drawing camera, along each axis. A
/// working pixel centre takes the coverage of the nearest sample: a
/// boundary moves by at most half a sample (an eighth of a pixel).
pub(crate) const FINE: f32 = 4.0;

/// A mask's garment pixels counted along its rows.
pub(crate) struct MaskRows {
    w: usize,
    h: usize,
    /// Garment pixels in row `y` left of `x`, at `y * (w + 1) + x`.
    before: Vec<u32>,
    /// Garment pixels in all.
    total: usize,
}

impl MaskRows {
    /// The counts of `mask` (garment > 127).
    pub(crate) fn new(mask: &GrayImage) -> Self {
        let (w, h) = (mask.width() as usize, mask.height() as usize);
        let mut before = vec![0u32; (w + 1) * h];
        for (y, row) in mask.as_raw().chunks_exact(w.max(1)).enumerate().take(h) {
            for (x, &m) in row.iter().enumerate() {
                before[y * (w + 1) + x + 1] = before[y * (w + 1) + x] + u32::from(m > 127);
            }
        }
        let total = (0..h).map(|y| before[y * (w + 1) + w] as usize).sum();
        MaskRows { w, h, before, total }
    }
}

/// The smallest integer at least `x` (`ceil` is a library call on baseline
/// x86-64; this is a conversion and a comparison).
#[inline(always)]
fn ceil_i(x: f32) -> i64 {
    let t = x as i64;
    t + i64::from((t as f32) < x)
}

/// A silhouette on the fine grid: per grid row, runs of covered samples.
pub(crate) struct SilhouetteRuns {
    /// Drawing-camera pixel at the grid's top-left corner.
    origin: Vec2,
    /// Where each grid row's runs start in `runs` (one more entry than rows).
    starts: Vec<u32>,
    /// First and one-past-last covered sample of each run.
    runs: Vec<(u32, u32)>,
}

impl SilhouetteRuns {
    /// The silhouette of `faces` over `pix`, their positions as the drawing
    /// camera projects them (pixels).
    pub(crate) fn new(pix: &[Vec3], faces: &[[u32; 3]]) -> Self {
        let (lo, hi) = pix.iter().fold((Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)), |(lo, hi), p| {
            (lo.min(p.truncate()), hi.max(p.truncate()))
        });
        if !(lo.is_finite() && hi.is_finite()) {
            return SilhouetteRuns { origin: Vec2::ZERO, starts: vec![0], runs: Vec::new() };
        }
        let origin = lo - Vec2::splat(1.0);
        let size = ((hi - origin) * FINE).as_uvec2() + glam::UVec2::splat(2);
        let (w, h) = (size.x as usize, size.y as usize);
        let grid: Vec<Vec3> = pix.iter().map(|p| ((p.truncate() - origin) * FINE).extend(p.z)).collect();
        let covered = raster_coverage(&grid, faces, h, w);
        let (mut starts, mut runs) = (Vec::with_capacity(h + 1), Vec::new());
        for row in covered.chunks_exact(w) {
            starts.push(runs.len() as u32);
            let mut x = 0;
            while x < w {
                if row[x] {
                    let first = x;
                    while x < w && row[x] {
                        x += 1;
                    }
                    runs.push((first as u32, x as u32));
                }
                x += 1;
            }
        }
        starts.push(runs.len() as u32);
        SilhouetteRuns { origin, starts, runs }
    }

    /// IoU with `mask` of the silhouette seen by a camera `ratio` times the
    /// drawing camera's scale that puts the drawing camera's pixel `pivot`
    /// at pixel `to`.
    pub(crate) fn iou(&self, mask: &MaskRows, ratio: f32, pivot: Vec2, to: Vec2) -> f32 {
        let rows = self.starts.len() - 1;
        let (mut covered, mut inter) = (0usize, 0usize);
        for y in 0..mask.h {
            let gy = (pivot.y + (y as f32 + 0.5 - to.y) / ratio - self.origin.y) * FINE;
            if !(0.0..rows as f32).contains(&gy) {
                continue;
            }
            let gy = gy as usize;
            let row = &mask.before[y * (mask.w + 1)..][..mask.w + 1];
            for &(a, b) in &self.runs[self.starts[gy] as usize..self.starts[gy + 1] as usize] {
                // Working pixels whose centres fall in the run's span.
                let at = |i: u32| to.x + (self.origin.x + i as f32 / FINE - pivot.x) * ratio - 0.5;
                let (x0, x1) = (ceil_i(at(a)).clamp(0, mask.w as i64) as usize, ceil_i(at(b)).clamp(0, mask.w as i64) as usize);
                if x1 > x0 {
                    covered += x1 - x0;
                    inter += (row[x1] - row[x0]) as usize;
                }
            }
        }
        inter as f32 / (covered + mask.total - inter).max(1) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scaling::{camera, silhouette_iou};
    use cloth2tex_mesh::{BuildOptions, Panel, Template};
    use cloth2tex_raster::Projection;
    use image::Luma;

    /// Against the exact raster: cameras scaled and shifted from the
    /// drawing one, front and back, IoU with an ellipse mask.
    #[test]
    fn runs_score_like_a_raster_of_each_camera() {
        let t = Template::builtin("hoodie", &BuildOptions::default()).unwrap();
        let (lo, hi) = t.mesh.bounds();
        let (w, h) = (180u32, 240u32);
        let mask = GrayImage::from_fn(w, h, |x, y| {
            let (u, v) = ((x as f32 - 92.0) / 80.0, (y as f32 - 118.0) / 105.0);
            Luma([if u * u + v * v < 1.0 { 255 } else { 0 }])
        });
        let rows = MaskRows::new(&mask);
        let anchor = ((lo + hi) * 0.5).truncate();
        let at = Vec2::new(88.5, 121.25);
        for panel in Panel::BOTH {
            let s = (0.85 * w as f32 / (hi.x - lo.x)).min(0.85 * h as f32 / (hi.y - lo.y));
            let drawn = camera(panel, &mask, s, anchor, at);
            let pix: Vec<Vec3> = t.mesh.positions.iter().map(|&p| drawn.project(p)).collect();
            let runs = SilhouetteRuns::new(&pix, &t.mesh.faces);
            for (ratio, shift) in [(1.0, Vec2::ZERO), (0.83, Vec2::new(3.3, -7.1)), (1.27, Vec2::new(-11.6, 20.2)), (1.05, Vec2::new(0.37, 0.61))] {
                let exact = silhouette_iou(&t.mesh, &camera(panel, &mask, s * ratio, anchor, at + shift), &mask);
                let fast = runs.iou(&rows, ratio, at, at + shift);
                assert!(exact > 0.3 && (exact - fast).abs() < 2e-3, "{panel:?} ratio {ratio} shift {shift}: {fast} vs {exact}");
            }
        }
    }

    #[test]
    fn ceil_rounds_up() {
        for x in [-2.5f32, -2.0, -0.3, 0.0, 0.2, 1.0, 7.9] {
            assert_eq!(ceil_i(x), x.ceil() as i64, "{x}");
        }
    }
}
