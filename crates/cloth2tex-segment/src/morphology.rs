//! Binary morphology with square structuring elements (separable).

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
}
