//! Levelling a tilted photo. A garment laid out or hung for a catalog photo
//! is mirror-symmetric about a vertical axis, but a scan or a shot taken
//! askew shows it turned, and automatic scaling searches scale and
//! placement, not a roll of the camera: the template then stands upright in
//! a leaning outline and misses a sleeve. So the axis about which the mask
//! is most nearly its own mirror image is found ([`tilt`]), and where it
//! leans by [`MIN_TILT`] or more, the photo, its masks and its landmarks are
//! turned upright ([`View::levelled`]) before anything is fitted.

use std::borrow::Cow;

use glam::Vec2;
use image::{GrayImage, Luma, Rgb, RgbImage};
use serde::Serialize;

use cloth2tex_segment::Candidate;

use crate::review::nearly_a_rectangle;
use crate::{MaskSource, View};

/// Largest tilt searched either way (degrees).
pub const MAX_TILT: f32 = 15.0;
/// Smallest tilt that is corrected (degrees): upright catalog photos
/// measure at most 1.5 degrees.
pub const MIN_TILT: f32 = 2.0;
/// Least mirror overlap at the measured axis for a tilt to be trusted: a
/// garment that is not symmetric at all (a flat lay with one sleeve folded
/// over) says nothing about its tilt. Upright catalog masks score 0.979 or
/// more.
pub const MIN_SYMMETRY: f32 = 0.95;
/// How much more mirror overlap the tilted axis must give than the best
/// vertical one.
pub const MIN_GAIN: f32 = 0.01;

/// Steps of the searched axis angles (degrees): every whole degree, then
/// half a degree either side of the best.
const COARSE_STEP: f32 = 1.0;
const FINE_STEP: f32 = 0.5;
/// Axis offsets searched either side of the mask's centroid, as a share of
/// its width (the centroid of a garment with one sleeve raised lies off
/// its axis), and how many.
const OFFSET_SPAN: f32 = 0.05;
const OFFSETS: usize = 11;
/// Longer side of the grid the mask is measured on (pixels).
const GRID_SIDE: u32 = 192;

/// The symmetry axis of a garment mask.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Tilt {
    /// How far the axis leans from vertical, clockwise as the photo shows
    /// it (degrees, within [`MAX_TILT`] either way).
    pub degrees: f32,
    /// Share of the mask's pixels whose mirror image across that axis
    /// lies in the mask.
    pub symmetry: f32,
    /// The same for the best vertical axis.
    pub upright_symmetry: f32,
}

impl Tilt {
    /// Whether the photo should be turned upright: it leans by at least
    /// [`MIN_TILT`], and the leaning axis is a clear and good one.
    pub fn needs_levelling(&self) -> bool {
        self.degrees.abs() >= MIN_TILT && self.symmetry >= MIN_SYMMETRY && self.symmetry >= self.upright_symmetry + MIN_GAIN
    }
}

/// The axis about which `mask` (garment > 127) is most nearly its own
/// mirror image, among axes leaning up to [`MAX_TILT`] degrees either way
/// through points near its centroid, measured on the mask scaled to
/// [`GRID_SIDE`] pixels. `None` for an empty mask.
pub fn tilt(mask: &GrayImage) -> Option<Tilt> {
    let grid = Grid::new(mask);
    let points: Vec<Vec2> = (0..grid.h)
        .flat_map(|y| (0..grid.w).map(move |x| (x, y)))
        .filter(|&(x, y)| grid.on[(y * grid.w + x) as usize])
        .map(|(x, y)| Vec2::new(x as f32 + 0.5, y as f32 + 0.5))
        .collect();
    if points.is_empty() {
        return None;
    }
    let centroid = points.iter().copied().sum::<Vec2>() / points.len() as f32;
    let (lo, hi) = points.iter().fold((f32::MAX, f32::MIN), |(lo, hi), p| (lo.min(p.x), hi.max(p.x)));
    let span = OFFSET_SPAN * (hi - lo + 1.0);
    // The best overlap over the searched offsets of an axis leaning `degrees`.
    let symmetry = |degrees: f32| {
        // The axis's unit normal: (1, 0) for a vertical axis, turning with it.
        let (s, c) = degrees.to_radians().sin_cos();
        let normal = Vec2::new(c, s);
        (0..OFFSETS)
            .map(|k| {
                let offset = span * (2.0 * k as f32 / (OFFSETS - 1) as f32 - 1.0);
                let hits = points.iter().filter(|&&p| grid.holds(p - 2.0 * ((p - centroid).dot(normal) - offset) * normal)).count();
                hits as f32 / points.len() as f32
            })
            .fold(0.0, f32::max)
    };
    let best = |scored: &[(f32, f32)]| *scored.iter().fold(&scored[0], |b, s| if s.1 > b.1 { s } else { b });
    let steps = (MAX_TILT / COARSE_STEP).round() as i32;
    let coarse: Vec<(f32, f32)> = (-steps..=steps).map(|k| k as f32 * COARSE_STEP).map(|a| (a, symmetry(a))).collect();
    let upright = coarse[steps as usize];
    let (around, score) = best(&coarse);
    let fine: Vec<(f32, f32)> = [(around, score), (around - FINE_STEP, symmetry(around - FINE_STEP)), (around + FINE_STEP, symmetry(around + FINE_STEP))]
        .into_iter()
        .filter(|(a, _)| a.abs() <= MAX_TILT)
        .collect();
    let (degrees, symmetry) = best(&fine);
    Some(Tilt { degrees, symmetry, upright_symmetry: upright.1 })
}

/// A mask scaled down to at most [`GRID_SIDE`] pixels a side: a grid
/// pixel is on where most of the mask pixels it covers are.
struct Grid {
    w: u32,
    h: u32,
    on: Vec<bool>,
}

impl Grid {
    fn new(mask: &GrayImage) -> Self {
        let (mw, mh) = mask.dimensions();
        let step = mw.max(mh).div_ceil(GRID_SIDE).max(1);
        let (w, h) = (mw.div_ceil(step), mh.div_ceil(step));
        let mut count = vec![(0u32, 0u32); (w * h) as usize];
        for (x, y, p) in mask.enumerate_pixels() {
            let c = &mut count[((y / step) * w + x / step) as usize];
            c.0 += u32::from(p[0] > 127);
            c.1 += 1;
        }
        Grid { w, h, on: count.into_iter().map(|(on, all)| 2 * on > all).collect() }
    }

    /// Whether the grid point `p` (pixels) lies on the mask.
    fn holds(&self, p: Vec2) -> bool {
        p.x >= 0.0 && p.y >= 0.0 && p.x < self.w as f32 && p.y < self.h as f32 && self.on[(p.y as u32 * self.w + p.x as u32) as usize]
    }
}

/// A turn of a photo about its centre onto a canvas grown to hold all of it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Levelling {
    /// The turn, clockwise as the photo shows it (degrees).
    pub degrees: f32,
    /// The photo's size before.
    pub from: (u32, u32),
    /// Its size after.
    pub to: (u32, u32),
}

impl Levelling {
    /// The turn by `degrees` (clockwise) of a photo of size `from`.
    pub fn new(degrees: f32, from: (u32, u32)) -> Self {
        let (s, c) = degrees.to_radians().sin_cos();
        let (w, h) = (from.0 as f32, from.1 as f32);
        let side = |a: f32, b: f32| (a * c.abs() + b * s.abs() - 1e-3).ceil() as u32;
        Levelling { degrees, from, to: (side(w, h), side(h, w)) }
    }

    /// The same turn onto the photo's own canvas (its corners cut) where
    /// the grown one would hold more than `max_pixels`.
    pub fn within(self, max_pixels: u64) -> Self {
        if u64::from(self.to.0) * u64::from(self.to.1) > max_pixels {
            Levelling { to: self.from, ..self }
        } else {
            self
        }
    }

    fn centres(&self) -> (Vec2, Vec2) {
        (Vec2::new(self.from.0 as f32, self.from.1 as f32) * 0.5, Vec2::new(self.to.0 as f32, self.to.1 as f32) * 0.5)
    }

    /// Where the point `p` (pixels, image y down) of the photo lands.
    pub fn point(&self, p: Vec2) -> Vec2 {
        let (before, after) = self.centres();
        after + Vec2::from_angle(self.degrees.to_radians()).rotate(p - before)
    }

    /// The point of the photo that lands on `q`.
    fn source(&self, q: Vec2) -> Vec2 {
        let (before, after) = self.centres();
        before + Vec2::from_angle(-self.degrees.to_radians()).rotate(q - after)
    }

    /// The turned photo (bilinear), `fill` where no photo pixel lands.
    pub fn image(&self, image: &RgbImage, fill: [u8; 3]) -> RgbImage {
        RgbImage::from_fn(self.to.0, self.to.1, |x, y| {
            let p = self.source(Vec2::new(x as f32 + 0.5, y as f32 + 0.5));
            Rgb(bilinear(p, self.from, |i, j| image.get_pixel(i, j).0.map(f32::from), fill.map(f32::from)).map(|v| v.round() as u8))
        })
    }

    /// The turned mask (bilinear, then > 127), empty where no photo pixel lands.
    pub fn mask(&self, mask: &GrayImage) -> GrayImage {
        GrayImage::from_fn(self.to.0, self.to.1, |x, y| {
            let p = self.source(Vec2::new(x as f32 + 0.5, y as f32 + 0.5));
            let v = bilinear(p, self.from, |i, j| [f32::from(mask.get_pixel(i, j)[0])], [0.0])[0];
            Luma([if v > 127.5 { 255 } else { 0 }])
        })
    }
}

/// The bilinear sample at `p` (pixel centres at half-integers) of a
/// `size` image whose pixel (i, j) is `at(i, j)`, `outside` off it.
fn bilinear<const N: usize>(p: Vec2, size: (u32, u32), at: impl Fn(u32, u32) -> [f32; N], outside: [f32; N]) -> [f32; N] {
    let q = p - 0.5;
    let (x0, y0) = (q.x.floor(), q.y.floor());
    let (fx, fy) = (q.x - x0, q.y - y0);
    let texel = |x: f32, y: f32| if x < 0.0 || y < 0.0 || x >= size.0 as f32 || y >= size.1 as f32 { outside } else { at(x as u32, y as u32) };
    let corners = [(x0, y0, (1.0 - fx) * (1.0 - fy)), (x0 + 1.0, y0, fx * (1.0 - fy)), (x0, y0 + 1.0, (1.0 - fx) * fy), (x0 + 1.0, y0 + 1.0, fx * fy)];
    corners.iter().fold([0.0; N], |mut acc, &(x, y, wgt)| {
        let v = texel(x, y);
        acc.iter_mut().zip(v).for_each(|(a, v)| *a += wgt * v);
        acc
    })
}

/// The ground's colour: the median, channel by channel, of the photo's
/// border pixels outside the mask (a tag or a banner in a corner does not
/// move it); white where the garment covers the whole border.
pub fn ground_colour(image: &RgbImage, mask: &GrayImage) -> [u8; 3] {
    let (w, h) = image.dimensions();
    let border = (0..w).flat_map(|x| [(x, 0), (x, h - 1)]).chain((0..h).flat_map(|y| [(0, y), (w - 1, y)]));
    let ground: Vec<[u8; 3]> = border.filter(|&(x, y)| mask.get_pixel(x, y)[0] <= 127).map(|(x, y)| image.get_pixel(x, y).0).collect();
    if ground.is_empty() {
        return [255; 3];
    }
    cloth2tex_segment::median_colour(&ground)
}

/// Where `mask` is a page on `image` (nearly a rectangle, as the review
/// tells a frame or panel from a garment: over 92% of a box over 25% of
/// the photo), the automatic masks found
/// inside it (see [`cloth2tex_segment::candidates_inside`]); none where it
/// is no page or nothing is found. Segmentation peels frames and panels
/// only when they are square: a photo pasted askew inside a frame is
/// square once upright, but the page around it is not.
pub fn inside_page(image: &RgbImage, mask: &GrayImage) -> Option<Vec<Candidate>> {
    let (w, h) = mask.dimensions();
    let fill = crate::frame::box_fill(mask);
    let (x0, y0, x1, y1) = crate::frame::mask_box(mask);
    if fill == 0.0 || !nearly_a_rectangle(fill, (x1 - x0) * (y1 - y0) / (w * h) as f32) {
        return None;
    }
    let found = cloth2tex_segment::candidates_inside(image, &cloth2tex_segment::SegmentOptions::default(), (x0 as u32, y0 as u32, x1 as u32, y1 as u32));
    (!found.is_empty()).then_some(found)
}

impl View {
    /// The view turned by `turn`: the photo, the mask, the automatic masks
    /// and the landmarks alike, the ground's colour (see [`ground_colour`])
    /// where the canvas has no photo.
    pub fn turned(&self, turn: &Levelling) -> View {
        let mut view = self.clone();
        view.image = turn.image(&self.image, ground_colour(&self.image, &self.mask));
        view.mask = turn.mask(&self.mask);
        view.auto_masks.iter_mut().for_each(|c| c.mask = turn.mask(&c.mask));
        view.landmarks.values_mut().for_each(|p| *p = turn.point(*p));
        view
    }

    /// The view turned upright where its mask's symmetry axis leans (see
    /// [`Tilt::needs_levelling`] and [`View::turned`]), onto a canvas grown
    /// to hold all of the photo but not past [`crate::MAX_PIXELS`], with
    /// [`View::levelling`] saying how. Where an automatic mask, once
    /// upright, is a page (a photo pasted askew inside a frame, its own
    /// ground taken for the garment; see [`inside_page`]), the garment is
    /// looked for inside that page. An upright view comes back borrowed,
    /// as does one levelled before.
    pub fn levelled(&self) -> Cow<'_, View> {
        let Some(tilt) = self.levelling.is_none().then(|| tilt(&self.mask)).flatten().filter(Tilt::needs_levelling) else {
            return Cow::Borrowed(self);
        };
        // Within the largest photo accepted, which bounds the fit's memory.
        let turn = Levelling::new(-tilt.degrees, self.image.dimensions()).within(crate::MAX_PIXELS);
        let mut view = self.turned(&turn);
        view.levelling = Some(turn);
        if view.mask_source == MaskSource::Auto {
            if let Some(found) = inside_page(&view.image, &view.mask) {
                view.mask = found[0].mask.clone();
                view.mask_how = Some(format!("{}, inside the page the photo was pasted on askew", found[0].method));
                view.auto_masks = found;
            }
        }
        Cow::Owned(view)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A T-shirt-like mask, symmetric about x = 150: a body and two sleeves.
    fn shirt() -> GrayImage {
        GrayImage::from_fn(300, 260, |x, y| {
            let (dx, y) = ((x as f32 - 150.0).abs(), y as f32);
            let body = dx < 60.0 && (60.0..230.0).contains(&y);
            let sleeve = dx < 120.0 && (60.0..60.0 + 0.6 * (120.0 - dx).max(0.0) + 20.0).contains(&y);
            Luma([if body || sleeve { 255 } else { 0 }])
        })
    }

    fn count(m: &GrayImage) -> usize {
        m.pixels().filter(|p| p[0] > 127).count()
    }

    #[test]
    fn a_turn_moves_points_and_pixels_alike_and_a_null_turn_changes_nothing() {
        let turn = Levelling::new(9.0, (300, 260));
        assert_eq!(turn.to, ((300.0 * 0.98769 + 260.0 * 0.15643f32).ceil() as u32, (260.0 * 0.98769 + 300.0 * 0.15643f32).ceil() as u32));
        let p = Vec2::new(37.0, 201.0);
        assert!(turn.source(turn.point(p)).distance(p) < 1e-3);
        // The top of a vertical segment turns clockwise: to the right of its foot.
        let (top, foot) = (turn.point(Vec2::new(150.0, 50.0)), turn.point(Vec2::new(150.0, 200.0)));
        assert!(top.x > foot.x + 20.0, "{top} {foot}");
        // A pixel of a one-pixel dot lands where its centre does.
        let dot = GrayImage::from_fn(300, 260, |x, y| Luma([if (x, y) == (37, 201) { 255 } else { 0 }]));
        let image = RgbImage::from_fn(300, 260, |x, y| Rgb([dot.get_pixel(x, y)[0]; 3]));
        let turned = turn.image(&image, [0; 3]);
        let q = turn.point(Vec2::new(37.5, 201.5));
        let brightest = turned.enumerate_pixels().max_by_key(|(.., p)| p[0]).map(|(x, y, _)| Vec2::new(x as f32 + 0.5, y as f32 + 0.5)).unwrap();
        assert!(brightest.distance(q) < 1.0, "{brightest} against {q}");
        // The mask keeps its area.
        let m = shirt();
        assert!((count(&turn.mask(&m)) as f32 / count(&m) as f32 - 1.0).abs() < 0.01);
        // Past a pixel budget the canvas keeps the photo's size, the turn about the same centre.
        let kept = turn.within(300 * 260);
        assert_eq!((kept.from, kept.to), ((300, 260), (300, 260)));
        assert!(kept.point(Vec2::new(150.0, 130.0)).distance(Vec2::new(150.0, 130.0)) < 1e-3);
        assert_eq!(turn.within(u64::from(turn.to.0 * turn.to.1)), turn);
        let none = Levelling::new(0.0, (300, 260));
        assert_eq!(none.to, (300, 260));
        assert_eq!(none.mask(&m), m);
        assert_eq!(none.image(&image, [9; 3]), image);
    }

    #[test]
    fn the_tilt_of_a_turned_garment_is_measured_and_an_upright_one_is_left_alone() {
        let upright = tilt(&shirt()).unwrap();
        assert!(upright.degrees.abs() < 0.6 && upright.symmetry > 0.99 && !upright.needs_levelling(), "{upright:?}");
        for degrees in [7.0, -4.0, 12.0] {
            let t = tilt(&Levelling::new(degrees, (300, 260)).mask(&shirt())).unwrap();
            assert!((t.degrees - degrees).abs() <= 0.6, "turned {degrees}: {t:?}");
            assert!(t.needs_levelling() && t.symmetry > 0.98 && t.upright_symmetry < t.symmetry - 0.05, "{t:?}");
        }
        // Slight leans are left as they are.
        assert!(!tilt(&Levelling::new(1.0, (300, 260)).mask(&shirt())).unwrap().needs_levelling());
        assert!(tilt(&GrayImage::new(30, 30)).is_none());
    }

    #[test]
    fn the_ground_is_the_border_s_median_outside_the_garment() {
        // A white ground with an orange tag in a corner, and a black garment touching the border.
        let image = RgbImage::from_fn(100, 80, |x, y| Rgb(if x < 30 && y < 20 { [230, 90, 30] } else if x > 60 { [0; 3] } else { [250, 251, 252] }));
        let mask = GrayImage::from_fn(100, 80, |x, _| Luma([if x > 60 { 255 } else { 0 }]));
        assert_eq!(ground_colour(&image, &mask), [250, 251, 252]);
        assert_eq!(ground_colour(&image, &GrayImage::from_pixel(100, 80, Luma([255]))), [255; 3]);
    }

    #[test]
    fn a_garment_without_a_mirror_axis_is_not_turned() {
        // An L: no axis gives it a mirror overlap near 0.95.
        let l = GrayImage::from_fn(300, 260, |x, y| Luma([if (50..110).contains(&x) && (30..230).contains(&y) || (50..250).contains(&x) && (170..230).contains(&y) { 255 } else { 0 }]));
        let t = tilt(&Levelling::new(6.0, (300, 260)).mask(&l)).unwrap();
        assert!(t.symmetry < MIN_SYMMETRY && !t.needs_levelling(), "{t:?}");
    }
}
