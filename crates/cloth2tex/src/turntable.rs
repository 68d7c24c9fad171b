//! A turntable of the textured garment: shaded views around the vertical
//! axis, as an animated GIF.

use std::path::Path;

use cloth2tex_mesh::{Mesh, Panel};
use cloth2tex_raster::{render, Material, OrthoCamera, RenderOptions};
use glam::{Quat, Vec3};
use image::codecs::gif::{GifEncoder, Repeat};
use image::{Delay, Frame, Rgba, RgbaImage};

use crate::Error;

/// Views in a turn.
pub const VIEWS: usize = 16;

/// Side of each view (pixels).
pub const SIDE: u32 = 256;

/// Milliseconds each view shows.
const FRAME_MS: u32 = 150;

/// The garment `mesh` with `texture`, shaded by a light at the camera,
/// seen from `VIEWS` directions around the vertical axis (front first),
/// each on white; the framing holds the garment in every view.
pub fn views(mesh: &Mesh, texture: &RgbaImage) -> Vec<RgbaImage> {
    let (lo, hi) = mesh.bounds();
    let centre = 0.5 * (lo + hi);
    let reach = mesh.positions.iter().map(|p| Vec3::new(p.x - centre.x, 0.0, p.z - centre.z).length()).fold(0.0, f32::max);
    let (box_lo, box_hi) = (Vec3::new(centre.x - reach, lo.y, centre.z - reach), Vec3::new(centre.x + reach, hi.y, centre.z + reach));
    let camera = OrthoCamera::framing(Panel::Front, box_lo, box_hi, SIDE, SIDE, 0.05);
    let opts = RenderOptions { material: Material::Texture(texture), shaded: true, supersample: 2 };
    (0..VIEWS)
        .map(|i| {
            let turn = Quat::from_rotation_y(i as f32 / VIEWS as f32 * std::f32::consts::TAU);
            let turned = Mesh { positions: mesh.positions.iter().map(|&p| centre + turn * (p - centre)).collect(), ..mesh.clone() };
            on_white(&render(&turned, &camera, &opts))
        })
        .collect()
}

/// `img` composited over white, opaque.
fn on_white(img: &RgbaImage) -> RgbaImage {
    RgbaImage::from_fn(img.width(), img.height(), |x, y| {
        let p = img.get_pixel(x, y);
        let a = p[3] as f32 / 255.0;
        let c = |k: usize| (p[k] as f32 * a + 255.0 * (1.0 - a)).round() as u8;
        Rgba([c(0), c(1), c(2), 255])
    })
}

/// Writes `views` as an endlessly looping animated GIF at `path`.
pub fn write_gif(path: &Path, views: Vec<RgbaImage>) -> Result<(), Error> {
    let file = std::fs::File::create(path).map_err(|e| Error::write(path, e))?;
    let mut encoder = GifEncoder::new_with_speed(std::io::BufWriter::new(file), 10);
    encoder.set_repeat(Repeat::Infinite).map_err(|e| Error::write(path, e))?;
    let frames = views.into_iter().map(|v| Frame::from_parts(v, 0, 0, Delay::from_numer_denom_ms(FRAME_MS, 1)));
    encoder.encode_frames(frames).map_err(|e| Error::write(path, e))
}
