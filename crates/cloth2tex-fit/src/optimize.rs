//! Texture recovery by image-based optimisation (the paper's): the UV
//! texture minimises `w_img * L1(render - photo)` over both views plus
//! `w_tv * TV(texture)`, with the fitted geometry fixed.

use burn::tensor::{Device, Tensor, TensorData};
use cloth2tex_mesh::Mesh;
use cloth2tex_raster::plain::{interpolate_forward, raster_hard_bary};
use cloth2tex_raster::{texture, Projection};
use glam::Vec3;
use image::{GrayImage, Rgba, RgbaImage};

use crate::adam::Adam;
use crate::bake::Photo;

/// The paper's weights of the photometric and total-variation terms.
const W_IMG: f32 = 100.0;
const W_TV: f32 = 1.0;

/// UVs and target colours of the photo pixels the fitted garment covers.
fn samples(mesh: &Mesh, photo: &Photo) -> (Vec<f32>, Vec<f32>) {
    let (w, h) = (photo.image.width() as usize, photo.image.height() as usize);
    let pix: Vec<Vec3> = mesh.positions.iter().map(|p| photo.camera.project(*p)).collect();
    let (face, bary) = raster_hard_bary(&pix, &mesh.faces, h, w);
    let uv_attr: Vec<f32> = mesh.uvs.iter().flat_map(|u| u.to_array()).collect();
    let uv = interpolate_forward(&uv_attr, 2, &mesh.face_uvs, &face, &bary);
    let (mut uvs, mut colours) = (Vec::new(), Vec::new());
    for i in 0..w * h {
        if face[i] >= 0 && photo.mask.as_raw()[i] > 127 {
            uvs.extend_from_slice(&uv[2 * i..2 * i + 2]);
            let p = photo.image.as_raw();
            colours.extend((0..3).map(|k| p[3 * i + k] as f32 / 255.0));
        }
    }
    (uvs, colours)
}

/// Optimises the texture for `steps` Adam steps from `init`; `progress(step, loss)` after each.
pub fn optimize(mesh: &Mesh, photos: &[Photo], init: &RgbaImage, used: &GrayImage, steps: usize, progress: &mut dyn FnMut(usize, f32)) -> RgbaImage {
    let device = Device::flex().autodiff();
    let s = init.width() as usize;
    let views: Vec<(Tensor<3>, Tensor<3>)> = photos
        .iter()
        .map(|ph| {
            let (uv, col) = samples(mesh, ph);
            let n = uv.len() / 2;
            (
                Tensor::from_data(TensorData::new(uv, [n, 1, 2]), &device),
                Tensor::from_data(TensorData::new(col, [n, 1, 3]), &device),
            )
        })
        .collect();
    let mut params: Vec<f32> = init.pixels().flat_map(|p| (0..3).map(move |k| p[k] as f32 / 255.0)).collect();
    let mut adam = Adam::new(params.len());
    let lr = vec![5e-3f32; params.len()];
    for step in 0..steps {
        let tex = Tensor::<3>::from_data(TensorData::new(params.clone(), [s, s, 3]), &device).require_grad();
        let mut loss = total_variation(tex.clone()) * W_TV;
        for (uv, target) in &views {
            loss = loss + (texture(tex.clone(), uv.clone()) - target.clone()).abs().mean() * W_IMG;
        }
        let value = loss.clone().into_data().try_into_vec_as::<f32>().expect("f32")[0];
        let grads = loss.backward();
        let g = tex.grad(&grads).expect("texture gradient").into_data().try_into_vec_as::<f32>().expect("f32");
        adam.step(&mut params, &g, &lr);
        params.iter_mut().for_each(|v| *v = v.clamp(0.0, 1.0));
        progress(step, value);
    }
    RgbaImage::from_fn(s as u32, s as u32, |x, y| {
        let i = (y as usize * s + x as usize) * 3;
        let c = |k: usize| (params[i + k] * 255.0).round() as u8;
        Rgba([c(0), c(1), c(2), used.get_pixel(x, y)[0]])
    })
}

/// Mean absolute difference between neighbouring texels (both axes).
fn total_variation(t: Tensor<3>) -> Tensor<1> {
    let [h, w, c] = t.dims();
    let dy = t.clone().slice([1..h, 0..w, 0..c]) - t.clone().slice([0..h - 1, 0..w, 0..c]);
    let dx = t.clone().slice([0..h, 1..w, 0..c]) - t.slice([0..h, 0..w - 1, 0..c]);
    dy.abs().mean() + dx.abs().mean()
}
