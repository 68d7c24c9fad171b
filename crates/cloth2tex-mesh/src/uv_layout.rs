//! Where a built-in template's two panels go in the UV square.
//!
//! The panels are laid out side by side (front left, back right) or stacked
//! (front on top, back below), whichever uses more of the square. Both get
//! the same scale, so a print keeps its size across the side seam; the
//! scale along u and along v may differ, by at most [`MAX_ANISOTROPY`], so
//! that short, wide panels (a T-shirt) fill the square too. The back panel
//! is mirrored in u, as seen from behind.

use glam::Vec2;

use crate::mesh::Panel;

/// Empty border around each panel's half of the square (UV units: 4
/// texels at 512, so bilinear lookups at a panel's edge stay inside it).
pub const MARGIN: f32 = 0.008;
/// Largest ratio between the u and the v scale (texel height over width
/// in garment units, or its inverse).
pub const MAX_ANISOTROPY: f32 = 2.0;

/// Placement of both panels of a pattern in the UV square.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvLayout {
    /// Front on top and back below (else front left and back right).
    pub stacked: bool,
    /// UV units per pattern unit, along u and along v.
    pub scale: Vec2,
    /// The pattern point that lands at the centre of each panel's half.
    pub centre: Vec2,
}

impl UvLayout {
    /// The layout that covers the most of the square for panels whose
    /// points span the box `lo`..`hi` of the pattern plane.
    pub fn fit(lo: Vec2, hi: Vec2) -> UvLayout {
        let size = (hi - lo).max(Vec2::splat(1e-6));
        let centre = (lo + hi) * 0.5;
        let place = |stacked: bool| {
            let cell = if stacked { Vec2::new(1.0, 0.5) } else { Vec2::new(0.5, 1.0) };
            let full = (cell - 2.0 * MARGIN) / size;
            let scale = full.min(Vec2::splat(full.min_element() * MAX_ANISOTROPY));
            UvLayout { stacked, scale, centre }
        };
        let (side, stack) = (place(false), place(true));
        if stack.scale.x * stack.scale.y > side.scale.x * side.scale.y {
            stack
        } else {
            side
        }
    }

    /// The UV coordinates of pattern point `q` of `panel` (v up).
    pub fn uv(&self, panel: Panel, q: Vec2) -> Vec2 {
        let d = (q - self.centre) * self.scale;
        let d = if panel == Panel::Front { d } else { Vec2::new(-d.x, d.y) };
        let cell_centre = match (self.stacked, panel) {
            (false, Panel::Front) => Vec2::new(0.25, 0.5),
            (false, Panel::Back) => Vec2::new(0.75, 0.5),
            (true, Panel::Front) => Vec2::new(0.5, 0.75),
            (true, Panel::Back) => Vec2::new(0.5, 0.25),
        };
        cell_centre + d
    }

    /// Ratio of the larger to the smaller of the two scales.
    pub fn anisotropy(&self) -> f32 {
        self.scale.max_element() / self.scale.min_element()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wide_panels_stack_and_tall_panels_sit_side_by_side() {
        let wide = UvLayout::fit(Vec2::new(-1.5, -0.5), Vec2::new(1.5, 0.5));
        assert!(wide.stacked);
        let tall = UvLayout::fit(Vec2::new(-0.5, -1.0), Vec2::new(0.5, 1.0));
        assert!(!tall.stacked);
        // Only the margins keep a 1:2 panel from filling its half at one scale.
        assert!(tall.anisotropy() < 1.02, "{}", tall.anisotropy());
    }

    #[test]
    fn panels_stay_inside_their_half_with_the_margin() {
        for (lo, hi) in [(Vec2::new(-2.0, 0.0), Vec2::new(2.0, 1.0)), (Vec2::new(-0.3, -2.0), Vec2::new(0.3, 0.1))] {
            let layout = UvLayout::fit(lo, hi);
            assert!(layout.anisotropy() <= MAX_ANISOTROPY + 1e-5);
            for panel in Panel::BOTH {
                let corners = [lo, hi, Vec2::new(lo.x, hi.y), Vec2::new(hi.x, lo.y)].map(|q| layout.uv(panel, q));
                let (a, b) = (corners.iter().fold(Vec2::ONE, |m, c| m.min(*c)), corners.iter().fold(Vec2::ZERO, |m, c| m.max(*c)));
                let front_half = |p: Vec2| if layout.stacked { p.y >= 0.5 } else { p.x <= 0.5 };
                assert!(a.min_element() >= MARGIN - 1e-5 && b.max_element() <= 1.0 - MARGIN + 1e-5, "{panel:?} leaves the square: {a} {b}");
                assert_eq!(front_half(a) && front_half(b), panel == Panel::Front, "{panel:?} is in the wrong half: {a} {b}");
                assert!((b - a).max_element() > 0.5 - 2.0 * MARGIN - 1e-4, "the panel fills its half along one side");
            }
        }
    }

    #[test]
    fn back_is_mirrored() {
        let layout = UvLayout::fit(Vec2::new(-1.0, -1.0), Vec2::new(1.0, 1.0));
        let (f, b) = (layout.uv(Panel::Front, Vec2::new(0.5, 0.0)), layout.uv(Panel::Back, Vec2::new(0.5, 0.0)));
        let (fc, bc) = (layout.uv(Panel::Front, Vec2::ZERO), layout.uv(Panel::Back, Vec2::ZERO));
        assert!((f.x - fc.x) > 0.0 && (b.x - bc.x) < 0.0 && ((f.x - fc.x) + (b.x - bc.x)).abs() < 1e-6);
    }
}
