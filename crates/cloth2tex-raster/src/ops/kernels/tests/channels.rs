//! The per-pixel kernels come in instances with the channel count fixed at
//! compile time (1 to 4) and one that reads it at run time (5 and more).
//! Channels never mix, so every instance must give, channel by channel, what
//! the one-channel instance gives on that channel alone (forward and
//! backward); the per-pixel UV and barycentric gradients are the sums of the
//! single-channel ones.

use cloth2tex_test_support::random;

use crate::ops::kernels;

/// Channel `ch` of interleaved `values` with `c` channels.
fn channel(values: &[f32], c: usize, ch: usize) -> Vec<f32> {
    values.iter().skip(ch).step_by(c).copied().collect()
}

fn assert_close(a: &[f32], b: &[f32], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= 1e-5 * (1.0 + y.abs()), "{what}[{i}]: {x} vs {y}");
    }
}

/// 64 pixels over 4 faces of 6 attribute rows; some pixels background.
fn raster() -> (Vec<[u32; 3]>, Vec<i64>, Vec<f32>) {
    let faces = vec![[0, 1, 2], [2, 3, 4], [4, 5, 0], [1, 3, 5]];
    let ids: Vec<i64> = (0..64).map(|i| if i % 5 == 0 { kernels::BACKGROUND } else { i % 4 }).collect();
    let bary = random(64 * 3, 3, 0.0, 1.0);
    (faces, ids, bary)
}

#[test]
fn interpolate_instances_agree_channel_by_channel() {
    let (faces, ids, bary) = raster();
    for c in [2, 3, 4, 5, 7] {
        let attr = random(6 * c, 10 + c as u64, -1.0, 1.0);
        let grad = random(64 * c, 20 + c as u64, -1.0, 1.0);
        let out = kernels::interpolate_forward(&attr, c, &faces, &ids, &bary);
        let (g_attr, g_bary) = kernels::interpolate_backward(&attr, c, &faces, &ids, &bary, &grad, true);
        let mut g_bary_sum = vec![0f32; g_bary.len()];
        for ch in 0..c {
            let a1 = channel(&attr, c, ch);
            let g1 = channel(&grad, c, ch);
            assert_close(&channel(&out, c, ch), &kernels::interpolate_forward(&a1, 1, &faces, &ids, &bary), &format!("c={c} out"));
            let (ga1, gb1) = kernels::interpolate_backward(&a1, 1, &faces, &ids, &bary, &g1, true);
            assert_close(&channel(&g_attr, c, ch), &ga1, &format!("c={c} attribute gradient"));
            g_bary_sum.iter_mut().zip(gb1).for_each(|(s, g)| *s += g);
        }
        assert_close(&g_bary, &g_bary_sum, &format!("c={c} barycentric gradient"));
    }
}

#[test]
fn texture_instances_agree_channel_by_channel() {
    let (tw, th, n) = (5, 4, 50);
    let uv = random(2 * n, 4, -0.1, 1.1);
    for c in [2, 3, 4, 5, 7] {
        let tex = random(tw * th * c, 30 + c as u64, 0.0, 1.0);
        let grad: Vec<f32> = random(n * c, 40 + c as u64, -1.0, 1.0).iter().enumerate().map(|(i, &g)| if i / c % 7 == 0 { 0.0 } else { g }).collect();
        let out = kernels::texture_forward(&tex, tw, th, c, &uv);
        let (g_tex, g_uv) = kernels::texture_backward(&tex, tw, th, c, &uv, &grad);
        let mut g_uv_sum = vec![0f32; g_uv.len()];
        for ch in 0..c {
            let t1 = channel(&tex, c, ch);
            let g1 = channel(&grad, c, ch);
            assert_close(&channel(&out, c, ch), &kernels::texture_forward(&t1, tw, th, 1, &uv), &format!("c={c} out"));
            let (gt1, gu1) = kernels::texture_backward(&t1, tw, th, 1, &uv, &g1);
            assert_close(&channel(&g_tex, c, ch), &gt1, &format!("c={c} texture gradient"));
            g_uv_sum.iter_mut().zip(gu1).for_each(|(s, g)| *s += g);
        }
        assert_close(&g_uv, &g_uv_sum, &format!("c={c} uv gradient"));
    }
}
