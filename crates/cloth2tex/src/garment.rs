//! A finished garment: the fit, its completed texture and every output writer.

use std::borrow::Cow;
use std::path::Path;
use std::sync::OnceLock;
use std::time::Instant;

use cloth2tex_fit::{write_labelme, Event, Fit, Fitter, Report, View};
use cloth2tex_inpaint::{inpaint, Coarse, Method};
use cloth2tex_mesh::{cutout, io, Panel, Pattern, Template};
use image::{GrayImage, RgbImage, RgbaImage};

use crate::category::{choose_category, CategoryChoice};
use crate::html::Page;
use crate::staging::save_png;
use crate::{Error, Options, Photo};

/// Height of the overlay's thumbnail (pixels).
const THUMB_HEIGHT: u32 = 160;
/// The size the pattern is written at: the photos carry no scale, so the
/// pieces keep the template's base size with the fitted proportions.
const PATTERN_SIZE: &str = "BASE";

/// What Phase II did to the texture.
#[derive(Clone, Debug)]
pub struct Inpainting {
    /// The method's name (`pix2pixhd`, `ns`, `none`).
    pub method: &'static str,
    /// Whether it took the photos' light out of the texture.
    pub delit: bool,
    /// Seconds it took.
    pub seconds: f64,
}

/// A textured 3D garment fitted to a photo pair.
pub struct Garment {
    /// The template's name (category or file).
    pub name: String,
    /// The fit: mesh, texture (completed by Phase II), cameras, renders,
    /// landmarks and report.
    pub fit: Fit,
    /// The front and back views as fitted (turned upright where they
    /// leaned, their masks as chosen).
    pub views: [View; 2],
    /// Phase I's texture, before inpainting (holes transparent).
    pub coarse: RgbaImage,
    /// What Phase II did, where it ran.
    pub inpainting: Option<Inpainting>,
    /// What `report.html` shows beyond the garment (command line, 3D viewer).
    pub page: Page,
    /// How the template was chosen, where `--category auto` chose it.
    pub category: Option<CategoryChoice>,
    /// The sewing pattern, once laid flat (see [`Garment::pattern`]).
    pattern: OnceLock<Result<Option<Pattern>, String>>,
}

impl Garment {
    /// Fits `template` to the `front` and `back` photos (Phase I) and
    /// completes the texture (Phase II).
    pub fn fit(template: &Template, front: Photo, back: Photo, options: &Options) -> Result<Self, Error> {
        Self::fit_with_events(template, &front, &back, options, &mut |_| {})
    }

    /// As [`Garment::fit`], telling `events` of each stage, step and warning
    /// (for progress bars and logs).
    pub fn fit_with_events(template: &Template, front: &Photo, back: &Photo, options: &Options, events: &mut dyn FnMut(Event)) -> Result<Self, Error> {
        Self::fit_chosen(Some(template), front, back, options, events)
    }

    /// As [`Garment::fit_with_events`] with the built-in template that
    /// explains the photos best ([`choose_category`]): its choice and every
    /// template's score go into the report; a close call asks for review.
    pub fn fit_auto(front: &Photo, back: &Photo, options: &Options, events: &mut dyn FnMut(Event)) -> Result<Self, Error> {
        Self::fit_chosen(None, front, back, options, events)
    }

    /// Fits `template`, or the one [`choose_category`] picks where none is given.
    fn fit_chosen(template: Option<&Template>, front: &Photo, back: &Photo, options: &Options, events: &mut dyn FnMut(Event)) -> Result<Self, Error> {
        options.fit.check()?;
        let method = options.inpaint.method()?;
        // Warnings of reading the inputs are told and go into the report.
        let mut read_warnings = Vec::new();
        let mut warn = |m: String| {
            events(Event::Warning(m.clone()));
            read_warnings.push(m);
        };
        let (front, back) = (front.view(&mut warn)?, back.view(&mut warn)?);
        let (template, category) = match template {
            Some(t) => (Cow::Borrowed(t), None),
            None => {
                events(Event::Stage("category", 1));
                let start = Instant::now();
                let choice = choose_category(&front, &back, &options.fit);
                (Cow::Owned(crate::builtin_template(&choice.chosen)?), Some((choice, start.elapsed().as_secs_f64())))
            }
        };
        let fitter = Fitter::new(options.fit.clone());
        // The automatic masks the template explains best, also in the outputs.
        let [front, back] = fitter.inputs(&template, &front, &back).map(|v| v.into_owned());
        let mut fit = fitter.fit(&template, &front, &back, events)?;
        fit.report.warnings.splice(0..0, read_warnings);
        let category = category.map(|(choice, seconds)| {
            fit.report.stages.insert(0, cloth2tex_fit::StageReport { name: "category", seconds, loss: None });
            if let Some(reason) = &choice.close_call {
                fit.report.review.review = true;
                fit.report.review.reasons.push(reason.clone());
            }
            choice
        });
        let mut garment = Self::complete(&template.name, fit, [front, back], Some(&method));
        garment.category = category;
        Ok(garment)
    }

    /// The garment `name` of a finished Phase I `fit` of `views`, its
    /// texture completed by `method` (none: left as Phase I made it).
    pub fn complete(name: &str, mut fit: Fit, views: [View; 2], method: Option<&Method>) -> Self {
        let coarse = fit.texture.clone();
        let inpainting = method.map(|m| {
            let start = Instant::now();
            let normals = if m.reads_normals() { fit.normal_map() } else { RgbImage::new(0, 0) };
            fit.texture = inpaint(Coarse { texture: &coarse, observed: &fit.observed, panels: &panels(&coarse), normals: &normals }, m);
            Inpainting { method: m.name(), delit: m.delights(), seconds: start.elapsed().as_secs_f64() }
        });
        Garment { name: name.to_string(), fit, views, coarse, inpainting, page: Page::default(), category: None, pattern: OnceLock::new() }
    }

    /// The fit's figures.
    pub fn report(&self) -> &Report {
        &self.fit.report
    }

    /// The finished UV texture.
    pub fn texture(&self) -> &RgbaImage {
        &self.fit.texture
    }

    /// The report as written to `report.json` (with Phase II's entry).
    pub fn report_json(&self) -> serde_json::Value {
        let mut report = serde_json::to_value(&self.fit.report).expect("the report serialises");
        // `cloth2tex drape` rebuilds the template from its name.
        report["template"] = serde_json::json!(self.name);
        if let Some(p) = &self.inpainting {
            report["inpainting"] = serde_json::json!({"method": p.method, "delit": p.delit, "seconds": p.seconds});
        }
        if let Some(c) = &self.category {
            report["category"] = serde_json::to_value(c).expect("the choice serialises");
        }
        if let Ok(Some(pattern)) = self.pattern() {
            report["pattern"] = pattern_json(pattern);
        }
        report
    }

    /// The files of [`Garment::write_into`] but the turntable and the reports.
    pub(crate) fn write_files(&self, dir: &Path) -> Result<(), Error> {
        let fit = &self.fit;
        let save = |img: &dyn Fn(&Path) -> image::ImageResult<()>, name: &str| {
            let path = dir.join(name);
            img(&path).map_err(|e| Error::write(&path, e))
        };
        let png = save_png(&fit.texture, &dir.join("texture.png"))?;
        save(&|p| fit.observed.save(p), "observed_mask.png")?;
        save(&|p| fit.renders[0].save(p), "front_render.png")?;
        save(&|p| fit.renders[1].save(p), "back_render.png")?;
        let overlay = crate::overlay::overlay(fit, &self.views);
        save(&|p| overlay.save(p), "overlay.png")?;
        let thumb = image::imageops::resize(&overlay, THUMB_HEIGHT * overlay.width() / overlay.height().max(1), THUMB_HEIGHT, image::imageops::FilterType::Triangle);
        save(&|p| image::DynamicImage::ImageRgba8(thumb.clone()).to_rgb8().save(p), "overlay_thumb.jpg")?;
        save(&|p| crate::provenance::map(&fit.observed, &panels(&self.coarse)).save(p), "provenance.png")?;
        self.write_obj(dir, "garment")?;
        self.write_glb(&dir.join("garment.glb"), &png)?;
        io::usdz::write_scene(&dir.join("garment.usdz"), "garment", &[self.part(&png)]).map_err(|e| Error::Output(e.to_string()))?;
        self.write_pattern(dir)?;
        for (i, view) in self.views.iter().enumerate() {
            let side = Panel::BOTH[i].name();
            save(&|p| view.mask.save(p), &format!("{side}_mask.png"))?;
            save(&|p| view.image.save(p), &format!("{side}_photo.jpg"))?;
            let name = view.source.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
            let path = dir.join(format!("{side}_landmarks.json"));
            write_labelme(&path, &fit.landmarks[i], &name, view.image.width(), view.image.height()).map_err(|e| Error::write(&path, e))?;
        }
        if self.inpainting.is_some() {
            save(&|p| self.coarse.save(p), "texture_coarse.png")?;
        }
        Ok(())
    }

    /// Writes the textured garment as one binary glTF file (texture embedded).
    pub fn save_glb(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        let mut png = Vec::new();
        self.fit.texture.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).map_err(|e| Error::write(path.as_ref(), e))?;
        self.write_glb(path.as_ref(), &png)
    }

    /// Writes `NAME.obj`, `NAME.mtl` and `texture.png` into the folder `dir`.
    pub fn save_obj(&self, dir: impl AsRef<Path>, name: &str) -> Result<(), Error> {
        save_png(&self.fit.texture, &dir.as_ref().join("texture.png"))?;
        self.write_obj(dir.as_ref(), name)
    }

    /// Writes the finished UV texture as PNG.
    pub fn save_texture(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        save_png(&self.fit.texture, path.as_ref()).map(|_| ())
    }

    fn write_obj(&self, dir: &Path, name: &str) -> Result<(), Error> {
        // Mesh errors name their file.
        io::obj::write(&self.fit.mesh, dir, name, Some("texture.png")).map_err(|e| Error::Output(e.to_string()))
    }

    /// The sewing pattern of the fitted garment, one piece per panel; none
    /// for a template read from a file, which has no flat pattern. Laid
    /// flat once, on first use.
    pub fn pattern(&self) -> Result<Option<&Pattern>, Error> {
        let laid = self.pattern.get_or_init(|| {
            let Some(template) = &self.fit.template_positions else { return Ok(None) };
            Pattern::from_fit(&self.fit.mesh, template, &self.fit.panels).map(Some).map_err(|e| e.to_string())
        });
        laid.as_ref().map(Option::as_ref).map_err(|e| Error::Output(e.clone()))
    }

    /// Writes `pattern.dxf` (DXF-AAMA), `pattern.svg` (the prints
    /// inside) and each piece's print, in the piece's coordinates, as
    /// `pattern/<piece>.png`; nothing for a template read from a file.
    pub fn save_pattern(&self, dir: impl AsRef<Path>) -> Result<(), Error> {
        self.write_pattern(dir.as_ref())
    }

    fn write_pattern(&self, dir: &Path) -> Result<(), Error> {
        let Some(pattern) = self.pattern()? else { return Ok(()) };
        let folder = dir.join("pattern");
        std::fs::create_dir_all(&folder).map_err(|e| Error::write(&folder, e))?;
        let mut images = Vec::new();
        for piece in &pattern.pieces {
            let name = format!("{}.png", piece.name.to_lowercase().replace(' ', "_"));
            let png = save_png(&cutout::cut_out(piece, &self.fit.mesh, &self.fit.texture), &folder.join(&name))?;
            // The drawing holds its prints, so it shows wherever it is opened.
            images.push(Some(format!("data:image/png;base64,{}", crate::html::base64(&png))));
        }
        let style = io::dxf::Style { name: &self.name, size: PATTERN_SIZE };
        io::dxf::write(&dir.join("pattern.dxf"), pattern, &style).map_err(|e| Error::Output(e.to_string()))?;
        io::svg::write(&dir.join("pattern.svg"), pattern, &images).map_err(|e| Error::Output(e.to_string()))
    }

    fn write_glb(&self, path: &Path, png: &[u8]) -> Result<(), Error> {
        io::glb::write_scene(path, &[self.part(png)]).map_err(|e| Error::Output(e.to_string()))
    }

    /// The textured mesh as one part of a GLB or USDZ scene.
    fn part<'a>(&'a self, png: &'a [u8]) -> io::Part<'a> {
        io::Part { name: "garment", mesh: &self.fit.mesh, blendshapes: &[], texture_png: Some(png), colour: None }
    }
}

/// The pieces of a pattern as `report.json` lists them: name, area (m²)
/// and each seam's length (m).
fn pattern_json(pattern: &Pattern) -> serde_json::Value {
    let pieces: Vec<_> = pattern
        .pieces
        .iter()
        .map(|p| {
            let seams: serde_json::Map<_, _> = p.seams.iter().map(|s| (s.label.clone(), serde_json::json!(s.length()))).collect();
            serde_json::json!({"name": p.name, "area_m2": p.area(), "width_m": p.size.x, "height_m": p.size.y, "seams_m": seams})
        })
        .collect();
    serde_json::json!({"size": PATTERN_SIZE, "local_stretch": pattern.local_stretch, "pieces": pieces})
}

/// The UV panels of a recovered texture: its opaque texels.
pub fn panels(texture: &RgbaImage) -> GrayImage {
    GrayImage::from_fn(texture.width(), texture.height(), |x, y| image::Luma([if texture.get_pixel(x, y)[3] > 0 { 255 } else { 0 }]))
}
