//! The side of the recovered texture: fixed, or chosen from the photos so
//! that the garment's photo pixels are not downsampled.

use cloth2tex_mesh::{Panel, Template};
use image::GrayImage;
use serde::{Serialize, Serializer};

/// Smallest side [`TextureSize::Auto`] chooses: the former fixed default,
/// so that small photos are never recovered less sharply than before.
pub const AUTO_MIN: u32 = 512;
/// Largest side [`TextureSize::Auto`] chooses (16 MB of RGBA).
pub const AUTO_MAX: u32 = 2048;
/// [`TextureSize::Auto`] rounds up to a multiple of this.
pub const AUTO_STEP: u32 = 64;

/// Side of the recovered UV texture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TextureSize {
    /// Chosen from the photos by [`auto_texture_size`].
    Auto,
    /// This many texels a side.
    Fixed(u32),
}

impl TextureSize {
    /// The side for `template` fitted to photos with these garment masks.
    pub fn resolve(self, template: &Template, masks: [&GrayImage; 2]) -> u32 {
        match self {
            TextureSize::Fixed(n) => n,
            TextureSize::Auto => auto_texture_size(template, masks),
        }
    }
}

impl std::str::FromStr for TextureSize {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "auto" => Ok(TextureSize::Auto),
            n => n.parse().map(TextureSize::Fixed).map_err(|_| format!("`{s}` is neither `auto` nor a number of pixels")),
        }
    }
}

impl std::fmt::Display for TextureSize {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TextureSize::Auto => f.write_str("auto"),
            TextureSize::Fixed(n) => write!(f, "{n}"),
        }
    }
}

impl Serialize for TextureSize {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            TextureSize::Auto => s.serialize_str("auto"),
            TextureSize::Fixed(n) => s.serialize_u32(*n),
        }
    }
}

/// The texture side that gives each view's garment at least one texel per
/// photo pixel along both axes: per view, the width (height) of the mask's
/// bounding box in photo pixels over the width (height) of its panel's
/// bounding box in UV units, the largest of the four; rounded up to a
/// multiple of [`AUTO_STEP`] and held within [`AUTO_MIN`]..=[`AUTO_MAX`].
pub fn auto_texture_size(template: &Template, masks: [&GrayImage; 2]) -> u32 {
    let mut need = 0f32;
    for (panel, mask) in Panel::BOTH.into_iter().zip(masks) {
        let (Some(photo), Some(uv)) = (mask_extent(mask), uv_extent(template, panel)) else { continue };
        need = need.max(photo[0] / uv[0].max(1e-3)).max(photo[1] / uv[1].max(1e-3));
    }
    let rounded = (need / AUTO_STEP as f32).ceil() as u32 * AUTO_STEP;
    rounded.clamp(AUTO_MIN, AUTO_MAX)
}

/// Width and height of the bounding box of a mask's set pixels.
fn mask_extent(mask: &GrayImage) -> Option<[f32; 2]> {
    let (mut lo, mut hi) = ([u32::MAX; 2], [0u32; 2]);
    for (x, y, p) in mask.enumerate_pixels() {
        if p[0] > 127 {
            (lo, hi) = ([lo[0].min(x), lo[1].min(y)], [hi[0].max(x + 1), hi[1].max(y + 1)]);
        }
    }
    (hi[0] > lo[0]).then(|| [(hi[0] - lo[0]) as f32, (hi[1] - lo[1]) as f32])
}

/// Width and height of the bounding box of `panel`'s UV triangles.
fn uv_extent(template: &Template, panel: Panel) -> Option<[f32; 2]> {
    let uvs = (0..template.mesh.face_count()).filter(|&f| template.face_panels[f] == panel).flat_map(|f| template.mesh.uv_triangle(f));
    let (lo, hi) = uvs.fold((glam::Vec2::INFINITY, glam::Vec2::NEG_INFINITY), |(lo, hi), q| (lo.min(q), hi.max(q)));
    (hi.x > lo.x).then(|| [hi.x - lo.x, hi.y - lo.y])
}

#[cfg(test)]
mod tests {
    use super::*;
    use cloth2tex_mesh::BuildOptions;

    fn template() -> Template {
        Template::builtin("skirt", &BuildOptions { vertices: 400, ..Default::default() }).unwrap()
    }

    fn boxed(w: u32, h: u32, bw: u32, bh: u32) -> GrayImage {
        GrayImage::from_fn(w, h, |x, y| image::Luma([if x >= 10 && x < 10 + bw && y >= 5 && y < 5 + bh { 255 } else { 0 }]))
    }

    #[test]
    fn auto_size_holds_every_photo_pixel_and_is_capped() {
        let t = template();
        let [fw, fh] = uv_extent(&t, Panel::Front).unwrap();
        let (bw, bh) = (700, 420);
        let mask = boxed(900, 600, bw, bh);
        let n = auto_texture_size(&t, [&mask, &mask]);
        assert_eq!(n % AUTO_STEP, 0);
        assert!(n as f32 * fw >= bw as f32 && n as f32 * fh >= bh as f32, "{n} texels hold a {bw}x{bh} garment");
        assert!(((n - AUTO_STEP) as f32 * fw) < bw as f32 || ((n - AUTO_STEP) as f32 * fh) < bh as f32, "{n} is the smallest such size");
        let small = boxed(64, 64, 20, 20);
        assert_eq!(auto_texture_size(&t, [&small, &small]), AUTO_MIN);
        let huge = boxed(9000, 9000, 8000, 8000);
        assert_eq!(auto_texture_size(&t, [&huge, &huge]), AUTO_MAX);
    }

    #[test]
    fn parses_and_prints() {
        assert_eq!("auto".parse::<TextureSize>(), Ok(TextureSize::Auto));
        assert_eq!("768".parse::<TextureSize>(), Ok(TextureSize::Fixed(768)));
        assert!("big".parse::<TextureSize>().unwrap_err().contains("`big`"));
        assert_eq!(TextureSize::Fixed(64).to_string(), "64");
        assert_eq!(serde_json::to_string(&TextureSize::Auto).unwrap(), "\"auto\"");
    }
}
