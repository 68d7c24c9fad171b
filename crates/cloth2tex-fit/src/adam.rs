//! Adam on a flat parameter vector (the graph's few thousand numbers).

/// Adam state (betas 0.9 / 0.999).
pub struct Adam {
    m: Vec<f32>,
    v: Vec<f32>,
    t: i32,
    /// Parameter groups (index lists) normalised by one shared second
    /// moment (their largest) instead of one per parameter; empty: plain Adam.
    uniform: Vec<Vec<usize>>,
}

impl Adam {
    /// Fresh state for `n` parameters (plain Adam).
    pub fn new(n: usize) -> Self {
        Adam { m: vec![0.0; n], v: vec![0.0; n], t: 0, uniform: Vec::new() }
    }

    /// Fresh state for `n` parameters where each group's step is scaled by
    /// the group's largest gradient magnitude: parameters with small
    /// gradients take proportionally small steps, instead of full-size
    /// steps that random-walk them.
    pub fn uniform(n: usize, groups: Vec<Vec<usize>>) -> Self {
        Adam { uniform: groups, ..Adam::new(n) }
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
        }
        let mut scale: Vec<f32> = self.v.iter().map(|v| (v / c2).sqrt()).collect();
        for group in &self.uniform {
            let top = group.iter().map(|&i| scale[i]).fold(0.0, f32::max);
            group.iter().for_each(|&i| scale[i] = top);
        }
        for i in 0..params.len() {
            params[i] -= lr[i] * (self.m[i] / c1) / (scale[i] + eps);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_steps_are_proportional_to_the_gradients() {
        let (mut plain, mut shared) = (Adam::new(2), Adam::uniform(2, vec![vec![0, 1]]));
        let (mut a, mut b) = ([0f32; 2], [0f32; 2]);
        plain.step(&mut a, &[1.0, 0.01], &[0.1, 0.1]);
        shared.step(&mut b, &[1.0, 0.01], &[0.1, 0.1]);
        // Plain Adam's first step is lr * sign(g) for every parameter.
        assert!((a[0] + 0.1).abs() < 1e-5 && (a[1] + 0.1).abs() < 1e-5, "{a:?}");
        assert!((b[0] + 0.1).abs() < 1e-5 && (b[1] + 0.001).abs() < 1e-6, "{b:?}");
    }
}
