//! The Gaussian filter of SSIM: sigma 1.5, truncated at 3.5 sigma (11 taps),
//! borders mirrored (scipy's `reflect` mode: `d c b a | a b c d`).

const SIGMA: f64 = 1.5;
const RADIUS: i64 = 5;

/// The window's 11 taps (they sum to 1); the 2D window is their outer product.
pub fn taps() -> [f64; 11] {
    let mut k = [0.0; 11];
    for (i, t) in k.iter_mut().enumerate() {
        let x = i as f64 - RADIUS as f64;
        *t = (-x * x / (2.0 * SIGMA * SIGMA)).exp();
    }
    let s: f64 = k.iter().sum();
    k.map(|t| t / s)
}

/// Index `i` mirrored into `0..n` (half-sample symmetric).
fn mirror(mut i: i64, n: i64) -> usize {
    let period = 2 * n;
    i = i.rem_euclid(period);
    (if i >= n { period - 1 - i } else { i }) as usize
}

/// Separable Gaussian blur of a `w x h` row-major plane.
pub fn blur(src: &[f64], w: u32, h: u32) -> Vec<f64> {
    let (w, h) = (w as i64, h as i64);
    let k = taps();
    let mut tmp = vec![0.0; src.len()];
    for y in 0..h {
        for x in 0..w {
            tmp[(y * w + x) as usize] =
                (-RADIUS..=RADIUS).map(|d| k[(d + RADIUS) as usize] * src[(y * w) as usize + mirror(x + d, w)]).sum();
        }
    }
    let mut out = vec![0.0; src.len()];
    for y in 0..h {
        for x in 0..w {
            out[(y * w + x) as usize] =
                (-RADIUS..=RADIUS).map(|d| k[(d + RADIUS) as usize] * tmp[mirror(y + d, h) * w as usize + x as usize]).sum();
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirror_follows_scipy_reflect() {
        let idx: Vec<usize> = (-3..7).map(|i| mirror(i, 4)).collect();
        assert_eq!(idx, vec![2, 1, 0, 0, 1, 2, 3, 3, 2, 1]);
    }

    #[test]
    fn blur_keeps_constants_and_sums() {
        let c = blur(&[7.0; 30], 6, 5);
        assert!(c.iter().all(|v| (v - 7.0).abs() < 1e-12));
        assert!((taps().iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }
}
