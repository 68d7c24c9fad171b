//! Images to and from the generator's tensors. The input stacks the coarse
//! texture with its holes pre-filled by the UV-constrained diffusion (so a
//! hole carries a smooth guess instead of black), the observed-texel mask,
//! the UV panel mask and the layout's edge map (panel boundaries), and for a
//! generator that reads them the fitted surface's normals (so it can tell
//! baked light from print), all in [-1, 1]; sides are padded up to a
//! multiple of the network's stride.

use burn::prelude::*;
use image::{GrayImage, Rgba, RgbaImage};

use super::generator::{GeneratorConfig, BASE_INPUTS};
use crate::diffusion::diffuse;
use crate::Coarse;

/// Texels of `mask` (> 127) with a 4-neighbour outside it: the panel outlines.
pub fn edges(mask: &GrayImage) -> GrayImage {
    let (w, h) = mask.dimensions();
    let on = |x: i64, y: i64| x >= 0 && y >= 0 && x < w as i64 && y < h as i64 && mask.get_pixel(x as u32, y as u32)[0] > 127;
    GrayImage::from_fn(w, h, |x, y| {
        let (x, y) = (x as i64, y as i64);
        let edge = on(x, y) && [(1, 0), (-1, 0), (0, 1), (0, -1)].iter().any(|(dx, dy)| !on(x + dx, y + dy));
        image::Luma([if edge { 255 } else { 0 }])
    })
}

/// The network's input for one texture, as `[C, H', W']` values, with
/// `(H', W')` the padded size (multiples of `multiple`).
pub struct NetworkInput {
    /// Channel-major values in [-1, 1].
    pub values: Vec<f32>,
    /// Channels: [`BASE_INPUTS`], plus 3 with the normals.
    pub channels: usize,
    /// Padded height and width.
    pub size: (usize, usize),
    /// The pre-filled texture (the diffusion result), at the original size.
    pub prefilled: RgbaImage,
}

impl NetworkInput {
    /// Builds the input of Phase I's result `coarse` for a generator of
    /// shape `config` (padded to its stride, with the normals if it reads them).
    pub fn new(coarse: Coarse, config: &GeneratorConfig) -> Self {
        let Coarse { texture, observed, panels, normals: normal_map } = coarse;
        let (multiple, normals, channels) = (1 << config.downsamplings, config.normals, config.inputs());
        assert!(!normals || normal_map.dimensions() == texture.dimensions(), "the generator reads normals: they must have the texture's size");
        let prefilled = diffuse(texture, observed, panels);
        let outline = edges(panels);
        let (w, h) = (texture.width() as usize, texture.height() as usize);
        let (pw, ph) = (w.div_ceil(multiple) * multiple, h.div_ceil(multiple) * multiple);
        let mut values = vec![-1f32; channels * pw * ph];
        let plane = pw * ph;
        for y in 0..h {
            for x in 0..w {
                let i = y * pw + x;
                let inside = panels.get_pixel(x as u32, y as u32)[0] > 127;
                let p = prefilled.get_pixel(x as u32, y as u32);
                for c in 0..3 {
                    values[c * plane + i] = if inside { p[c] as f32 / 127.5 - 1.0 } else { 0.0 };
                }
                let flags = [observed.get_pixel(x as u32, y as u32)[0] > 127 && inside, inside, outline.get_pixel(x as u32, y as u32)[0] > 127];
                for (k, f) in flags.into_iter().enumerate() {
                    values[(3 + k) * plane + i] = if f { 1.0 } else { -1.0 };
                }
                if normals {
                    let n = normal_map.get_pixel(x as u32, y as u32);
                    for c in 0..3 {
                        values[(BASE_INPUTS + c) * plane + i] = if inside { n[c] as f32 / 127.5 - 1.0 } else { 0.0 };
                    }
                }
            }
        }
        NetworkInput { values, channels, size: (ph, pw), prefilled }
    }

    /// The input as a `[1, C, H', W']` tensor.
    pub fn tensor(&self, device: &Device) -> Tensor<4> {
        let (h, w) = self.size;
        Tensor::from_data(TensorData::new(self.values.clone(), [1, self.channels, h, w]), device)
    }
}

/// An RGB image `[3, H', W']` in [-1, 1] (channel-major), cropped to `w` x `h`, alpha 255.
pub fn to_image(values: &[f32], padded: (usize, usize), w: u32, h: u32) -> RgbaImage {
    let plane = padded.0 * padded.1;
    RgbaImage::from_fn(w, h, |x, y| {
        let i = y as usize * padded.1 + x as usize;
        let c = |k: usize| ((values[k * plane + i] + 1.0) * 127.5).round().clamp(0.0, 255.0) as u8;
        Rgba([c(0), c(1), c(2), 255])
    })
}

/// An RGB image as a `[3, H', W']` channel-major vector in [-1, 1], zero-padded to `padded`.
pub fn from_image(img: &RgbaImage, padded: (usize, usize)) -> Vec<f32> {
    let plane = padded.0 * padded.1;
    let mut out = vec![0f32; 3 * plane];
    for (x, y, p) in img.enumerate_pixels() {
        for c in 0..3 {
            out[c * plane + y as usize * padded.1 + x as usize] = p[c] as f32 / 127.5 - 1.0;
        }
    }
    out
}
