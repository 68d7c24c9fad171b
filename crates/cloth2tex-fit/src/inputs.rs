//! Reading a view: the photo, its garment mask and its landmarks, with
//! checks that name the file and the problem.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use glam::Vec2;
use image::{GrayImage, RgbImage, RgbaImage};

use crate::error::FitError;

/// One photo of the garment, ready to fit.
#[derive(Clone, Debug)]
pub struct View {
    /// The photo.
    pub image: RgbImage,
    /// Garment mask (255 = garment), same size as the image.
    pub mask: GrayImage,
    /// Landmark label -> pixel position (labels as in the catalog README).
    pub landmarks: BTreeMap<String, Vec2>,
    /// Where the photo came from (for messages).
    pub source: PathBuf,
    /// Where the mask came from.
    pub mask_source: MaskSource,
    /// The plausible automatic masks, the segmentation's preferred first
    /// (empty unless the mask is automatic, or once
    /// [`View::with_best_mask`] has chosen): `mask` is one of them.
    pub auto_masks: Vec<cloth2tex_segment::Candidate>,
    /// How the automatic mask in use was found (none for files and alpha).
    pub mask_how: Option<String>,
    /// How the photo was turned upright before fitting (see
    /// [`View::levelled`]); none for a photo as it was read.
    pub levelling: Option<crate::Levelling>,
}

/// Where a view's garment mask came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MaskSource {
    /// The photo's alpha channel.
    Alpha,
    /// A mask file.
    File,
    /// Automatic segmentation of the photo (`cloth2tex-segment`).
    Auto,
}

/// Largest photo or mask accepted, in pixels: a fit peaks at about 100
/// bytes per photo pixel (1.58 GB measured on a 4000 x 4000 pair), so this
/// keeps it under 2 GB.
pub const MAX_PIXELS: u64 = 16_000_000;

/// Smallest photo side accepted, in pixels.
pub const MIN_SIDE: u32 = 32;

/// Fewest garment pixels a mask must hold (a 16 x 16 square).
pub const MIN_MASK_PIXELS: usize = 256;

/// An alpha channel is a garment mask only where some pixel lies below
/// this (one that is all but opaque is not).
const OPAQUE_ALPHA: u8 = 250;

/// The garment mask (255 where alpha > 127) that a photo's alpha channel
/// gives, as fits read it: none where the photo is opaque or all but
/// opaque (every alpha at least 250; an RGB photo's is 255).
pub fn alpha_mask(rgba: &RgbaImage) -> Option<GrayImage> {
    rgba.pixels()
        .any(|p| p[3] < OPAQUE_ALPHA)
        .then(|| GrayImage::from_fn(rgba.width(), rgba.height(), |x, y| image::Luma([if rgba.get_pixel(x, y)[3] > 127 { 255 } else { 0 }])))
}

/// Decodes the image file at `path` (PNG, JPEG or WebP) whole, upright
/// (its EXIF orientation applied) and within [`MAX_PIXELS`]; `warn` hears
/// of an orientation applied.
pub fn open_image(path: &Path, warn: &mut dyn FnMut(String)) -> Result<image::DynamicImage, FitError> {
    let bad = |m: String| FitError::Input(format!("{}: {m}", path.display()));
    cloth2tex_mesh::io::require_file(path, "an image file").map_err(|e| bad(e.to_string()))?;
    let bytes = std::fs::read(path).map_err(|e| bad(format!("cannot read ({e})")))?;
    let reader = || image::ImageReader::new(std::io::Cursor::new(&bytes)).with_guessed_format().expect("reading from memory");
    let unreadable = |e: image::ImageError| bad(format!("not a readable image ({e})"));
    let (w, h) = reader().into_dimensions().map_err(unreadable)?;
    if u64::from(w) * u64::from(h) > MAX_PIXELS {
        return Err(bad(format!("the image is {w}x{h}; at most {} megapixels are accepted: downscale it", MAX_PIXELS / 1_000_000)));
    }
    if reader().format() == Some(image::ImageFormat::Jpeg) && !jpeg_is_whole(&bytes) {
        return Err(bad("the JPEG is truncated (its data ends before the end-of-image marker)".into()));
    }
    let mut decoder = reader().into_decoder().map_err(unreadable)?;
    let orientation = image::ImageDecoder::orientation(&mut decoder).unwrap_or(image::metadata::Orientation::NoTransforms);
    let mut img = image::DynamicImage::from_decoder(decoder).map_err(unreadable)?;
    if orientation != image::metadata::Orientation::NoTransforms {
        img.apply_orientation(orientation);
        warn(format!("{}: EXIF orientation {orientation:?} applied: the photo is read as it displays", path.display()));
    }
    Ok(img)
}

/// Whether a JPEG file holds an end-of-image marker after its first
/// start-of-scan: entropy-coded data never holds `FF D9` (a data byte `FF`
/// is followed by `00`), so a file cut off in its scan data has none.
pub fn jpeg_is_whole(bytes: &[u8]) -> bool {
    let Some(scan) = bytes.windows(2).position(|m| m == [0xFF, 0xDA]) else { return false };
    bytes[scan..].windows(2).any(|m| m == [0xFF, 0xD9])
}

impl View {
    /// Loads a photo; the mask comes from `mask` (a grey or RGB image,
    /// garment > 127) if given, else from the photo's alpha channel if it has
    /// a non-trivial one, else from automatic segmentation of the photo.
    /// `warn` receives messages about problems the run can live with.
    pub fn load(image: &Path, mask: Option<&Path>, landmarks: Option<&Path>, warn: &mut dyn FnMut(String)) -> Result<Self, FitError> {
        let photo = open_image(image, warn)?;
        let mask_img = mask.map(|m| open_image(m, warn).map(|i| (i.to_luma8(), m))).transpose()?;
        let mut view = Self::from_image(photo, image, mask_img.as_ref().map(|(m, p)| (m, *p)), warn)?;
        if let Some(p) = landmarks {
            view.landmarks = read_labelme(p, view.image.width(), view.image.height(), warn)?;
        }
        Ok(view)
    }

    /// A view of a decoded photo (named `source` in messages) without
    /// landmarks; the mask is `mask` (an image and its path, garment > 127)
    /// if given, else the photo's alpha channel if it has a non-trivial one,
    /// else automatic segmentation of the photo.
    pub fn from_image(
        photo: image::DynamicImage,
        source: &Path,
        mask: Option<(&GrayImage, &Path)>,
        warn: &mut dyn FnMut(String),
    ) -> Result<Self, FitError> {
        if photo.width().min(photo.height()) < MIN_SIDE {
            return Err(FitError::Input(format!(
                "{}: the photo is {}x{}: photos of at least {MIN_SIDE}x{MIN_SIDE} pixels are fitted",
                source.display(),
                photo.width(),
                photo.height()
            )));
        }
        let rgba = photo.to_rgba8();
        let alpha = if photo.color().has_alpha() { alpha_mask(&rgba) } else { None };
        let alpha_used = alpha.is_some();
        let mut auto_masks = Vec::new();
        let (mask_img, mask_source) = match (alpha, mask) {
            (_, Some((m_img, m))) => {
                if m_img.dimensions() != rgba.dimensions() {
                    return Err(FitError::Input(format!(
                        "{}: mask is {}x{} but the photo {} is {}x{}",
                        m.display(),
                        m_img.width(),
                        m_img.height(),
                        source.display(),
                        rgba.width(),
                        rgba.height()
                    )));
                }
                let bin = GrayImage::from_fn(m_img.width(), m_img.height(), |x, y| {
                    image::Luma([if m_img.get_pixel(x, y)[0] > 127 { 255 } else { 0 }])
                });
                (bin, MaskSource::File)
            }
            (Some(bin), None) => (bin, MaskSource::Alpha),
            (None, None) => {
                auto_masks = cloth2tex_segment::garment_candidates(&photo.to_rgb8(), &cloth2tex_segment::SegmentOptions::default())
                    .map_err(|e| FitError::Input(format!("{}: no alpha channel and no mask file, and {e} (--front-mask / --back-mask)", source.display())))?;
                (auto_masks[0].mask.clone(), MaskSource::Auto)
            }
        };
        let mask_how = auto_masks.first().map(|c| c.method.to_string());
        let src = mask.map_or(source, |(_, p)| p);
        let covered = mask_img.pixels().filter(|p| p[0] > 0).count();
        let total = (mask_img.width() * mask_img.height()) as usize;
        if covered == 0 {
            return Err(FitError::Input(format!("{}: the garment mask is empty", src.display())));
        }
        if covered < MIN_MASK_PIXELS {
            return Err(FitError::Input(format!(
                "{}: the garment mask covers only {covered} pixels: at least {MIN_MASK_PIXELS} are needed to fit",
                src.display()
            )));
        }
        if covered == total {
            return Err(FitError::Input(format!("{}: the garment mask covers the whole image", src.display())));
        }
        let (w, h) = mask_img.dimensions();
        let on_border = (0..w).any(|x| mask_img.get_pixel(x, 0)[0] > 0 || mask_img.get_pixel(x, h - 1)[0] > 0)
            || (0..h).any(|y| mask_img.get_pixel(0, y)[0] > 0 || mask_img.get_pixel(w - 1, y)[0] > 0);
        if on_border {
            warn(format!("{}: the garment touches the image border and may be cut off", src.display()));
        }
        // Transparent pixels show white, as on a catalog page.
        let rgb = if alpha_used {
            RgbImage::from_fn(rgba.width(), rgba.height(), |x, y| {
                let p = rgba.get_pixel(x, y);
                let a = p[3] as f32 / 255.0;
                image::Rgb(std::array::from_fn(|k| (p[k] as f32 * a + 255.0 * (1.0 - a)).round() as u8))
            })
        } else {
            photo.to_rgb8()
        };
        Ok(View { image: rgb, mask: mask_img, landmarks: BTreeMap::new(), source: source.to_path_buf(), mask_source, auto_masks, mask_how, levelling: None })
    }
}

/// Reads a labelme JSON of a `w` x `h` image as
/// [`cloth2tex_mesh::labelme::read_labelme`] does, its errors as
/// [`FitError::Input`] (bad landmark files are bad fit inputs).
pub fn read_labelme(path: &Path, w: u32, h: u32, warn: &mut dyn FnMut(String)) -> Result<BTreeMap<String, Vec2>, FitError> {
    cloth2tex_mesh::labelme::read_labelme(path, w, h, warn).map_err(|e| FitError::Input(e.to_string()))
}
