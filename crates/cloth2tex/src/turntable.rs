//! A turntable of the textured garment: shaded views around the vertical
//! axis, as an animated GIF.

use std::path::Path;

use cloth2tex_mesh::{Mesh, Panel};
use cloth2tex_raster::{render, Material, OrthoCamera, RenderOptions, Shading};
use glam::{Quat, Vec3};
use image::{Rgba, RgbaImage};
use rayon::prelude::*;

use crate::Error;

/// Views in a turn.
pub const VIEWS: usize = 16;

/// Side of each view (pixels).
pub const SIDE: u32 = 256;

/// Hundredths of a second each view shows.
const FRAME_CS: u16 = 15;

/// The GIF quantiser's speed (1-30: higher is faster and coarser).
const QUANTISER_SPEED: i32 = 10;

/// The garment `mesh` with `texture`, shaded by a light at the camera,
/// seen from `VIEWS` directions around the vertical axis (front first),
/// each on white; the framing holds the garment in every view.
pub fn views(mesh: &Mesh, texture: &RgbaImage) -> Vec<RgbaImage> {
    let (lo, hi) = mesh.bounds();
    let centre = 0.5 * (lo + hi);
    let reach = mesh.positions.iter().map(|p| Vec3::new(p.x - centre.x, 0.0, p.z - centre.z).length()).fold(0.0, f32::max);
    let (box_lo, box_hi) = (Vec3::new(centre.x - reach, lo.y, centre.z - reach), Vec3::new(centre.x + reach, hi.y, centre.z + reach));
    let camera = OrthoCamera::framing(Panel::Front, box_lo, box_hi, SIDE, SIDE, 0.05);
    let opts = RenderOptions { material: Material::Texture(texture), shading: Shading::Headlight, supersample: 2 };
    (0..VIEWS)
        .into_par_iter()
        .map(|i| {
            let turn = Quat::from_rotation_y(i as f32 / VIEWS as f32 * std::f32::consts::TAU);
            let turned = Mesh { positions: mesh.positions.iter().map(|&p| centre + turn * (p - centre)).collect(), ..mesh.clone() };
            on_white(&render(&turned, &camera, &opts))
        })
        .collect()
}

/// `img` composited over white, opaque.
pub(crate) fn on_white(img: &RgbaImage) -> RgbaImage {
    RgbaImage::from_fn(img.width(), img.height(), |x, y| {
        let p = img.get_pixel(x, y);
        let a = p[3] as f32 / 255.0;
        let c = |k: usize| (p[k] as f32 * a + 255.0 * (1.0 - a)).round() as u8;
        Rgba([c(0), c(1), c(2), 255])
    })
}

/// Writes `views` as an endlessly looping animated GIF at `path` (each
/// view quantised to its own palette, the views in parallel).
pub fn write_gif(path: &Path, views: Vec<RgbaImage>) -> Result<(), Error> {
    let Some(first) = views.first() else {
        return Ok(());
    };
    let size = |n: u32| u16::try_from(n).map_err(|_| Error::write(path, format!("a view of {n} pixels is too large for a GIF")));
    let (w, h) = (size(first.width())?, size(first.height())?);
    let frames: Vec<gif::Frame<'static>> = views
        .into_par_iter()
        .map(|view| {
            let mut rgba = view.into_raw();
            let mut frame = gif::Frame::from_rgba_speed(w, h, &mut rgba, QUANTISER_SPEED);
            frame.delay = FRAME_CS;
            frame.dispose = gif::DisposalMethod::Background;
            frame
        })
        .collect();
    let file = std::fs::File::create(path).map_err(|e| Error::write(path, e))?;
    let mut encoder = gif::Encoder::new(std::io::BufWriter::new(file), w, h, &[]).map_err(|e| Error::write(path, e))?;
    encoder.set_repeat(gif::Repeat::Infinite).map_err(|e| Error::write(path, e))?;
    frames.iter().try_for_each(|frame| encoder.write_frame(frame)).map_err(|e| Error::write(path, e))?;
    // The trailer and the buffer's last bytes, with their errors (a drop would hide them).
    let mut file = encoder.into_inner().map_err(|e| Error::write(path, e))?;
    std::io::Write::flush(&mut file).map_err(|e| Error::write(path, e))
}
