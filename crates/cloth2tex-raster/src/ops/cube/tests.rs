//! The wgpu (CubeCL) ops agree with the CPU ones, on the T-shirt template
//! framed at 64x64 (f32 on both sides; tolerances stated per check). Runs
//! on Mesa's lavapipe where there is no GPU (`apt-get install -y
//! mesa-vulkan-drivers`); set `CLOTH2TEX_WGPU=gpu` to use a discrete GPU.
//! Skipped, saying so, where no Vulkan driver is installed.

use burn::tensor::{Device, DeviceKind, Int, Tensor, TensorData};
use cloth2tex_mesh::spec::SplitMix64;
use cloth2tex_mesh::{BuildOptions, Panel, Template};
use crate::ops::kernels::soft_silhouette_exact;
use crate::{faces_tensor, interpolate, rasterize, soft_silhouette, texture, OrthoCamera, Projection};
use cloth2tex_test_support::values;
use glam::Vec3;

const N: usize = 64;

/// The wgpu device, or `None` (with a message) without a Vulkan driver.
fn gpu() -> Option<Device> {
    let drivers =
        ["/usr/share/vulkan/icd.d", "/etc/vulkan/icd.d"].iter().any(|d| std::fs::read_dir(d).map(|mut e| e.next().is_some()).unwrap_or(false));
    if !drivers {
        eprintln!("SKIPPED: no Vulkan driver found (apt-get install -y mesa-vulkan-drivers)");
        return None;
    }
    std::env::set_var("XDG_RUNTIME_DIR", std::env::var("XDG_RUNTIME_DIR").unwrap_or_else(|_| "/tmp".into()));
    let kind = if std::env::var("CLOTH2TEX_WGPU").as_deref() == Ok("gpu") { DeviceKind::DiscreteGpu(0) } else { DeviceKind::Cpu };
    let device = Device::wgpu(kind);
    // The adapter is opened on first use: a driver that cannot run is a skip, not a failure.
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| Tensor::<1>::zeros([1], &device).into_data())) {
        Ok(_) => Some(device),
        Err(_) => {
            eprintln!("SKIPPED: the Vulkan driver found could not open a wgpu device");
            None
        }
    }
}

fn ids(t: Tensor<2, Int>) -> Vec<i64> {
    t.into_data().convert::<i64>().try_to_vec::<i64>().unwrap()
}

/// The T-shirt's projected vertices `[V, 3]`, faces, UVs and UV faces.
struct Scene {
    pixels: Vec<f32>,
    faces: Vec<[u32; 3]>,
    uvs: Vec<f32>,
    uv_faces: Vec<[u32; 3]>,
}

fn scene() -> Scene {
    let t = Template::builtin("tshirt", &BuildOptions::default()).unwrap();
    let (lo, hi) = t.mesh.bounds();
    let cam = OrthoCamera::framing(Panel::Front, lo, hi, N as u32, N as u32, 0.05);
    let pixels = t.mesh.positions.iter().flat_map(|&p: &Vec3| cam.project(p).to_array()).collect();
    let uvs = t.mesh.uvs.iter().flat_map(|u| u.to_array()).collect();
    Scene { pixels, faces: t.mesh.faces.clone(), uvs, uv_faces: t.mesh.face_uvs.clone() }
}

/// Face ids, barycentrics, interpolated UVs and soft silhouette on `d`.
fn run(s: &Scene, d: &Device) -> (Vec<i64>, Vec<f32>, Vec<f32>, Vec<f32>) {
    let p = Tensor::<2>::from_data(TensorData::new(s.pixels.clone(), [s.pixels.len() / 3, 3]), d);
    let faces = faces_tensor(&s.faces, d);
    let uvs = Tensor::<2>::from_data(TensorData::new(s.uvs.clone(), [s.uvs.len() / 2, 2]), d);
    let uv_faces = faces_tensor(&s.uv_faces, d);
    let r = rasterize(p.clone(), faces.clone(), N, N);
    let uv = interpolate(uvs, uv_faces, &r);
    let sil = soft_silhouette(p, faces, N, N, 1.0);
    (ids(r.face_ids.clone()), values(r.bary.clone()), values(uv), values(sil))
}

#[test]
fn wgpu_ops_agree_with_the_cpu() {
    let Some(gpu) = gpu() else { return };
    let s = scene();
    let (cpu, wgpu) = (run(&s, &Device::flex()), run(&s, &gpu));
    // Face ids: the same test in the same face order; float rounding may flip a pixel on a shared edge.
    let differ = cpu.0.iter().zip(&wgpu.0).filter(|(a, b)| a != b).count();
    assert!(differ * 200 <= N * N, "{differ} of {} face ids differ", N * N);
    let same: Vec<usize> = (0..N * N).filter(|&i| cpu.0[i] == wgpu.0[i]).collect();
    for (name, (a, b), k) in [("barycentrics", (&cpu.1, &wgpu.1), 3), ("UVs", (&cpu.2, &wgpu.2), 2)] {
        let worst = same.iter().flat_map(|&i| (0..k).map(move |c| (a[k * i + c] - b[k * i + c]).abs())).fold(0.0, f32::max);
        assert!(worst < 1e-4, "{name} differ by {worst}");
    }
    // The wgpu silhouette is the exact one (no saturated-interior shortcut).
    let pix: Vec<Vec3> = s.pixels.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect();
    let exact = soft_silhouette_exact(&pix, &s.faces, N, N, 1.0);
    let worst = exact.iter().zip(&wgpu.3).map(|(a, b)| (a - b).abs()).fold(0.0, f32::max);
    assert!(worst < 1e-4, "soft silhouette differs by {worst}");
    assert!(wgpu.3.iter().sum::<f32>() > 100.0, "the garment covers part of the image");
}

#[test]
fn texture_and_its_gradients_agree_under_autodiff() {
    let Some(gpu) = gpu() else { return };
    let mut rng = SplitMix64(7);
    let tex: Vec<f32> = (0..8 * 6 * 3).map(|_| rng.next_f32()).collect();
    let uv: Vec<f32> = (0..5 * 7 * 2).map(|_| rng.next_f32() * 1.2 - 0.1).collect();
    let run = |d: Device| {
        let t = Tensor::<3>::from_data(TensorData::new(tex.clone(), [6, 8, 3]), &d).require_grad();
        let u = Tensor::<3>::from_data(TensorData::new(uv.clone(), [5, 7, 2]), &d).require_grad();
        let out = texture(t.clone(), u.clone());
        let weights = Tensor::<3>::from_data(TensorData::new((0..105).map(|i| (i % 7) as f32 - 3.0).collect::<Vec<f32>>(), [5, 7, 3]), &d);
        let grads = (out.clone() * weights).sum().backward();
        (values(out), values(t.grad(&grads).unwrap()), values(u.grad(&grads).unwrap()))
    };
    let (a, b) = (run(Device::flex().autodiff()), run(gpu.autodiff()));
    for (name, x, y) in [("colours", a.0, b.0), ("texture gradient", a.1, b.1), ("uv gradient", a.2, b.2)] {
        let worst = x.iter().zip(&y).map(|(p, q)| (p - q).abs()).fold(0.0, f32::max);
        assert!(x.len() == y.len() && worst < 1e-3, "{name} differ by {worst}");
    }
}
