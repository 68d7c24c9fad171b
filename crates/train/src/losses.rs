//! The GAN losses: least squares (LSGAN), feature matching between the
//! discriminator's layers on real and generated inputs, and L1 and SSIM
//! inside the UV panels.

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

/// `t` padded by `p` on both sides of dimension `dim`, half-sample
/// symmetric (`d c b a | a b c d`), as the evaluation's blur mirrors.
fn mirrored(t: Tensor<4>, dim: usize, p: usize) -> Tensor<4> {
    let n = t.dims()[dim];
    let before = t.clone().narrow(dim, 0, p).flip([dim]);
    let after = t.clone().narrow(dim, n - p, p).flip([dim]);
    Tensor::cat(vec![before, t, after], dim)
}

/// One minus the mean SSIM, over the texels where `mask` `[1, 1, H, W]`
/// is 1, of `a` and `b` `[1, 3, H, W]` in [-1, 1]: the evaluation's SSIM
/// (Gaussian window, 8-bit stabilisers, mirrored borders, the images black
/// outside the mask), made differentiable.
pub fn ssim_loss(a: Tensor<4>, b: Tensor<4>, mask: Tensor<4>) -> Tensor<1> {
    let device = a.device();
    let c = a.dims()[1];
    let to_levels = |x: Tensor<4>| (x * mask.clone() + mask.clone() - 1.0) * 127.5 + 127.5;
    let (x, y) = (to_levels(a), to_levels(b));
    let taps = cloth2tex_metrics::ssim_window();
    let kernel: Vec<f32> = (0..c).flat_map(|_| (0..121).map(|i| (taps[i / 11] * taps[i % 11]) as f32)).collect();
    let weight = Tensor::<4>::from_data(TensorData::new(kernel, [c, 1, 11, 11]), &device);
    let window = |t: Tensor<4>| {
        let padded = mirrored(mirrored(t, 2, 5), 3, 5);
        burn::tensor::module::conv2d(padded, weight.clone(), None, burn::tensor::ops::ConvOptions::new([1, 1], [0, 0], [1, 1], c))
    };
    let (ux, uy) = (window(x.clone()), window(y.clone()));
    let vx = window(x.clone() * x.clone()) - ux.clone() * ux.clone();
    let vy = window(y.clone() * y.clone()) - uy.clone() * uy.clone();
    let vxy = window(x * y) - ux.clone() * uy.clone();
    let (c1, c2) = (cloth2tex_metrics::C1 as f32, cloth2tex_metrics::C2 as f32);
    let map = ((ux.clone() * uy.clone() * 2.0 + c1) * (vxy * 2.0 + c2)) / ((ux.clone() * ux + uy.clone() * uy + c1) * (vx + vy + c2));
    let count = mask.clone().sum() * c as f32 + 1e-6;
    -(map * mask).sum() / count + 1.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use cloth2tex_mesh::spec::SplitMix64;
    use image::{GrayImage, Luma, Rgba, RgbaImage};

    fn tensor(img: &RgbaImage, device: &Device) -> Tensor<4> {
        let (w, h) = img.dimensions();
        let v: Vec<f32> = (0..3).flat_map(|c| img.pixels().map(move |p| p[c] as f32 / 127.5 - 1.0)).collect();
        Tensor::from_data(TensorData::new(v, [1, 3, h as usize, w as usize]), device)
    }

    #[test]
    fn ssim_loss_is_one_minus_the_evaluations_ssim() {
        let device = Device::flex();
        let mut rng = SplitMix64(7);
        let (w, h) = (23, 19);
        let truth = RgbaImage::from_fn(w, h, |x, y| Rgba([(x * 11) as u8, (y * 13) as u8, ((x + y) * 5) as u8, 255]));
        let noisy = RgbaImage::from_fn(w, h, |x, y| {
            let p = truth.get_pixel(x, y);
            Rgba(std::array::from_fn(|c| if c == 3 { 255 } else { (p[c] as f32 + 60.0 * (rng.next_f32() - 0.5)).clamp(0.0, 255.0) as u8 }))
        });
        let panels = GrayImage::from_fn(w, h, |x, y| Luma([if x > 3 && y + x < 30 { 255 } else { 0 }]));
        let mask = Tensor::<4>::from_data(TensorData::new(panels.pixels().map(|p| (p[0] / 255) as f32).collect::<Vec<f32>>(), [1, 1, h as usize, w as usize]), &device);
        let expected = cloth2tex_eval::score(&noisy, &truth, &panels).ssim;
        assert!(expected < 0.9, "the noise must matter: {expected}");
        let loss = ssim_loss(tensor(&noisy, &device), tensor(&truth, &device), mask.clone()).into_scalar::<f32>() as f64;
        assert!((1.0 - loss - expected).abs() < 1e-4, "1 - loss {} against the evaluation's {expected}", 1.0 - loss);
        let same = ssim_loss(tensor(&truth, &device), tensor(&truth, &device), mask).into_scalar::<f32>();
        assert!(same.abs() < 1e-5, "{same}");
    }
}
