//! Where each texel of the finished texture came from: the photos, Phase
//! II's inpainting, or nowhere (outside the UV panels).

use image::{GrayImage, Rgba, RgbaImage};

/// Colour of texels taken from the photos.
pub const FROM_PHOTOS: Rgba<u8> = Rgba([46, 160, 67, 255]);
/// Colour of texels filled by inpainting.
pub const INPAINTED: Rgba<u8> = Rgba([240, 140, 20, 255]);
/// Colour of texels outside the UV panels (never shown on the garment).
pub const OUTSIDE: Rgba<u8> = Rgba([225, 225, 225, 255]);

/// The provenance map of a texture: `observed` texels (255) green, other
/// texels inside `panels` (255) orange, the rest light grey.
pub fn map(observed: &GrayImage, panels: &GrayImage) -> RgbaImage {
    RgbaImage::from_fn(panels.width(), panels.height(), |x, y| match (observed.get_pixel(x, y)[0] > 127, panels.get_pixel(x, y)[0] > 127) {
        (_, false) => OUTSIDE,
        (true, true) => FROM_PHOTOS,
        (false, true) => INPAINTED,
    })
}

/// Shares of the panels' texels from the photos and inpainted.
pub fn shares(observed: &GrayImage, panels: &GrayImage) -> (f64, f64) {
    let inside: Vec<bool> = observed.pixels().zip(panels.pixels()).filter(|(_, p)| p[0] > 127).map(|(o, _)| o[0] > 127).collect();
    let n = inside.len().max(1) as f64;
    let seen = inside.iter().filter(|&&o| o).count() as f64;
    (seen / n, (inside.len() as f64 - seen) / n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_texel_is_coloured_by_where_it_came_from() {
        let panels = GrayImage::from_fn(4, 1, |x, _| image::Luma([if x < 3 { 255 } else { 0 }]));
        let observed = GrayImage::from_fn(4, 1, |x, _| image::Luma([if x < 2 { 255 } else { 0 }]));
        let m = map(&observed, &panels);
        assert_eq!([0, 1, 2, 3].map(|x| *m.get_pixel(x, 0)), [FROM_PHOTOS, FROM_PHOTOS, INPAINTED, OUTSIDE]);
        let (seen, filled) = shares(&observed, &panels);
        assert!((seen - 2.0 / 3.0).abs() < 1e-12 && (filled - 1.0 / 3.0).abs() < 1e-12);
    }
}
