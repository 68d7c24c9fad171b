//! Labels on pictures: a 3 x 5 pixel font of capitals, digits and the
//! decimal point, scaled up.

use image::{Rgba, RgbaImage};

/// Rows of each capital letter A-Z, top first; bit 2 is the left column.
const GLYPHS: [[u8; 5]; 26] = [
    [0b010, 0b101, 0b111, 0b101, 0b101],
    [0b110, 0b101, 0b110, 0b101, 0b110],
    [0b011, 0b100, 0b100, 0b100, 0b011],
    [0b110, 0b101, 0b101, 0b101, 0b110],
    [0b111, 0b100, 0b110, 0b100, 0b111],
    [0b111, 0b100, 0b110, 0b100, 0b100],
    [0b011, 0b100, 0b101, 0b101, 0b011],
    [0b101, 0b101, 0b111, 0b101, 0b101],
    [0b111, 0b010, 0b010, 0b010, 0b111],
    [0b001, 0b001, 0b001, 0b101, 0b010],
    [0b101, 0b101, 0b110, 0b101, 0b101],
    [0b100, 0b100, 0b100, 0b100, 0b111],
    [0b101, 0b111, 0b111, 0b101, 0b101],
    [0b110, 0b101, 0b101, 0b101, 0b101],
    [0b010, 0b101, 0b101, 0b101, 0b010],
    [0b110, 0b101, 0b110, 0b100, 0b100],
    [0b010, 0b101, 0b101, 0b110, 0b011],
    [0b110, 0b101, 0b110, 0b101, 0b101],
    [0b011, 0b100, 0b010, 0b001, 0b110],
    [0b111, 0b010, 0b010, 0b010, 0b010],
    [0b101, 0b101, 0b101, 0b101, 0b111],
    [0b101, 0b101, 0b101, 0b101, 0b010],
    [0b101, 0b101, 0b111, 0b111, 0b101],
    [0b101, 0b101, 0b010, 0b101, 0b101],
    [0b101, 0b101, 0b010, 0b010, 0b010],
    [0b111, 0b001, 0b010, 0b100, 0b111],
];

/// Rows of each digit 0-9, as [`GLYPHS`].
const DIGITS: [[u8; 5]; 10] = [
    [0b111, 0b101, 0b101, 0b101, 0b111],
    [0b010, 0b110, 0b010, 0b010, 0b111],
    [0b110, 0b001, 0b010, 0b100, 0b111],
    [0b110, 0b001, 0b010, 0b001, 0b110],
    [0b101, 0b101, 0b111, 0b001, 0b001],
    [0b111, 0b100, 0b110, 0b001, 0b110],
    [0b011, 0b100, 0b111, 0b101, 0b111],
    [0b111, 0b001, 0b010, 0b010, 0b010],
    [0b111, 0b101, 0b111, 0b101, 0b111],
    [0b111, 0b101, 0b111, 0b001, 0b110],
];

/// The rows of `ch` (letters in either case), if the font has it.
fn glyph(ch: char) -> Option<[u8; 5]> {
    let up = ch.to_ascii_uppercase();
    match up {
        'A'..='Z' => Some(GLYPHS[(up as u8 - b'A') as usize]),
        '0'..='9' => Some(DIGITS[(up as u8 - b'0') as usize]),
        '.' => Some([0, 0, 0, 0, 0b010]),
        _ => None,
    }
}

/// Width in pixels of `text` drawn at `scale` (letters 3 wide, 1 apart).
pub fn width(text: &str, scale: u32) -> u32 {
    (text.chars().count() as u32 * 4).saturating_sub(1) * scale
}

/// Draws `text` (letters, digits and points; others leave a gap) in capitals with its top-left
/// corner at (`x`, `y`), each font pixel a `scale` x `scale` square, on a
/// white box one font pixel wider all round; clipped to the image.
pub fn text(img: &mut RgbaImage, x: i64, y: i64, text: &str, scale: u32, colour: Rgba<u8>) {
    let s = scale as i64;
    let (w, h) = (width(text, scale) as i64 + 2 * s, 7 * s);
    let mut put = |px: i64, py: i64, c: Rgba<u8>| {
        if px >= 0 && py >= 0 && px < img.width() as i64 && py < img.height() as i64 {
            img.put_pixel(px as u32, py as u32, c);
        }
    };
    for py in 0..h {
        for px in 0..w {
            put(x - s + px, y - s + py, Rgba([255, 255, 255, 255]));
        }
    }
    for (i, ch) in text.chars().enumerate() {
        let Some(glyph) = glyph(ch) else { continue };
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..3 {
                if bits >> (2 - col) & 1 == 1 {
                    for (dx, dy) in (0..s).flat_map(|dx| (0..s).map(move |dy| (dx, dy))) {
                        put(x + (i as i64 * 4 + col) * s + dx, y + row as i64 * s + dy, colour);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn letters_are_drawn_where_their_bits_are() {
        let mut img = RgbaImage::from_pixel(20, 10, Rgba([0, 0, 0, 255]));
        let ink = Rgba([200, 0, 0, 255]);
        text(&mut img, 2, 2, "lT", 1, ink);
        // L: the left column and the bottom row; T: the top row and the middle column.
        let inked: Vec<(u32, u32)> = (0..10).flat_map(|y| (0..20).map(move |x| (x, y))).filter(|&(x, y)| img.get_pixel(x, y) == &ink).collect();
        let expected: Vec<(u32, u32)> = {
            let mut e = vec![(2, 2), (6, 2), (7, 2), (8, 2), (2, 3), (7, 3), (2, 4), (7, 4), (2, 5), (7, 5), (2, 6), (3, 6), (4, 6), (7, 6)];
            e.sort_by_key(|&(x, y)| (y, x));
            e
        };
        assert_eq!(inked, expected);
        assert_eq!(img.get_pixel(1, 1), &Rgba([255, 255, 255, 255]), "on a white box");
        assert_eq!(width("lso", 3), 33);
    }

    #[test]
    fn digits_and_the_point_have_glyphs_and_other_signs_leave_a_gap() {
        let ink = Rgba([0, 0, 0, 255]);
        let inked = |t: &str| {
            let mut img = RgbaImage::from_pixel(12, 8, Rgba([255, 255, 255, 255]));
            text(&mut img, 1, 1, t, 1, ink);
            img.pixels().filter(|p| **p == ink).count()
        };
        // 1: 1 + 2 + 1 + 1 + 3 pixels; 8: 3 + 2 + 3 + 2 + 3; the point: one.
        assert_eq!((inked("1"), inked("8"), inked("."), inked("-")), (8, 13, 1, 0));
    }
}
