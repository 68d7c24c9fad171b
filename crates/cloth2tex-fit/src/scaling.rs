//! Automatic scaling: the camera (scale and placement) that makes the
//! undeformed template's silhouette match the garment mask best (IoU), and
//! the search over the template's height-to-width stretch and pose that
//! runs it for both views.

use cloth2tex_mesh::{Blendshape, Mesh, Panel, Template};
use cloth2tex_raster::plain::raster_coverage;
use cloth2tex_raster::{OrthoCamera, Projection};
use glam::{Vec2, Vec3};
use image::GrayImage;
use rayon::prelude::*;

use crate::frame::{mask_box, WorkFrame};
use crate::inputs::View;
use crate::report::Event;
use crate::silhouette_runs::{MaskRows, SilhouetteRuns};

/// Intersection over union of the mesh's hard silhouette and `mask`.
pub fn silhouette_iou(mesh: &Mesh, cam: &OrthoCamera, mask: &GrayImage) -> f32 {
    let pix: Vec<Vec3> = mesh.positions.iter().map(|p| cam.project(*p)).collect();
    let (w, h) = (mask.width() as usize, mask.height() as usize);
    let covered = raster_coverage(&pix, &mesh.faces, h, w);
    cloth2tex_metrics::iou(covered, mask.as_raw().iter().map(|m| *m > 127))
}

/// A camera for `view` with scale `s` (pixels per metre) that puts the
/// world point `anchor` at pixel `at`.
pub(crate) fn camera(view: Panel, mask: &GrayImage, s: f32, anchor: Vec2, at: Vec2) -> OrthoCamera {
    let (w, h) = (mask.width() as f32, mask.height() as f32);
    let sx = if view == Panel::Front { 1.0 } else { -1.0 };
    let centre = Vec2::new(anchor.x - sx * (at.x - 0.5 * w) / s, anchor.y + (at.y - 0.5 * h) / s);
    OrthoCamera { view, centre, scale: s, width: mask.width(), height: mask.height() }
}

/// Finds the scale and placement of `mesh` seen from `view` that maximise
/// the silhouette IoU with `mask`: bounding boxes first, then a shrinking
/// coordinate search, each camera scored on the silhouette drawn once
/// with the first ([`SilhouetteRuns`]; the IoU returned is exact). With
/// landmarks (vertex, target pixel), the score also penalises their mean
/// distance (relative to the mask's size), which keeps garments whose
/// outline is ambiguous (a hood, a cut-off hem) in place. Returns the
/// camera and its IoU.
pub fn auto_scale(mesh: &Mesh, view: Panel, mask: &GrayImage, landmarks: &[(u32, Vec2)]) -> (OrthoCamera, f32) {
    let (lo, hi) = mesh.bounds();
    let (x0, y0, x1, y1) = mask_box(mask);
    let anchor = ((lo + hi) * 0.5).truncate();
    let size = (hi - lo).truncate();
    let s0 = ((x1 - x0) / size.x).min((y1 - y0) / size.y);
    let mut best = (s0, Vec2::new(0.5 * (x0 + x1), 0.5 * (y0 + y1)));
    let diag = ((x1 - x0).powi(2) + (y1 - y0).powi(2)).sqrt();
    // The silhouette drawn once with the first camera scores every other.
    let (drawn, pivot) = (camera(view, mask, s0, anchor, best.1), best.1);
    let runs = SilhouetteRuns::new(&mesh.positions.iter().map(|p| drawn.project(*p)).collect::<Vec<_>>(), &mesh.faces);
    let rows = MaskRows::new(mask);
    let score = |s: f32, at: Vec2| {
        let cam = camera(view, mask, s, anchor, at);
        let miss = if landmarks.is_empty() {
            0.0
        } else {
            let total: f32 = landmarks.iter().map(|(v, p)| cam.project(mesh.positions[*v as usize]).truncate().distance(*p)).sum();
            total / landmarks.len() as f32 / diag
        };
        runs.iou(&rows, s / s0, pivot, at) - miss
    };
    let mut best_iou = score(best.0, best.1);
    for f in [0.8, 0.9, 1.1, 1.2, 1.3] {
        let iou = score(s0 * f, best.1);
        if iou > best_iou {
            (best_iou, best.0) = (iou, s0 * f);
        }
    }
    let mut step = (0.08, 0.04 * (x1 - x0).max(y1 - y0));
    for _ in 0..6 {
        let mut improved = true;
        while improved {
            improved = false;
            let (s, at) = best;
            let candidates = [
                (s * (1.0 + step.0), at),
                (s * (1.0 - step.0), at),
                (s, at + Vec2::new(step.1, 0.0)),
                (s, at - Vec2::new(step.1, 0.0)),
                (s, at + Vec2::new(0.0, step.1)),
                (s, at - Vec2::new(0.0, step.1)),
            ];
            for (cs, cat) in candidates {
                let iou = score(cs, cat);
                if iou > best_iou + 1e-5 {
                    (best_iou, best, improved) = (iou, (cs, cat), true);
                }
            }
        }
        step = (step.0 * 0.5, step.1 * 0.5);
    }
    let cam = camera(view, mask, best.0, anchor, best.1);
    let iou = silhouette_iou(mesh, &cam, mask);
    (cam, iou)
}

/// Margin of the working frame around the garment (a fraction of its longer side).
pub(crate) const FRAME_MARGIN: f32 = 0.06;

/// The outcome of automatic scaling in given working frames.
pub(crate) struct Scaled {
    /// The template's height-to-width stretch.
    pub(crate) aspect: f32,
    /// The blendshape weights of its pose.
    pub(crate) pose: Vec<(String, f32)>,
    /// The posed and stretched template.
    pub(crate) template: Template,
    /// Per view, the working camera and its IoU.
    pub(crate) cameras: Vec<(OrthoCamera, f32)>,
    /// Per view, the working mask and the landmarks (vertex, working pixel).
    pub(crate) prepared: Vec<(GrayImage, Vec<(u32, Vec2)>)>,
}

/// Automatic scaling in the views' working frames (`work_size` pixels on
/// the longer side). The silhouette term sees only the working frame: where
/// the scaled template reaches beyond it (an artist's long T-shirt on a
/// cropped one), the frame is widened to hold it and the scaling runs again
/// in that frame.
pub(crate) fn scale_in_frames(template: &Template, views: &[&View; 2], work_size: u32, search: Search, events: &mut dyn FnMut(Event)) -> (Vec<WorkFrame>, Scaled) {
    let frames: Vec<WorkFrame> = views.iter().map(|v| WorkFrame::around(&v.mask, work_size, FRAME_MARGIN)).collect();
    let scaled = scale_template(template, views, &frames, search, events);
    let wider: Vec<WorkFrame> =
        frames.iter().zip(&scaled.cameras).map(|(f, (cam, _))| f.holding(&scaled.template.mesh, cam, FRAME_MARGIN)).collect();
    if wider == frames {
        return (frames, scaled);
    }
    let scaled = scale_template(template, views, &wider, search, events);
    (wider, scaled)
}

/// How far automatic scaling searches the template's stretch and pose.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Search {
    /// The grids, on past the stretch grid's ends, then the compass search.
    Full,
    /// The grids alone: the stretch stays within [`ASPECTS`], so that a
    /// template keeps its proportions (a skirt cannot become a sweatshirt
    /// by stretching), as the choice of a template needs.
    Grids,
}

/// How many candidates automatic scaling tries in one frame on the grids
/// and in a compass search that never moves (the progress total: the
/// search may go on past an end of the grid, and each compass move adds more).
pub(crate) fn planned_candidates(template: &Template) -> usize {
    let shapes = pose_shapes(template).count();
    let halvings = (COMPASS_START / COMPASS_END).log2() as usize + 1;
    ASPECTS.len() + shapes * POSE_WEIGHTS.len() + halvings * 2 * (shapes + 1)
}

/// A candidate of automatic scaling and its score (both views' IoU, less
/// their landmark misses).
struct Candidate {
    score: f32,
    aspect: f32,
    pose: Vec<(String, f32)>,
    template: Template,
    cameras: Vec<(OrthoCamera, f32)>,
}

/// Automatic scaling of `template` to both views in their working `frames`:
/// every stretch of [`ASPECTS`] (and on past an end of it while that end is
/// the best), the best camera per view for each, the best stretch for both;
/// then, at that stretch, each blendshape in turn at the weights of
/// [`POSE_WEIGHTS`], kept at the best weight where it raises the score;
/// then a compass search from there over the stretch and the weights kept,
/// together, its step halved from [`COMPASS_START`] to [`COMPASS_END`]
/// whenever no move raises the score.
fn scale_template(template: &Template, views: &[&View; 2], frames: &[WorkFrame], search: Search, events: &mut dyn FnMut(Event)) -> Scaled {
    let prepared: Vec<(GrayImage, Vec<(u32, Vec2)>)> = views
        .iter()
        .zip(frames)
        .zip(Panel::BOTH)
        .map(|((view, frame), panel)| {
            let ids = template.landmarks.view(panel);
            let landmarks = view.landmarks.iter().filter_map(|(label, p)| ids.get(label).map(|&v| (v, frame.to_work(*p)))).collect();
            (frame.mask(&view.mask), landmarks)
        })
        .collect();
    let mut best: Option<Candidate> = None;
    let mut tried = 0;
    // Scores a candidate and keeps it if it is the best so far.
    let mut try_candidate = |aspect: f32, pose: Vec<(String, f32)>, best: &mut Option<Candidate>| -> bool {
        let candidate = stretch(posed(template, &pose), aspect);
        let cameras: Vec<(OrthoCamera, f32)> = prepared
            .par_iter()
            .zip(Panel::BOTH)
            .map(|((mask, lm), panel)| auto_scale(&candidate.mesh, panel, mask, lm))
            .collect();
        let score = cameras.iter().map(|c| c.1).sum::<f32>();
        events(Event::Step(tried, 2.0 - score));
        tried += 1;
        let better = best.as_ref().is_none_or(|b| score > b.score);
        if better {
            *best = Some(Candidate { score, aspect, pose, template: candidate, cameras });
        }
        better
    };
    ASPECTS.iter().for_each(|&a| {
        try_candidate(a, Vec::new(), &mut best);
    });
    // Beyond the grid while the best stretch is the last one on that side.
    let beyond: &[(f32, f32)] = if search == Search::Full { &BEYOND_GRID } else { &[] };
    for &(mut edge, factor) in beyond {
        while best.as_ref().is_some_and(|b| b.aspect == edge) && (0.5..=2.0).contains(&(edge * factor)) {
            edge *= factor;
            try_candidate(edge, Vec::new(), &mut best);
        }
    }
    let aspect = best.as_ref().expect("at least one aspect").aspect;
    for shape in pose_shapes(template) {
        let pose = best.as_ref().expect("a best candidate").pose.clone();
        for &w in &POSE_WEIGHTS {
            let trial: Vec<(String, f32)> = pose.iter().cloned().chain([(shape.name.clone(), w)]).collect();
            try_candidate(aspect, trial, &mut best);
        }
    }
    // Then a compass search from there over the stretch and the weights the
    // grid kept, all at once: a stretch chosen at rest can stand in for a pose.
    let names: Vec<String> = best.as_ref().expect("a best candidate").pose.iter().map(|(n, _)| n.clone()).collect();
    let mut step = if search == Search::Full { COMPASS_START } else { 0.0 };
    while step >= COMPASS_END {
        let b = best.as_ref().expect("a best candidate");
        let (aspect, weights): (f32, Vec<f32>) = (b.aspect, names.iter().map(|n| weight_of(&b.pose, n)).collect());
        let mut moved = false;
        'moves: for k in 0..=names.len() {
            for sign in [1.0, -1.0] {
                let (mut a, mut w) = (aspect, weights.clone());
                if k == names.len() {
                    a *= 1.0 + sign * step * ASPECT_PER_STEP;
                } else {
                    w[k] = (w[k] + sign * step).clamp(0.0, 1.0);
                    if w[k] == weights[k] {
                        continue;
                    }
                }
                if try_candidate(a, names.iter().cloned().zip(w).filter(|(_, w)| *w > 0.0).collect(), &mut best) {
                    moved = true;
                    break 'moves;
                }
            }
        }
        if !moved {
            step /= 2.0;
        }
    }
    let Candidate { aspect, pose, template, cameras, .. } = best.expect("a best candidate");
    Scaled { aspect, pose, template, cameras, prepared }
}

/// Blendshape weights tried by automatic scaling, one blendshape at a time.
const POSE_WEIGHTS: [f32; 4] = [0.25, 0.5, 0.75, 1.0];
/// First step of the compass search on the stretch and pose weights. The
/// grid chooses the stretch at rest and each weight with the others fixed,
/// so a stretch of 0.8 could stand in for raised sleeves. The search moves
/// only the blendshapes the grid kept: over every one, it also found poses
/// that fit bare catalog photos' noisier masks better but distorted the
/// texture (CHANGELOG, Tried and dropped).
const COMPASS_START: f32 = 0.25;
/// Last step of the compass search.
const COMPASS_END: f32 = 1.0 / 32.0;
/// The stretch's relative change per unit of compass step.
const ASPECT_PER_STEP: f32 = 0.2;

/// The weight of blendshape `name` in `pose` (0 when left out).
fn weight_of(pose: &[(String, f32)], name: &str) -> f32 {
    pose.iter().filter(|(n, _)| n == name).map(|(_, w)| w).sum()
}

/// The blendshapes the pose search tries: those that move the surface more
/// within the image plane than in depth. The front and back silhouettes see
/// the first, but a sleeve swung toward the camera only as foreshortening,
/// which a shorter sleeve explains as well (and catalog garments lie flat).
/// Folds are not tried: a hood fallen back also explains a short hood that
/// stands, and was picked on the catalog's hoodies, whose hoods stand.
fn pose_shapes(template: &Template) -> impl Iterator<Item = &Blendshape> {
    template.blendshapes.iter().filter(|shape| !shape.fold).filter(|shape| {
        let (xy, z) = shape.offsets.iter().fold((0.0, 0.0), |(xy, z), o| (xy + o.truncate().length(), z + o.z.abs()));
        xy >= z
    })
}

/// The template posed by blendshape weights (graph nodes moved with their vertices).
fn posed(template: &Template, pose: &[(String, f32)]) -> Template {
    let mut t = template.clone();
    t.mesh = template.posed(pose).expect("the template's own blendshapes");
    t.graph.node_positions = t.graph.nodes.iter().map(|&v| t.mesh.positions[v as usize]).collect();
    t
}

/// Height-to-width stretches of the template tried by automatic scaling.
const ASPECTS: [f32; 7] = [0.8, 0.88, 0.94, 1.0, 1.06, 1.14, 1.25];
/// The ends of [`ASPECTS`] and the factor of each further stretch tried past them.
const BEYOND_GRID: [(f32, f32); 2] = [(ASPECTS[0], 1.0 / 1.12), (ASPECTS[ASPECTS.len() - 1], 1.12)];

/// The template with every height multiplied by `aspect` (graph included).
fn stretch(mut t: Template, aspect: f32) -> Template {
    t.mesh.positions.iter_mut().for_each(|p| p.y *= aspect);
    t.graph.node_positions.iter_mut().for_each(|p| p.y *= aspect);
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use cloth2tex_mesh::BuildOptions;

    #[test]
    fn the_pose_search_tries_in_plane_shapes_but_no_fold() {
        let hoodie = Template::builtin("hoodie", &BuildOptions { vertices: 1500, ..Default::default() }).unwrap();
        let tried: Vec<&str> = pose_shapes(&hoodie).map(|b| b.name.as_str()).collect();
        assert!(hoodie.blendshapes.iter().any(|b| b.fold), "the hoodie has a fold to leave out");
        assert_eq!(tried, ["sleeve_raise", "sleeve_lower"], "sleeve_forward moves in depth; hood_down is a fold");
    }
}
