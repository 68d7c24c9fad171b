//! Helpers the cloth2tex crates' tests share (a dev-dependency only).

use std::path::PathBuf;

use burn::tensor::Tensor;
use cloth2tex_mesh::spec::SplitMix64;

/// A fresh, empty temporary folder for the test `name` (removed first if
/// an earlier run left it; one per process, so parallel test binaries do
/// not meet).
pub fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cloth2tex-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create a temporary folder");
    dir
}

/// `n` values drawn uniformly from `[lo, hi)` with `seed`.
pub fn random(n: usize, seed: u64, lo: f32, hi: f32) -> Vec<f32> {
    let mut r = SplitMix64(seed);
    (0..n).map(|_| lo + (hi - lo) * r.next_f32()).collect()
}

/// A float tensor's values, row-major, as f32.
pub fn values<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.into_data().convert::<f32>().try_to_vec::<f32>().expect("f32 values")
}
