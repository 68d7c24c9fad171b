//! Overlap of binary masks.

use image::GrayImage;

/// Intersection over union of two equally long boolean sequences (0 when both are empty).
pub fn iou(a: impl IntoIterator<Item = bool>, b: impl IntoIterator<Item = bool>) -> f32 {
    let (mut inter, mut union) = (0usize, 0usize);
    for (x, y) in a.into_iter().zip(b) {
        inter += usize::from(x && y);
        union += usize::from(x || y);
    }
    inter as f32 / union.max(1) as f32
}

/// IoU of two masks (garment > 127).
pub fn mask_iou(a: &GrayImage, b: &GrayImage) -> f32 {
    assert_eq!(a.dimensions(), b.dimensions(), "IoU needs masks of one size");
    iou(a.as_raw().iter().map(|&v| v > 127), b.as_raw().iter().map(|&v| v > 127))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iou_counts_overlap() {
        assert_eq!(iou([true, true, false, false], [true, false, true, false]), 1.0 / 3.0);
        assert_eq!(iou([false; 3], [false; 3]), 0.0);
    }
}
