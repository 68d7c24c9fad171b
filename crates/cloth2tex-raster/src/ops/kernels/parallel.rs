//! The parallel loops the kernels share: per-item outputs, lock-free
//! scatter-adds into per-thread accumulators, and channel-count dispatch.

use rayon::prelude::*;

/// Splits items `0..n` into one contiguous run per thread. Each run gets a
/// zeroed accumulator of `len` floats and its part of `out` (the same number
/// of floats per item, possibly none); `body(item, accumulator, slot)` runs
/// for each item, and the accumulators' sum is returned (scatter-adds
/// without locks, per-item outputs in the same pass). The runs are summed
/// in order, so on a given thread count every call gives the same floats.
pub(super) fn par_scatter(n: usize, len: usize, out: &mut [f32], body: impl Fn(usize, &mut [f32], &mut [f32]) + Sync) -> Vec<f32> {
    let stride = out.len() / n.max(1);
    let parts = rayon::current_num_threads().max(1);
    let chunk = n.div_ceil(parts).max(1);
    let mut runs = Vec::with_capacity(parts);
    let mut rest = out;
    for p in 0..parts {
        let items = ((p + 1) * chunk).min(n).saturating_sub(p * chunk);
        let (run, tail) = rest.split_at_mut(items * stride);
        runs.push((p * chunk, items, run));
        rest = tail;
    }
    runs.into_par_iter()
        .map(|(first, items, run)| {
            let mut acc = vec![0f32; len];
            for j in 0..items {
                body(first + j, &mut acc, &mut run[j * stride..(j + 1) * stride]);
            }
            acc
        })
        .collect::<Vec<_>>()
        .into_iter()
        .reduce(add_into)
        .unwrap_or_else(|| vec![0f32; len])
}

/// `a += b`, elementwise and in parallel (the reduction of per-thread
/// accumulators).
fn add_into(mut a: Vec<f32>, b: Vec<f32>) -> Vec<f32> {
    const CHUNK: usize = 1 << 15;
    a.par_chunks_mut(CHUNK).zip(b.par_chunks(CHUNK)).for_each(|(a, b)| a.iter_mut().zip(b).for_each(|(x, y)| *x += y));
    a
}

/// Fills `out` (items of `stride` floats) in parallel blocks of items:
/// `body(first item, block)`.
#[inline(always)]
pub(super) fn par_blocks(out: &mut [f32], stride: usize, body: impl Fn(usize, &mut [f32]) + Sync) {
    const BLOCK: usize = 2048;
    out.par_chunks_mut(BLOCK * stride).enumerate().for_each(|(b, block)| body(b * BLOCK, block));
}

/// Fills `out` (items of `stride` floats) in parallel: `body(item, slot)`.
#[inline(always)]
pub(super) fn par_items(out: &mut [f32], stride: usize, body: impl Fn(usize, &mut [f32]) + Sync) {
    par_blocks(out, stride, |first, block| {
        for (j, slot) in block.chunks_exact_mut(stride).enumerate() {
            body(first + j, slot);
        }
    });
}

/// The channel count of a kernel instance: `C` when it is fixed at compile
/// time (the per-channel loops then unroll), else the run-time `c` (`C` = 0).
#[inline(always)]
pub(super) fn width<const C: usize>(c: usize) -> usize {
    if C == 0 {
        c
    } else {
        C
    }
}

/// Calls `$f::<C>(args)` with `C` the channel count `$c` when it is 1 to 4,
/// else `$f::<0>(args)` (the count read at run time).
macro_rules! by_channels {
    ($c:expr, $f:ident($($arg:expr),*)) => {
        match $c {
            1 => $f::<1>($($arg),*),
            2 => $f::<2>($($arg),*),
            3 => $f::<3>($($arg),*),
            4 => $f::<4>($($arg),*),
            _ => $f::<0>($($arg),*),
        }
    };
}
pub(super) use by_channels;
