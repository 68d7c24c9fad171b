//! 2D sewing patterns: the front and back panel outlines of a category,
//! as a pattern maker draws them, with seams, openings and landmark points.
//!
//! Coordinates are metres in the garment's frame: x to the image right of the
//! front view, y up, the neck point (or waist) at y = 0. Every outline is built
//! as its right half (x >= 0) and mirrored, so garments are symmetric.

use std::collections::BTreeMap;

use glam::Vec2;

use crate::mesh::Panel;
use crate::spec::{param, Kind, Shape, TemplateSpec};
use crate::Error;

/// One boundary piece of a panel: a straight line or a quadratic Bezier curve.
#[derive(Clone, Copy, Debug)]
pub struct Segment {
    /// First point.
    pub start: Vec2,
    /// Bezier control point; `None` for a straight line.
    pub ctrl: Option<Vec2>,
    /// Last point.
    pub end: Vec2,
    /// Sewn to the other panel (true) or an opening (false).
    pub seam: bool,
}

impl Segment {
    /// Point at curve parameter `t` in [0, 1].
    pub fn point(&self, t: f32) -> Vec2 {
        match self.ctrl {
            None => self.start.lerp(self.end, t),
            Some(c) => {
                let u = 1.0 - t;
                self.start * (u * u) + c * (2.0 * u * t) + self.end * (t * t)
            }
        }
    }

    fn dense(&self) -> Vec<Vec2> {
        let n = if self.ctrl.is_some() { 128 } else { 1 };
        (0..=n).map(|i| self.point(i as f32 / n as f32)).collect()
    }

    /// Arc length.
    pub fn length(&self) -> f32 {
        self.dense().windows(2).map(|w| w[0].distance(w[1])).sum()
    }

    /// Points spaced evenly by arc length, at most `h` apart, from `start`
    /// (included) to `end` (excluded).
    pub fn sample(&self, h: f32) -> Vec<Vec2> {
        let dense = self.dense();
        let total = self.length();
        let n = ((total / h).ceil() as usize).max(1);
        let mut out = Vec::with_capacity(n);
        let (mut walked, mut k) = (0.0, 0);
        for i in 0..n {
            let target = total * i as f32 / n as f32;
            while k + 1 < dense.len() - 1 && walked + dense[k].distance(dense[k + 1]) < target {
                walked += dense[k].distance(dense[k + 1]);
                k += 1;
            }
            let seg = dense[k].distance(dense[k + 1]).max(1e-12);
            out.push(dense[k].lerp(dense[k + 1], ((target - walked) / seg).clamp(0.0, 1.0)));
        }
        out
    }

    fn mirrored_reversed(&self) -> Segment {
        let m = |p: Vec2| Vec2::new(-p.x, p.y);
        Segment { start: m(self.end), ctrl: self.ctrl.map(m), end: m(self.start), seam: self.seam }
    }
}

/// A closed loop of segments.
pub type Loop = Vec<Segment>;

/// One panel: its outer boundary, holes (openings inside it) and landmark
/// targets labelled as seen by this panel's camera.
#[derive(Clone, Debug)]
pub struct PanelOutline {
    /// Outer boundary, a closed loop.
    pub boundary: Loop,
    /// Openings inside the panel (all unsewn).
    pub holes: Vec<Loop>,
    /// Landmark label (image left/right of this panel's view) -> 2D point.
    pub landmarks: BTreeMap<String, Vec2>,
}

/// What the blendshapes move, per pattern family.
#[derive(Clone, Copy, Debug)]
pub enum Rig {
    /// Sleeves hinge at the shoulder; the armhole runs from shoulder to armpit.
    Sleeves {
        /// Right shoulder tip.
        shoulder: Vec2,
        /// Right armpit.
        armpit: Vec2,
        /// Right cuff, inner corner.
        cuff_inner: Vec2,
        /// Height of the line the hood folds back along, for a garment
        /// with a hood.
        hood_fold: Option<f32>,
    },
    /// Legs hinge at the hips, below the crotch.
    Legs {
        /// Crotch point (x = 0).
        crotch: Vec2,
        /// Right hip point.
        hip: Vec2,
    },
    /// A hem that flares below `top_y` down to `bottom_y`.
    Hem {
        /// Where the flare starts.
        top_y: f32,
        /// Hem height.
        bottom_y: f32,
    },
}

/// Front and back outlines of a garment, sewn along their common seams.
#[derive(Clone, Debug)]
pub struct GarmentOutline {
    /// Front panel (seen by the front camera).
    pub front: PanelOutline,
    /// Back panel (seen by the back camera).
    pub back: PanelOutline,
    /// Blendshape rig.
    pub rig: Rig,
}

/// Builds the right half of a loop from its top centre point, then mirrors it.
struct HalfLoop {
    at: Vec2,
    segments: Vec<Segment>,
}

impl HalfLoop {
    fn from(start: Vec2) -> Self {
        HalfLoop { at: start, segments: Vec::new() }
    }
    fn line(mut self, to: Vec2, seam: bool) -> Self {
        self.segments.push(Segment { start: self.at, ctrl: None, end: to, seam });
        self.at = to;
        self
    }
    fn curve(mut self, ctrl: Vec2, to: Vec2, seam: bool) -> Self {
        self.segments.push(Segment { start: self.at, ctrl: Some(ctrl), end: to, seam });
        self.at = to;
        self
    }
    fn mirror(self) -> Loop {
        let mut full = self.segments.clone();
        full.extend(self.segments.iter().rev().map(Segment::mirrored_reversed));
        full
    }
}

/// Adds a symmetric landmark pair: `p` is the right-half (x >= 0) point.
/// Front view: image right is +x. Back view: image right is -x.
fn add_pair(map: &mut BTreeMap<String, Vec2>, panel: Panel, name: &str, p: Vec2) {
    let mirrored = Vec2::new(-p.x, p.y);
    let (right, left) = match panel {
        Panel::Front => (p, mirrored),
        Panel::Back => (mirrored, p),
    };
    map.insert(format!("r{name}"), right);
    map.insert(format!("l{name}"), left);
}

/// Builds the outline of a spec at the given shape.
pub fn build(spec: &TemplateSpec, shape: &Shape) -> Result<GarmentOutline, Error> {
    let p = |name: &str| param(shape, name);
    match spec.kind {
        Kind::Top => top(spec, &p),
        Kind::Pants => pants(&p),
        Kind::Skirt => skirt(&p),
    }
}

/// Share of the hood's height, from the neck line up, that stays standing
/// when the hood falls back.
const HOOD_FOLD_SHARE: f32 = 0.3;

type Params<'a> = dyn Fn(&str) -> Result<f32, Error> + 'a;

fn top(spec: &TemplateSpec, p: &Params) -> Result<GarmentOutline, Error> {
    let n = Vec2::new(p("neck_half")?, 0.0);
    let s = Vec2::new(p("shoulder_x")?, -p("shoulder_drop")?);
    let a = Vec2::new(p("armpit_x")?, -p("armpit_drop")?);
    let m = Vec2::new(p("waist_half")?, -p("waist_drop")?);
    let length = p("length")?;
    let h = Vec2::new(p("hem_half")?, -length);
    let hem_centre = Vec2::new(0.0, -length - p("hem_dip")?);
    let sleeve_length = p("sleeve_length")?;
    let hood = spec.has_feature("hood");

    let panel = |which: Panel| -> Result<PanelOutline, Error> {
        let depth = p(match which {
            Panel::Front => "neck_depth_front",
            Panel::Back => "neck_depth_back",
        })?;
        let neck_centre = Vec2::new(0.0, -depth);
        let mut lm = BTreeMap::new();
        let mut holes = Vec::new();
        let mut half = if hood {
            let (hh, hw) = (p("hood_height")?, p("hood_half")?);
            let side = Vec2::new(hw, 0.45 * hh);
            if which == Panel::Front {
                // The face opening: a hole in the front panel, from the neckline
                // centre up into the hood.
                let (fw, ft) = (p("face_half")?, p("face_top")?);
                let mid = Vec2::new(fw, 0.5 * (ft - depth));
                holes.push(
                    HalfLoop::from(Vec2::new(0.0, ft))
                        .curve(Vec2::new(fw, ft), mid, false)
                        .curve(Vec2::new(fw, -depth), neck_centre, false)
                        .mirror(),
                );
            }
            HalfLoop::from(Vec2::new(0.0, hh))
                .curve(Vec2::new(0.95 * hw, hh), side, true)
                .curve(Vec2::new(hw, 0.0), n, true)
        } else {
            HalfLoop::from(neck_centre).curve(Vec2::new(0.9 * n.x, -depth), n, false)
        };
        lm.insert("mn".to_string(), neck_centre);
        half = half.line(s, true);
        if sleeve_length > 0.0 {
            let theta = p("sleeve_angle")?.to_radians();
            let dir = Vec2::new(theta.cos(), -theta.sin());
            let po = s + dir * sleeve_length;
            let pi = po + Vec2::new(-theta.sin(), -theta.cos()) * p("cuff_width")?;
            half = half.line(po, true).line(pi, false).line(a, true);
            add_pair(&mut lm, which, "po", po);
            add_pair(&mut lm, which, "pi", pi);
            add_pair(&mut lm, which, "eo", s.lerp(po, 0.5));
            add_pair(&mut lm, which, "ei", a.lerp(pi, 0.5));
        } else {
            let ctrl = Vec2::new(a.x.min(s.x) - 0.03, 0.5 * (s.y + a.y));
            half = half.curve(ctrl, a, false);
        }
        half = half.line(m, true).line(h, true).curve(
            Vec2::new(0.5 * h.x, hem_centre.y),
            hem_centre,
            false,
        );
        add_pair(&mut lm, which, "n", n);
        add_pair(&mut lm, which, "so", s);
        add_pair(&mut lm, which, "si", a);
        add_pair(&mut lm, which, "m", m);
        add_pair(&mut lm, which, "h", h);
        if spec.has_feature("collar") && which == Panel::Front {
            let px = p("placket_half")?;
            add_pair(&mut lm, which, "mn", Vec2::new(px, -depth));
            add_pair(&mut lm, which, "ln", Vec2::new(px, -depth - p("placket_length")?));
        }
        Ok(PanelOutline { boundary: half.mirror(), holes, landmarks: lm })
    };
    let rig = if sleeve_length > 0.0 {
        let front = panel(Panel::Front)?;
        // A hood falls back along a line a third of the way up from the neck.
        let hood_fold = if hood { Some(HOOD_FOLD_SHARE * p("hood_height")?) } else { None };
        Rig::Sleeves { shoulder: s, armpit: a, cuff_inner: front.landmarks["rpi"], hood_fold }
    } else {
        Rig::Hem { top_y: m.y, bottom_y: h.y }
    };
    Ok(GarmentOutline { front: panel(Panel::Front)?, back: panel(Panel::Back)?, rig })
}

fn pants(p: &Params) -> Result<GarmentOutline, Error> {
    let wc = Vec2::new(0.0, -p("waist_dip")?);
    let w = Vec2::new(p("waist_half")?, 0.0);
    let hip = Vec2::new(p("hip_half")?, -p("hip_drop")?);
    let length = p("length")?;
    let lo = Vec2::new(p("leg_out_x")?, -length);
    let li = Vec2::new(lo.x - p("leg_opening")?, -length - p("leg_slant")?);
    let c = Vec2::new(0.0, -p("crotch_drop")?);
    let panel = |which: Panel| {
        let half = HalfLoop::from(wc)
            .curve(Vec2::new(0.5 * w.x, wc.y), w, false)
            .curve(Vec2::new(hip.x, 0.3 * hip.y), hip, true)
            .line(lo, true)
            .line(li, false)
            .curve(Vec2::new(0.5 * li.x, c.y - 0.03), c, true);
        let mut lm = BTreeMap::new();
        add_pair(&mut lm, which, "w", w);
        add_pair(&mut lm, which, "lo", lo);
        add_pair(&mut lm, which, "li", li);
        lm.insert("mw".to_string(), wc);
        lm.insert("cc".to_string(), c);
        PanelOutline { boundary: half.mirror(), holes: Vec::new(), landmarks: lm }
    };
    Ok(GarmentOutline {
        front: panel(Panel::Front),
        back: panel(Panel::Back),
        rig: Rig::Legs { crotch: c, hip },
    })
}

fn skirt(p: &Params) -> Result<GarmentOutline, Error> {
    let wc = Vec2::new(0.0, -p("waist_dip")?);
    let w = Vec2::new(p("waist_half")?, 0.0);
    let hip = Vec2::new(p("hip_half")?, -p("hip_drop")?);
    let length = p("length")?;
    let hem = Vec2::new(p("hem_half")?, -length);
    let hem_centre = Vec2::new(0.0, -length - p("hem_dip")?);
    let panel = |which: Panel| {
        let half = HalfLoop::from(wc)
            .curve(Vec2::new(0.5 * w.x, wc.y), w, false)
            .curve(Vec2::new(hip.x, 0.3 * hip.y), hip, true)
            .line(hem, true)
            .curve(Vec2::new(0.5 * hem.x, hem_centre.y), hem_centre, false);
        let mut lm = BTreeMap::new();
        add_pair(&mut lm, which, "w", w);
        add_pair(&mut lm, which, "l", hem);
        lm.insert("mw".to_string(), wc);
        lm.insert("ml".to_string(), hem_centre);
        PanelOutline { boundary: half.mirror(), holes: Vec::new(), landmarks: lm }
    };
    Ok(GarmentOutline {
        front: panel(Panel::Front),
        back: panel(Panel::Back),
        rig: Rig::Hem { top_y: hip.y, bottom_y: hem.y },
    })
}
