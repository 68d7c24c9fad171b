//! A procedural test texture (the data generator's Python families are richer).

use cloth2tex_mesh::spec::SplitMix64;
use image::{Rgba, RgbaImage};

/// A garment-like test texture: coloured stripes and blocks in the left
/// half of the square, checks in the right half.
pub fn pattern_texture(size: u32, seed: u64) -> RgbaImage {
    let mut rng = SplitMix64(seed);
    let mut channel = || 40 + (rng.next_f32() * 200.0) as u8;
    let palette: Vec<[u8; 3]> = (0..4).map(|_| [channel(), channel(), channel()]).collect();
    RgbaImage::from_fn(size, size, |x, y| {
        let (u, v) = (x as f32 / size as f32, y as f32 / size as f32);
        let c = if u < 0.5 {
            let stripe = ((v * 24.0) as u32) % 2;
            let block = (((u * 8.0) as u32) + ((v * 8.0) as u32)) % 2;
            palette[(stripe + 2 * block) as usize]
        } else {
            let check = (((u * 32.0) as u32) + ((v * 32.0) as u32)) % 2;
            palette[(check * 3) as usize]
        };
        Rgba([c[0], c[1], c[2], 255])
    })
}
