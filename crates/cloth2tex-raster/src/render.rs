//! Plain (non-differentiable) rendering of a textured mesh to RGBA with
//! antialiasing by supersampling: alpha is the pixel's coverage.

use cloth2tex_mesh::Mesh;
use glam::{Vec2, Vec3};
use image::{Rgba, RgbaImage};

use crate::camera::Projection;
use crate::ops::kernels::{centre_span, Bilinear};

/// Surface colour of a render.
#[derive(Clone, Copy, Debug)]
pub enum Material<'a> {
    /// Sample this UV texture bilinearly (row 0 is v = 1).
    Texture(&'a RgbaImage),
    /// One linear RGB colour in [0, 1].
    Colour([f32; 3]),
}

/// How to render.
#[derive(Clone, Copy, Debug)]
pub struct RenderOptions<'a> {
    /// Surface colour.
    pub material: Material<'a>,
    /// Emission only (false) or a headlight that shades by the normal (true).
    pub shaded: bool,
    /// Samples per pixel along each axis (antialiasing).
    pub supersample: u32,
}

impl Default for RenderOptions<'_> {
    fn default() -> Self {
        RenderOptions { material: Material::Colour([0.8, 0.8, 0.8]), shaded: false, supersample: 3 }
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
    let mut depth = vec![f32::INFINITY; w * h];
    let mut hit = vec![(u32::MAX, 0f32, 0f32); w * h];
    let projected: Vec<Vec3> = mesh
        .positions
        .iter()
        .map(|&p| {
            let q = cam.project(p);
            Vec3::new(q.x * ss as f32, q.y * ss as f32, q.z)
        })
        .collect();
    for (f, face) in mesh.faces.iter().enumerate() {
        let [a, b, c] = face.map(|i| projected[i as usize]);
        let area = (b - a).truncate().perp_dot((c - a).truncate());
        if area.abs() < 1e-12 {
            continue;
        }
        let (lo, hi) = (a.min(b).min(c), a.max(b).max(c));
        let ((x0, x1), (y0, y1)) = (centre_span(lo.x, hi.x, w), centre_span(lo.y, hi.y, h));
        for y in y0..=y1 {
            for x in x0..=x1 {
                let q = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                let w0 = (b.truncate() - q).perp_dot(c.truncate() - q) / area;
                let w1 = (c.truncate() - q).perp_dot(a.truncate() - q) / area;
                let w2 = 1.0 - w0 - w1;
                if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                    continue;
                }
                let z = w0 * a.z + w1 * b.z + w2 * c.z;
                let i = y as usize * w + x as usize;
                if z < depth[i] {
                    depth[i] = z;
                    hit[i] = (f as u32, w0, w1);
                }
            }
        }
    }
    let normals = opts.shaded.then(|| mesh.vertex_normals());
    let toward = cam.toward_camera();
    let shade = |&(f, w0, w1): &(u32, f32, f32)| -> Vec3 {
        let f = f as usize;
        let bary = [w0, w1, 1.0 - w0 - w1];
        let colour = match opts.material {
            Material::Colour(c) => Vec3::from(c),
            Material::Texture(tex) => {
                let uv = mesh.uv_triangle(f).iter().zip(bary).map(|(t, b)| *t * b).sum();
                sample_texture(tex, uv)
            }
        };
        match &normals {
            None => colour,
            Some(n) => {
                let nrm: Vec3 = mesh.faces[f].iter().zip(bary).map(|(&v, b)| n[v as usize] * b).sum();
                colour * (0.3 + 0.7 * nrm.normalize_or_zero().dot(toward).abs())
            }
        }
    };
    let mut out = RgbaImage::new(cw, ch);
    for py in 0..ch as usize {
        for px in 0..cw as usize {
            let (mut sum, mut covered) = (Vec3::ZERO, 0u32);
            for sy in 0..ss as usize {
                for sx in 0..ss as usize {
                    let s = &hit[(py * ss as usize + sy) * w + px * ss as usize + sx];
                    if s.0 != u32::MAX {
                        sum += shade(s);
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
