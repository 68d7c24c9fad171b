//! The tabulated sigmoid of the soft silhouette against the formula in f64.

use crate::ops::kernels::soft_silhouette::{SigmoidTable, MIN_OPEN};

#[test]
fn table_matches_the_formula_over_the_range_in_use() {
    let table = SigmoidTable::get();
    let (mut worst_prob, mut worst_log) = (0f64, 0f64);
    for i in 0..=100_000 {
        // From the cut-off (about -9.2) to past the clamp, off the table's grid.
        let x = -9.5 + 24.0 * i as f64 / 100_000.0 + 1e-4;
        let prob = 1.0 / (1.0 + (-x).exp());
        let log_open = (1.0 - prob).max(MIN_OPEN as f64).ln();
        worst_prob = worst_prob.max((table.prob(x as f32) as f64 - prob).abs());
        worst_log = worst_log.max((table.log_open(x as f32) as f64 - log_open).abs());
    }
    // Interpolation error is below 5e-7; the rest is f32 rounding of x and
    // of values up to 13.8 (f32 spacing there: 1e-6).
    assert!(worst_prob < 2e-6, "sigmoid off by {worst_prob}");
    assert!(worst_log < 4e-6, "ln(1 - sigmoid) off by {worst_log}");
}

#[test]
fn clamp_point_is_where_one_minus_d_reaches_min_open() {
    let x = SigmoidTable::get().clamped() as f64;
    let open = 1.0 - 1.0 / (1.0 + (-x).exp());
    assert!((open / MIN_OPEN as f64 - 1.0).abs() < 1e-4, "1 - D = {open} at the clamp");
}
