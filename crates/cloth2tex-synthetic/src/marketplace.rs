//! Marketplace-style composites: a garment's photo pixels (under a known
//! mask) pasted onto generated shop backgrounds: coloured frames around a
//! studio ground, tinted banners with text, price strips, logos, pale or
//! gradient grounds, soft shadows, and a JPEG re-encode. The pasted mask is
//! the ground truth, so automatic segmentation can be scored on photos it
//! was never tuned on.

use cloth2tex_mesh::spec::SplitMix64;
use image::{GrayImage, Luma, Rgb, RgbImage};
use serde::Serialize;

/// The kinds of background, one per composite in turn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// A coloured frame (with text on it) around a white studio ground.
    Frame,
    /// A tinted banner with text along the top or bottom, and a price strip.
    Banner,
    /// A vertical gradient between two pale colours, with a soft shadow.
    Gradient,
    /// A pale tinted ground with a logo and a line of text.
    Tinted,
    /// A frame and a banner around a gradient ground, with a shadow.
    FrameBannerGradient,
    /// White with a soft shadow and small text in two corners.
    WhiteShadow,
}

impl Kind {
    /// Every kind, in the order composites cycle through them.
    pub const ALL: [Kind; 6] = [Kind::Frame, Kind::Banner, Kind::Gradient, Kind::Tinted, Kind::FrameBannerGradient, Kind::WhiteShadow];
}

/// What was drawn for one composite (every draw, for the record).
#[derive(Clone, Debug, Serialize)]
pub struct Draws {
    /// The kind of background.
    pub kind: Kind,
    /// The seed everything was drawn from.
    pub seed: u64,
    /// Frame width (pixels) and colour, if any.
    pub frame: Option<(u32, [u8; 3])>,
    /// Banner height (pixels), colour and edge (`top` or `bottom`), if any.
    pub banner: Option<(u32, [u8; 3], &'static str)>,
    /// Ground colours (top and bottom; equal when plain).
    pub ground: ([u8; 3], [u8; 3]),
    /// Shadow offset (pixels) and darkening, if any.
    pub shadow: Option<((i32, i32), f32)>,
    /// Garment size as a share of the inner area's shorter side.
    pub scale: f32,
    /// Where the photo landed: its point `(x, y)` (pixel centres at
    /// halves) is at `(zoom * x + shift.0, zoom * y + shift.1)` in the composite.
    pub zoom: f32,
    /// See [`Draws::zoom`].
    pub shift: (f32, f32),
    /// JPEG quality of the re-encode.
    pub jpeg_quality: u8,
}

/// A composite photo, its true garment mask (255 = garment) and its draws.
pub struct Composite {
    /// The photo.
    pub image: RgbImage,
    /// The garment mask.
    pub mask: GrayImage,
    /// What was drawn.
    pub draws: Draws,
}

/// Saturated colours of promotional frames, banners and logos.
const LOUD: [[u8; 3]; 7] = [[240, 120, 20], [210, 30, 40], [20, 70, 170], [20, 20, 20], [30, 140, 70], [120, 40, 150], [250, 200, 0]];

/// Pale grounds: greys, beige, pink, blue, mint.
const PALE: [[u8; 3]; 6] = [[236, 236, 236], [242, 234, 220], [246, 226, 230], [225, 235, 245], [226, 242, 232], [214, 214, 216]];

struct Rng(SplitMix64);

impl Rng {
    fn unit(&mut self) -> f32 {
        self.0.next_f32()
    }
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }
    fn pick<T: Copy>(&mut self, from: &[T]) -> T {
        from[(self.unit() * from.len() as f32) as usize % from.len()]
    }
}

/// Composites the garment of `photo` (where `mask` > 127) onto a
/// background of `kind` drawn from `seed`, as a `size` x `size` photo.
pub fn composite(photo: &RgbImage, mask: &GrayImage, kind: Kind, seed: u64, size: u32) -> Composite {
    let mut rng = Rng(SplitMix64(seed ^ 0x5107_0000));
    let s = size as f32;
    let has_frame = matches!(kind, Kind::Frame | Kind::FrameBannerGradient);
    let has_banner = matches!(kind, Kind::Banner | Kind::FrameBannerGradient);
    let frame = has_frame.then(|| ((rng.range(0.03, 0.1) * s) as u32, rng.pick(&LOUD)));
    let banner = has_banner.then(|| ((rng.range(0.09, 0.16) * s) as u32, rng.pick(&LOUD), if rng.unit() < 0.5 { "top" } else { "bottom" }));
    let ground = match kind {
        Kind::Frame | Kind::Banner | Kind::WhiteShadow => {
            let w = 255 - (rng.unit() * 6.0) as u8;
            ([w; 3], [w; 3])
        }
        Kind::Tinted => {
            let c = rng.pick(&PALE);
            (c, c)
        }
        Kind::Gradient | Kind::FrameBannerGradient => (rng.pick(&PALE), rng.pick(&PALE).map(|v| v.saturating_sub((rng.unit() * 25.0) as u8))),
    };
    let shadow = matches!(kind, Kind::Gradient | Kind::FrameBannerGradient | Kind::WhiteShadow)
        .then(|| (((rng.range(-0.02, 0.03) * s) as i32, (rng.range(0.0, 0.03) * s) as i32), rng.range(0.1, 0.3)));

    // The inner area the garment sits in: inside the frame, beside the banner.
    let fw = frame.map_or(0, |f| f.0);
    let (mut y0, mut y1) = (fw, size - fw);
    if let Some((bh, _, edge)) = banner {
        if edge == "top" {
            y0 += bh;
        } else {
            y1 -= bh;
        }
    }
    let (x0, x1) = (fw, size - fw);
    let mut image = RgbImage::from_fn(size, size, |_, y| {
        let t = (y as f32 - y0 as f32) / (y1 - y0).max(1) as f32;
        Rgb(std::array::from_fn(|c| lerp(ground.0[c], ground.1[c], t.clamp(0.0, 1.0))))
    });

    // Place the garment: scaled so its box fills `scale` of the inner area's shorter side.
    let scale = rng.range(0.6, 0.85);
    let (bx0, by0, bx1, by1) = bounds(mask);
    let (bw, bh) = ((bx1 - bx0) as f32, (by1 - by0) as f32);
    let (iw, ih) = ((x1 - x0) as f32, (y1 - y0) as f32);
    let k = scale * (iw / bw).min(ih / bh);
    let (gw, gh) = (bw * k, bh * k);
    let ox = x0 as f32 + (iw - gw) * rng.range(0.2, 0.8);
    let oy = y0 as f32 + (ih - gh) * rng.range(0.2, 0.8);
    let alpha = GrayImage::from_fn(size, size, |x, y| {
        let (u, v) = ((x as f32 + 0.5 - ox) / k + bx0 as f32 - 0.5, (y as f32 + 0.5 - oy) / k + by0 as f32 - 0.5);
        Luma([bilinear(mask, u, v, 0)])
    });
    if let Some(((dx, dy), dark)) = shadow {
        let blurred = box_blur(&alpha, (0.025 * s) as u32 + 2, 3);
        for (x, y, p) in image.enumerate_pixels_mut() {
            let (sx, sy) = (x as i64 - dx as i64, y as i64 - dy as i64);
            if sx >= 0 && sy >= 0 && (sx as u32) < size && (sy as u32) < size {
                let a = blurred.get_pixel(sx as u32, sy as u32)[0] as f32 / 255.0;
                p.0 = p.0.map(|v| (v as f32 * (1.0 - dark * a)).round() as u8);
            }
        }
    }
    if let Some((w, c)) = frame {
        fill_rect(&mut image, 0, 0, size, size, c, |x, y| x < w || y < w || x >= size - w || y >= size - w);
        let text = if c.iter().map(|&v| v as u32).sum::<u32>() > 380 { [20; 3] } else { [250; 3] };
        let cell = (w / 8).max(1);
        draw_text(&mut image, &mut rng, w / 2 + cell, size - w / 2 - 3 * cell, cell, 12, text);
    }
    if let Some((bh, c, edge)) = banner {
        let top = if edge == "top" { fw } else { size - fw - bh };
        fill_rect(&mut image, fw, top, size - fw, top + bh, c, |_, _| true);
        let cell = (bh / 9).max(1);
        draw_text(&mut image, &mut rng, fw + 3 * cell, top + bh / 2 - 3 * cell, cell, 14, [250; 3]);
        // A price strip: a small tag in a contrasting colour at the banner's far end.
        let tag = rng.pick(&LOUD);
        let tx = size - fw - bh * 2;
        fill_rect(&mut image, tx, top + bh / 5, size - fw - cell, top + bh - bh / 5, tag, |_, _| true);
        draw_text(&mut image, &mut rng, tx + cell, top + bh / 2 - 2 * cell, cell.max(2) * 2 / 3, 4, [255; 3]);
    }
    match kind {
        Kind::Tinted => {
            // A logo in a corner and a line of text along the other side.
            let r = (0.05 * s) as i64;
            let (cx, cy) = ((fw as f32 + 0.09 * s) as i64, (y0 as f32 + 0.09 * s) as i64);
            let c = rng.pick(&LOUD);
            fill_rect(&mut image, 0, 0, size, size, c, |x, y| (x as i64 - cx).pow(2) + (y as i64 - cy).pow(2) <= r * r);
            draw_text(&mut image, &mut rng, (cx - r / 2) as u32, (cy - r / 3) as u32, (r as u32 / 5).max(1), 2, [255; 3]);
            draw_text(&mut image, &mut rng, size / 2, y1 - (0.05 * s) as u32, 2, 10, [60; 3]);
        }
        Kind::WhiteShadow => {
            draw_text(&mut image, &mut rng, 6, 6, 2, 8, [120; 3]);
            draw_text(&mut image, &mut rng, size - 80, size - 18, 2, 10, [150; 3]);
        }
        _ => {}
    }
    // Paste the garment over everything drawn so far (it sits in the inner area).
    for (x, y, p) in image.enumerate_pixels_mut() {
        let a = alpha.get_pixel(x, y)[0] as f32 / 255.0;
        if a > 0.0 {
            let (u, v) = ((x as f32 + 0.5 - ox) / k + bx0 as f32 - 0.5, (y as f32 + 0.5 - oy) / k + by0 as f32 - 0.5);
            p.0 = std::array::from_fn(|c| (bilinear_rgb(photo, u, v, c) as f32 * a + p.0[c] as f32 * (1.0 - a)).round() as u8);
        }
    }
    let jpeg_quality = rng.range(70.0, 93.0) as u8;
    let image = jpeg_round_trip(&image, jpeg_quality);
    let mask = GrayImage::from_fn(size, size, |x, y| Luma([if alpha.get_pixel(x, y)[0] > 127 { 255 } else { 0 }]));
    Composite { image, mask, draws: Draws { kind, seed, frame, banner, ground, shadow, scale, zoom: k, shift: (ox - k * bx0 as f32, oy - k * by0 as f32), jpeg_quality } }
}

fn lerp(a: u8, b: u8, t: f32) -> u8 {
    (a as f32 + (b as f32 - a as f32) * t).round() as u8
}

/// Bounding box (x0, y0, x1, y1), exclusive ends, of the mask's pixels above 127.
fn bounds(mask: &GrayImage) -> (u32, u32, u32, u32) {
    let mut b = (u32::MAX, u32::MAX, 0, 0);
    for (x, y, p) in mask.enumerate_pixels() {
        if p[0] > 127 {
            b = (b.0.min(x), b.1.min(y), b.2.max(x + 1), b.3.max(y + 1));
        }
    }
    if b.0 == u32::MAX {
        (0, 0, mask.width(), mask.height())
    } else {
        b
    }
}

/// Channel `c` of a one- or three-channel buffer sampled bilinearly at
/// pixel-centre coordinates (outside counts as 0).
fn sample(raw: &[u8], w: u32, h: u32, channels: usize, u: f32, v: f32, c: usize) -> u8 {
    let (fx, fy) = (u.floor(), v.floor());
    let (tx, ty) = (u - fx, v - fy);
    let at = |x: i64, y: i64| -> f32 {
        if x < 0 || y < 0 || x >= w as i64 || y >= h as i64 {
            0.0
        } else {
            raw[(y as usize * w as usize + x as usize) * channels + c] as f32
        }
    };
    let (x, y) = (fx as i64, fy as i64);
    let top = at(x, y) * (1.0 - tx) + at(x + 1, y) * tx;
    let bottom = at(x, y + 1) * (1.0 - tx) + at(x + 1, y + 1) * tx;
    (top * (1.0 - ty) + bottom * ty).round().clamp(0.0, 255.0) as u8
}

fn bilinear(img: &GrayImage, u: f32, v: f32, c: usize) -> u8 {
    sample(img.as_raw(), img.width(), img.height(), 1, u, v, c)
}

fn bilinear_rgb(img: &RgbImage, u: f32, v: f32, c: usize) -> u8 {
    // Clamped inside the photo, so the garment's edge does not fade to black.
    let u = u.clamp(0.0, img.width() as f32 - 1.0);
    let v = v.clamp(0.0, img.height() as f32 - 1.0);
    sample(img.as_raw(), img.width(), img.height(), 3, u, v, c)
}

/// `passes` box blurs of radius `r` (approximately Gaussian).
fn box_blur(img: &GrayImage, r: u32, passes: usize) -> GrayImage {
    let (w, h) = img.dimensions();
    let mut cur: Vec<f32> = img.as_raw().iter().map(|&v| v as f32).collect();
    let r = r as i64;
    for _ in 0..passes {
        for horizontal in [true, false] {
            let (n, len) = if horizontal { (h, w) } else { (w, h) };
            let idx = |line: u32, i: i64| -> usize { if horizontal { (line * w) as usize + i as usize } else { (i as usize) * w as usize + line as usize } };
            let mut next = cur.clone();
            for line in 0..n {
                for i in 0..len as i64 {
                    let (lo, hi) = ((i - r).max(0), (i + r).min(len as i64 - 1));
                    let sum: f32 = (lo..=hi).map(|j| cur[idx(line, j)]).sum();
                    next[idx(line, i)] = sum / (2 * r + 1) as f32;
                }
            }
            cur = next;
        }
    }
    GrayImage::from_raw(w, h, cur.iter().map(|&v| v.round().clamp(0.0, 255.0) as u8).collect()).expect("same size")
}

/// Paints `colour` over the pixels of the box [x0, x1) x [y0, y1) where `inside` holds.
fn fill_rect(img: &mut RgbImage, x0: u32, y0: u32, x1: u32, y1: u32, colour: [u8; 3], inside: impl Fn(u32, u32) -> bool) {
    for y in y0..y1.min(img.height()) {
        for x in x0..x1.min(img.width()) {
            if inside(x, y) {
                img.put_pixel(x, y, Rgb(colour));
            }
        }
    }
}

/// A line of `chars` text-like glyphs (random 3x5 bitmaps), each bitmap
/// cell `cell` pixels wide, with its top-left corner at (x, y).
fn draw_text(img: &mut RgbImage, rng: &mut Rng, x: u32, y: u32, cell: u32, chars: u32, colour: [u8; 3]) {
    for ch in 0..chars {
        let bits = (rng.unit() * 32768.0) as u32 | 0b010_010_010_010_010;
        for row in 0..5 {
            for col in 0..3 {
                if bits >> (row * 3 + col) & 1 == 1 {
                    let (px, py) = (x + (ch * 4 + col) * cell, y + row * cell);
                    fill_rect(img, px, py, px + cell, py + cell, colour, |_, _| true);
                }
            }
        }
    }
}

/// `img` encoded as JPEG at `quality` and decoded again.
pub fn jpeg_round_trip(img: &RgbImage, quality: u8) -> RgbImage {
    let mut bytes = Vec::new();
    image::codecs::jpeg::JpegEncoder::new_with_quality(&mut bytes, quality).encode_image(img).expect("JPEG encoding into memory");
    image::load_from_memory(&bytes).expect("our own JPEG decodes").to_rgb8()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn garment() -> (RgbImage, GrayImage) {
        let inside = |x: u32, y: u32| (20..80).contains(&x) && (10..90).contains(&y) && !((40..60).contains(&x) && y > 60);
        let photo = RgbImage::from_fn(100, 100, |x, y| if inside(x, y) { Rgb([30, 60, 160]) } else { Rgb([255; 3]) });
        let mask = GrayImage::from_fn(100, 100, |x, y| Luma([if inside(x, y) { 255 } else { 0 }]));
        (photo, mask)
    }

    #[test]
    fn the_same_seed_gives_the_same_composite_and_every_kind_keeps_the_garment() {
        let (photo, mask) = garment();
        for (i, kind) in Kind::ALL.into_iter().enumerate() {
            let a = composite(&photo, &mask, kind, i as u64, 200);
            let b = composite(&photo, &mask, kind, i as u64, 200);
            assert_eq!(a.image, b.image, "{kind:?}");
            // The garment keeps its share of its box: 60x80 minus a 20x30 notch.
            let area = a.mask.pixels().filter(|p| p[0] > 0).count() as f32;
            let (x0, y0, x1, y1) = bounds(&a.mask);
            let fill = area / ((x1 - x0) * (y1 - y0)) as f32;
            assert!((fill - 0.875).abs() < 0.04, "{kind:?}: fill {fill}");
            // The photo's garment box lands where `zoom` and `shift` say.
            let (px0, py0, px1, py1) = bounds(&mask);
            let at = |v: u32, shift: f32| a.draws.zoom * v as f32 + shift;
            let (ex, ey) = (a.draws.shift.0, a.draws.shift.1);
            for (want, got) in [(x0, at(px0, ex)), (y0, at(py0, ey)), (x1, at(px1, ex)), (y1, at(py1, ey))] {
                assert!((want as f32 - got).abs() <= 1.0, "{kind:?}: box edge {want} placed at {got}");
            }
            // Inside the true mask the colour is the garment's (JPEG aside).
            let inner = a.image.get_pixel((x0 + x1) / 2, (y0 + y1) / 3);
            assert!(inner[2] > 120 && inner[0] < 70, "{kind:?}: {inner:?}");
        }
    }

    #[test]
    fn frames_and_banners_are_drawn_where_recorded() {
        let (photo, mask) = garment();
        let c = composite(&photo, &mask, Kind::FrameBannerGradient, 3, 200);
        let (w, colour) = c.draws.frame.unwrap();
        let p = c.image.get_pixel(w / 2, 100);
        assert!((0..3).all(|k| p[k].abs_diff(colour[k]) < 40), "{p:?} vs {colour:?}");
        assert!(c.mask.get_pixel(w / 2, 100)[0] == 0);
    }
}
