//! Texture recovery by direct projection ("baking"): each texel's fitted
//! surface point takes its colour from the view that sees it most squarely,
//! with visibility from that view's depth buffer. Texels seen only edge-on
//! keep that colour but do not count as observed.

use cloth2tex_mesh::Mesh;
use cloth2tex_raster::plain::{raster_hard, Bilinear};
use cloth2tex_raster::{OrthoCamera, Projection, UvRaster};
use glam::{Vec2, Vec3};
use image::{GrayImage, Luma, Rgba, RgbaImage, RgbImage};
use rayon::prelude::*;

/// A photo with its camera and mask, at the photo's resolution.
pub struct Photo<'a> {
    /// Camera of the fitted mesh in this photo.
    pub camera: OrthoCamera,
    /// The photo.
    pub image: &'a RgbImage,
    /// Its garment mask.
    pub mask: &'a GrayImage,
}

/// A per-vertex quantity interpolated at texel `i` of `uv` (none outside the panels).
pub(crate) fn at(uv: &UvRaster, mesh: &Mesh, values: &[Vec3], i: usize) -> Option<Vec3> {
    let f = uv.face[i];
    (f >= 0).then(|| mesh.faces[f as usize].iter().enumerate().map(|(k, &v)| values[v as usize] * uv.bary[3 * i + k]).sum())
}

/// Depth tolerance (metres) for a texel to count as visible.
const DEPTH_TOLERANCE: f32 = 0.012;

/// The smallest cosine between a texel's normal and the direction to the
/// camera that sees it best for the texel to count as observed (the
/// surface turned at most about 70 degrees away). Beyond it one photo pixel
/// spans three or more texels along the surface, so the colour is a smear
/// of its neighbours': such texels keep it in the texture, but the
/// observed mask leaves them to inpainting. On `bench synthetic` they are
/// 2-3% of the panels, mostly along the side seams, and the worst-recovered.
pub const MIN_FACING: f32 = 0.35;

/// Bakes the texture over the UV raster `uv`; returns it and the mask of
/// observed texels (seen at a facing of at least [`MIN_FACING`]).
pub fn bake(mesh: &Mesh, photos: &[Photo], uv: &UvRaster) -> (RgbaImage, GrayImage) {
    let size = uv.size;
    let normals = mesh.vertex_normals();
    let buffers: Vec<(Vec<i64>, Vec<f32>)> = photos
        .iter()
        .map(|ph| {
            let pix: Vec<Vec3> = mesh.positions.iter().map(|p| ph.camera.project(*p)).collect();
            raster_hard(&pix, &mesh.faces, ph.image.height() as usize, ph.image.width() as usize)
        })
        .collect();
    let n = (size * size) as usize;
    let texels: Vec<Option<(f32, [f32; 3])>> = (0..n)
        .into_par_iter()
        .map(|i| {
            let p = at(uv, mesh, &mesh.positions, i)?;
            let nrm = at(uv, mesh, &normals, i)?.normalize_or_zero();
            let mut best: Option<(f32, [f32; 3])> = None;
            for (ph, (_, depth)) in photos.iter().zip(&buffers) {
                let q = ph.camera.project(p);
                let (w, h) = (ph.image.width() as i64, ph.image.height() as i64);
                let (x, y) = (q.x.floor() as i64, q.y.floor() as i64);
                if x < 0 || y < 0 || x >= w || y >= h || ph.mask.get_pixel(x as u32, y as u32)[0] < 128 {
                    continue;
                }
                if q.z > depth[(y * w + x) as usize] + DEPTH_TOLERANCE {
                    continue;
                }
                let facing = nrm.dot(ph.camera.toward_camera());
                if best.is_none_or(|(b, _)| facing > b) {
                    best = Some((facing, sample(ph.image, Vec2::new(q.x, q.y))));
                }
            }
            best
        })
        .collect();
    let observed = GrayImage::from_fn(size, size, |x, y| {
        Luma([if texels[(y * size + x) as usize].is_some_and(|(f, _)| f >= MIN_FACING) { 255 } else { 0 }])
    });
    let seen: Vec<Option<[f32; 3]>> = texels.iter().map(|t| t.map(|(_, c)| c)).collect();
    let texture = fill_holes(&seen, &uv.used(), size);
    (texture, observed)
}

/// Bilinear sample of a photo at pixel coordinates (pixel centres at +0.5).
pub fn sample(img: &RgbImage, p: Vec2) -> [f32; 3] {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let s = Bilinear::at(Vec2::new(p.x / w as f32, 1.0 - p.y / h as f32), w, h);
    let mut out = [0f32; 3];
    for (&t, wgt) in s.texels.iter().zip(s.weights()) {
        let px = img.get_pixel((t % w) as u32, (t / w) as u32);
        for k in 0..3 {
            out[k] += wgt * px[k] as f32;
        }
    }
    out
}

/// Fills unobserved texels inside the panels from their observed
/// neighbours (repeated 4-neighbour averaging, 64 rounds; what is left takes
/// the mean observed colour), so the texture has no black holes; texels
/// outside the panels stay transparent. The observed mask says which
/// texels are real.
pub fn fill_holes(texels: &[Option<[f32; 3]>], used: &GrayImage, size: u32) -> RgbaImage {
    let s = size as usize;
    let mut colour: Vec<Option<[f32; 3]>> = texels.to_vec();
    for _ in 0..64 {
        let snapshot = colour.clone();
        let mut changed = false;
        for i in 0..s * s {
            if snapshot[i].is_some() || used.as_raw()[i] == 0 {
                continue;
            }
            let (x, y) = (i % s, i / s);
            let (mut sum, mut n) = ([0f32; 3], 0);
            for (dx, dy) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)] {
                let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                if nx < 0 || ny < 0 || nx >= s as i64 || ny >= s as i64 {
                    continue;
                }
                if let Some(c) = snapshot[ny as usize * s + nx as usize] {
                    (0..3).for_each(|k| sum[k] += c[k]);
                    n += 1;
                }
            }
            if n > 0 {
                colour[i] = Some(sum.map(|v| v / n as f32));
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    let seen: Vec<[f32; 3]> = texels.iter().flatten().copied().collect();
    let mean = seen.iter().fold([0f32; 3], |a, c| [a[0] + c[0], a[1] + c[1], a[2] + c[2]]).map(|v| v / seen.len().max(1) as f32);
    RgbaImage::from_fn(size, size, |x, y| {
        let i = (y * size + x) as usize;
        match colour[i].or(Some(mean)) {
            Some(c) if used.as_raw()[i] > 0 => Rgba([c[0].round() as u8, c[1].round() as u8, c[2].round() as u8, 255]),
            _ => Rgba([0, 0, 0, 0]),
        }
    })
}
