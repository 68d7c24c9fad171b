//! Taking the studio light out of Phase I's texture.
//!
//! A catalog photo bakes its lighting into the texels Phase I recovers: a
//! sleeve turned from the key light comes out darker than the body in the
//! same fabric. Studio light is set up around the camera, so that shading
//! is mostly a smooth function of the surface normal in the camera's frame,
//! which the fitted mesh gives per texel ([`Coarse::normals`]). Its log is
//! modelled as a quadratic in the normal's components, and fitted to the
//! texture itself: neighbouring observed texels' differences of log
//! luminance are matched to the model's differences under an L1 loss
//! (iteratively reweighted least squares), so that the few large steps of
//! a print or a seam count as outliers and the many small steps of the
//! shading decide the fit. Differences fix the shading up to a constant:
//! a texel facing its camera squarely keeps its photographed colour.
//!
//! White light scales red, green and blue alike, so it leaves the
//! chromaticity (log red/green, log blue/green) unchanged. The
//! chromaticity's differences enter the fit as two more columns that are
//! not divided out: a step of luminance that comes with a change of hue
//! (a dye fading from green to pink across the garment) is the fabric's,
//! not the light's.

use image::{Rgba, RgbaImage};

use crate::Coarse;

/// Texels per side of the grid the shading is fitted on (the texture is
/// sampled every `side / FIT_SIDE` texels).
const FIT_SIDE: u32 = 256;
/// Offsets, in grid steps, of the texel pairs compared.
const STRIDES: [u32; 3] = [1, 2, 4];
/// Reweighting rounds of the L1 fit.
const ROUNDS: usize = 30;
/// Residual under which a pair's L1 weight stops growing.
const L1_FLOOR: f64 = 1e-3;
/// Fewest texel pairs the shading is fitted from; with fewer the texture is
/// left as it is.
const MIN_PAIRS: usize = 200;
/// Largest factor by which a texel is brightened or darkened.
const MAX_GAIN: f64 = 2.0;

/// Terms of the shading model: the normal's components and the squares of
/// x and y (z² = 1 - x² - y² for a unit normal).
const TERMS: usize = 5;
/// Columns of the fit: the shading terms, then the two chromaticities.
const COLUMNS: usize = TERMS + 2;

/// The fitted shading: log shading = `coefficients` . terms(normal),
/// zero for a normal facing the camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shading {
    /// Weights of x, y, z, x², y² of the normal.
    pub coefficients: [f64; TERMS],
}

impl Shading {
    /// The factor by which light scaled a texel of normal `n`, relative to
    /// one facing the camera, within `[1 / MAX_GAIN, MAX_GAIN]`.
    pub fn factor(&self, n: [f64; 3]) -> f64 {
        let log = dot(&self.coefficients, &terms(n)) - dot(&self.coefficients, &terms([0.0, 0.0, 1.0]));
        log.exp().clamp(1.0 / MAX_GAIN, MAX_GAIN)
    }
}

/// The shading fitted to `coarse`'s observed texels, if there are enough.
pub fn fit_shading(coarse: Coarse) -> Option<Shading> {
    let (w, h) = coarse.texture.dimensions();
    assert_eq!(coarse.normals.dimensions(), (w, h), "delighting needs the normal map");
    let step = w.max(h).div_ceil(FIT_SIDE).max(1);
    let (gw, gh) = (w.div_ceil(step), h.div_ceil(step));
    // Per grid point: the columns and the log luminance, if observed.
    let grid: Vec<Option<([f64; COLUMNS], f64)>> = (0..gh * gw)
        .map(|i| {
            let (x, y) = ((i % gw) * step, (i / gw) * step);
            let n = normal_at(coarse, x, y)?;
            let p = coarse.texture.get_pixel(x, y);
            let (t, c) = (terms(n), chromaticity(p));
            Some((std::array::from_fn(|k| if k < TERMS { t[k] } else { c[k - TERMS] }), log_luminance(p)))
        })
        .collect();
    let mut rows = Vec::new();
    for s in STRIDES {
        for (dx, dy) in [(s, 0), (0, s)] {
            for y in 0..gh.saturating_sub(dy) {
                for x in 0..gw.saturating_sub(dx) {
                    let (Some(a), Some(b)) = (grid[(y * gw + x) as usize], grid[((y + dy) * gw + x + dx) as usize]) else { continue };
                    rows.push((std::array::from_fn(|k| b.0[k] - a.0[k]), b.1 - a.1));
                }
            }
        }
    }
    if rows.len() < MIN_PAIRS {
        return None;
    }
    let mut weights = vec![1.0; rows.len()];
    let mut c = [0.0; COLUMNS];
    for _ in 0..ROUNDS {
        c = weighted_least_squares(&rows, &weights)?;
        for (w, (t, d)) in weights.iter_mut().zip(&rows) {
            *w = 1.0 / (d - dot(&c, t)).abs().max(L1_FLOOR);
        }
    }
    Some(Shading { coefficients: std::array::from_fn(|k| c[k]) })
}

/// `coarse`'s texture with the shading fitted to it divided out of its
/// observed texels (unchanged where too little was observed to fit it), and
/// the shading.
pub fn delight(coarse: Coarse) -> (RgbaImage, Option<Shading>) {
    let mut out = coarse.texture.clone();
    let Some(shading) = fit_shading(coarse) else { return (out, None) };
    for (x, y, p) in out.enumerate_pixels_mut() {
        if let Some(n) = normal_at(coarse, x, y) {
            let f = shading.factor(n);
            let lit = |c: u8| (c as f64 / f).round().clamp(0.0, 255.0) as u8;
            *p = Rgba([lit(p[0]), lit(p[1]), lit(p[2]), p[3]]);
        }
    }
    (out, Some(shading))
}

/// The decoded normal at an observed texel inside the panels.
fn normal_at(coarse: Coarse, x: u32, y: u32) -> Option<[f64; 3]> {
    if coarse.observed.get_pixel(x, y)[0] < 128 || coarse.panels.get_pixel(x, y)[0] < 128 {
        return None;
    }
    let n = coarse.normals.get_pixel(x, y).0.map(|c| c as f64 / 127.5 - 1.0);
    let length = dot(&n, &n).sqrt();
    (length > 0.5).then(|| n.map(|c| c / length))
}

fn terms([x, y, z]: [f64; 3]) -> [f64; TERMS] {
    [x, y, z, x * x, y * y]
}

/// Log of the mean of the red, green and blue channels (0-255, floored at 2).
fn log_luminance(p: &Rgba<u8>) -> f64 {
    ((p[0] as f64 + p[1] as f64 + p[2] as f64) / 3.0).max(2.0).ln()
}

/// Log red/green and log blue/green (channels floored at 2): unchanged by white light.
fn chromaticity(p: &Rgba<u8>) -> [f64; 2] {
    let log = |c: u8| (c as f64).max(2.0).ln();
    [log(p[0]) - log(p[1]), log(p[2]) - log(p[1])]
}

fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

/// Minimises sum w (d - c . t)² over c (with a tiny ridge); none if the
/// system is singular.
fn weighted_least_squares(rows: &[([f64; COLUMNS], f64)], weights: &[f64]) -> Option<[f64; COLUMNS]> {
    let mut a = [[0.0; COLUMNS]; COLUMNS];
    let mut b = [0.0; COLUMNS];
    for ((t, d), w) in rows.iter().zip(weights) {
        for i in 0..COLUMNS {
            b[i] += w * t[i] * d;
            for j in 0..COLUMNS {
                a[i][j] += w * t[i] * t[j];
            }
        }
    }
    let scale = (0..COLUMNS).map(|i| a[i][i]).fold(0.0, f64::max);
    for (i, row) in a.iter_mut().enumerate() {
        row[i] += 1e-9 * scale + 1e-12;
    }
    cholesky_solve(a, b)
}

/// Solves `a x = b` for a symmetric positive definite `a`.
fn cholesky_solve<const N: usize>(a: [[f64; N]; N], b: [f64; N]) -> Option<[f64; N]> {
    let mut l = [[0.0; N]; N];
    for i in 0..N {
        for j in 0..=i {
            let s = a[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            if i == j {
                if s <= 0.0 {
                    return None;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    let mut y = [0.0; N];
    for i in 0..N {
        y[i] = (b[i] - (0..i).map(|k| l[i][k] * y[k]).sum::<f64>()) / l[i][i];
    }
    let mut x = [0.0; N];
    for i in (0..N).rev() {
        x[i] = (y[i] - (i + 1..N).map(|k| l[k][i] * x[k]).sum::<f64>()) / l[i][i];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{GrayImage, Luma, RgbImage};

    const SIDE: u32 = 128;

    /// A cylinder's normals across the texture (turning from -60 to 60
    /// degrees along x, tilting up to 20 degrees along y), encoded.
    fn cylinder() -> RgbImage {
        RgbImage::from_fn(SIDE, SIDE, |x, y| {
            let (a, b) = ((x as f64 / SIDE as f64 - 0.5) * 120f64.to_radians(), (y as f64 / SIDE as f64 - 0.5) * 40f64.to_radians());
            let n = [a.sin() * b.cos(), -b.sin(), a.cos() * b.cos()];
            image::Rgb(n.map(|c| ((c + 1.0) * 127.5).round() as u8))
        })
    }

    /// A print: stripes of three colours with dots of a fourth.
    fn albedo() -> RgbaImage {
        let colours = [[200, 60, 50], [40, 90, 160], [220, 200, 120], [30, 30, 30]];
        RgbaImage::from_fn(SIDE, SIDE, |x, y| {
            let dot = (x % 16).abs_diff(8).pow(2) + (y % 16).abs_diff(8).pow(2) < 9;
            let c = if dot { colours[3] } else { colours[((x + y / 2) / 11 % 3) as usize] };
            Rgba([c[0], c[1], c[2], 255])
        })
    }

    fn all(v: u8) -> GrayImage {
        GrayImage::from_pixel(SIDE, SIDE, Luma([v]))
    }

    fn shaded(albedo: &RgbaImage, normals: &RgbImage, shading: &Shading) -> RgbaImage {
        let mut out = albedo.clone();
        for (x, y, p) in out.enumerate_pixels_mut() {
            let n = normals.get_pixel(x, y).0.map(|c| c as f64 / 127.5 - 1.0);
            let f = shading.factor(n);
            (0..3).for_each(|c| p[c] = (p[c] as f64 * f).round().clamp(0.0, 255.0) as u8);
        }
        out
    }

    fn mean_abs(a: &RgbaImage, b: &RgbaImage) -> f64 {
        a.pixels().zip(b.pixels()).map(|(p, q)| (0..3).map(|c| (p[c] as f64 - q[c] as f64).abs()).sum::<f64>()).sum::<f64>() / (3 * a.len() / 4) as f64
    }

    #[test]
    fn a_known_shading_is_found_and_divided_out_despite_the_print() {
        // A key light from the upper left: the right side falls to about 0.6.
        let truth = Shading { coefficients: [-0.35, 0.2, 0.3, -0.1, 0.05] };
        let (normals, albedo, observed) = (cylinder(), albedo(), all(255));
        let photo = shaded(&albedo, &normals, &truth);
        let coarse = Coarse { texture: &photo, observed: &observed, panels: &observed, normals: &normals };
        let (delit, fitted) = delight(coarse);
        let fitted = fitted.expect("enough texels to fit");
        for n in [[0.8, 0.0, 0.6], [-0.8, 0.0, 0.6], [0.0, 0.3, 0.95]] {
            assert!((fitted.factor(n) / truth.factor(n) - 1.0).abs() < 0.03, "{n:?}: {} against {}", fitted.factor(n), truth.factor(n));
        }
        let (before, after) = (mean_abs(&photo, &albedo), mean_abs(&delit, &albedo));
        assert!(before > 15.0 && after < 2.0, "mean error {before:.2} -> {after:.2}");
    }

    #[test]
    fn an_unlit_texture_is_left_as_it_is() {
        let (normals, albedo, observed) = (cylinder(), albedo(), all(255));
        let coarse = Coarse { texture: &albedo, observed: &observed, panels: &observed, normals: &normals };
        let (delit, fitted) = delight(coarse);
        let fitted = fitted.expect("enough texels to fit");
        for n in [[0.85, 0.0, 0.5], [-0.85, 0.0, 0.5]] {
            assert!((fitted.factor(n) - 1.0).abs() < 0.01, "{n:?}: {}", fitted.factor(n));
        }
        assert!(mean_abs(&delit, &albedo) < 0.5);
    }

    #[test]
    fn a_dye_fading_across_the_garment_is_not_read_as_light() {
        // Green fading to pink from left to right, as the normal turns: unlit,
        // the luminance rises with the normal's x like a key light from the right.
        // Read by luminance alone, it was light: factors 0.69 and 1.30 at the
        // two sides, a mean change of 24 levels. The chromaticity columns
        // explain most of it (0.91 and 1.13, 8 levels; a hue that changes
        // along a curve is not a linear function of luminance).
        let (green, pink) = ([50.0, 150.0, 80.0], [250.0, 140.0, 170.0]);
        let dye = RgbaImage::from_fn(SIDE, SIDE, |x, _| {
            let t = x as f64 / (SIDE - 1) as f64;
            let c: [u8; 3] = std::array::from_fn(|k| (green[k] * (1.0 - t) + pink[k] * t).round() as u8);
            Rgba([c[0], c[1], c[2], 255])
        });
        let (normals, observed) = (cylinder(), all(255));
        let (delit, fitted) = delight(Coarse { texture: &dye, observed: &observed, panels: &observed, normals: &normals });
        let fitted = fitted.expect("enough texels to fit");
        for n in [[0.85, 0.0, 0.5], [-0.85, 0.0, 0.5]] {
            assert!((fitted.factor(n) - 1.0).abs() < 0.15, "{n:?}: {}", fitted.factor(n));
        }
        assert!(mean_abs(&delit, &dye) < 12.0, "mean change {:.2}", mean_abs(&delit, &dye));
    }

    #[test]
    fn texels_not_observed_are_not_read_nor_changed() {
        let (normals, albedo) = (cylinder(), albedo());
        let photo = shaded(&albedo, &normals, &Shading { coefficients: [-0.35, 0.2, 0.3, -0.1, 0.05] });
        // Only a 6 x 6 corner observed: too few pairs to fit from.
        let observed = GrayImage::from_fn(SIDE, SIDE, |x, y| Luma([if x < 6 && y < 6 { 255 } else { 0 }]));
        let (delit, fitted) = delight(Coarse { texture: &photo, observed: &observed, panels: &all(255), normals: &normals });
        assert!(fitted.is_none());
        assert_eq!(delit, photo);
        // Half observed: the other half keeps its texels.
        let half = GrayImage::from_fn(SIDE, SIDE, |x, _| Luma([if x < SIDE / 2 { 255 } else { 0 }]));
        let (delit, fitted) = delight(Coarse { texture: &photo, observed: &half, panels: &all(255), normals: &normals });
        assert!(fitted.is_some());
        assert!(delit.enumerate_pixels().filter(|(x, ..)| *x >= SIDE / 2).all(|(x, y, p)| p == photo.get_pixel(x, y)));
    }
}
