//! The Pix2PixHD multiscale discriminator: PatchGANs (4x4 convolutions,
//! leaky ReLU 0.2, instance norm) on the full-size and on average-pooled
//! inputs. Each returns its intermediate feature maps, for the
//! feature-matching loss.

use burn::module::Module;
use burn::nn::pool::{AvgPool2d, AvgPool2dConfig};
use burn::nn::{InstanceNorm, InstanceNormConfig, PaddingConfig2d};
use burn::prelude::*;
use burn::tensor::activation::leaky_relu;
use serde::{Deserialize, Serialize};

use super::generator::conv;

/// Shape of a multiscale discriminator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct DiscriminatorConfig {
    /// Input channels (condition and image concatenated).
    pub input: usize,
    /// Channels of the first layer; doubled per layer up to 8x.
    pub channels: usize,
    /// Stride-2 layers per PatchGAN.
    pub layers: usize,
    /// PatchGANs, each on a half-size input of the previous one.
    pub scales: usize,
}

/// One layer: convolution, optional instance norm, leaky ReLU (none after the last).
#[derive(Module, Debug)]
struct Layer {
    conv: burn::nn::conv::Conv2d,
    norm: Option<InstanceNorm>,
    activate: bool,
}

/// One PatchGAN.
#[derive(Module, Debug)]
struct PatchGan {
    layers: Vec<Layer>,
}

impl PatchGan {
    fn new(c: &DiscriminatorConfig, device: &Device) -> Self {
        let padded = |i, o, s| conv(i, o, 4, s, 2, device);
        let mut layers = vec![Layer { conv: padded(c.input, c.channels, 2), norm: None, activate: true }];
        let mut nf = c.channels;
        for n in 1..=c.layers {
            let prev = nf;
            nf = (c.channels << n).min(c.channels * 8);
            let stride = if n == c.layers { 1 } else { 2 };
            layers.push(Layer { conv: padded(prev, nf, stride), norm: Some(InstanceNormConfig::new(nf).with_affine(false).init(device)), activate: true });
        }
        layers.push(Layer { conv: padded(nf, 1, 1), norm: None, activate: false });
        PatchGan { layers }
    }

    fn forward(&self, mut x: Tensor<4>) -> Vec<Tensor<4>> {
        let mut out = Vec::with_capacity(self.layers.len());
        for l in &self.layers {
            x = l.conv.forward(x);
            if let Some(n) = &l.norm {
                x = n.forward(x);
            }
            if l.activate {
                x = leaky_relu(x, 0.2);
            }
            out.push(x.clone());
        }
        out
    }
}

/// The multiscale discriminator.
#[derive(Module, Debug)]
pub struct Discriminator {
    scales: Vec<PatchGan>,
    pool: AvgPool2d,
}

impl Discriminator {
    /// A freshly initialised discriminator on `device`.
    pub fn new(config: &DiscriminatorConfig, device: &Device) -> Self {
        let pool = AvgPool2dConfig::new([3, 3])
            .with_strides([2, 2])
            .with_padding(PaddingConfig2d::Explicit(1, 1, 1, 1))
            .with_count_include_pad(false)
            .init();
        Discriminator { scales: (0..config.scales).map(|_| PatchGan::new(config, device)).collect(), pool }
    }

    /// Feature maps of every layer of every scale, full size first; the
    /// last map of each scale is its real/fake score map.
    pub fn forward(&self, mut x: Tensor<4>) -> Vec<Vec<Tensor<4>>> {
        let mut out = Vec::with_capacity(self.scales.len());
        for (i, d) in self.scales.iter().enumerate() {
            if i > 0 {
                x = self.pool.forward(x);
            }
            out.push(d.forward(x.clone()));
        }
        out
    }
}
