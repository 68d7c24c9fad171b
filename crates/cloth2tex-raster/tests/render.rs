//! Camera convention, coverage and texture sampling of the plain renderer.

use cloth2tex_mesh::{Mesh, Panel};
use cloth2tex_raster::render::sample_texture;
use cloth2tex_raster::{render, Material, OrthoCamera, Projection, RenderOptions, Shading};
use glam::{Vec2, Vec3};
use image::{Rgba, RgbaImage};

fn triangle(a: Vec3, b: Vec3, c: Vec3) -> Mesh {
    Mesh {
        positions: vec![a, b, c],
        faces: vec![[0, 1, 2]],
        uvs: vec![Vec2::ZERO, Vec2::X, Vec2::Y],
        face_uvs: vec![[0, 1, 2]],
    }
}

fn camera(view: Panel) -> OrthoCamera {
    // 1 pixel per centimetre, world origin at the image centre.
    OrthoCamera { view, centre: Vec2::ZERO, scale: 100.0, width: 100, height: 80 }
}

#[test]
fn front_and_back_cameras_follow_the_convention() {
    let p = Vec3::new(0.2, 0.1, 0.05);
    let f = camera(Panel::Front).project(p);
    assert_eq!((f.x, f.y), (70.0, 30.0), "front: +x is image right, +y is image up");
    let b = camera(Panel::Back).project(p);
    assert_eq!((b.x, b.y), (30.0, 30.0), "back: +x is image left");
    // Nearer to each camera means smaller depth.
    assert!(f.z < camera(Panel::Front).project(Vec3::new(0.2, 0.1, -0.05)).z);
    assert!(b.z > camera(Panel::Back).project(Vec3::new(0.2, 0.1, -0.05)).z);
}

#[test]
fn coverage_of_a_triangle_matches_its_area() {
    // Right triangle with legs 0.6 m x 0.5 m = 60 x 50 px: area 1500 px^2.
    let mesh = triangle(Vec3::new(-0.3, -0.25, 0.0), Vec3::new(0.3, -0.25, 0.0), Vec3::new(-0.3, 0.25, 0.0));
    let img = render(&mesh, &camera(Panel::Front), &RenderOptions { supersample: 4, ..Default::default() });
    let coverage: f32 = img.pixels().map(|p| p[3] as f32 / 255.0).sum();
    // Supersampling 4x4 quantises each edge pixel's coverage to 1/16: the
    // error stays under 1% of the area here.
    assert!((coverage - 1500.0).abs() < 15.0, "coverage {coverage}");
}

#[test]
fn the_nearer_face_wins_in_each_view() {
    let mut mesh = triangle(Vec3::new(-0.4, -0.3, 0.1), Vec3::new(0.4, -0.3, 0.1), Vec3::new(0.0, 0.3, 0.1));
    let far = triangle(Vec3::new(-0.4, -0.3, -0.1), Vec3::new(0.4, -0.3, -0.1), Vec3::new(0.0, 0.3, -0.1));
    mesh.positions.extend(far.positions);
    mesh.faces.push([3, 4, 5]);
    mesh.uvs = vec![Vec2::new(0.25, 0.5), Vec2::new(0.75, 0.5)];
    mesh.face_uvs = vec![[0, 0, 0], [1, 1, 1]];
    let mut tex = RgbaImage::from_pixel(2, 1, Rgba([255, 0, 0, 255]));
    tex.put_pixel(1, 0, Rgba([0, 0, 255, 255]));
    let opts = RenderOptions { material: Material::Texture(&tex), shading: Shading::Emission, supersample: 1 };
    let centre = |view| *render(&mesh, &camera(view), &opts).get_pixel(50, 45);
    assert_eq!(centre(Panel::Front), Rgba([255, 0, 0, 255]), "front camera sees z = +0.1");
    assert_eq!(centre(Panel::Back), Rgba([0, 0, 255, 255]), "back camera sees z = -0.1");
}

#[test]
fn texture_sampling_is_exact_at_texel_centres() {
    let tex = RgbaImage::from_fn(4, 3, |x, y| Rgba([(x * 60) as u8, (y * 100) as u8, 7, 255]));
    for y in 0..3 {
        for x in 0..4 {
            let uv = Vec2::new((x as f32 + 0.5) / 4.0, 1.0 - (y as f32 + 0.5) / 3.0);
            let c = sample_texture(&tex, uv) * 255.0;
            assert!((c.x - (x * 60) as f32).abs() < 1e-3 && (c.y - (y * 100) as f32).abs() < 1e-3, "texel {x},{y}: {c}");
        }
    }
    // Half-way between two texel centres is their mean.
    let c = sample_texture(&tex, Vec2::new(1.0 / 4.0, 1.0 - 0.5 / 3.0)) * 255.0;
    assert!((c.x - 30.0).abs() < 1e-3);
}

#[test]
fn tensor_projection_matches_point_projection_for_both_camera_kinds() {
    use burn::tensor::{Device, Tensor, TensorData};
    use cloth2tex_raster::PerspectiveCamera;
    let pts = [Vec3::new(0.2, 0.1, 0.05), Vec3::new(-0.3, -0.2, -0.1), Vec3::new(0.0, 0.4, 0.2)];
    let data: Vec<f32> = pts.iter().flat_map(|p| p.to_array()).collect();
    let ortho = OrthoCamera { view: Panel::Back, centre: Vec2::new(0.05, -0.1), scale: 300.0, width: 200, height: 100 };
    let persp = PerspectiveCamera { view: Panel::Front, centre: Vec2::new(0.05, -0.1), distance: 2.5, focal: 600.0, width: 200, height: 100 };
    let cams: [&dyn Fn(Tensor<2>) -> Tensor<2>; 2] = [&|t| ortho.project_tensor(t), &|t| persp.project_tensor(t)];
    let points: [&dyn Fn(Vec3) -> Vec3; 2] = [&|p| ortho.project(p), &|p| persp.project(p)];
    for (tensor_fn, point_fn) in cams.iter().zip(points) {
        let t = Tensor::<2>::from_data(TensorData::new(data.clone(), [3, 3]), &Device::flex());
        let out = tensor_fn(t).into_data().convert::<f32>().try_to_vec::<f32>().unwrap();
        for (i, p) in pts.iter().enumerate() {
            let q = point_fn(*p);
            for k in 0..3 {
                assert!((out[3 * i + k] - q[k]).abs() < 1e-3, "point {i} axis {k}: {} vs {}", out[3 * i + k], q[k]);
            }
        }
    }
    // Perspective: nearer points spread out more.
    let near = persp.project(Vec3::new(0.3, 0.0, 0.5)).x - 100.0;
    let far = persp.project(Vec3::new(0.3, 0.0, -0.5)).x - 100.0;
    assert!(near > far);
}
