//! UV-constrained diffusion inpainting: the unknown texels solve Laplace's
//! equation with the observed texels as boundary values, and neighbours
//! outside the UV panels do not take part. Each panel (connected region of
//! the panel mask) is solved on its own, so colour never leaks across the
//! gaps between panels, coarse to fine: each level starts from the
//! upsampled solution of the half-size level, then Gauss-Seidel sweeps.

use image::{GrayImage, Rgba, RgbaImage};

/// Gauss-Seidel sweeps per level.
const SWEEPS: usize = 40;

/// Successive over-relaxation factor of the sweeps (1 = plain Gauss-Seidel).
const OVER_RELAXATION: f32 = 1.7;

/// One level of the pyramid: colour, known flag and inside-panel flag per texel.
struct Level {
    w: usize,
    h: usize,
    colour: Vec<[f32; 3]>,
    known: Vec<bool>,
    inside: Vec<bool>,
}

impl Level {
    /// The half-size level: a texel is inside if any of its 2x2 children
    /// is, known if any child is known (the mean of the known children).
    fn half(&self) -> Level {
        let (w, h) = (self.w.div_ceil(2), self.h.div_ceil(2));
        let mut l = Level { w, h, colour: vec![[0.0; 3]; w * h], known: vec![false; w * h], inside: vec![false; w * h] };
        for y in 0..h {
            for x in 0..w {
                let (mut sum, mut n) = ([0f32; 3], 0);
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let (cx, cy) = (2 * x + dx, 2 * y + dy);
                    if cx >= self.w || cy >= self.h {
                        continue;
                    }
                    let c = cy * self.w + cx;
                    l.inside[y * w + x] |= self.inside[c];
                    if self.known[c] {
                        (0..3).for_each(|k| sum[k] += self.colour[c][k]);
                        n += 1;
                    }
                }
                if n > 0 {
                    l.known[y * w + x] = true;
                    l.colour[y * w + x] = sum.map(|v| v / n as f32);
                }
            }
        }
        l
    }

    /// Relaxes the unknown inside texels towards the mean of their inside neighbours.
    fn relax(&mut self) {
        for _ in 0..SWEEPS {
            for y in 0..self.h {
                for x in 0..self.w {
                    let i = y * self.w + x;
                    if self.known[i] || !self.inside[i] {
                        continue;
                    }
                    let (mut sum, mut n) = ([0f32; 3], 0);
                    let neighbours = [(x > 0).then(|| i - 1), (x + 1 < self.w).then(|| i + 1), (y > 0).then(|| i - self.w), (y + 1 < self.h).then(|| i + self.w)];
                    for j in neighbours.into_iter().flatten().filter(|&j| self.inside[j]) {
                        (0..3).for_each(|k| sum[k] += self.colour[j][k]);
                        n += 1;
                    }
                    if n > 0 {
                        let c = self.colour[i];
                        self.colour[i] = std::array::from_fn(|k| c[k] + OVER_RELAXATION * (sum[k] / n as f32 - c[k]));
                    }
                }
            }
        }
    }

    /// Sets every unknown inside texel to the mean of the known ones (the
    /// starting guess at the coarsest level).
    fn start_from_mean(&mut self) {
        let known: Vec<[f32; 3]> = (0..self.colour.len()).filter(|&i| self.known[i]).map(|i| self.colour[i]).collect();
        let n = known.len().max(1) as f32;
        let mean = known.iter().fold([0f32; 3], |a, c| [a[0] + c[0], a[1] + c[1], a[2] + c[2]]).map(|v| v / n);
        for i in 0..self.colour.len() {
            if self.inside[i] && !self.known[i] {
                self.colour[i] = mean;
            }
        }
    }
}

/// Solves `level` in place: recursively on the half-size level, whose
/// solution initialises the unknown texels here, then relaxation.
fn solve(level: &mut Level) {
    if level.w > 8 && level.h > 8 && level.known.iter().any(|k| !k) {
        let mut coarse = level.half();
        solve(&mut coarse);
        for y in 0..level.h {
            for x in 0..level.w {
                let i = y * level.w + x;
                if !level.known[i] {
                    level.colour[i] = coarse.colour[(y / 2) * coarse.w + x / 2];
                }
            }
        }
    } else {
        level.start_from_mean();
    }
    level.relax();
}

/// Fills the texels of `panels` that `observed` lacks by UV-constrained
/// diffusion; observed texels, texels outside the panels and panels with no
/// observed texel are kept.
pub fn diffuse(texture: &RgbaImage, observed: &GrayImage, panels: &GrayImage) -> RgbaImage {
    let (w, h) = texture.dimensions();
    let (wu, hu) = (w as usize, h as usize);
    let inside: Vec<bool> = panels.as_raw().iter().map(|&v| v > 127).collect();
    let known: Vec<bool> = observed.as_raw().iter().zip(&inside).map(|(&o, &i)| o > 127 && i).collect();
    let colour: Vec<[f32; 3]> = texture.pixels().map(|p| [p[0] as f32, p[1] as f32, p[2] as f32]).collect();
    let (label, count) = cloth2tex_segment::connected_regions(&inside, w, h);
    let mut filled: Vec<Option<[f32; 3]>> = vec![None; inside.len()];
    for region in 0..count {
        let mine: Vec<bool> = label.iter().map(|&l| l == region).collect();
        let known_here: Vec<bool> = known.iter().zip(&mine).map(|(k, m)| *k && *m).collect();
        if !known_here.iter().any(|&k| k) {
            continue;
        }
        let mut level = Level { w: wu, h: hu, colour: colour.clone(), known: known_here, inside: mine };
        solve(&mut level);
        for i in 0..inside.len() {
            if level.inside[i] && !level.known[i] {
                filled[i] = Some(level.colour[i]);
            }
        }
    }
    RgbaImage::from_fn(w, h, |x, y| match filled[(y * w + x) as usize] {
        Some(c) => Rgba([c[0].round() as u8, c[1].round() as u8, c[2].round() as u8, 255]),
        None => *texture.get_pixel(x, y),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Luma;

    #[test]
    fn fills_a_hole_with_the_linear_ramp_around_it() {
        // A horizontal colour ramp with a square hole: the harmonic fill of
        // a linear function is the function itself.
        let (w, h) = (64u32, 48u32);
        let tex = RgbaImage::from_fn(w, h, |x, _| Rgba([(x * 4) as u8, 100, 200, 255]));
        let observed = GrayImage::from_fn(w, h, |x, y| Luma([if (20..40).contains(&x) && (10..30).contains(&y) { 0 } else { 255 }]));
        let panels = GrayImage::from_pixel(w, h, Luma([255]));
        let mut holed = tex.clone();
        for (x, y, p) in holed.enumerate_pixels_mut() {
            if observed.get_pixel(x, y)[0] == 0 {
                *p = Rgba([0, 0, 0, 255]);
            }
        }
        let out = diffuse(&holed, &observed, &panels);
        let worst = out.pixels().zip(tex.pixels()).map(|(a, b)| (a[0] as i32 - b[0] as i32).abs()).max().unwrap();
        assert!(worst <= 2, "worst error {worst}");
    }

    #[test]
    fn colour_does_not_cross_between_panels() {
        // Two panels separated by a gap; the right one has no observed texel
        // next to the left one's red: its hole takes its own blue.
        let (w, h) = (40u32, 20u32);
        let panels = GrayImage::from_fn(w, h, |x, _| Luma([if x < 18 || x >= 22 { 255 } else { 0 }]));
        let tex = RgbaImage::from_fn(w, h, |x, _| if x < 20 { Rgba([255, 0, 0, 255]) } else { Rgba([0, 0, 255, 255]) });
        let observed = GrayImage::from_fn(w, h, |x, _| Luma([if x < 18 || x >= 36 { 255 } else { 0 }]));
        let out = diffuse(&tex, &observed, &panels);
        let p = out.get_pixel(23, 10);
        assert!(p[2] > 250 && p[0] < 5, "{p:?}");
    }
}
