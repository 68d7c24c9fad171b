//! Try-on: a fitted garment draped on a body, and the folder it is written
//! to (`tryon.glb`, the draped garment alone, renders, a turntable,
//! `tryon.html` and `report.json`).

use std::path::Path;

use cloth2tex_body::Chosen;
use cloth2tex_mesh::{io, Mesh, Panel, Template};
use cloth2tex_raster::{render, Material, OrthoCamera, RenderOptions, Shading};
use cloth2tex_tryon::{Drape, DrapeOptions};
use glam::Vec2;
use image::{Rgba, RgbaImage};

use crate::html::Page;
use crate::staging::{save_png, staged};
use crate::{Error, Garment};

/// The body's colour in renders and in `tryon.glb` (sRGB).
const SKIN: [u8; 3] = [214, 180, 160];

/// Size of the front and back renders (pixels: width, height).
const RENDER_SIZE: (u32, u32) = (512, 768);

/// A garment draped on a body.
pub struct TryOn {
    /// The garment's template name.
    pub name: String,
    /// The body and, where it was built to measurements, how close it came.
    pub body: Chosen,
    /// The simulation's result and figures.
    pub drape: Drape,
    /// The draped garment with its UVs.
    pub mesh: Mesh,
    /// The garment's texture.
    pub texture: RgbaImage,
    /// What `tryon.html` says beyond the drape.
    pub page: Page,
}

impl Garment {
    /// Drapes this garment on `body` (see [`TryOn::new`]).
    pub fn drape(&self, body: &Chosen, options: &DrapeOptions, progress: &mut dyn FnMut(usize, usize, f32)) -> Result<TryOn, Error> {
        let template = builtin_for(&self.name)?;
        TryOn::new(&template, &self.fit.mesh, &self.fit.texture, body, options, progress)
    }
}

/// The built-in template a garment was fitted to (only those have a
/// sewing pattern to drape).
fn builtin_for(name: &str) -> Result<Template, Error> {
    crate::builtin_template(name)
        .map_err(|_| Error::Input(format!("`{name}` is not a built-in category: only garments fitted to a built-in template have a sewing pattern to drape")))
}

impl TryOn {
    /// Drapes the garment `fitted` (a fit of `template`: the same vertices,
    /// its UVs and `texture`) on `body`. The cloth's rest state is the
    /// template's pattern with the fit's proportions (width over height);
    /// `progress` hears (substep, most substeps, speed).
    pub fn new(
        template: &Template,
        fitted: &Mesh,
        texture: &RgbaImage,
        body: &Chosen,
        options: &DrapeOptions,
        progress: &mut dyn FnMut(usize, usize, f32),
    ) -> Result<Self, Error> {
        if fitted.vertex_count() != template.mesh.vertex_count() {
            return Err(Error::Input(format!(
                "the garment has {} vertices but the `{}` template {}: it was not fitted to this template",
                fitted.vertex_count(),
                template.name,
                template.mesh.vertex_count()
            )));
        }
        let aspect = |m: &Mesh| {
            let (lo, hi) = m.bounds();
            (hi.x - lo.x) / (hi.y - lo.y).max(1e-6)
        };
        let proportions = [aspect(fitted) / aspect(&template.mesh), 1.0];
        let mut drape = cloth2tex_tryon::drape(template, None, proportions, &body.body, options, progress)?;
        // A body that missed an asked measurement makes the try-on one to look at.
        drape.review.extend(body.matched.iter().flat_map(|m| m.misses()));
        let mesh = Mesh { positions: drape.positions.clone(), ..fitted.clone() };
        Ok(TryOn { name: template.name.clone(), body: body.clone(), drape, mesh, texture: texture.clone(), page: Page::default() })
    }

    /// Drapes the garment in the folder `dir` that `fit` wrote
    /// (`report.json`, `garment.obj`, `texture.png`) on `body`.
    pub fn from_folder(dir: &Path, body: &Chosen, options: &DrapeOptions, progress: &mut dyn FnMut(usize, usize, f32)) -> Result<Self, Error> {
        let report = dir.join("report.json");
        let text = std::fs::read_to_string(&report)
            .map_err(|e| Error::Input(format!("{}: cannot read ({e}): is {} a folder written by `cloth2tex fit`?", report.display(), dir.display())))?;
        let json: serde_json::Value = serde_json::from_str(&text).map_err(|e| Error::Input(format!("{}: not a fit report ({e})", report.display())))?;
        let name = json["template"]
            .as_str()
            .ok_or_else(|| Error::Input(format!("{}: names no template (written by an older cloth2tex? fit again)", report.display())))?;
        let template = builtin_for(name)?;
        let mesh = io::obj::read(&dir.join("garment.obj"))?;
        let path = dir.join("texture.png");
        let texture = image::open(&path).map_err(|e| Error::Input(format!("{}: cannot read the texture ({e})", path.display())))?.to_rgba8();
        Self::new(&template, &mesh, &texture, body, options, progress)
    }

    /// The figures as written to `report.json`.
    pub fn report_json(&self) -> serde_json::Value {
        let body = &self.body.body;
        let mut json = serde_json::json!({
            "garment": self.name,
            "body": { "name": body.name, "measurements": body.measurements, "landmarks": body.landmarks },
            "drape": self.drape,
            "review": { "review": !self.drape.review.is_empty(), "reasons": self.drape.review },
        });
        if let Some(m) = &self.body.matched {
            let rows: Vec<_> =
                m.residuals().into_iter().map(|(n, asked, got)| serde_json::json!({"measurement": n, "asked_cm": asked, "built_cm": got})).collect();
            json["body"]["matched"] = serde_json::json!({ "phenotype": m.phenotype, "scale": m.scale, "residuals": rows });
        }
        json
    }

    /// Body and garment as one mesh on one texture: the garment's texture
    /// above a band of skin colour that the body's UVs point into.
    pub fn scene(&self) -> (Mesh, RgbaImage) {
        let (w, h) = self.texture.dimensions();
        let band = (h / 32).max(8);
        let mut atlas = RgbaImage::from_pixel(w, h + band, Rgba([SKIN[0], SKIN[1], SKIN[2], 255]));
        image::imageops::replace(&mut atlas, &self.texture, 0, 0);
        let total = (h + band) as f32;
        let mut mesh = self.mesh.clone();
        for uv in &mut mesh.uvs {
            uv.y = (band as f32 + uv.y * h as f32) / total;
        }
        let body = mesh_of(&self.body.body);
        let (base, uv_base) = (mesh.positions.len() as u32, mesh.uvs.len() as u32);
        mesh.positions.extend(&body.positions);
        mesh.uvs.push(Vec2::new(0.5, 0.5 * band as f32 / total));
        mesh.faces.extend(body.faces.iter().map(|f| f.map(|v| v + base)));
        mesh.face_uvs.extend(body.faces.iter().map(|_| [uv_base; 3]));
        (mesh, atlas)
    }

    /// Writes every output into the folder `dir`, all at once: nothing of
    /// it is left half-written on failure.
    pub fn save(&self, dir: impl AsRef<Path>) -> Result<(), Error> {
        staged(dir.as_ref(), |stage| self.write_into(stage))
    }

    /// Writes `tryon.glb` and `tryon.usdz` (body and garment),
    /// `garment_draped.glb` and `.usdz`,
    /// `garment_draped.obj` (+ `.mtl`, `texture.png`), `front_render.png`,
    /// `back_render.png`, `turntable.gif`, `tryon.html` and `report.json`
    /// (last) into the existing folder `dir`.
    pub fn write_into(&self, dir: &Path) -> Result<(), Error> {
        let (scene, atlas) = self.scene();
        let views = || crate::turntable::views(&scene, &atlas);
        let files = || self.write_files(dir, &scene, &atlas);
        crate::folder::finish_folder(dir, views, files, &self.page, ("tryon.glb", "tryon.html"), |glb| crate::page::tryon_page(self, glb), || self.report_json())
    }

    fn write_files(&self, dir: &Path, scene: &Mesh, atlas: &RgbaImage) -> Result<(), Error> {
        let png = save_png(&self.texture, &dir.join("texture.png"))?;
        let out = |e: cloth2tex_mesh::Error| Error::Output(e.to_string());
        io::obj::write(&self.mesh, dir, "garment_draped", Some("texture.png")).map_err(out)?;
        let garment = io::Part { name: "garment", mesh: &self.mesh, blendshapes: &[], texture_png: Some(&png), colour: None };
        io::glb::write_scene(&dir.join("garment_draped.glb"), std::slice::from_ref(&garment)).map_err(out)?;
        io::usdz::write_scene(&dir.join("garment_draped.usdz"), "garment", std::slice::from_ref(&garment)).map_err(out)?;
        let skin = SKIN.map(|c| srgb_to_linear(c as f32 / 255.0));
        let body_mesh = mesh_of(&self.body.body);
        let body = io::Part { name: "body", mesh: &body_mesh, blendshapes: &[], texture_png: None, colour: Some([skin[0], skin[1], skin[2], 1.0]) };
        let scene_parts = [body, garment];
        io::glb::write_scene(&dir.join("tryon.glb"), &scene_parts).map_err(out)?;
        io::usdz::write_scene(&dir.join("tryon.usdz"), "tryon", &scene_parts).map_err(out)?;
        let (lo, hi) = scene.bounds();
        let opts = RenderOptions { material: Material::Texture(atlas), shading: Shading::Headlight, supersample: 2 };
        for view in Panel::BOTH {
            let camera = OrthoCamera::framing(view, lo, hi, RENDER_SIZE.0, RENDER_SIZE.1, 0.04);
            let path = dir.join(format!("{}_render.png", view.name()));
            crate::turntable::on_white(&render(scene, &camera, &opts)).save(&path).map_err(|e| Error::write(&path, e))?;
        }
        Ok(())
    }
}

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// A front view of `body` alone in skin colour on white (`bodies list --pictures`).
pub fn body_picture(body: &cloth2tex_body::Body) -> RgbaImage {
    let mesh = mesh_of(body);
    let (lo, hi) = mesh.bounds();
    let camera = OrthoCamera::framing(Panel::Front, lo, hi, RENDER_SIZE.0 / 2, RENDER_SIZE.1 / 2, 0.04);
    let opts = RenderOptions { material: Material::Colour(SKIN.map(|c| srgb_to_linear(c as f32 / 255.0))), shading: Shading::Headlight, supersample: 2 };
    crate::turntable::on_white(&render(&mesh, &camera, &opts))
}

/// `body` as a mesh of this crate (one UV, no texture).
fn mesh_of(body: &cloth2tex_body::Body) -> Mesh {
    let b = &body.mesh;
    Mesh { positions: b.positions.clone(), faces: b.triangles.clone(), uvs: vec![Vec2::ZERO], face_uvs: vec![[0; 3]; b.triangles.len()] }
}
