//! Pictures for people: the UV layout of a template, a front/back preview
//! and its labelled landmarks.

use cloth2tex_mesh::{topology, Mesh, Panel, Template};
use std::collections::BTreeMap;

use cloth2tex_raster::{draw, render, Material, OrthoCamera, Projection, RenderOptions, Shading};
use glam::Vec2;
use image::{imageops, Rgba, RgbaImage};

const FRONT_FILL: Rgba<u8> = Rgba([186, 212, 240, 255]);
const BACK_FILL: Rgba<u8> = Rgba([244, 214, 178, 255]);
const SEAM: Rgba<u8> = Rgba([200, 30, 40, 255]);
const OPENING: Rgba<u8> = Rgba([30, 70, 200, 255]);
const LANDMARK: Rgba<u8> = Rgba([20, 140, 60, 255]);

fn to_pixels(uv: Vec2, size: u32) -> Vec2 {
    Vec2::new(uv.x, 1.0 - uv.y) * size as f32
}

/// The UV corner of vertex `v` on a face of `panel`, if any.
fn panel_uv(t: &Template, panel: Panel, v: u32) -> Option<Vec2> {
    t.mesh.faces.iter().zip(&t.mesh.face_uvs).zip(&t.face_panels).find_map(|((f, uvf), p)| {
        let k = f.iter().position(|&x| x == v)?;
        (*p == panel).then(|| t.mesh.uvs[uvf[k] as usize])
    })
}

/// UV layout: panels filled (front blue, back orange), seams red, openings
/// blue, landmarks green (front-view labels on the front panel, back-view
/// labels on the back panel).
pub fn uv_layout(t: &Template, size: u32) -> RgbaImage {
    let mut img = RgbaImage::from_pixel(size, size, Rgba([255, 255, 255, 255]));
    for f in 0..t.mesh.face_count() {
        let fill = if t.face_panels[f] == Panel::Front { FRONT_FILL } else { BACK_FILL };
        draw::fill_triangle(&mut img, t.mesh.uv_triangle(f).map(|q| to_pixels(q, size)), fill);
    }
    let width = (size as f32 / 400.0).max(1.0);
    for e in topology::uv_border_edges(&t.mesh) {
        let c = if e.sewn { SEAM } else { OPENING };
        draw::line(&mut img, to_pixels(e.uv[0], size), to_pixels(e.uv[1], size), width, c);
    }
    for panel in Panel::BOTH {
        for &v in t.landmarks.view(panel).values() {
            if let Some(uv) = panel_uv(t, panel, v) {
                draw::disk(&mut img, to_pixels(uv, size), 3.0 * width, LANDMARK);
            }
        }
    }
    img
}

/// Front and back views side by side, shaded, on white.
pub fn preview(mesh: &Mesh, texture: &RgbaImage, size: u32) -> RgbaImage {
    let (lo, hi) = mesh.bounds();
    let mut out = RgbaImage::from_pixel(2 * size, size, Rgba([255, 255, 255, 255]));
    let opts = RenderOptions { material: Material::Texture(texture), shading: Shading::Headlight, supersample: 3 };
    for (i, view) in Panel::BOTH.into_iter().enumerate() {
        let cam = OrthoCamera::framing(view, lo, hi, size, size, 0.05);
        imageops::overlay(&mut out, &render(mesh, &cam, &opts), i as i64 * size as i64, 0);
    }
    out
}

/// Front and back views of `t` (each `size` square, shaded, on white) with
/// every landmark as a dot and its label; also the front view's landmark
/// positions (pixels of the front half).
pub fn landmarks(t: &Template, size: u32) -> (RgbaImage, BTreeMap<String, Vec2>) {
    let mut out = preview(&t.mesh, &RgbaImage::from_pixel(4, 4, Rgba([235, 235, 235, 255])), size);
    let (lo, hi) = t.mesh.bounds();
    let scale = (size / 200).max(1);
    let mut front = BTreeMap::new();
    for (i, view) in Panel::BOTH.into_iter().enumerate() {
        let cam = OrthoCamera::framing(view, lo, hi, size, size, 0.05);
        for (label, &v) in t.landmarks.view(view) {
            let p = cam.project(t.mesh.positions[v as usize]).truncate();
            if view == Panel::Front {
                front.insert(label.clone(), p);
            }
            let at = p + Vec2::new((i as u32 * size) as f32, 0.0);
            draw::disk(&mut out, at, 2.0 * scale as f32, LANDMARK);
            // Labels sit beside their dot, toward the picture's inside.
            let w = crate::lettering::width(label, scale) as f32;
            let x = if p.x < size as f32 / 2.0 { at.x + 4.0 * scale as f32 } else { at.x - 4.0 * scale as f32 - w };
            crate::lettering::text(&mut out, x.round() as i64, (at.y - 2.5 * scale as f32).round() as i64, label, scale, LANDMARK);
        }
    }
    (out, front)
}
