//! Connected regions of a binary mask (row-major `Vec<bool>`, 4-connectivity).

use std::collections::VecDeque;

fn neighbours(i: usize, w: u32, h: u32) -> impl Iterator<Item = usize> {
    let (w, h) = (w as usize, h as usize);
    let (x, y) = (i % w, i / w);
    [(x > 0).then(|| i - 1), (x + 1 < w).then(|| i + 1), (y > 0).then(|| i - w), (y + 1 < h).then(|| i + w)].into_iter().flatten()
}

/// Flood fill from `seeds` through pixels where `pass` holds; returns the reached set.
fn flood(w: u32, h: u32, seeds: impl Iterator<Item = usize>, pass: impl Fn(usize) -> bool) -> Vec<bool> {
    let mut seen = vec![false; (w * h) as usize];
    let mut queue: VecDeque<usize> = VecDeque::new();
    for s in seeds {
        if pass(s) && !seen[s] {
            seen[s] = true;
            queue.push_back(s);
        }
    }
    while let Some(i) = queue.pop_front() {
        for j in neighbours(i, w, h) {
            if !seen[j] && pass(j) {
                seen[j] = true;
                queue.push_back(j);
            }
        }
    }
    seen
}

/// Pixels within `ring` pixels of the image border.
fn ring_pixels(w: u32, h: u32, ring: u32) -> impl Iterator<Item = usize> {
    (0..(w * h) as usize).filter(move |&i| crate::background::in_ring(i as u32 % w, i as u32 / w, w, h, ring))
}

/// Pixels NOT reachable from the image border through pixels where `background` holds.
pub fn not_reachable_from_border(w: u32, h: u32, background: impl Fn(usize) -> bool) -> Vec<bool> {
    not_reachable_from_ring(w, h, 1, |_| true, background)
}

/// Pixels NOT reachable through pixels where `background` holds from the
/// pixels of the outer `ring` where `seed` holds.
pub fn not_reachable_from_ring(w: u32, h: u32, ring: u32, seed: impl Fn(usize) -> bool, background: impl Fn(usize) -> bool) -> Vec<bool> {
    flood(w, h, ring_pixels(w, h, ring).filter(|&i| seed(i)), background).into_iter().map(|b| !b).collect()
}

/// Clears bands of rows (from the top and bottom) and columns (from the
/// left and right) that are almost entirely foreground: banners and strips
/// along the image border, not part of a garment that sits inside the frame.
pub fn clear_border_bands(mask: &mut [bool], w: u32, h: u32, share: f32) {
    let (wu, hu) = (w as usize, h as usize);
    let row_full = |m: &[bool], y: usize| m[y * wu..(y + 1) * wu].iter().filter(|&&b| b).count() as f32 >= share * w as f32;
    let col_full = |m: &[bool], x: usize| (0..hu).filter(|&y| m[y * wu + x]).count() as f32 >= share * h as f32;
    for rows in [Box::new(0..hu) as Box<dyn Iterator<Item = usize>>, Box::new((0..hu).rev())] {
        for y in rows.take_while(|&y| row_full(mask, y)).collect::<Vec<_>>() {
            mask[y * wu..(y + 1) * wu].iter_mut().for_each(|b| *b = false);
        }
    }
    for cols in [Box::new(0..wu) as Box<dyn Iterator<Item = usize>>, Box::new((0..wu).rev())] {
        for x in cols.take_while(|&x| col_full(mask, x)).collect::<Vec<_>>() {
            (0..hu).for_each(|y| mask[y * wu + x] = false);
        }
    }
}

/// Labels the 4-connected regions of `mask` (`u32::MAX` outside it), in the
/// order of their first pixel; returns the labels and their count.
pub fn connected_regions(mask: &[bool], w: u32, h: u32) -> (Vec<u32>, u32) {
    let mut label = vec![u32::MAX; mask.len()];
    let mut count = 0;
    for start in 0..mask.len() {
        if !mask[start] || label[start] != u32::MAX {
            continue;
        }
        let mut stack = vec![start];
        label[start] = count;
        while let Some(i) = stack.pop() {
            for j in neighbours(i, w, h) {
                if mask[j] && label[j] == u32::MAX {
                    label[j] = count;
                    stack.push(j);
                }
            }
        }
        count += 1;
    }
    (label, count)
}

/// The largest 4-connected component of `mask` (the first of equal ones),
/// or `None` if it is empty.
pub fn largest_component(mask: &[bool], w: u32, h: u32) -> Option<Vec<bool>> {
    let (label, count) = connected_regions(mask, w, h);
    let mut sizes = vec![0usize; count as usize];
    label.iter().filter(|&&l| l != u32::MAX).for_each(|&l| sizes[l as usize] += 1);
    let best = (0..count).fold(None, |best: Option<u32>, l| match best {
        Some(b) if sizes[b as usize] >= sizes[l as usize] => Some(b),
        _ => Some(l),
    });
    best.map(|b| label.iter().map(|&l| l == b).collect())
}

/// `mask` with every hole (background not connected to the border) filled.
pub fn fill_holes(mask: &[bool], w: u32, h: u32) -> Vec<bool> {
    not_reachable_from_border(w, h, |i| !mask[i])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(rows: &[&str]) -> (Vec<bool>, u32, u32) {
        let h = rows.len() as u32;
        let w = rows[0].len() as u32;
        (rows.iter().flat_map(|r| r.chars().map(|c| c == '#')).collect(), w, h)
    }

    #[test]
    fn holes_fill_and_the_largest_component_wins() {
        let (m, w, h) = grid(&["......", ".####.", ".#..#.", ".####.", "......", "#....."]);
        let filled = fill_holes(&m, w, h);
        assert!(filled[2 * 6 + 2] && filled[2 * 6 + 3], "the hole is filled");
        let big = largest_component(&filled, w, h).unwrap();
        assert!(!big[5 * 6], "the lone pixel is dropped");
        assert_eq!(big.iter().filter(|&&b| b).count(), 12);
    }

    #[test]
    fn border_bands_are_cleared() {
        let (mut m, w, h) = grid(&["......", "..##..", "..##..", "######", "######"]);
        clear_border_bands(&mut m, w, h, 0.9);
        assert_eq!(m.iter().filter(|&&b| b).count(), 4);
    }
}
