//! Whether what the shadow pass of automatic segmentation removed was
//! shadow: the garment's category is known, and where the removal borders
//! only part of the outline and the template, after automatic scaling,
//! explains the mask without it clearly better (a white lining or
//! under-layer taken for a soft shadow), that mask is the garment.
//!
//! Only this one choice is left to the template: measured on marketplace
//! composites, the undeformed template also prefers masks bloated by a real
//! shadow and, for some categories, a whole rectangle to the garment, so it
//! does not choose among tolerances or frames.

use std::borrow::Cow;

use cloth2tex_mesh::{Mesh, Panel};
use image::GrayImage;

use crate::frame::WorkFrame;
use crate::inputs::View;
use crate::scaling::auto_scale;

/// How much higher the scaled-template IoU of the mask without the shadow
/// removal must be than that of the mask with it to replace it.
pub const SWITCH_MARGIN: f32 = 0.02;

/// Most of the shadow-crossed mask's outline that what the shadow pass
/// removed may border for the removal to be undone: a lining or an
/// under-layer shows along part of a garment's outline, a soft shadow
/// surrounds most of it (and the template, being fuller than many
/// garments, would take the shadow).
pub const MAX_OUTLINE_SHARE: f32 = 0.5;

/// The share of `kept`'s outline pixels within 2 pixels of what `fuller`
/// holds beyond it.
fn outline_share(kept: &GrayImage, fuller: &GrayImage) -> f32 {
    use cloth2tex_segment::morphology::{dilate, erode};
    let (w, h) = kept.dimensions();
    let k: Vec<bool> = kept.as_raw().iter().map(|&v| v > 127).collect();
    let beyond: Vec<bool> = k.iter().zip(fuller.as_raw()).map(|(k, &f)| f > 127 && !k).collect();
    let (near, inner) = (dilate(&beyond, w, h, 2), erode(&k, w, h, 1));
    let outline = (0..k.len()).filter(|&i| k[i] && !inner[i]);
    let (n, touched) = outline.fold((0usize, 0usize), |(n, t), i| (n + 1, t + usize::from(near[i])));
    touched as f32 / n.max(1) as f32
}

/// The IoU of `mesh` seen from `panel` with `mask` after automatic scaling
/// in a working frame of `work_size` pixels.
fn scaled_iou(mesh: &Mesh, panel: Panel, mask: &GrayImage, work_size: u32) -> f32 {
    let frame = WorkFrame::around(mask, work_size, crate::scaling::FRAME_MARGIN);
    auto_scale(mesh, panel, &frame.mask(mask), &[]).1
}

impl View {
    /// This view with the mask that `mesh` seen from `panel` explains best,
    /// where its automatic mask crossed soft shadows: the same mask without
    /// crossing them replaces it where what the crossing removed borders at
    /// most [`MAX_OUTLINE_SHARE`] of the outline and its scaled-template IoU
    /// is [`SWITCH_MARGIN`] higher; `mask_how` then says so. The view comes back
    /// with no alternatives left, so a second call changes nothing; a view
    /// without alternatives comes back borrowed, not copied.
    pub fn with_best_mask(&self, mesh: &Mesh, panel: Panel, work_size: u32) -> Cow<'_, View> {
        if self.auto_masks.is_empty() {
            return Cow::Borrowed(self);
        }
        let mut view = self.clone();
        view.auto_masks.clear();
        let Some(preferred) = self.auto_masks.first().filter(|c| c.method.shadows_crossed) else { return Cow::Owned(view) };
        let unshadowed = cloth2tex_segment::Method { shadows_crossed: false, ..preferred.method };
        let Some(other) = self.auto_masks.iter().find(|c| c.method == unshadowed) else { return Cow::Owned(view) };
        if outline_share(&preferred.mask, &other.mask) > MAX_OUTLINE_SHARE {
            return Cow::Owned(view);
        }
        let (kept, undone) = (scaled_iou(mesh, panel, &preferred.mask, work_size), scaled_iou(mesh, panel, &other.mask, work_size));
        if undone > kept + SWITCH_MARGIN {
            view.mask = other.mask.clone();
            view.mask_how = Some(format!("{}; the template explains it better than with shadows crossed (scaled IoU {undone:.2} against {kept:.2})", other.method));
        }
        Cow::Owned(view)
    }
}
