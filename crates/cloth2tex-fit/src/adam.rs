//! Adam on a flat parameter vector (the graph's few thousand numbers).

/// Adam state (betas 0.9 / 0.999).
pub struct Adam {
    m: Vec<f32>,
    v: Vec<f32>,
    t: i32,
}

impl Adam {
    /// Fresh state for `n` parameters.
    pub fn new(n: usize) -> Self {
        Adam { m: vec![0.0; n], v: vec![0.0; n], t: 0 }
    }

    /// One update of `params` from `grad` with per-parameter learning rates.
    pub fn step(&mut self, params: &mut [f32], grad: &[f32], lr: &[f32]) {
        let (b1, b2, eps) = (0.9f32, 0.999f32, 1e-8f32);
        self.t += 1;
        let (c1, c2) = (1.0 - b1.powi(self.t), 1.0 - b2.powi(self.t));
        for i in 0..params.len() {
            let g = if grad[i].is_finite() { grad[i] } else { 0.0 };
            self.m[i] = b1 * self.m[i] + (1.0 - b1) * g;
            self.v[i] = b2 * self.v[i] + (1.0 - b2) * g * g;
            params[i] -= lr[i] * (self.m[i] / c1) / ((self.v[i] / c2).sqrt() + eps);
        }
    }
}
