//! The TPS-warping baseline of texture recovery: per view, a thin-plate
//! spline driven by the landmark correspondences between the UV panel and
//! the photo maps every texel of the panel to a photo pixel.

use std::collections::BTreeMap;

use cloth2tex_fit::texture::{fill_holes, sample, UvRaster};
use cloth2tex_mesh::{Panel, Template};
use glam::{DVec2, Vec2};
use image::{GrayImage, Luma, RgbImage, RgbaImage};

use crate::tps::Tps;

/// A photo and what the baseline needs of it.
pub struct TpsView<'a> {
    /// The photo.
    pub image: &'a RgbImage,
    /// Its garment mask (texels landing outside it stay unobserved).
    pub mask: &'a GrayImage,
    /// Its landmarks (label -> pixel).
    pub landmarks: &'a BTreeMap<String, Vec2>,
}

/// Texel coordinates (x right, y down) of landmark vertex `v` in the UV
/// island of `panel`, if a face of that panel uses it.
fn landmark_texel(template: &Template, panel: Panel, v: u32, size: u32) -> Option<DVec2> {
    let mesh = &template.mesh;
    mesh.faces.iter().zip(&mesh.face_uvs).zip(&template.face_panels).find_map(|((f, uvf), p)| {
        let k = f.iter().position(|&x| x == v)?;
        (*p == panel).then(|| {
            let uv = mesh.uvs[uvf[k] as usize];
            DVec2::new(uv.x as f64 * size as f64, (1.0 - uv.y as f64) * size as f64)
        })
    })
}

/// Recovers a `size` x `size` texture of `template` from the front and back
/// views by TPS warping; returns it (holes filled as in Phase I) and the
/// mask of observed texels. A view with fewer than 3 usable landmarks
/// contributes nothing.
pub fn tps_texture(template: &Template, views: [&TpsView; 2], size: u32) -> (RgbaImage, GrayImage) {
    let uv = UvRaster::new(&template.mesh, size);
    let mut texels: Vec<Option<[f32; 3]>> = vec![None; (size * size) as usize];
    for (view, panel) in views.iter().zip(Panel::BOTH) {
        let pairs: Vec<(DVec2, DVec2)> = template
            .landmarks
            .view(panel)
            .iter()
            .filter_map(|(label, &v)| {
                let p = view.landmarks.get(label)?;
                Some((landmark_texel(template, panel, v, size)?, DVec2::new(p.x as f64, p.y as f64)))
            })
            .collect();
        let (from, to): (Vec<DVec2>, Vec<DVec2>) = pairs.into_iter().unzip();
        let Some(tps) = Tps::fit(&from, &to, 1e-3) else { continue };
        let (w, h) = view.image.dimensions();
        for (i, texel) in texels.iter_mut().enumerate() {
            let f = uv.face[i];
            if f < 0 || template.face_panels[f as usize] != panel {
                continue;
            }
            let t = DVec2::new((i as u32 % size) as f64 + 0.5, (i as u32 / size) as f64 + 0.5);
            let p = tps.apply(t);
            let inside = p.x >= 0.0 && p.y >= 0.0 && p.x < w as f64 && p.y < h as f64;
            if inside && view.mask.get_pixel(p.x as u32, p.y as u32)[0] > 127 {
                *texel = Some(sample(view.image, Vec2::new(p.x as f32, p.y as f32)));
            }
        }
    }
    let used = uv.used();
    let observed = GrayImage::from_fn(size, size, |x, y| Luma([if texels[(y * size + x) as usize].is_some() { 255 } else { 0 }]));
    (fill_holes(&texels, &used, size), observed)
}
