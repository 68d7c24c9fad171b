//! The Pix2PixHD global generator: reflection-padded 7x7 convolution,
//! strided downsampling, residual blocks at the bottleneck, transposed
//! convolutions back up, and a 7x7 convolution to RGB. Every normalisation
//! is a (non-affine) instance norm. The network predicts a correction that
//! is added to the pre-filled input texture.

use burn::module::{Module, Param};
use burn::nn::conv::{Conv2d, Conv2dConfig, ConvTranspose2d, ConvTranspose2dConfig};
use burn::nn::{InstanceNorm, InstanceNormConfig, Initializer, PaddingConfig2d};
use burn::prelude::*;
use burn::tensor::activation::{relu, tanh};
use burn::tensor::ops::PadMode;
use serde::{Deserialize, Serialize};

/// Channels of every generator's input: pre-filled RGB, observed mask, panel mask, layout edges.
pub const BASE_INPUTS: usize = 6;

/// Shape of a generator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct GeneratorConfig {
    /// Channels of the first layer; doubled at every downsampling.
    pub channels: usize,
    /// Number of stride-2 downsamplings (and of upsamplings).
    pub downsamplings: usize,
    /// Residual blocks at the bottleneck.
    pub blocks: usize,
    /// Whether the input also holds the fitted surface's normals (3 more
    /// channels). Model files from before it read as `false`.
    #[serde(default)]
    pub normals: bool,
}

impl GeneratorConfig {
    /// Channels of the input.
    pub fn inputs(&self) -> usize {
        BASE_INPUTS + if self.normals { 3 } else { 0 }
    }

    /// Checks the shape against bounds that keep the weights to a few
    /// hundred MB: channels 1-64, downsamplings 1-5, at most 512 channels at
    /// the bottleneck, 0-16 blocks.
    pub fn check(&self) -> Result<(), String> {
        let (c, d) = (self.channels, self.downsamplings);
        if (1..=64).contains(&c) && (1..=5).contains(&d) && c << d <= 512 && self.blocks <= 16 {
            return Ok(());
        }
        Err(format!(
            "the generator shape (channels {c}, downsamplings {d}, blocks {}) is out of range: channels 1-64, downsamplings 1-5, channels x 2^downsamplings at most 512, blocks 0-16",
            self.blocks
        ))
    }
}

impl Default for GeneratorConfig {
    /// The shipped model's shape: small enough to train on a CPU.
    fn default() -> Self {
        GeneratorConfig { channels: 16, downsamplings: 3, blocks: 3, normals: true }
    }
}

/// The Pix2PixHD weight initialisation, N(0, 0.02).
pub(crate) fn init() -> Initializer {
    Initializer::Normal { mean: 0.0, std: 0.02 }
}

/// A convolution with the Pix2PixHD initialisation.
pub(crate) fn conv(input: usize, output: usize, kernel: usize, stride: usize, padding: usize, device: &Device) -> Conv2d {
    Conv2dConfig::new([input, output], [kernel, kernel])
        .with_stride([stride, stride])
        .with_padding(PaddingConfig2d::Explicit(padding, padding, padding, padding))
        .with_initializer(init())
        .init(device)
}

fn norm(channels: usize, device: &Device) -> InstanceNorm {
    InstanceNormConfig::new(channels).with_affine(false).init(device)
}

fn reflect(x: Tensor<4>, p: usize) -> Tensor<4> {
    x.pad([(p, p), (p, p)], PadMode::Reflect)
}

/// Conv, instance norm and ReLU.
#[derive(Module, Debug)]
struct ConvNormRelu {
    conv: Conv2d,
    norm: InstanceNorm,
    /// Reflection padding before the convolution (0: the convolution pads with zeros).
    reflect: usize,
}

impl ConvNormRelu {
    fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        let x = if self.reflect > 0 { reflect(x, self.reflect) } else { x };
        relu(self.norm.forward(self.conv.forward(x)))
    }
}

/// Transposed conv (x2 upsampling), instance norm and ReLU.
#[derive(Module, Debug)]
struct UpNormRelu {
    conv: ConvTranspose2d,
    norm: InstanceNorm,
}

/// A residual block: two reflection-padded 3x3 convolutions with a skip.
#[derive(Module, Debug)]
struct ResBlock {
    first: ConvNormRelu,
    conv: Conv2d,
    norm: InstanceNorm,
}

impl ResBlock {
    fn new(c: usize, device: &Device) -> Self {
        ResBlock { first: ConvNormRelu { conv: conv(c, c, 3, 1, 0, device), norm: norm(c, device), reflect: 1 }, conv: conv(c, c, 3, 1, 0, device), norm: norm(c, device) }
    }

    fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        let y = self.norm.forward(self.conv.forward(reflect(self.first.forward(x.clone()), 1)));
        x + y
    }
}

/// The global generator.
#[derive(Module, Debug)]
pub struct Generator {
    stem: ConvNormRelu,
    down: Vec<ConvNormRelu>,
    blocks: Vec<ResBlock>,
    up: Vec<UpNormRelu>,
    head: Conv2d,
}

impl Generator {
    /// A freshly initialised generator on `device` (seed the device first for determinism).
    pub fn new(config: &GeneratorConfig, device: &Device) -> Self {
        let c = config.channels;
        let stem = ConvNormRelu { conv: conv(config.inputs(), c, 7, 1, 0, device), norm: norm(c, device), reflect: 3 };
        let down = (0..config.downsamplings)
            .map(|i| {
                let ci = c << i;
                ConvNormRelu { conv: conv(ci, ci * 2, 3, 2, 1, device), norm: norm(ci * 2, device), reflect: 0 }
            })
            .collect();
        let cb = c << config.downsamplings;
        let blocks = (0..config.blocks).map(|_| ResBlock::new(cb, device)).collect();
        let up = (0..config.downsamplings)
            .rev()
            .map(|i| {
                let ci = c << (i + 1);
                let conv = ConvTranspose2dConfig::new([ci, ci / 2], [3, 3])
                    .with_stride([2, 2])
                    .with_padding([1, 1])
                    .with_padding_out([1, 1])
                    .with_initializer(init())
                    .init(device);
                UpNormRelu { conv, norm: norm(ci / 2, device) }
            })
            .collect();
        // The last layer starts at zero: the untrained network returns its
        // pre-filled input unchanged, and training only has to learn the correction.
        let mut head = conv(c, 3, 7, 1, 0, device);
        head.weight = Param::from_tensor(head.weight.val().zeros_like());
        head.bias = head.bias.map(|b| Param::from_tensor(b.val().zeros_like()));
        Generator { stem, down, blocks, up, head }
    }

    /// Input `[B, 6, H, W]` in [-1, 1] (H and W multiples of 2^downsamplings)
    /// -> completed RGB `[B, 3, H, W]` in [-1, 1]: the input's first three
    /// channels plus the predicted correction.
    pub fn forward(&self, input: Tensor<4>) -> Tensor<4> {
        let [b, _, h, w] = input.dims();
        let prefilled = input.clone().slice([0..b, 0..3, 0..h, 0..w]);
        let mut x = self.stem.forward(input);
        for d in &self.down {
            x = d.forward(x);
        }
        for r in &self.blocks {
            x = r.forward(x);
        }
        for u in &self.up {
            x = relu(u.norm.forward(u.conv.forward(x)));
        }
        let correction = tanh(self.head.forward(reflect(x, 3))) * 2.0;
        (prefilled + correction).clamp(-1.0, 1.0)
    }
}
