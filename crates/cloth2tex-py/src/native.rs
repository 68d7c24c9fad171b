//! The native module: `fit`, the `Garment` it returns, `templates`,
//! `fit_pair_image`, and the exceptions.

use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use cloth2tex::{Error, FitConfig, Garment, Inpaint, Optimizer, Options, Photo, TextureSize};
use glam::Vec2;
use image::{DynamicImage, GrayImage, RgbImage, RgbaImage};
use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::pybacked::PyBackedBytes;
use pyo3::types::PyBytes;

create_exception!(_native, InputError, PyValueError, "Bad input: a photo, mask, landmark file, template or option (the message names it).");
create_exception!(_native, OutputError, PyOSError, "An output that could not be written (the message names the path).");

/// A library error as the Python exception of its kind, with the message
/// the command line prints.
fn raise(e: Error) -> PyErr {
    match e {
        Error::Output(m) => OutputError::new_err(m),
        other => InputError::new_err(other.to_string()),
    }
}

/// What unwinds a fit that Python interrupted (Ctrl-C): raised by
/// [`interruptible`] without the panic hook, caught by [`detached`].
struct Interrupted(PyErr);

/// Runs `work` without the GIL; a panic becomes a `RuntimeError`, an
/// [`Interrupted`] fit the signal's exception (`KeyboardInterrupt`).
fn detached<T: Send>(py: Python<'_>, work: impl FnOnce() -> Result<T, Error> + Send) -> PyResult<T> {
    py.detach(|| catch_unwind(AssertUnwindSafe(work)))
        .map_err(|panic| match panic.downcast::<Interrupted>() {
            Ok(interrupted) => interrupted.0,
            Err(panic) => {
                let why = panic.downcast_ref::<String>().cloned().or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()));
                PyRuntimeError::new_err(format!("internal error: {}", why.unwrap_or_else(|| "a panic".into())))
            }
        })?
        .map_err(raise)
}

/// The fit's events, telling Python's signal handlers at every step: where
/// one raises (Ctrl-C), the fit unwinds as [`Interrupted`].
fn interruptible(event: cloth2tex::Event) {
    if let cloth2tex::Event::Step(..) = event {
        if let Err(e) = Python::attach(|py| py.check_signals()) {
            std::panic::resume_unwind(Box::new(Interrupted(e)));
        }
    }
}

/// An image from Python: a file, or pixels (`bytes`, width, height,
/// channels 1, 3 or 4), as the Python side hands them over.
#[derive(FromPyObject)]
enum Pixels {
    File(PathBuf),
    Raw(PyBackedBytes, u32, u32, u32),
}

impl Pixels {
    fn image(&self, what: &str) -> PyResult<DynamicImage> {
        let Pixels::Raw(bytes, w, h, c) = self else { unreachable!("files are opened by the library") };
        let (data, len) = (bytes.to_vec(), bytes.len());
        let bad = || InputError::new_err(format!("{what}: {len} bytes are not {w} x {h} x {c}"));
        Ok(match c {
            1 => DynamicImage::ImageLuma8(GrayImage::from_raw(*w, *h, data).ok_or_else(bad)?),
            3 => DynamicImage::ImageRgb8(RgbImage::from_raw(*w, *h, data).ok_or_else(bad)?),
            4 => DynamicImage::ImageRgba8(RgbaImage::from_raw(*w, *h, data).ok_or_else(bad)?),
            _ => return Err(InputError::new_err(format!("{what}: {c} channels (give 1, 3 or 4)"))),
        })
    }
}

/// Landmarks from Python: a labelme file or `{label: (x, y)}` in pixels.
#[derive(FromPyObject)]
enum Points {
    File(PathBuf),
    Map(BTreeMap<String, (f32, f32)>),
}

/// The photo of one view with its mask and landmarks.
fn photo(view: &str, image: Pixels, mask: Option<Pixels>, landmarks: Option<Points>) -> PyResult<Photo> {
    let mut photo = match &image {
        Pixels::File(p) => Photo::open(p),
        raw => Photo::from_image(raw.image(&format!("the {view} image"))?, format!("{view} (array)")),
    };
    photo = match mask {
        None => photo,
        Some(Pixels::File(p)) => photo.with_mask_file(p),
        Some(raw) => photo.with_mask(raw.image(&format!("the {view} mask"))?.to_luma8()),
    };
    Ok(match landmarks {
        None => photo,
        Some(Points::File(p)) => photo.with_landmarks_file(p),
        Some(Points::Map(m)) => photo.with_landmarks(m.into_iter().map(|(k, (x, y))| (k, Vec2::new(x, y))).collect()),
    })
}

/// The inpainting choice by the command line's names.
fn inpaint(name: &str, model: Option<PathBuf>, keep_light: bool) -> Result<Inpaint, Error> {
    let chosen = match (name, model) {
        ("pix2pixhd", Some(m)) => Inpaint::model_file(m)?,
        ("pix2pixhd", None) => Inpaint::Pix2PixHd,
        (_, Some(_)) => return Err(Error::Input("model is a Pix2PixHD model: it goes with inpaint=\"pix2pixhd\"".into())),
        ("ns", None) => Inpaint::Diffusion,
        ("none", None) => Inpaint::None,
        (other, None) => return Err(Error::Input(format!("inpaint={other:?}: give \"pix2pixhd\", \"ns\" or \"none\""))),
    };
    if keep_light {
        chosen.keeping_light()
    } else {
        Ok(chosen)
    }
}

/// Fits a template to a front and a back photo (Phase I) and completes the
/// texture (Phase II); see the Python package's `fit`.
#[pyfunction]
#[pyo3(signature = (front, back, category, front_mask, back_mask, front_landmarks, back_landmarks, steps, texture_size, optimizer, keep_tilt, inpaint_method, model, keep_light))]
#[allow(clippy::too_many_arguments)]
fn fit(
    py: Python<'_>,
    front: Pixels,
    back: Pixels,
    category: String,
    front_mask: Option<Pixels>,
    back_mask: Option<Pixels>,
    front_landmarks: Option<Points>,
    back_landmarks: Option<Points>,
    steps: usize,
    texture_size: String,
    optimizer: String,
    keep_tilt: bool,
    inpaint_method: String,
    model: Option<PathBuf>,
    keep_light: bool,
) -> PyResult<PyGarment> {
    let (front, back) = (photo("front", front, front_mask, front_landmarks)?, photo("back", back, back_mask, back_landmarks)?);
    let texture_size: TextureSize = texture_size.parse().map_err(|e| InputError::new_err(format!("texture_size={texture_size:?}: {e}")))?;
    let optimizer: Optimizer = optimizer.parse().map_err(|e| InputError::new_err(format!("optimizer={optimizer:?}: {e}")))?;
    let garment = detached(py, move || {
        let fit = FitConfig { steps, texture_size, optimizer, level: !keep_tilt, ..Default::default() };
        let options = Options { fit, inpaint: inpaint(&inpaint_method, model, keep_light)? };
        if category == "auto" {
            Garment::fit_auto(&front, &back, &options, &mut interruptible)
        } else {
            Garment::fit_with_events(&cloth2tex::builtin_template(&category)?, &front, &back, &options, &mut interruptible)
        }
    })?;
    Ok(PyGarment { garment })
}

/// The built-in template names.
#[pyfunction]
fn templates() -> Vec<&'static str> {
    cloth2tex::categories()
}

/// The front and the back photo of one side-by-side picture: (bytes,
/// width, height) of each, RGB.
#[pyfunction]
#[pyo3(signature = (path, back_left = false))]
fn pair_image(py: Python<'_>, path: PathBuf, back_left: bool) -> PyResult<Vec<(Py<PyBytes>, u32, u32)>> {
    let photos = detached(py, move || {
        let [front, back] = cloth2tex::photos_side_by_side(&path, back_left)?;
        Ok([front, back].map(|p| p.view(&mut |_| {}).map(|v| v.image)))
    })?;
    photos.into_iter().map(|p| p.map_err(raise).map(|img| (PyBytes::new(py, img.as_raw()).unbind(), img.width(), img.height()))).collect()
}

/// A fitted, textured garment.
#[pyclass(name = "Garment", module = "cloth2tex._native", frozen)]
struct PyGarment {
    garment: Garment,
}

/// An RGBA image as (bytes, width, height).
fn rgba(py: Python<'_>, img: &RgbaImage) -> (Py<PyBytes>, u32, u32) {
    (PyBytes::new(py, img.as_raw()).unbind(), img.width(), img.height())
}

/// Little-endian bytes of `values`.
fn le_bytes<T: Copy, const N: usize>(py: Python<'_>, values: impl Iterator<Item = T>, bytes: impl Fn(T) -> [u8; N]) -> Py<PyBytes> {
    PyBytes::new(py, &values.flat_map(bytes).collect::<Vec<u8>>()).unbind()
}

#[pymethods]
impl PyGarment {
    /// The template's name.
    #[getter]
    fn name(&self) -> &str {
        &self.garment.name
    }

    /// The finished UV texture: (RGBA bytes, width, height).
    fn texture(&self, py: Python<'_>) -> (Py<PyBytes>, u32, u32) {
        rgba(py, self.garment.texture())
    }

    /// Phase I's texture before inpainting: (RGBA bytes, width, height).
    fn texture_coarse(&self, py: Python<'_>) -> (Py<PyBytes>, u32, u32) {
        rgba(py, &self.garment.coarse)
    }

    /// The fitted garment rendered with the camera of `view` (0 front, 1
    /// back), at the photo's resolution: (RGBA bytes, width, height).
    fn render(&self, py: Python<'_>, view: usize) -> PyResult<(Py<PyBytes>, u32, u32)> {
        let r = self.garment.fit.renders.get(view).ok_or_else(|| InputError::new_err(format!("view {view}: give \"front\" or \"back\"")))?;
        Ok(rgba(py, r))
    }

    /// Vertex positions, metres: little-endian f32, 3 per vertex.
    fn vertices(&self, py: Python<'_>) -> Py<PyBytes> {
        le_bytes(py, self.garment.fit.mesh.positions.iter().flat_map(|p| p.to_array()), f32::to_le_bytes)
    }

    /// Triangles: little-endian u32 vertex indices, 3 per face.
    fn faces(&self, py: Python<'_>) -> Py<PyBytes> {
        le_bytes(py, self.garment.fit.mesh.faces.iter().flatten().copied(), u32::to_le_bytes)
    }

    /// Texture coordinates: little-endian f32, 2 per UV vertex (v up).
    fn uvs(&self, py: Python<'_>) -> Py<PyBytes> {
        le_bytes(py, self.garment.fit.mesh.uvs.iter().flat_map(|p| p.to_array()), f32::to_le_bytes)
    }

    /// Each face's UV vertices: little-endian u32, 3 per face.
    fn face_uvs(&self, py: Python<'_>) -> Py<PyBytes> {
        le_bytes(py, self.garment.fit.mesh.face_uvs.iter().flatten().copied(), u32::to_le_bytes)
    }

    /// `report.json` as text.
    fn report_json(&self) -> String {
        self.garment.report_json().to_string()
    }

    /// Writes every output into `folder`, as `cloth2tex fit --out` does.
    fn save(&self, py: Python<'_>, folder: PathBuf) -> PyResult<()> {
        detached(py, || self.garment.save(&folder))
    }

    /// Writes the binary glTF to `path`.
    fn save_glb(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        detached(py, || self.garment.save_glb(&path))
    }
}

/// The `cloth2tex._native` module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(fit, m)?)?;
    m.add_function(wrap_pyfunction!(templates, m)?)?;
    m.add_function(wrap_pyfunction!(pair_image, m)?)?;
    m.add_class::<PyGarment>()?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("OutputError", m.py().get_type::<OutputError>())?;
    Ok(())
}
