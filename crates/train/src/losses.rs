//! The GAN losses: least squares (LSGAN), feature matching between the
//! discriminator's layers on real and generated inputs, and L1 inside the
//! UV panels.

use burn::prelude::*;

/// LSGAN loss of score maps against `target` (1 real, 0 fake), mean over scales.
pub fn lsgan(outputs: &[Vec<Tensor<4>>], target: f32) -> Tensor<1> {
    let n = outputs.len() as f32;
    outputs
        .iter()
        .map(|layers| (layers.last().expect("a score map").clone() - target).powf_scalar(2.0).mean())
        .reduce(|a, b| a + b)
        .expect("a scale")
        / n
}

/// Pix2PixHD's feature matching: L1 between fake and (detached) real
/// features of every layer but the score map, weighted 4 / (layers + 1) per
/// layer and 1 / scales per scale.
pub fn feature_matching(fake: &[Vec<Tensor<4>>], real: &[Vec<Tensor<4>>]) -> Tensor<1> {
    let scales = fake.len() as f32;
    let mut total: Option<Tensor<1>> = None;
    for (f, r) in fake.iter().zip(real) {
        let layer_weight = 4.0 / f.len() as f32;
        for (a, b) in f.iter().zip(r).take(f.len() - 1) {
            let term = (a.clone() - b.clone().detach()).abs().mean() * (layer_weight / scales);
            total = Some(match total {
                Some(t) => t + term,
                None => term,
            });
        }
    }
    total.expect("features")
}

/// Mean absolute error over the texels where `mask` `[1, 1, H, W]` is 1.
pub fn masked_l1(a: Tensor<4>, b: Tensor<4>, mask: Tensor<4>) -> Tensor<1> {
    let count = mask.clone().sum() * 3.0 + 1e-6;
    ((a - b).abs() * mask).sum() / count
}
