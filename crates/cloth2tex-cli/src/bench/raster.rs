//! `cloth2tex bench raster`: the differentiable ops on a real template.

use std::time::Instant;

use anyhow::Result;
use burn::tensor::{Device, Tensor, TensorData};
use cloth2tex_mesh::{BuildOptions, Mesh, Panel, Template};
use cloth2tex_raster::{faces_tensor, interpolate, rasterize, render, soft_silhouette, texture, Material, OrthoCamera, Projection, RenderOptions, Shading};

/// Sharpness of the benchmarked soft silhouette, in pixels squared.
pub const SIGMA: f32 = 1.0;

fn median_ms(runs: usize, mut f: impl FnMut()) -> f64 {
    f(); // warm-up
    let times: Vec<f64> = (0..runs.max(1))
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    super::median(times)
}

fn positions(mesh: &Mesh, device: &Device) -> Tensor<2> {
    let flat: Vec<f32> = mesh.positions.iter().flat_map(|p| p.to_array()).collect();
    Tensor::from_data(TensorData::new(flat, [mesh.vertex_count(), 3]), device)
}

/// The measured figures (median milliseconds) and what they ran on.
pub struct Figures {
    /// Faces of the benchmark mesh.
    pub faces: usize,
    /// `(key, milliseconds)` in the order printed.
    pub rows: Vec<(&'static str, f64)>,
}

/// Runs the raster benchmarks on the T-shirt template (about 16k faces).
pub fn run(runs: usize) -> Result<Figures> {
    let t = Template::builtin("tshirt", &BuildOptions::default())?;
    let mesh = &t.mesh;
    let (lo, hi) = mesh.bounds();
    let device = Device::flex().autodiff();
    let faces = faces_tensor(&mesh.faces, &device);
    let mut rows = Vec::new();

    for (key, size) in [("soft_silhouette_256_fwd_bwd_ms", 256), ("soft_silhouette_512_fwd_bwd_ms", 512)] {
        let cam = OrthoCamera::framing(Panel::Front, lo, hi, size, size, 0.05);
        let n = size as usize;
        let target = Tensor::<2>::ones([n, n], &device) * 0.5;
        rows.push((
            key,
            median_ms(runs, || {
                let world = positions(mesh, &device).require_grad();
                let sil = soft_silhouette(cam.project_tensor(world.clone()), faces.clone(), n, n, SIGMA);
                let grads = (sil - target.clone()).powf_scalar(2.0).sum().backward();
                let _ = world.grad(&grads);
            }),
        ));
    }

    let cam512 = OrthoCamera::framing(Panel::Front, lo, hi, 512, 512, 0.05);
    let uv_flat: Vec<f32> = mesh.uvs.iter().flat_map(|u| u.to_array()).collect();
    let uvs = Tensor::<2>::from_data(TensorData::new(uv_flat, [mesh.uvs.len(), 2]), &device);
    let uv_faces = faces_tensor(&mesh.face_uvs, &device);
    // The upstream gradient: d(sum(colour * g)) / d(colour) = g, a fixed
    // +-1 pattern on the covered pixels and 0 on the background (as under a
    // masked photometric loss), so the figure is the ops' own cost and not
    // that of a loss's elementwise tensor ops.
    let coverage = rasterize(cam512.project_tensor(positions(mesh, &device)), faces.clone(), 512, 512).mask();
    let signs: Vec<f32> = (0..512 * 512 * 3).map(|i| if (i / 3 + i % 3) % 2 == 0 { 1.0 } else { -1.0 }).collect();
    let upstream = Tensor::<3>::from_data(TensorData::new(signs, [512, 512, 3]), &device) * coverage.unsqueeze_dim::<3>(2);
    rows.push((
        "raster_texture_512_fwd_bwd_ms",
        median_ms(runs, || {
            let world = positions(mesh, &device).require_grad();
            let tex = (Tensor::<3>::ones([512, 512, 3], &device) * 0.7).require_grad();
            let r = rasterize(cam512.project_tensor(world.clone()), faces.clone(), 512, 512);
            let uv = interpolate(uvs.clone(), uv_faces.clone(), &r);
            let grads = (texture(tex.clone(), uv) * upstream.clone()).sum().backward();
            let _ = (world.grad(&grads), tex.grad(&grads));
        }),
    ));

    let image = cloth2tex_raster::draw::checker_texture(512, 16);
    let opts = RenderOptions { material: Material::Texture(&image), shading: Shading::Emission, supersample: 3 };
    rows.push(("render_512_ms", median_ms(runs, || drop(render(mesh, &cam512, &opts)))));
    Ok(Figures { faces: mesh.face_count(), rows })
}
