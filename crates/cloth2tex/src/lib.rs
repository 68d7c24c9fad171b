//! cloth2tex: the front and back photos of a garment in, a textured 3D
//! garment out. This crate is the one entry point: [`Garment::fit`] runs
//! Phase I (fitting a template to the photos, recovering its UV texture)
//! and Phase II (completing the texture with the shipped Pix2PixHD model),
//! and [`Garment::save`] writes the whole output folder.
//!
//! ```no_run
//! use cloth2tex::{Garment, Options, Photo};
//!
//! let template = cloth2tex::builtin_template("tshirt")?;
//! let front = Photo::open("front.jpg");
//! let back = Photo::open("back.jpg").with_mask_file("back_mask.png");
//! let garment = Garment::fit(&template, front, back, &Options::default())?;
//! garment.save("out/tshirt")?; // every output, written all at once
//! garment.save_glb("tshirt.glb")?; // or only the GLB
//! println!("silhouette IoU {:?}", garment.report().iou);
//! # Ok::<(), cloth2tex::Error>(())
//! ```
//!
//! The crates below do the work: `cloth2tex-mesh` (templates),
//! `cloth2tex-raster` (the differentiable renderer), `cloth2tex-fit`
//! (Phase I) and `cloth2tex-inpaint` (Phase II).

mod category;
mod error;
mod folder;
mod gallery;
mod garment;
pub mod html;
mod options;
mod overlay;
mod page;
mod photo;
mod provenance;
mod side_by_side;
pub mod staging;
mod tryon;
mod turntable;

pub use cloth2tex_body::{
    choose as choose_body, names_a_file as body_names_a_file, preset as body_preset, Body, Chosen as ChosenBody, MeasurementRequest, PRESETS as BODY_PRESETS, RANGES_CM as BODY_RANGES_CM,
};
pub use cloth2tex_fit::{Event, Fit, FitConfig, MaskSource, Optimizer, Report, TextureMethod, TextureSize, View};
pub use cloth2tex_mesh::{BuildOptions, Template};
pub use cloth2tex_tryon::{DrapeOptions, GarmentSize, Sizing};
pub use category::{choose_category, CategoryChoice, CLOSE_CALL};
pub use cloth2tex_fit::TemplateScore;
pub use error::Error;
pub use gallery::Gallery;
pub use garment::{panels, Garment, Inpainting};
pub use html::Page;
pub use options::{Inpaint, Options};
pub use photo::Photo;
pub use side_by_side::photos_side_by_side;
pub use tryon::{body_picture, TryOn};

/// The built-in template of a garment category (`tshirt`, `dress`, ...;
/// [`categories`] lists them), built with the default options.
pub fn builtin_template(category: &str) -> Result<Template, Error> {
    Ok(Template::builtin(category, &BuildOptions::default())?)
}

/// The names of the built-in garment categories.
pub fn categories() -> Vec<&'static str> {
    cloth2tex_mesh::library::names()
}

/// Your own template: an OBJ mesh with UVs and its landmark JSON
/// (`{"front": {label: vertex}, "back": {...}}`).
pub fn own_template(obj: impl AsRef<std::path::Path>, landmarks: impl AsRef<std::path::Path>) -> Result<Template, Error> {
    Ok(Template::from_obj(obj.as_ref(), landmarks.as_ref(), &BuildOptions::default())?)
}
