//! One image with the front and the back side by side (or one above the
//! other), as many listings show a garment: cut into the two photos a fit
//! needs.

use std::path::Path;

use cloth2tex_fit::{alpha_mask, open_image};
use cloth2tex_segment::{pair_cut, SegmentOptions};

use crate::{Error, Photo};

/// The front and back photos of the image at `path`, which shows both
/// side by side or one above the other: cut apart where
/// [`cloth2tex_segment::pair_cut`] finds the gap between the two garments,
/// each photo cropped around its garment. The front is the left or top
/// one (`back_left`: the right or bottom one). A
/// cut-out's alpha channel finds the garments where it has one. An image
/// of one garment, or of three views, is an [`Error::Input`]. Where the
/// image was cut (and any warning of reading it) is told when the front
/// photo is read, and so lands in the fit's report.
pub fn photos_side_by_side(path: impl AsRef<Path>, back_left: bool) -> Result<[Photo; 2], Error> {
    let path = path.as_ref();
    let mut notes = Vec::new();
    let image = open_image(path, &mut |m| notes.push(m))?;
    // The garments are found in the alpha channel where a fit would take it for the mask.
    let alpha = if image.color().has_alpha() { alpha_mask(&image.to_rgba8()) } else { None };
    let pair = pair_cut(&image.to_rgb8(), alpha.as_ref(), &SegmentOptions::default()).map_err(|e| Error::Input(format!("{}: {e}", path.display())))?;
    let [left, right] = pair.photos.map(|(x0, y0, x1, y1)| image.crop_imm(x0, y0, x1 - x0, y1 - y0));
    let name = |side: &str| format!("{} ({side})", path.display());
    let (front, back) = if back_left { (right, left) } else { (left, right) };
    let (layout, line, mut sides) = if pair.stacked { ("one above the other", "row", ["top", "bottom"]) } else { ("side by side", "column", ["left", "right"]) };
    if back_left {
        sides.reverse();
    }
    notes.push(format!("{}: front and back {layout}, cut at {line} {}: the front is the {} one", path.display(), pair.cut, sides[0]));
    Ok([Photo::from_image(front, name(sides[0])).with_notes(notes), Photo::from_image(back, name(sides[1]))])
}
