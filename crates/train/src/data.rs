//! Training pairs in memory: the generator's input (built once per sample)
//! and the ground truth, as tensors, with a seeded horizontal flip (which
//! also turns the normals' x component around).

use std::path::Path;

use anyhow::{anyhow, Result};
use burn::prelude::*;
use cloth2tex_inpaint::dataset::{samples, Sample};
use cloth2tex_inpaint::delight::delight as delit;
use cloth2tex_inpaint::network::features::{from_image, NetworkInput};
use cloth2tex_inpaint::network::generator::{GeneratorConfig, BASE_INPUTS};
use image::imageops::{self, FilterType};
use image::{GrayImage, RgbaImage};

/// One sample, ready for the network.
pub struct Pair {
    /// The generator's input (its pre-filled texture is the diffusion baseline's result).
    pub input: NetworkInput,
    /// Ground truth `[3, H, W]` in [-1, 1].
    pub truth: Vec<f32>,
    /// Panel mask `[1, H, W]` (1 inside).
    pub panels: Vec<f32>,
    /// The images, for validation scoring and sample grids.
    pub images: Sample,
}

impl Pair {
    /// Tensors `(input [1,C,H,W], truth [1,3,H,W], panels [1,1,H,W])`,
    /// mirrored left-right if `flip`.
    pub fn tensors(&self, flip: bool, device: &Device) -> (Tensor<4>, Tensor<4>, Tensor<4>) {
        let (h, w) = self.input.size;
        let t = |v: &Vec<f32>, c: usize| {
            let t = Tensor::<4>::from_data(TensorData::new(v.clone(), [1, c, h, w]), device);
            if flip { t.flip([3]) } else { t }
        };
        let channels = self.input.channels;
        let mut input = t(&self.input.values, channels);
        if flip && channels > BASE_INPUTS {
            // A mirrored garment's normals point the other way along x.
            let signs: Vec<f32> = (0..channels).map(|c| if c == BASE_INPUTS { -1.0 } else { 1.0 }).collect();
            input = input * Tensor::<4>::from_data(TensorData::new(signs, [1, channels, 1, 1]), device);
        }
        (input, t(&self.truth, 3), t(&self.panels, 1))
    }
}

fn panel_values(panels: &GrayImage, size: (usize, usize)) -> Vec<f32> {
    let mut v = vec![0f32; size.0 * size.1];
    for (x, y, p) in panels.enumerate_pixels() {
        v[y as usize * size.1 + x as usize] = if p[0] > 127 { 1.0 } else { 0.0 };
    }
    v
}

/// `images` scaled down so that their longer side is at most `side`
/// (masks thresholded again at half).
fn at_most(images: Sample, side: Option<u32>) -> Sample {
    let (w, h) = images.fine.dimensions();
    let Some(side) = side.filter(|&s| s < w.max(h)) else { return images };
    let (nw, nh) = ((w * side / w.max(h)).max(1), (h * side / w.max(h)).max(1));
    let colour = |i: &RgbaImage| imageops::resize(i, nw, nh, FilterType::Triangle);
    let normals = imageops::resize(&images.normals, nw, nh, FilterType::Triangle);
    let mask = |m: &GrayImage| cloth2tex_segment::morphology::resized(m, nw, nh);
    Sample { fine: colour(&images.fine), coarse: colour(&images.coarse), observed: mask(&images.observed), panels: mask(&images.panels), normals }
}

/// Loads every finished sample of the set in `dir` as the input of a
/// generator of shape `config`, its coarse texture delit if `delight`,
/// scaled down to `resolution` where given, calling `each` after each.
pub fn load(dir: &Path, config: &GeneratorConfig, delight: bool, resolution: Option<u32>, each: &mut dyn FnMut()) -> Result<Vec<Pair>> {
    let list = samples(dir).map_err(|e| anyhow!(e))?;
    let mut out = Vec::with_capacity(list.len());
    for s in list {
        let mut images = at_most(Sample::load(&s.dir).map_err(|e| anyhow!(e))?, resolution);
        if delight {
            images.coarse = delit(images.phase1()).0;
        }
        let input = NetworkInput::new(images.phase1(), config);
        let truth = from_image(&images.fine, input.size);
        let panels = panel_values(&images.panels, input.size);
        out.push(Pair { input, truth, panels, images });
        each();
    }
    Ok(out)
}

/// `fine` made opaque, for grids.
pub fn opaque(img: &RgbaImage) -> RgbaImage {
    let mut o = img.clone();
    o.pixels_mut().for_each(|p| p[3] = 255);
    o
}
