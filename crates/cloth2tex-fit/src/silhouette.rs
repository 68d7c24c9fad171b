//! Silhouette matching: the deformation graph's rotations and translations
//! optimised with Adam against silhouette IoU, landmarks, ARAP and normal
//! consistency on both views at once (the paper's weights, cosine decay).

use cloth2tex_raster::plain::{soft_silhouette_backward, soft_silhouette_forward};
use cloth2tex_raster::{OrthoCamera, Projection};
use glam::{Vec2, Vec3};
use image::GrayImage;

use crate::adam::Adam;
use crate::config::{Optimizer, Weights};
use crate::deform::{Deformer, Pose, PoseGradient};
use crate::regions::regions;

/// What one view contributes to the loss.
pub struct ViewTarget {
    /// Camera at working resolution.
    pub camera: OrthoCamera,
    /// Garment mask at working resolution.
    pub mask: GrayImage,
    /// Landmark vertices and their target pixels (working resolution).
    pub landmarks: Vec<(u32, Vec2)>,
}

/// The optimisation's outcome.
pub struct Fitted {
    /// Deformed vertex positions of the best step.
    pub positions: Vec<Vec3>,
    /// Total loss per step.
    pub losses: Vec<f32>,
    /// Step with the lowest loss.
    pub best_step: usize,
}

/// The sharpness (pixels squared) from which the silhouette term is
/// computed at half the working resolution with a quarter of the sigma
/// (the same blur), and from which at a quarter of it with a sixteenth:
/// wide blurs need no fine pixels (docs/method.md).
const COARSER_FROM_SIGMA: [f32; 2] = [1.0, 6.0];

/// A view's mask as 0 / 1 per pixel, and the coarser levels of
/// [`COARSER_FROM_SIGMA`]: each the mean of 2 x 2 blocks of the one
/// before (an odd side gains a half-empty last block).
pub(crate) struct Masks {
    /// Per level, the mask and its width and height.
    levels: Vec<(Vec<f32>, (usize, usize))>,
}

impl Masks {
    /// The levels of `mask` (garment > 127).
    pub(crate) fn new(mask: &GrayImage) -> Self {
        let full: Vec<f32> = mask.as_raw().iter().map(|&x| if x > 127 { 1.0 } else { 0.0 }).collect();
        let mut levels = vec![(full, (mask.width() as usize, mask.height() as usize))];
        for _ in COARSER_FROM_SIGMA {
            let (fine, (w, h)) = levels.last().expect("the full level");
            let at = |x: usize, y: usize| if x < *w && y < *h { fine[y * w + x] } else { 0.0 };
            let (cw, ch) = (w.div_ceil(2), h.div_ceil(2));
            let coarse = (0..ch)
                .flat_map(|y| (0..cw).map(move |x| (y, x)))
                .map(|(y, x)| 0.25 * (at(2 * x, 2 * y) + at(2 * x + 1, 2 * y) + at(2 * x, 2 * y + 1) + at(2 * x + 1, 2 * y + 1)))
                .collect();
            levels.push((coarse, (cw, ch)));
        }
        Masks { levels }
    }

    /// The level for `sigma`: how many times the resolution is halved.
    fn level(sigma: f32) -> usize {
        COARSER_FROM_SIGMA.iter().filter(|&&from| sigma >= from).count()
    }
}

/// Soft IoU loss `1 - sum(A M) / sum(A + M - A M)` of the coverage `a`
/// and the mask `m`, and its gradient with respect to `a` times `scale`.
fn iou_loss(a: &[f32], m: &[f32], scale: f32) -> (f32, Vec<f32>) {
    let (inter, union) = a.iter().zip(m).fold((0f64, 0f64), |(i, u), (&a, &m)| (i + (a * m) as f64, u + (a + m - a * m) as f64));
    let union = union + 1e-6;
    let grad = m.iter().map(|&m| (-(m as f64 * union - inter * (1.0 - m as f64)) / (union * union)) as f32 * scale).collect();
    ((1.0 - inter / union) as f32, grad)
}

/// First learning rate (radians for rotations; times the garment's extent
/// for translations) of each optimiser (for `Uniform`, that of the node
/// with the largest gradient).
fn first_lr(optimizer: Optimizer) -> f32 {
    match optimizer {
        Optimizer::Adam => 0.002,
        Optimizer::Uniform | Optimizer::Regional => 0.005,
    }
}

/// Regions of the graph of the `Regional` optimiser.
pub const REGIONS: usize = 8;

/// Parameter groups sharing a step scale: the rotations and the
/// translations of each of `k` graph regions (parameters of node `i`:
/// rotation at `3i..3i+3`, translation at `3(n+i)..3(n+i)+3`).
fn groups(deformer: &Deformer, k: usize) -> Vec<Vec<usize>> {
    let n = deformer.node_count;
    regions(&deformer.neighbours, k)
        .into_iter()
        .flat_map(|r| [0, n].map(|base| r.iter().flat_map(|&i| (0..3).map(move |c| 3 * (base + i) + c)).collect()))
        .collect()
}

/// Final learning rate as a fraction of the first.
const LR_END: f32 = 0.1;

/// Weight of the penalty on vertices projected outside the working image,
/// where the silhouette term cannot see (and so cannot pull back) them.
const OUTSIDE_WEIGHT: f32 = 0.01;

/// Sum of squared distances (pixels) of projected vertices beyond the `w`
/// x `h` image, times `scale`; its gradient is added to `dpix`.
fn outside_frame(pix: &[Vec3], (w, h): (u32, u32), scale: f32, dpix: &mut [Vec3]) -> f32 {
    let size = Vec2::new(w as f32, h as f32);
    let mut sum = 0.0;
    for (p, d) in pix.iter().zip(dpix) {
        let xy = p.truncate();
        let beyond = (-xy).max(Vec2::ZERO) + (xy - size).max(Vec2::ZERO);
        let sign = Vec2::select(xy.cmplt(Vec2::ZERO), Vec2::NEG_ONE, Vec2::ONE);
        sum += beyond.length_squared();
        *d += (2.0 * scale * beyond * sign).extend(0.0);
    }
    sum * scale
}

/// Mean squared distance of the landmark vertices' projections to their
/// targets, in pixels of a 512-pixel image (as the paper's weight assumes),
/// times `scale`; its gradient is added to `dpix`.
fn landmark_distance(pix: &[Vec3], landmarks: &[(u32, Vec2)], (w, h): (u32, u32), scale: f32, dpix: &mut [Vec3]) -> f32 {
    let to512 = 512.0 / w.max(h) as f32;
    let s = scale * to512 * to512 / landmarks.len().max(1) as f32;
    let mut sum = 0.0;
    for &(v, target) in landmarks {
        let e = pix[v as usize].truncate() - target;
        sum += e.length_squared();
        dpix[v as usize] += (2.0 * s * e).extend(0.0);
    }
    sum * s
}

/// One view's silhouette, frame and landmark terms at the deformed `verts`
/// for the sharpness `sigma`; their gradient is added to `dverts`.
fn view_energy(view: &ViewTarget, masks: &Masks, faces: &[[u32; 3]], verts: &[Vec3], sigma: f32, weights: &Weights, dverts: &mut [Vec3]) -> f32 {
    let camera = &view.camera;
    let size = camera.size();
    let pix: Vec<Vec3> = verts.iter().map(|&p| camera.project(p)).collect();
    // Wide blurs at a coarser resolution, with the sigma scaled alike (the
    // same blur): each face visits a quarter of the pixels per level.
    let level = Masks::level(sigma);
    let (mask, (w, h)) = &masks.levels[level];
    let (w, h) = (*w, *h);
    let to_pix = 0.5f32.powi(level as i32);
    let s = sigma * to_pix * to_pix;
    let scaled: Vec<Vec3>;
    let pts = if level == 0 {
        &pix[..]
    } else {
        scaled = pix.iter().map(|p| Vec3::new(to_pix * p.x, to_pix * p.y, p.z)).collect();
        &scaled[..]
    };
    let alpha = soft_silhouette_forward(pts, faces, h, w, s);
    let (iou, dalpha) = iou_loss(&alpha, mask, weights.silhouette);
    let dsil = soft_silhouette_backward(pts, faces, h, w, s, &alpha, &dalpha);
    let mut dpix: Vec<Vec3> = dsil.chunks_exact(3).map(|g| Vec3::from_slice(g) * to_pix).collect();
    let mut loss = iou * weights.silhouette;
    loss += outside_frame(&pix, size, OUTSIDE_WEIGHT, &mut dpix);
    loss += landmark_distance(&pix, &view.landmarks, size, weights.landmarks, &mut dpix);
    // The camera is affine with a diagonal matrix: its entries are the
    // projection of (1, 1, 1) less that of the origin.
    let jacobian = camera.project(Vec3::ONE) - camera.project(Vec3::ZERO);
    for (d, p) in dverts.iter_mut().zip(dpix) {
        *d += p * jacobian;
    }
    loss
}

/// The total energy of silhouette matching at `params` (see [`Pose::new`])
/// and its gradient, for the step's `sigma` and ARAP and normal-consistency
/// weights.
#[allow(clippy::too_many_arguments)]
pub(crate) fn energy(
    deformer: &Deformer,
    faces: &[[u32; 3]],
    views: &[(&ViewTarget, Masks)],
    params: &[f32],
    sigma: f32,
    (w_arap, w_norm): (f32, f32),
    weights: &Weights,
) -> (f32, Vec<f32>) {
    let pose = Pose::new(params);
    let verts = deformer.deform(&pose);
    let mut grad = PoseGradient::zeros(deformer.node_count);
    let mut dverts = vec![Vec3::ZERO; verts.len()];
    let mut loss = deformer.arap(&pose, w_arap, &mut grad) + deformer.normal_consistency(&verts, w_norm, &mut dverts);
    for (view, masks) in views {
        loss += view_energy(view, masks, faces, &verts, sigma, weights, &mut dverts);
    }
    deformer.deform_backward(&dverts, &mut grad);
    (loss, grad.flat(&pose))
}

/// Runs `steps` Adam steps with the soft-silhouette sharpness annealed from
/// `sigma.0` to `sigma.1`; `progress(step, loss)` after each.
#[allow(clippy::too_many_arguments)]
pub fn fit(
    deformer: &Deformer,
    faces: &[[u32; 3]],
    extent: f32,
    views: &[ViewTarget],
    weights: &Weights,
    steps: usize,
    optimizer: Optimizer,
    sigma: (f32, f32),
    progress: &mut dyn FnMut(usize, f32),
) -> Fitted {
    let n = deformer.node_count;
    let mut params = vec![0f32; n * 6];
    // Plain Adam gives interior nodes, whose gradients are tiny, full-size
    // steps that make the surface wobble inside the silhouette and smear
    // the texture; one step scale per group (the group's largest gradient)
    // removes the wobble. One group for the whole graph (`Uniform`) is slow
    // to pull sleeves and hoods out to the mask; one per region of the graph
    // (`Regional`) lets each region move at its own pace (README, Benchmarks).
    let mut adam = match optimizer {
        Optimizer::Adam => Adam::new(n * 6),
        Optimizer::Uniform => Adam::uniform(n * 6, groups(deformer, 1)),
        Optimizer::Regional => Adam::uniform(n * 6, groups(deformer, REGIONS)),
    };
    let lr0 = first_lr(optimizer);
    let lr: Vec<f32> = (0..n * 6).map(|i| if i < n * 3 { lr0 } else { lr0 * extent }).collect();
    let views: Vec<(&ViewTarget, Masks)> = views.iter().map(|v| (v, Masks::new(&v.mask))).collect();
    let (mut best, mut best_step, mut losses) = ((f32::INFINITY, params.clone()), 0, Vec::with_capacity(steps));
    for step in 0..steps {
        let decay = 0.5 * (1.0 + (std::f32::consts::PI * step as f32 / steps.max(1) as f32).cos());
        let w_arap = weights.arap_end + (weights.arap - weights.arap_end) * decay;
        let w_norm = weights.normal_end + (weights.normal - weights.normal_end) * decay;
        // Coarse to fine: a wide silhouette first reaches mask pixels far from the template.
        let sigma = sigma.1 + (sigma.0 - sigma.1) * decay;
        let (value, g) = energy(deformer, faces, &views, &params, sigma, (w_arap / (extent * extent), w_norm), weights);
        losses.push(value);
        if !value.is_finite() {
            break;
        }
        if value < best.0 {
            best = (value, params.clone());
            best_step = step;
        }
        // The step size decays with the same cosine: late steps refine
        // instead of random-walking the nodes the silhouette does not see.
        let scaled: Vec<f32> = lr.iter().map(|l| l * (LR_END + (1.0 - LR_END) * decay)).collect();
        adam.step(&mut params, &g, &scaled);
        progress(step, value);
    }
    Fitted { positions: deformer.deform(&Pose::new(&best.1)), losses, best_step }
}
