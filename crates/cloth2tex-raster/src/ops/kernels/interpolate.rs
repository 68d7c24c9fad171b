//! Attribute interpolation over a raster, forward and backward.

use super::parallel::{by_channels, par_items, par_scatter, width};

/// The attribute corners of pixel `i`'s face, or `None` on background.
#[inline(always)]
fn corner_rows(f: i64, attr_faces: &[[u32; 3]]) -> Option<[u32; 3]> {
    usize::try_from(f).ok().map(|f| attr_faces[f])
}

/// Per-pixel attributes: `attr` is `[A, C]`, `attr_faces` indexes it per face corner.
pub fn interpolate_forward(attr: &[f32], c: usize, attr_faces: &[[u32; 3]], face_ids: &[i64], bary: &[f32]) -> Vec<f32> {
    by_channels!(c, interpolate_fwd(attr, c, attr_faces, face_ids, bary))
}

fn interpolate_fwd<const C: usize>(attr: &[f32], c: usize, attr_faces: &[[u32; 3]], face_ids: &[i64], bary: &[f32]) -> Vec<f32> {
    let mut out = vec![0f32; face_ids.len() * width::<C>(c)];
    par_items(&mut out, width::<C>(c), |i, px| {
        let c = width::<C>(c);
        let Some(t) = corner_rows(face_ids[i], attr_faces) else { return };
        for k in 0..3 {
            let (b, a) = (bary[3 * i + k], &attr[t[k] as usize * c..][..c]);
            for ch in 0..c {
                px[ch] += b * a[ch];
            }
        }
    });
    out
}

/// Gradients of `interpolate_forward` for the attributes (when
/// `attr_grad`; else an empty vector) and the barycentrics.
pub fn interpolate_backward(
    attr: &[f32],
    c: usize,
    attr_faces: &[[u32; 3]],
    face_ids: &[i64],
    bary: &[f32],
    grad: &[f32],
    attr_grad: bool,
) -> (Vec<f32>, Vec<f32>) {
    by_channels!(c, interpolate_bwd(attr, c, attr_faces, face_ids, bary, grad, attr_grad))
}

fn interpolate_bwd<const C: usize>(
    attr: &[f32],
    c: usize,
    attr_faces: &[[u32; 3]],
    face_ids: &[i64],
    bary: &[f32],
    grad: &[f32],
    attr_grad: bool,
) -> (Vec<f32>, Vec<f32>) {
    let mut g_bary = vec![0f32; bary.len()];
    let len = if attr_grad { attr.len() } else { 0 };
    let g_attr = par_scatter(face_ids.len(), len, &mut g_bary, |i, g_attr, gb| {
        let c = width::<C>(c);
        let Some(t) = corner_rows(face_ids[i], attr_faces) else { return };
        let g = &grad[i * c..][..c];
        for k in 0..3 {
            let base = t[k] as usize * c;
            let a = &attr[base..][..c];
            gb[k] = (0..c).map(|ch| a[ch] * g[ch]).sum();
            if attr_grad {
                let (b, ga) = (bary[3 * i + k], &mut g_attr[base..][..c]);
                for ch in 0..c {
                    ga[ch] += b * g[ch];
                }
            }
        }
    });
    (g_attr, g_bary)
}

