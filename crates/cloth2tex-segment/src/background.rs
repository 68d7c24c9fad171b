//! The background colour, estimated from the image border.

/// A plain background: its colour and how far a pixel may differ from it.
#[derive(Clone, Copy, Debug)]
pub struct Background {
    /// Median colour of the border.
    pub colour: [u8; 3],
    /// Largest channel difference still counted as background.
    pub tolerance: u8,
    /// Share of border pixels within the tolerance.
    pub plain_share: f32,
}

/// Width of the border ring the colour is estimated from (pixels).
const RING: u32 = 3;

fn median(mut v: Vec<u8>) -> u8 {
    v.sort_unstable();
    v[v.len() / 2]
}

impl Background {
    /// Estimates the background from the outer ring of `image`.
    pub fn from_border(image: &image::RgbImage) -> Self {
        let (w, h) = image.dimensions();
        let ring: Vec<[u8; 3]> = image
            .enumerate_pixels()
            .filter(|(x, y, _)| *x < RING || *y < RING || *x + RING >= w || *y + RING >= h)
            .map(|(_, _, p)| p.0)
            .collect();
        let colour: [u8; 3] = std::array::from_fn(|c| median(ring.iter().map(|p| p[c]).collect()));
        let dist = |p: &[u8; 3]| (0..3).map(|c| p[c].abs_diff(colour[c])).max().unwrap_or(0);
        // The tolerance follows the border's own noise (JPEG, gradients) within bounds.
        let mut d: Vec<u8> = ring.iter().map(dist).collect();
        d.sort_unstable();
        let noise = d[d.len() * 95 / 100];
        let tolerance = noise.saturating_mul(2).saturating_add(3).clamp(3, 40);
        let plain = d.iter().filter(|&&x| x <= tolerance).count();
        Background { colour, tolerance, plain_share: plain as f32 / d.len().max(1) as f32 }
    }

    /// Whether the pixel at index `i` of a packed RGB buffer looks like background.
    pub fn matches(&self, rgb: &[u8], i: usize) -> bool {
        (0..3).all(|c| rgb[3 * i + c].abs_diff(self.colour[c]) <= self.tolerance)
    }
}
