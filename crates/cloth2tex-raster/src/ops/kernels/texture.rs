//! Bilinear texture lookup, forward and backward.

use glam::Vec2;

use super::parallel::{by_channels, par_blocks, par_scatter, width};

/// The four texels and weights of a bilinear lookup at `uv` (v up, texel
/// centres at half-integers, clamped at the borders), plus the derivatives
/// of the interpolation fractions with respect to u and v (0 where clamped).
#[derive(Clone, Copy, Debug)]
pub struct Bilinear {
    /// Texel indices (row-major): (x0,y0), (x1,y0), (x0,y1), (x1,y1).
    pub texels: [usize; 4],
    /// Horizontal and vertical fractions.
    pub frac: Vec2,
    /// d frac.x / du and d frac.y / dv.
    pub dfrac: Vec2,
}

impl Bilinear {
    /// The lookup at `uv` in a `tw` x `th` texture.
    #[inline(always)]
    pub fn at(uv: Vec2, tw: usize, th: usize) -> Self {
        #[inline(always)]
        fn axis(t: f32, n: usize, scale: f32) -> (usize, usize, f32, f32) {
            // Signed conversions only: unsigned ones cost several instructions.
            let last = (n as i32 - 1) as f32;
            let raw = t * (n as i32) as f32 - 0.5;
            let x = raw.clamp(0.0, last);
            // x >= 0, so truncation is floor (and avoids a libm call).
            let i0 = (x as i32).min(n as i32 - 2).max(0) as usize;
            let i1 = (i0 + 1).min(n - 1);
            let slope = if raw > 0.0 && raw < last { scale * (n as i32) as f32 } else { 0.0 };
            (i0, i1, x - i0 as i32 as f32, slope)
        }
        let (x0, x1, fx, dx) = axis(uv.x, tw, 1.0);
        let (y0, y1, fy, dy) = axis(1.0 - uv.y, th, -1.0);
        Bilinear {
            texels: [y0 * tw + x0, y0 * tw + x1, y1 * tw + x0, y1 * tw + x1],
            frac: Vec2::new(fx, fy),
            dfrac: Vec2::new(dx, dy),
        }
    }

    /// Weights of the four texels.
    #[inline(always)]
    pub fn weights(&self) -> [f32; 4] {
        let Vec2 { x: fx, y: fy } = self.frac;
        [(1.0 - fx) * (1.0 - fy), fx * (1.0 - fy), (1.0 - fx) * fy, fx * fy]
    }
}

/// Bilinear sampling of `tex` (`[th, tw, c]`) at `uv` (`[n, 2]`) -> `[n, c]`.
pub fn texture_forward(tex: &[f32], tw: usize, th: usize, c: usize, uv: &[f32]) -> Vec<f32> {
    by_channels!(c, texture_fwd(tex, tw, th, c, uv))
}

fn texture_fwd<const C: usize>(tex: &[f32], tw: usize, th: usize, c: usize, uv: &[f32]) -> Vec<f32> {
    let mut out = vec![0f32; uv.len() / 2 * width::<C>(c)];
    par_blocks(&mut out, width::<C>(c), |first, block| {
        let c = width::<C>(c);
        // A pixel at the previous pixel's UV copies its colour: a run of
        // background pixels (all at UV 0) costs one lookup.
        let mut prev = None;
        for j in 0..block.len() / c {
            let at = Vec2::new(uv[2 * (first + j)], uv[2 * (first + j) + 1]);
            if prev == Some(at) {
                block.copy_within((j - 1) * c..j * c, j * c);
                continue;
            }
            prev = Some(at);
            let s = Bilinear::at(at, tw, th);
            let px = &mut block[j * c..][..c];
            for (&t, wgt) in s.texels.iter().zip(s.weights()) {
                let texel = &tex[t * c..][..c];
                for ch in 0..c {
                    px[ch] += wgt * texel[ch];
                }
            }
        }
    });
    out
}

/// Gradients of `texture_forward` for the texture and the UVs. Pixels with
/// a zero output gradient (background under a mask) are skipped.
pub fn texture_backward(tex: &[f32], tw: usize, th: usize, c: usize, uv: &[f32], grad: &[f32]) -> (Vec<f32>, Vec<f32>) {
    by_channels!(c, texture_bwd(tex, tw, th, c, uv, grad))
}

fn texture_bwd<const C: usize>(tex: &[f32], tw: usize, th: usize, c: usize, uv: &[f32], grad: &[f32]) -> (Vec<f32>, Vec<f32>) {
    let mut g_uv = vec![0f32; uv.len()];
    let g_tex = par_scatter(uv.len() / 2, tex.len(), &mut g_uv, |i, g_tex, gu| {
        let c = width::<C>(c);
        let g = &grad[i * c..][..c];
        if g.iter().all(|&v| v == 0.0) {
            return;
        }
        let s = Bilinear::at(Vec2::new(uv[2 * i], uv[2 * i + 1]), tw, th);
        let Vec2 { x: fx, y: fy } = s.frac;
        // Per texel, its weight's share of the gradient and g . colour.
        let mut dots = [0f32; 4];
        for (k, wgt) in s.weights().into_iter().enumerate() {
            let t = s.texels[k] * c;
            let (texel, gt) = (&tex[t..][..c], &mut g_tex[t..][..c]);
            for ch in 0..c {
                gt[ch] += wgt * g[ch];
                dots[k] += g[ch] * texel[ch];
            }
        }
        // Differences of the dots: a flat texture gives exactly no UV gradient.
        let du = (1.0 - fy) * (dots[1] - dots[0]) + fy * (dots[3] - dots[2]);
        let dv = (1.0 - fx) * (dots[2] - dots[0]) + fx * (dots[3] - dots[1]);
        gu[0] = du * s.dfrac.x;
        gu[1] = dv * s.dfrac.y;
    });
    (g_tex, g_uv)
}

