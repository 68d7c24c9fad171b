//! The background, estimated from the image border: a colour per pixel
//! that varies smoothly (a quadratic in x and y per channel, so plain,
//! tinted, gradient and vignetted grounds all fit), fitted robustly so that
//! banners, price strips and logos on part of the border do not pull it.

/// A smooth background: its colour model and how far a pixel may differ from it.
#[derive(Clone, Copy, Debug)]
pub struct Background {
    /// The model's colour at the image centre.
    pub colour: [u8; 3],
    /// Largest channel difference from the model still counted as background.
    pub tolerance: u8,
    /// Share of border pixels within the tolerance.
    pub plain_share: f32,
    /// Per channel, the coefficients of 1, u, v, u^2, v^2, uv, with u and v
    /// the pixel centre's position in [-0.5, 0.5] across the image.
    model: [[f32; TERMS]; 3],
    /// Image size the model was fitted for.
    size: (u32, u32),
}

/// Width of the border ring the background is estimated from (pixels).
pub(crate) const RING: u32 = 3;

/// Terms of the quadratic colour model.
const TERMS: usize = 6;

/// The darkest a shadow makes the background (a factor on its colour).
pub const DARKEST_SHADOW: f32 = 0.55;

/// How far (a share of the background's channel) a shadow's colour may
/// stray from a plain darkening: shadows are grey, beige fabric is not.
pub const SHADOW_TINT: f32 = 0.03;

/// Largest channel step between neighbouring pixels inside a soft shadow.
pub const SHADOW_STEP: u8 = 5;

/// Reweighting rounds of the robust fit.
const ROUNDS: usize = 4;

fn terms(u: f32, v: f32) -> [f32; TERMS] {
    [1.0, u, v, u * u, v * v, u * v]
}

fn median(mut v: Vec<f32>) -> f32 {
    v.sort_unstable_by(f32::total_cmp);
    v[v.len() / 2]
}

/// Least-squares coefficients of `values` on `rows` (Gaussian elimination
/// on the normal equations, with a little ridge for degenerate rings).
fn least_squares(rows: &[[f32; TERMS]], values: &[f32]) -> [f32; TERMS] {
    let mut a = [[0f64; TERMS + 1]; TERMS];
    for (r, &y) in rows.iter().zip(values) {
        for i in 0..TERMS {
            for j in 0..TERMS {
                a[i][j] += (r[i] * r[j]) as f64;
            }
            a[i][TERMS] += (r[i] * y) as f64;
        }
    }
    let n = rows.len().max(1) as f64;
    (0..TERMS).for_each(|i| a[i][i] += 1e-6 * n);
    for col in 0..TERMS {
        let pivot = (col..TERMS).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs())).unwrap_or(col);
        a.swap(col, pivot);
        let p = a[col][col];
        for row in 0..TERMS {
            if row != col {
                let f = a[row][col] / p;
                for k in col..=TERMS {
                    a[row][k] -= f * a[col][k];
                }
            }
        }
    }
    std::array::from_fn(|i| (a[i][TERMS] / a[i][i]) as f32)
}

/// Whether pixel (x, y) of a `w` x `h` image lies within `ring` pixels of its border.
pub(crate) fn in_ring(x: u32, y: u32, w: u32, h: u32, ring: u32) -> bool {
    x < ring || y < ring || x + ring >= w || y + ring >= h
}

/// The pixels of the outer [`RING`] of `image`, with their positions.
fn ring_pixels(image: &image::RgbImage) -> impl Iterator<Item = (u32, u32, [u8; 3])> + '_ {
    let (w, h) = image.dimensions();
    image.enumerate_pixels().filter(move |(x, y, _)| in_ring(*x, *y, w, h, RING)).map(|(x, y, p)| (x, y, p.0))
}

/// The per-channel median of `pixels` (not empty).
pub fn median_colour(pixels: &[[u8; 3]]) -> [u8; 3] {
    std::array::from_fn(|c| {
        let mut v: Vec<u8> = pixels.iter().map(|p| p[c]).collect();
        v.sort_unstable();
        v[v.len() / 2]
    })
}

/// The colour of a plain ground: the per-channel median of the outer
/// [`RING`] of `image` (where the robust fit of [`Background`] starts).
pub fn border_colour(image: &image::RgbImage) -> [u8; 3] {
    median_colour(&ring_pixels(image).map(|(_, _, p)| p).collect::<Vec<_>>())
}

/// The distance below which a ring pixel counts as fitting the model: 2.5
/// median distances, at least 6 levels.
fn inlier_limit(median_distance: f32) -> f32 {
    (2.5 * median_distance).max(6.0)
}

impl Background {
    /// Estimates the background from the outer ring of `image`.
    pub fn from_border(image: &image::RgbImage) -> Self {
        let (w, h) = image.dimensions();
        let size = (w, h);
        let (rows, pixels): (Vec<[f32; TERMS]>, Vec<[u8; 3]>) =
            ring_pixels(image).map(|(x, y, p)| (terms(Self::coord(x, w), Self::coord(y, h)), p)).unzip();
        // Start from the median colour; then fit the quadratic to the ring
        // pixels near the current model, a few times over.
        let start = median_colour(&pixels);
        let mut model = [[0f32; TERMS]; 3];
        for (c, m) in model.iter_mut().enumerate() {
            m[0] = start[c] as f32;
        }
        let dist = |model: &[[f32; TERMS]; 3], r: &[f32; TERMS], p: &[u8; 3]| {
            (0..3).map(|c| (p[c] as f32 - dot(&model[c], r)).abs()).fold(0f32, f32::max)
        };
        for _ in 0..ROUNDS {
            let d: Vec<f32> = rows.iter().zip(&pixels).map(|(r, p)| dist(&model, r, p)).collect();
            let keep = inlier_limit(median(d.clone()));
            let inliers: Vec<usize> = (0..d.len()).filter(|&i| d[i] <= keep).collect();
            if inliers.len() < 4 * TERMS {
                break;
            }
            let sub: Vec<[f32; TERMS]> = inliers.iter().map(|&i| rows[i]).collect();
            for (c, m) in model.iter_mut().enumerate() {
                *m = least_squares(&sub, &inliers.iter().map(|&i| pixels[i][c] as f32).collect::<Vec<_>>());
            }
        }
        // The tolerance follows the noise of the ring pixels that fit the
        // model (JPEG, texture of the ground), within bounds.
        let mut d: Vec<f32> = rows.iter().zip(&pixels).map(|(r, p)| dist(&model, r, p)).collect();
        d.sort_unstable_by(f32::total_cmp);
        let keep = inlier_limit(d[d.len() / 2]);
        let fitting: Vec<f32> = d.iter().copied().filter(|&x| x <= keep).collect();
        let noise = fitting[(fitting.len() * 95 / 100).min(fitting.len() - 1)];
        let tolerance = (2.0 * noise + 3.0).clamp(3.0, 40.0) as u8;
        let plain = d.iter().filter(|&&x| x <= tolerance as f32).count();
        let colour = std::array::from_fn(|c| model[c][0].round().clamp(0.0, 255.0) as u8);
        Background { colour, tolerance, plain_share: plain as f32 / d.len().max(1) as f32, model, size }
    }

    fn coord(x: u32, n: u32) -> f32 {
        (x as f32 + 0.5) / n as f32 - 0.5
    }

    /// The model's colour at pixel (x, y).
    pub fn at(&self, x: u32, y: u32) -> [f32; 3] {
        let r = terms(Self::coord(x, self.size.0), Self::coord(y, self.size.1));
        std::array::from_fn(|c| dot(&self.model[c], &r))
    }

    /// This background with another tolerance.
    pub fn with_tolerance(&self, tolerance: u8) -> Self {
        Background { tolerance, ..*self }
    }

    /// Per pixel of a packed RGB buffer of the fitted size, whether it looks like background.
    pub fn matches_all(&self, rgb: &[u8]) -> Vec<bool> {
        let (w, h) = self.size;
        let t = self.tolerance as f32;
        (0..(w * h) as usize)
            .map(|i| {
                let m = self.at(i as u32 % w, i as u32 / w);
                (0..3).all(|c| (rgb[3 * i + c] as f32 - m[c]).abs() <= t)
            })
            .collect()
    }

    /// Per pixel of a packed RGB buffer of the fitted size that is not
    /// `background` already, whether it looks like the background in shadow:
    /// the same colour darkened by a common factor down to
    /// [`DARKEST_SHADOW`], and smooth (no neighbour differs by more than
    /// [`SHADOW_STEP`]), as a soft shadow is and a garment's edge is not.
    pub fn shadows(&self, rgb: &[u8], background: &[bool]) -> Vec<bool> {
        let (w, h) = self.size;
        let smooth = |i: usize| {
            let (x, y) = (i as u32 % w, i as u32 / w);
            let near = [(x > 0).then(|| i - 1), (x + 1 < w).then(|| i + 1), (y > 0).then(|| i - w as usize), (y + 1 < h).then(|| i + w as usize)];
            near.into_iter().flatten().all(|j| (0..3).all(|c| rgb[3 * i + c].abs_diff(rgb[3 * j + c]) <= SHADOW_STEP))
        };
        (0..(w * h) as usize)
            .map(|i| {
                if background[i] {
                    return false;
                }
                let m = self.at(i as u32 % w, i as u32 / w);
                let p: [f32; 3] = std::array::from_fn(|c| rgb[3 * i + c] as f32);
                let k = (p[0] + p[1] + p[2]) / (m[0] + m[1] + m[2]).max(1.0);
                (DARKEST_SHADOW..1.0).contains(&k) && (0..3).all(|c| (p[c] - k * m[c]).abs() <= 3.0 + SHADOW_TINT * m[c]) && smooth(i)
            })
            .collect()
    }
}

fn dot(a: &[f32; TERMS], b: &[f32; TERMS]) -> f32 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{Rgb, RgbImage};

    #[test]
    fn a_gradient_ground_with_a_banner_is_modelled_and_the_banner_left_out() {
        // A vertical gradient from 240 to 200, with a red banner along the top.
        let img = RgbImage::from_fn(100, 80, |_, y| if y < 8 { Rgb([200, 20, 20]) } else { Rgb([240 - (y / 2) as u8; 3]) });
        let bg = Background::from_border(&img);
        assert!(bg.tolerance <= 8, "tolerance {}", bg.tolerance);
        for y in [10u32, 40, 79] {
            let m = bg.at(50, y);
            assert!((m[0] - (240 - y / 2) as f32).abs() < 2.0, "row {y}: {m:?}");
        }
        assert!(bg.plain_share > 0.6 && bg.plain_share < 0.9, "{}", bg.plain_share);
    }
}
