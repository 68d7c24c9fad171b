//! `cloth2tex bench inpaint`: seconds per texture of each inpainting method
//! on a T-shirt layout with a patterned texture and holes punched in it.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use cloth2tex_fit::texture::{normal_map, UvRaster};
use cloth2tex_inpaint::{inpaint, Coarse, Method};
use cloth2tex_mesh::{BuildOptions, Template};
use cloth2tex_synthetic::pattern_texture;
use glam::Vec3;
use image::{GrayImage, Luma};

/// Median milliseconds per `size` x `size` texture of each method in `names`.
pub fn run(names: &[crate::inpaint_args::InpaintArg], model: Option<&Path>, size: u32, runs: usize) -> Result<Vec<(String, f64)>> {
    let t = Template::builtin("tshirt", &BuildOptions::default())?;
    let panels = UvRaster::new(&t.mesh, size).used();
    // Holes: discs of a tenth of the side on a coarse grid, like occluded patches.
    let r = size as f32 / 20.0;
    let observed = GrayImage::from_fn(size, size, |x, y| {
        let (cx, cy) = ((x as f32 / (4.0 * r)).round() * 4.0 * r, (y as f32 / (4.0 * r)).round() * 4.0 * r);
        let hole = (x as f32 - cx).hypot(y as f32 - cy) < r;
        Luma([if panels.get_pixel(x, y)[0] > 127 && !hole { 255 } else { 0 }])
    });
    let mut texture = pattern_texture(size, 1);
    for (x, y, p) in texture.enumerate_pixels_mut() {
        if observed.get_pixel(x, y)[0] == 0 {
            p.0 = [0, 0, 0, if panels.get_pixel(x, y)[0] > 127 { 255 } else { 0 }];
        }
    }
    let normals = normal_map(&t.mesh, [Vec3::Z, Vec3::NEG_Z], size);
    let coarse = Coarse { texture: &texture, observed: &observed, panels: &panels, normals: &normals };
    let mut out = Vec::new();
    for n in names {
        let method: Method = n.method(model)?;
        let times: Vec<f64> = (0..runs.max(1))
            .map(|_| {
                let start = Instant::now();
                inpaint(coarse, &method);
                start.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        out.push((method.name().to_string(), super::median(times)));
    }
    Ok(out)
}
