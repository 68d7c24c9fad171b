//! One photo of the garment as a caller gives it: a file or a decoded
//! image, with an optional mask and optional landmarks.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use cloth2tex_fit::{open_image, read_labelme, View};
use glam::Vec2;
use image::{DynamicImage, GrayImage};

use crate::Error;

/// Where a part of a photo comes from.
#[derive(Clone, Debug)]
enum Source<T> {
    File(PathBuf),
    Given(T),
}

/// A front or back photo of the garment (PNG, JPEG or WebP), with an
/// optional garment mask (255 = garment) and labelme landmarks. Without a
/// mask, the photo's alpha channel is used, or else the garment is
/// segmented automatically; without landmarks, the fit detects them.
/// Files are read when the garment is fitted.
#[derive(Clone, Debug)]
pub struct Photo {
    image: Source<DynamicImage>,
    name: PathBuf,
    mask: Option<Source<GrayImage>>,
    landmarks: Option<Source<BTreeMap<String, Vec2>>>,
    /// Warnings of how the photo was made, told when it is read.
    notes: Vec<String>,
}

impl Photo {
    /// The photo in the file at `path`.
    pub fn open(path: impl AsRef<Path>) -> Self {
        let path = path.as_ref().to_path_buf();
        Photo { image: Source::File(path.clone()), name: path, mask: None, landmarks: None, notes: Vec::new() }
    }

    /// A decoded photo; `name` stands for it in messages and outputs.
    pub fn from_image(image: impl Into<DynamicImage>, name: impl AsRef<Path>) -> Self {
        Photo { image: Source::Given(image.into()), name: name.as_ref().to_path_buf(), mask: None, landmarks: None, notes: Vec::new() }
    }

    /// With the garment mask in the file at `path` (garment > 127).
    pub fn with_mask_file(mut self, path: impl AsRef<Path>) -> Self {
        self.mask = Some(Source::File(path.as_ref().to_path_buf()));
        self
    }

    /// With a garment mask (garment > 127), the photo's size.
    pub fn with_mask(mut self, mask: GrayImage) -> Self {
        self.mask = Some(Source::Given(mask));
        self
    }

    /// With the landmarks of the labelme JSON file at `path`.
    pub fn with_landmarks_file(mut self, path: impl AsRef<Path>) -> Self {
        self.landmarks = Some(Source::File(path.as_ref().to_path_buf()));
        self
    }

    /// With landmarks: label (see `docs/landmarks.md`) -> pixel position.
    pub fn with_landmarks(mut self, landmarks: BTreeMap<String, Vec2>) -> Self {
        self.landmarks = Some(Source::Given(landmarks));
        self
    }

    /// With warnings about how the photo was made (cut out of a larger
    /// image, ...), told when it is read and kept in the fit's report.
    pub(crate) fn with_notes(mut self, notes: Vec<String>) -> Self {
        self.notes.extend(notes);
        self
    }

    /// With the mask and landmark files given where present (`None`: none).
    pub fn with_files(self, mask: Option<&Path>, landmarks: Option<&Path>) -> Self {
        let p = match mask {
            Some(m) => self.with_mask_file(m),
            None => self,
        };
        match landmarks {
            Some(l) => p.with_landmarks_file(l),
            None => p,
        }
    }

    /// Reads and checks everything into a view ready to fit; `warn` hears
    /// of problems the fit can live with.
    pub fn view(&self, warn: &mut dyn FnMut(String)) -> Result<View, Error> {
        self.notes.iter().for_each(|n| warn(n.clone()));
        let photo = match &self.image {
            Source::File(path) => open_image(path, warn)?,
            Source::Given(img) => img.clone(),
        };
        let mask = match &self.mask {
            Some(Source::File(path)) => Some((open_image(path, warn)?.to_luma8(), path.clone())),
            Some(Source::Given(m)) => Some((m.clone(), self.name.with_extension("mask"))),
            None => None,
        };
        let mut view = View::from_image(photo, &self.name, mask.as_ref().map(|(m, p)| (m, p.as_path())), warn)?;
        match &self.landmarks {
            Some(Source::File(path)) => view.landmarks = read_labelme(path, view.image.width(), view.image.height(), warn)?,
            Some(Source::Given(map)) => view.landmarks = map.clone(),
            None => {}
        }
        Ok(view)
    }
}
