//! Plain (non-differentiable) rendering of a textured mesh to RGBA with
//! antialiasing by supersampling: alpha is the pixel's coverage.

use cloth2tex_mesh::Mesh;
use glam::{Vec2, Vec3};
use image::{Rgba, RgbaImage};

use crate::camera::Projection;
use crate::ops::kernels::{raster_hard_bary, Bilinear, BACKGROUND};
use crate::studio::{irradiance, linear_to_srgb, srgb_to_linear, ShadowMap, StudioLights};

/// Surface colour of a render.
#[derive(Clone, Copy, Debug)]
pub enum Material<'a> {
    /// Sample this UV texture bilinearly (row 0 is v = 1).
    Texture(&'a RgbaImage),
    /// One linear RGB colour in [0, 1].
    Colour([f32; 3]),
}

/// How a render is lit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shading {
    /// Emission only: the material's colour as it is.
    Emission,
    /// A light at the camera: the colour times 0.3 + 0.7 |cos| of the
    /// normal's angle to the view (pictures and turntables).
    Headlight,
    /// Diffuse shading by studio lights with soft shadows, in linear light.
    Studio(StudioLights),
}

/// How to render.
#[derive(Clone, Copy, Debug)]
pub struct RenderOptions<'a> {
    /// Surface colour.
    pub material: Material<'a>,
    /// The light.
    pub shading: Shading,
    /// Samples per pixel along each axis (antialiasing).
    pub supersample: u32,
}

impl Default for RenderOptions<'_> {
    fn default() -> Self {
        RenderOptions { material: Material::Colour([0.8, 0.8, 0.8]), shading: Shading::Emission, supersample: 3 }
    }
}

/// Bilinear texture lookup at `uv` (v up), clamped at the borders; RGB in
/// [0, 1]. The same lookup as the differentiable `texture` op.
pub fn sample_texture(tex: &RgbaImage, uv: Vec2) -> Vec3 {
    let (w, h) = (tex.width() as usize, tex.height() as usize);
    let s = Bilinear::at(uv, w, h);
    s.texels.iter().zip(s.weights()).fold(Vec3::ZERO, |acc, (&t, wgt)| {
        let p = tex.get_pixel((t % w) as u32, (t / w) as u32);
        acc + Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) * (wgt / 255.0)
    })
}

/// Renders `mesh` seen by `cam`.
pub fn render(mesh: &Mesh, cam: &impl Projection, opts: &RenderOptions) -> RgbaImage {
    let ss = opts.supersample.max(1);
    let (cw, ch) = cam.size();
    let (w, h) = ((cw * ss) as usize, (ch * ss) as usize);
    let projected: Vec<Vec3> = mesh
        .positions
        .iter()
        .map(|&p| {
            let q = cam.project(p);
            Vec3::new(q.x * ss as f32, q.y * ss as f32, q.z)
        })
        .collect();
    let (face_ids, bary) = raster_hard_bary(&projected, &mesh.faces, h, w);
    let normals = (opts.shading != Shading::Emission).then(|| mesh.vertex_normals());
    let studio = match opts.shading {
        Shading::Studio(l) => Some((l, [l.key.toward, l.fill.toward].map(|d| ShadowMap::new(mesh, d)))),
        _ => None,
    };
    let toward = cam.toward_camera();
    let shade = |i: usize| -> Vec3 {
        let f = face_ids[i] as usize;
        let bary = [bary[3 * i], bary[3 * i + 1], bary[3 * i + 2]];
        let colour = match opts.material {
            Material::Colour(c) => Vec3::from(c),
            Material::Texture(tex) => {
                let uv = mesh.uv_triangle(f).iter().zip(bary).map(|(t, b)| *t * b).sum();
                sample_texture(tex, uv)
            }
        };
        let Some(n) = &normals else { return colour };
        let nrm = mesh.faces[f].iter().zip(bary).map(|(&v, b)| n[v as usize] * b).sum::<Vec3>().normalize_or_zero();
        let Some((lights, maps)) = &studio else { return colour * (0.3 + 0.7 * nrm.dot(toward).abs()) };
        // Two-sided cloth: the side the camera sees is the one lit.
        let facing = if nrm.dot(toward) < 0.0 { -nrm } else { nrm };
        let p: Vec3 = mesh.faces[f].iter().zip(bary).map(|(&v, b)| mesh.positions[v as usize] * b).sum();
        let e = irradiance(lights, maps, p, facing);
        colour.to_array().map(|c| linear_to_srgb(srgb_to_linear(c) * e)).into()
    };
    let mut out = RgbaImage::new(cw, ch);
    for py in 0..ch as usize {
        for px in 0..cw as usize {
            let (mut sum, mut covered) = (Vec3::ZERO, 0u32);
            for sy in 0..ss as usize {
                for sx in 0..ss as usize {
                    let i = (py * ss as usize + sy) * w + px * ss as usize + sx;
                    if face_ids[i] != BACKGROUND {
                        sum += shade(i);
                        covered += 1;
                    }
                }
            }
            if covered > 0 {
                let c = (sum / covered as f32 * 255.0).round().clamp(Vec3::ZERO, Vec3::splat(255.0));
                let alpha = (255.0 * covered as f32 / (ss * ss) as f32).round() as u8;
                out.put_pixel(px as u32, py as u32, Rgba([c.x as u8, c.y as u8, c.z as u8, alpha]));
            }
        }
    }
    out
}
