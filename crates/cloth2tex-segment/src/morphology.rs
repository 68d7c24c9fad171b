//! Binary morphology with square structuring elements (separable), and
//! mask images scaled so that they stay binary.

use image::imageops::{self, FilterType};
use image::{GrayImage, Luma};

/// A mask image (set > 127) scaled to `w` x `h`: resampled bilinearly and
/// thresholded at half again, so it holds only 0 and 255.
pub fn resized(mask: &GrayImage, w: u32, h: u32) -> GrayImage {
    let scaled = imageops::resize(mask, w, h, FilterType::Triangle);
    GrayImage::from_fn(w, h, |x, y| Luma([if scaled.get_pixel(x, y)[0] > 127 { 255 } else { 0 }]))
}

/// Pixels within `r` (Chebyshev distance) of a set pixel along one axis.
fn spread(mask: &[bool], w: u32, h: u32, r: u32, horizontal: bool, grow: bool) -> Vec<bool> {
    let (w, h, r) = (w as i64, h as i64, r as i64);
    let mut out = vec![false; mask.len()];
    for y in 0..h {
        for x in 0..w {
            let hit = (-r..=r).any(|d| {
                let (xx, yy) = if horizontal { (x + d, y) } else { (x, y + d) };
                let inside = (0..w).contains(&xx) && (0..h).contains(&yy);
                // Outside the image counts as background for both operations.
                let v = inside && mask[(yy * w + xx) as usize];
                if grow { v } else { !v }
            });
            out[(y * w + x) as usize] = if grow { hit } else { !hit };
        }
    }
    out
}

/// Dilation by a (2r+1)-square.
pub fn dilate(mask: &[bool], w: u32, h: u32, r: u32) -> Vec<bool> {
    spread(&spread(mask, w, h, r, true, true), w, h, r, false, true)
}

/// Erosion by a (2r+1)-square.
pub fn erode(mask: &[bool], w: u32, h: u32, r: u32) -> Vec<bool> {
    spread(&spread(mask, w, h, r, true, false), w, h, r, false, false)
}

/// Opening (erosion then dilation): removes parts thinner than 2r+1.
pub fn open(mask: &[bool], w: u32, h: u32, r: u32) -> Vec<bool> {
    dilate(&erode(mask, w, h, r), w, h, r)
}

/// Per pixel, the Chebyshev distance to the nearest set pixel of `mask`,
/// where it is at most `limit`; `u32::MAX` beyond (and everywhere for an
/// empty mask). A breadth-first search over the 8 neighbours.
pub fn distance_within(mask: &[bool], w: u32, h: u32, limit: u32) -> Vec<u32> {
    let mut dist: Vec<u32> = mask.iter().map(|&m| if m { 0 } else { u32::MAX }).collect();
    let mut front: Vec<usize> = (0..mask.len()).filter(|&i| mask[i]).collect();
    for d in 1..=limit {
        let mut next = Vec::new();
        for i in front {
            let (x, y) = ((i as u32 % w) as i64, (i as u32 / w) as i64);
            for (dx, dy) in (-1..=1).flat_map(|dy| (-1..=1).map(move |dx| (dx, dy))) {
                let (xx, yy) = (x + dx, y + dy);
                if (0..w as i64).contains(&xx) && (0..h as i64).contains(&yy) {
                    let j = (yy * w as i64 + xx) as usize;
                    if dist[j] == u32::MAX {
                        dist[j] = d;
                        next.push(j);
                    }
                }
            }
        }
        front = next;
    }
    dist
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opening_removes_thin_lines_and_keeps_blocks() {
        let (w, h) = (12u32, 9u32);
        let mask: Vec<bool> = (0..w * h).map(|i| {
            let (x, y) = (i % w, i / w);
            (1..6).contains(&x) && (1..8).contains(&y) || (y == 4 && x >= 6)
        }).collect();
        let o = open(&mask, w, h, 1);
        assert!(o[(4 * w + 3) as usize], "block stays");
        assert!(!o[(4 * w + 9) as usize], "one-pixel line goes");
        assert_eq!(o.iter().filter(|&&b| b).count(), 35);
    }

    #[test]
    fn distances_agree_with_dilation() {
        // A pixel is within r of the mask exactly where the dilation by r holds.
        let (w, h) = (17u32, 11u32);
        let mask: Vec<bool> = (0..w * h).map(|i| matches!((i % w, i / w), (3, 4) | (12, 2) | (13, 9))).collect();
        let dist = distance_within(&mask, w, h, 4);
        for r in 0..=4 {
            let grown = dilate(&mask, w, h, r);
            assert!(dist.iter().zip(&grown).all(|(&d, &g)| (d <= r) == g), "radius {r}");
        }
        assert_eq!(dist[(9 * w + 8) as usize], u32::MAX, "5 from the nearest pixel, past the limit");
        assert_eq!(dist[(6 * w + 6) as usize], 3);
    }
}
