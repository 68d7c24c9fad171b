//! One image that shows the front and the back side by side (or one
//! above the other), as many listings do: where to cut it into two
//! photos. The largest garment is found first, then the largest once it is
//! painted over; the cut runs down the middle of the gap between them.

use image::{GrayImage, RgbImage};

use crate::{garment_candidates, morphology, regions, SegmentOptions, MAX_BOX_FILL};

/// Least area of the smaller garment, a share of the larger's: anything
/// smaller beside a garment is a tag, a logo or a swatch.
pub const MIN_SECOND_AREA: f32 = 0.4;

/// Least share of the shorter garment's height that two garments side by
/// side must have in common (of the narrower one's width, for two one
/// above the other).
pub const MIN_SHARED_SPAN: f32 = 0.5;

/// Least share of the preferred mask's area that another candidate tried
/// as the first garment must hold: where a soft shadow joins two garments,
/// each holds about two fifths of it; smaller ones are pieces of a garment
/// (a light panel taken for a shadow).
const MIN_FIRST_SHARE: f32 = 0.2;

/// Most that the two garments' boxes may differ in shape (width over
/// height, the larger ratio over the smaller): the front and back of one
/// garment have boxes of like shape, a banner beside a garment does not.
pub const MAX_ASPECT_RATIO: f32 = 2.0;

/// Most that the two garments' boxes may overlap across the cut, a share
/// of the shorter one's span: where a soft shadow reaches from one to the
/// other, each mask takes in a few pixels of it (a sweatshirt's hem and
/// the collar below it, 3-6 of 350-400 rows). The cut runs down the middle.
pub const MAX_BOX_OVERLAP: f32 = 0.03;

/// How far (pixels) the first garment's mask is grown before it is
/// painted over: its edge's halo goes with it.
const ERASE_GROWTH: u32 = 4;

/// Why an image could not be cut into a front and a back photo.
#[derive(Debug, thiserror::Error)]
pub enum PairError {
    /// Fewer than two garments were found side by side or one above the other.
    #[error("one garment found, not two side by side or one above the other: {0}; give the front and back as two photos")]
    One(String),
    /// The two garments' boxes overlap from left to right (from top to
    /// bottom where `stacked`) by more than [`MAX_BOX_OVERLAP`]: the two
    /// spans, exclusive ends.
    #[error("the two garments overlap {}: no straight cut parts them; crop them into two photos", overlap_words(*.stacked, *.first, *.second))]
    Overlap {
        /// One above the other: the spans are rows, not columns.
        stacked: bool,
        /// The first (left or top) garment's span.
        first: (u32, u32),
        /// The second garment's span.
        second: (u32, u32),
    },
    /// A third garment of like size and shape lies beside the two (a
    /// listing with a third view): which two are the front and the back
    /// is not for the cut to guess. Its box, exclusive ends.
    #[error("a third garment was found beside the two (columns {}-{}, rows {}-{}): crop the image to the front and back, or give them as two photos", .x.0, .x.1, .y.0, .y.1)]
    Third {
        /// Its columns.
        x: (u32, u32),
        /// Its rows.
        y: (u32, u32),
    },
    /// The image could not be segmented at all.
    #[error(transparent)]
    Segment(#[from] crate::SegmentError),
}

/// A garment found in an image: its mask's area and box (exclusive ends).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Found {
    area: usize,
    x: (u32, u32),
    y: (u32, u32),
}

impl Found {
    /// The area and box of the row-major `mask`, `w` pixels wide.
    fn of(mask: &[bool], w: u32) -> Option<Found> {
        let (mut area, mut x, mut y) = (0, (u32::MAX, 0), (u32::MAX, 0));
        for (i, _) in mask.iter().enumerate().filter(|(_, &m)| m) {
            let (px, py) = (i as u32 % w, i as u32 / w);
            area += 1;
            x = (x.0.min(px), x.1.max(px + 1));
            y = (y.0.min(py), y.1.max(py + 1));
        }
        (area > 0).then_some(Found { area, x, y })
    }

    /// Whether most of this one's columns and most of its rows are
    /// `other`'s too: its shadow or halo, not a garment beside it or above it.
    fn lies_over(&self, other: &Found) -> bool {
        common_share(self.x, other.x) > 0.5 && common_share(self.y, other.y) > 0.5
    }

    /// Whether it fills more than [`MAX_BOX_FILL`] of its box (holes
    /// filled, as every candidate mask is): a banner or a frame's inner
    /// ground, not a garment.
    fn is_panel(&self) -> bool {
        self.area as f32 > MAX_BOX_FILL * (len(self.x) * len(self.y)) as f32
    }

    /// Its box's width over height.
    fn aspect(&self) -> f32 {
        len(self.x) as f32 / len(self.y) as f32
    }

    /// Whether its box and `other`'s are of like shape: width-to-height
    /// ratios within `most` times each other.
    fn like_shaped(&self, other: &Found, most: f32) -> bool {
        let (a, b) = (self.aspect(), other.aspect());
        a.max(b) / a.min(b) <= most
    }

    /// Refused as [`PairError::Third`] where this one, found after `first`
    /// and `second`, is a third garment: [clear](Look::clear) of both as
    /// [`THIRD`] looks, and of like size ([`MIN_SECOND_AREA`] of the
    /// smaller's area at least).
    fn refuse_as_third(&self, first: &Found, second: &Found) -> Result<(), PairError> {
        let big = self.area as f32 >= MIN_SECOND_AREA * first.area.min(second.area) as f32;
        match big && THIRD.clear(self, &[*first, *second]) {
            true => Err(PairError::Third { x: self.x, y: self.y }),
            false => Ok(()),
        }
    }

    /// The same box with rows and columns swapped.
    fn transposed(self) -> Found {
        Found { x: self.y, y: self.x, ..self }
    }

    /// The box grown by [`CROP_MARGIN`], within columns `x0..x1` and rows `0..h`.
    fn grown(&self, x0: u32, x1: u32, h: u32) -> (u32, u32, u32, u32) {
        let m = (CROP_MARGIN * (self.x.1 - self.x.0).max(self.y.1 - self.y.0) as f32).ceil() as u32;
        (self.x.0.saturating_sub(m).max(x0), self.y.0.saturating_sub(m), (self.x.1 + m).min(x1), (self.y.1 + m).min(h))
    }
}

/// Where an image of two garments side by side or one above the other is
/// cut, and what each photo keeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pair {
    /// The cut: every column left of it belongs to the left photo (every
    /// row above it to the top photo, where `stacked`).
    pub cut: u32,
    /// The left and the right photo, or the top and the bottom one (`x0,
    /// y0, x1, y1`, exclusive ends): each garment's box grown by
    /// [`CROP_MARGIN`] within its side of the cut, then both given the rows
    /// of both and the wider one's width where their side has room (the
    /// columns of both and the taller one's height, stacked). A frame or
    /// banner around both garments mostly stays outside: a half cut through
    /// a frame would have it on three sides only.
    pub photos: [(u32, u32, u32, u32); 2],
    /// The garments lie one above the other, not side by side.
    pub stacked: bool,
}

impl Pair {
    /// The same pair with rows and columns swapped.
    fn transposed(self) -> Pair {
        Pair { photos: self.photos.map(|(x0, y0, x1, y1)| (y0, x0, y1, x1)), stacked: !self.stacked, ..self }
    }
}

/// The share of the shorter of the spans `a` and `b` (exclusive ends,
/// neither empty) that the two have in common.
fn common_share(a: (u32, u32), b: (u32, u32)) -> f32 {
    a.1.min(b.1).saturating_sub(a.0.max(b.0)) as f32 / len(a).min(len(b)) as f32
}

/// Pixels in the span `a`.
fn len(a: (u32, u32)) -> u32 {
    a.1 - a.0
}

/// How [`PairError::Overlap`] names the two spans.
fn overlap_words(stacked: bool, (a0, a1): (u32, u32), (b0, b1): (u32, u32)) -> String {
    let (way, spans) = if stacked { ("from top to bottom", "rows") } else { ("from left to right", "columns") };
    format!("{way} ({spans} {a0}-{a1} and {b0}-{b1})")
}

/// Margin around each garment kept in its photo, a share of the
/// garment's longer side.
pub const CROP_MARGIN: f32 = 0.1;

/// How [`beside`] looks for a garment beside those found.
struct Look {
    /// Most rounds of painting over what was found and lay over a garment
    /// found before (its soft shadow, its halo).
    rounds: usize,
    /// Most that its box's shape may differ from the first garment's
    /// (width over height, the larger ratio over the smaller).
    most_aspect: f32,
}

impl Look {
    /// Whether `f` is clear of every `known` garment's box, no panel, and
    /// shaped like the first of them.
    fn clear(&self, f: &Found, known: &[Found]) -> bool {
        !known.iter().any(|k| f.lies_over(k)) && !f.is_panel() && f.like_shaped(&known[0], self.most_aspect)
    }
}

/// How the second garment is looked for.
const SECOND: Look = Look { rounds: 3, most_aspect: MAX_ASPECT_RATIO };

/// How a third garment is looked for: one round (three found the same
/// ones on seed 8's composites, at 0.3 s more per cut), and closer in
/// shape than a pair must be. The pairs cut on seeds 4 and 8 had boxes
/// at most 1.30x apart in shape; a banner's piece taken for a third view
/// was 1.8x apart from the T-shirt beside it.
const THIRD: Look = Look { rounds: 1, most_aspect: 1.5 };

/// Where `image`, showing two garments side by side or one above the
/// other, is cut into two photos. The garments are the two largest opaque
/// regions of `alpha` (a cut-out's alpha channel, the image's size), or
/// else segmented: the first as [`crate::garment_mask`] finds it, the
/// second once the first is painted over with the ground beside it, as the
/// first of its [`garment_candidates`] that does not lie over the first
/// (painted over in turn where none is clear of it: its shadow). A
/// candidate that fills its box (a banner, a frame's inner ground) is no
/// garment. Where a soft shadow joins the two into one preferred mask, the
/// other candidates (shadows crossed) that hold at least a fifth of
/// its area are tried as the first garment, in their order. The two must
/// be of like size ([`MIN_SECOND_AREA`]) and shape ([`MAX_ASPECT_RATIO`]),
/// and their boxes may overlap across the cut by [`MAX_BOX_OVERLAP`] at most.
/// Where none gives a pair, the image is refused for the preferred mask's
/// reason. Where a third garment lies beside the two, found as the second
/// was (the third-largest opaque region of `alpha`), the image is refused
/// ([`PairError::Third`]).
pub fn pair_cut(image: &RgbImage, alpha: Option<&GrayImage>, opts: &SegmentOptions) -> Result<Pair, PairError> {
    let (w, h) = image.dimensions();
    if let Some(a) = alpha {
        // The three largest opaque regions, largest first.
        let mut rest = bools(a);
        let found: Vec<Found> = (0..3)
            .map_while(|_| {
                let region = regions::largest_component(&rest, w, h)?;
                rest.iter_mut().zip(&region).for_each(|(r, taken)| *r &= !taken);
                Found::of(&region, w)
            })
            .collect();
        let (first, second) = match found[..] {
            [] => return Err(crate::SegmentError::Empty.into()),
            [_] => return Err(nothing_beside()),
            [first, second, ..] => (first, second),
        };
        let pair = side_by_side(first, second, w, h)?;
        found.get(2).map_or(Ok(()), |third| third.refuse_as_third(&first, &second))?;
        return Ok(pair);
    }
    let (mut refusal, mut preferred_area) = (None, None);
    for candidate in garment_candidates(image, opts)? {
        let mask = bools(&candidate.mask);
        let first = Found::of(&mask, w).ok_or(crate::SegmentError::Empty)?;
        if first.is_panel() {
            refusal = refusal.or(Some(PairError::One("what was found fills its box: a banner or a panel, not a garment".into())));
            continue;
        }
        // The share is of the preferred mask that is not a panel.
        if (first.area as f32) < MIN_FIRST_SHARE * *preferred_area.get_or_insert(first.area) as f32 {
            continue;
        }
        let cut = beside(image, &[first], mask, opts, &SECOND).and_then(|second| {
            let second = second.ok_or_else(nothing_beside)?;
            let pair = side_by_side(first, second.found, w, h)?;
            // What cannot be segmented once the two are painted over holds no third.
            if let Ok(Some(third)) = beside(&second.painted, &[first, second.found], second.mask, opts, &THIRD) {
                third.found.refuse_as_third(&first, &second.found)?;
            }
            Ok(pair)
        });
        match cut {
            Ok(pair) => return Ok(pair),
            // No other first garment makes three into a pair.
            Err(e @ PairError::Third { .. }) => return Err(e),
            // The preferred mask's refusal is the one told.
            Err(e) => refusal = refusal.or(Some(e)),
        }
    }
    Err(refusal.unwrap_or(PairError::Segment(crate::SegmentError::Empty)))
}

/// Pixels of a mask image above half.
fn bools(mask: &GrayImage) -> Vec<bool> {
    mask.as_raw().iter().map(|&v| v > 127).collect()
}

/// Why an image with one garment found and nothing else is refused.
fn nothing_beside() -> PairError {
    PairError::One("nothing beside it".into())
}

/// What [`beside`] found: the garment, its mask, and the image it was
/// found in (all found before it painted over).
struct Beside {
    found: Found,
    mask: Vec<bool>,
    painted: RgbImage,
}

/// The garment beside those `known` (the last found as `over`) in
/// `image`: `over` painted over, the first of the painted image's
/// candidates [clear](Look::clear) of them as `look` looks; else the
/// preferred candidate once its rounds have painted over what lay over
/// them (a shadow, a halo) where it is no panel; none where nothing is
/// found.
fn beside(image: &RgbImage, known: &[Found], mut over: Vec<bool>, opts: &SegmentOptions, look: &Look) -> Result<Option<Beside>, PairError> {
    let (w, h) = image.dimensions();
    let (mut painted, mut last) = (image.clone(), None);
    for _ in 0..look.rounds {
        painted = painted_over(&painted, &morphology::dilate(&over, w, h, ERASE_GROWTH));
        let candidates = match garment_candidates(&painted, opts) {
            Ok(c) => c,
            Err(crate::SegmentError::Empty) => break,
            Err(e) => return Err(PairError::One(format!("beside it, {e}"))),
        };
        let mut found: Vec<(Option<Found>, Vec<bool>)> = candidates.iter().map(|c| bools(&c.mask)).map(|m| (Found::of(&m, w), m)).collect();
        if let Some(i) = found.iter().position(|(f, _)| f.as_ref().is_some_and(|f| look.clear(f, known))) {
            let (f, mask) = found.swap_remove(i);
            return Ok(f.map(|found| Beside { found, mask, painted }));
        }
        // None is clear of them: the preferred one is painted over in turn.
        let (Some(f), mask) = found.into_iter().next().expect("at least one candidate") else { break };
        over = mask.clone();
        last = Some(Beside { found: f, mask, painted: painted.clone() });
    }
    Ok(last.filter(|b| !b.found.is_panel()))
}

/// The pair the `first` garment found and the `second` one beside it
/// make in a `w` x `h` image, or why they are not one.
fn side_by_side(first: Found, second: Found, w: u32, h: u32) -> Result<Pair, PairError> {
    let share = second.area.min(first.area) as f32 / second.area.max(first.area) as f32;
    if share < MIN_SECOND_AREA {
        let whose = if second.area <= first.area { "the largest thing beside it has" } else { "it has" };
        return Err(PairError::One(format!("{whose} {:.0}% of the other's area", 100.0 * share)));
    }
    if !first.like_shaped(&second, MAX_ASPECT_RATIO) {
        let (a, b) = (first.aspect(), second.aspect());
        return Err(PairError::One(format!("the largest thing beside it has another shape (its box's width over height is {b:.1}, against {a:.1})")));
    }
    if common_share(first.y, second.y) >= MIN_SHARED_SPAN {
        cut_between(first, second, w, h, false)
    } else if common_share(first.x, second.x) >= MIN_SHARED_SPAN {
        cut_between(first.transposed(), second.transposed(), h, w, true)
    } else {
        Err(PairError::One("the largest thing beside it lies neither level with it nor above or below it".into()))
    }
}

/// The cut between two garments side by side in a `w` x `h` image; the
/// pair transposed back where the garments and image come `stacked`
/// (transposed: one above the other).
fn cut_between(first: Found, second: Found, w: u32, h: u32, stacked: bool) -> Result<Pair, PairError> {
    let (left, right) = if second.x.0 + second.x.1 >= first.x.0 + first.x.1 { (first, second) } else { (second, first) };
    if left.x.1.saturating_sub(right.x.0) as f32 > MAX_BOX_OVERLAP * len(left.x).min(len(right.x)) as f32 {
        return Err(PairError::Overlap { stacked, first: left.x, second: right.x });
    }
    let cut = (left.x.1 + right.x.0) / 2;
    let (l, r) = (left.grown(0, cut, h), right.grown(cut, w, h));
    // One size for both where there is room: the rows of both, the wider's width.
    let (y0, y1, wide) = (l.1.min(r.1), l.3.max(r.3), (l.2 - l.0).max(r.2 - r.0));
    let widened = |(x0, x1): (u32, u32), lo: u32, hi: u32| {
        let extra = wide - (x1 - x0);
        let x0 = x0.saturating_sub(extra / 2).min(hi.saturating_sub(wide)).max(lo);
        (x0, (x0 + wide).min(hi))
    };
    let ((lx0, lx1), (rx0, rx1)) = (widened((l.0, l.2), 0, cut), widened((r.0, r.2), cut, w));
    let pair = Pair { cut, photos: [(lx0, y0, lx1, y1), (rx0, y0, rx1, y1)], stacked: false };
    Ok(if stacked { pair.transposed() } else { pair })
}

/// `image` with the pixels of the row-major `mask` painted over, along
/// each row, by a blend of the colours just left and right of each run
/// (a vertical gradient, a frame's inner ground stay as they were).
fn painted_over(image: &RgbImage, mask: &[bool]) -> RgbImage {
    let (w, h) = image.dimensions();
    let mut out = image.clone();
    for y in 0..h {
        let row = |x: u32| mask[(y * w + x) as usize];
        let mut x = 0;
        while x < w {
            if !row(x) {
                x += 1;
                continue;
            }
            let start = x;
            while x < w && row(x) {
                x += 1;
            }
            let (l, r) = ((start > 0).then(|| *image.get_pixel(start - 1, y)), (x < w).then(|| *image.get_pixel(x, y)));
            let Some((l, r)) = l.zip(r).or(l.map(|l| (l, l))).or(r.map(|r| (r, r))) else { continue };
            for (k, px) in (start..x).enumerate() {
                let t = (k + 1) as f32 / (x - start + 1) as f32;
                out.put_pixel(px, y, image::Rgb(std::array::from_fn(|c| (l[c] as f32 + t * (r[c] as f32 - l[c] as f32)).round() as u8)));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgb;

    /// Whether `(x, y)` is in a T shape (a garment, not a panel) whose box
    /// is columns `c` and rows `r`: its bar the top third, its stem the
    /// middle half of the columns.
    fn in_t(x: u32, y: u32, c: (u32, u32), r: (u32, u32)) -> bool {
        let q = (c.1 - c.0) / 4;
        (r.0..r.1).contains(&y) && (c.0..c.1).contains(&x) && (y < r.0 + (r.1 - r.0) / 3 || (c.0 + q..c.1 - q).contains(&x))
    }

    /// A `w` x 100 white image with dark T shapes at the column ranges
    /// given (rows 20-80).
    fn blocks(w: u32, cols: &[(u32, u32)]) -> RgbImage {
        RgbImage::from_fn(w, 100, |x, y| if cols.iter().any(|&c| in_t(x, y, c, (20, 80))) { Rgb([40, 40, 90]) } else { Rgb([255; 3]) })
    }

    #[test]
    fn two_garments_side_by_side_are_cut_down_the_middle_of_the_gap() {
        let opts = SegmentOptions::default();
        assert_eq!(pair_cut(&blocks(240, &[(20, 100), (140, 220)]), None, &opts).unwrap(), Pair { cut: 120, photos: [(12, 12, 108, 88), (132, 12, 228, 88)], stacked: false });
        // The larger one on the right, the gap off-centre.
        // Both photos get the wider one's width where their side has room.
        let uneven = pair_cut(&blocks(300, &[(40, 110), (150, 280)]), None, &opts).unwrap();
        assert_eq!(uneven, Pair { cut: 130, photos: [(0, 7, 130, 93), (137, 7, 293, 93)], stacked: false });
    }

    #[test]
    fn two_garments_one_above_the_other_are_cut_across_the_gap() {
        let opts = SegmentOptions::default();
        // The uneven pair above, turned so that the garments lie one above the other.
        let side = blocks(300, &[(40, 110), (150, 280)]);
        let stacked = RgbImage::from_fn(100, 300, |x, y| *side.get_pixel(y, x));
        let pair = pair_cut(&stacked, None, &opts).unwrap();
        assert_eq!(pair, Pair { cut: 130, photos: [(7, 0, 93, 130), (7, 137, 93, 293)], stacked: true });
        // Apart, but their boxes overlap from top to bottom: the top one's
        // leg (columns 60-100) reaches down beside the bottom one's shoulder.
        let over = RgbImage::from_fn(240, 300, |x, y| {
            let top = (60..180).contains(&x) && (20..120).contains(&y) || (60..100).contains(&x) && (120..200).contains(&y);
            let bottom = (110..180).contains(&x) && (130..280).contains(&y) || (60..180).contains(&x) && (210..280).contains(&y);
            if top || bottom { Rgb([40, 40, 90]) } else { Rgb([255; 3]) }
        });
        let err = pair_cut(&over, None, &opts).unwrap_err();
        assert!(err.to_string().contains("from top to bottom (rows"), "{err}");
        // A leg that reaches 3 rows (under 3% of either's height) into the
        // bottom one's rows, beside its shoulder: cut down the middle.
        let near = RgbImage::from_fn(240, 300, |x, y| {
            let top = (60..180).contains(&x) && (20..120).contains(&y) || (60..80).contains(&x) && (120..133).contains(&y);
            let bottom = (100..180).contains(&x) && (130..180).contains(&y) || (60..180).contains(&x) && (180..250).contains(&y);
            if top || bottom { Rgb([40, 40, 90]) } else { Rgb([255; 3]) }
        });
        let pair = pair_cut(&near, None, &opts).unwrap();
        assert_eq!((pair.cut, pair.stacked), (131, true), "{pair:?}");
    }

    #[test]
    fn one_garment_a_small_tag_or_touching_garments_are_refused() {
        let opts = SegmentOptions::default();
        let one = pair_cut(&blocks(240, &[(60, 180)]), None, &opts).unwrap_err();
        assert!(matches!(one, PairError::One(_)), "{one}");
        // A banner below it is no second garment: it fills its box (a panel),
        // or, notched, has another shape.
        let t = blocks(240, &[(60, 180)]);
        let banner = |notch: bool| {
            let cut = move |x: u32, y: u32| notch && (80..160).contains(&x) && y < 91;
            RgbImage::from_fn(240, 100, |x, y| if (10..230).contains(&x) && (85..97).contains(&y) && !cut(x, y) { Rgb([210, 30, 40]) } else { *t.get_pixel(x, y) })
        };
        let err = pair_cut(&banner(false), None, &opts).unwrap_err();
        assert!(matches!(err, PairError::One(_)), "{err}");
        let err = pair_cut(&banner(true), None, &opts).unwrap_err();
        assert!(matches!(err, PairError::One(_)), "{err}");
        let strip = Found { area: 2400, x: (10, 230), y: (85, 97) };
        let t = Found { area: 4800, x: (60, 180), y: (20, 80) };
        assert!(side_by_side(t, strip, 240, 100).unwrap_err().to_string().contains("another shape"));
        let tag = pair_cut(&blocks(240, &[(20, 140), (180, 200)]), None, &opts).unwrap_err();
        assert!(tag.to_string().contains("% of the other's area"), "{tag}");
        // Nor is a garment beside a logo taken for the first garment.
        let (logo, shirt) = (Found { area: 2000, x: (20, 72), y: (19, 72) }, Found { area: 71000, x: (40, 460), y: (190, 460) });
        assert!(side_by_side(logo, shirt, 500, 500).unwrap_err().to_string().contains("it has 3% of the other's area"));
        // Touching: one garment as wide as both.
        assert!(matches!(pair_cut(&blocks(240, &[(20, 120), (120, 220)]), None, &opts), Err(PairError::One(_))));
    }

    #[test]
    fn a_third_garment_beside_the_two_is_refused() {
        let opts = SegmentOptions::default();
        let side = blocks(360, &[(20, 100), (140, 220), (260, 340)]);
        let err = pair_cut(&side, None, &opts).unwrap_err();
        assert!(matches!(err, PairError::Third { .. }), "{err}");
        let stacked = RgbImage::from_fn(100, 360, |x, y| *side.get_pixel(y, x));
        let err = pair_cut(&stacked, None, &opts).unwrap_err();
        assert!(matches!(err, PairError::Third { .. }), "{err}");
        // A tag beside the two is no third garment, nor is a thing of half
        // their area whose box is 1.8x apart in shape (a banner's piece).
        assert_eq!(pair_cut(&blocks(300, &[(20, 100), (140, 220), (250, 270)]), None, &opts).unwrap().cut, 120);
        assert_eq!(pair_cut(&blocks(330, &[(20, 100), (140, 220), (260, 304)]), None, &opts).unwrap().cut, 120);
        // A cut-out's third opaque region alike.
        let img = RgbImage::from_pixel(360, 100, Rgb([128; 3]));
        let views = |n: usize| GrayImage::from_fn(360, 100, |x, y| image::Luma([if [(20, 100), (140, 220), (260, 340)][..n].iter().any(|&c| in_t(x, y, c, (20, 80))) { 255 } else { 0 }]));
        assert!(matches!(pair_cut(&img, Some(&views(3)), &opts), Err(PairError::Third { .. })));
        assert_eq!(pair_cut(&img, Some(&views(2)), &opts).unwrap().cut, 120);
    }

    #[test]
    fn two_garments_joined_by_a_soft_shadow_are_cut_apart() {
        // Each block casts a soft shadow (its box moved 40 px right and 8 down,
        // fading over 12 px); the left one's reaches the right block.
        let shade = |x: i32, y: i32, x0: i32| {
            let (dx, dy) = ((x0 - x).max(x - (x0 + 89)).max(0), (28 - y).max(y - 97).max(0));
            (1.0 - ((dx * dx + dy * dy) as f32).sqrt() / 12.0).max(0.0)
        };
        let img = RgbImage::from_fn(300, 120, |x, y| match [(30, 120), (170, 260)].iter().any(|&c| in_t(x, y, c, (20, 90))) {
            true => Rgb([40, 40, 90]),
            false => Rgb([(255.0 - 30.0 * shade(x as i32, y as i32, 70).max(shade(x as i32, y as i32, 210))).round() as u8; 3]),
        });
        let pair = pair_cut(&img, None, &SegmentOptions::default()).unwrap();
        assert!((120..170).contains(&pair.cut), "{pair:?}");
        let [(l0, _, l1, _), (r0, _, r1, _)] = pair.photos;
        assert!(l0 <= 30 && l1 >= 120 && r0 <= 170 && r1 >= 260, "{pair:?}");
    }

    #[test]
    fn a_cut_out_is_cut_by_its_alpha() {
        let img = RgbImage::from_pixel(200, 100, Rgb([128; 3]));
        let alpha = GrayImage::from_fn(200, 100, |x, y| image::Luma([if (10..40).contains(&y) && ((10..80).contains(&x) || (130..190).contains(&x)) { 255 } else { 0 }]));
        assert_eq!(pair_cut(&img, Some(&alpha), &SegmentOptions::default()).unwrap().cut, 105);
    }
}
