//! Silhouette matching: the deformation graph's rotations and translations
//! optimised with Adam against silhouette IoU, landmarks, ARAP and normal
//! consistency on both views at once (the paper's weights, cosine decay).

use burn::tensor::{Device, Int, Tensor, TensorData};
use cloth2tex_raster::{soft_silhouette, OrthoCamera, Projection};
use glam::{Vec2, Vec3};
use image::GrayImage;

use crate::adam::Adam;
use crate::config::{Optimizer, Weights};
use crate::deform::{index_tensor, matrix, Deformer};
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

/// Landmark vertex indices and their target pixels `[L, 2]`.
type LandmarkTensors = (Tensor<1, Int>, Tensor<2>);

/// The optimisation's outcome.
pub struct Fitted {
    /// Deformed vertex positions of the best step.
    pub positions: Vec<Vec3>,
    /// Total loss per step.
    pub losses: Vec<f32>,
    /// Step with the lowest loss.
    pub best_step: usize,
}

fn values<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.into_data().try_into_vec_as::<f32>().expect("f32")
}

/// The sharpness (pixels squared) from which the silhouette term is
/// computed at half the working resolution.
const HALF_FROM_SIGMA: f32 = 4.0;

/// `mask` at half its resolution (the mean of each 2 x 2 block), or `None`
/// when a side is odd.
fn half_mask(mask: &Tensor<2>) -> Option<Tensor<2>> {
    let [h, w] = mask.dims();
    (h % 2 == 0 && w % 2 == 0).then(|| mask.clone().reshape([h / 2, 2, w / 2, 2]).mean_dim(3).mean_dim(1).reshape([h / 2, w / 2]))
}

/// Soft IoU loss 1 - sum(A M) / sum(A + M - A M).
fn iou_loss(a: Tensor<2>, m: Tensor<2>) -> Tensor<1> {
    let inter = (a.clone() * m.clone()).sum();
    let union = (a.clone() + m.clone() - a * m).sum();
    -(inter / (union + 1e-6)) + 1.0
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

/// Sum of squared distances (pixels) of projected vertices `[V, 3]` beyond the `w` x `h` image.
fn outside_frame(pix: Tensor<2>, w: u32, h: u32, device: &Device) -> Tensor<1> {
    let nv = pix.dims()[0];
    let xy = pix.slice([0..nv, 0..2]);
    let size = Tensor::<1>::from_floats([w as f32, h as f32], device).reshape([1, 2]);
    let beyond = xy.clone().neg().clamp_min(0.0) + (xy - size).clamp_min(0.0);
    beyond.powf_scalar(2.0).sum()
}

/// Runs `steps` Adam steps with the soft-silhouette sharpness annealed from
/// `sigma.0` to `sigma.1`; `progress(step, loss)` after each.
#[allow(clippy::too_many_arguments)]
pub fn fit(
    deformer: &Deformer,
    faces: &Tensor<2, Int>,
    extent: f32,
    views: &[ViewTarget],
    weights: &Weights,
    steps: usize,
    optimizer: Optimizer,
    sigma: (f32, f32),
    device: &Device,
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
    let masks: Vec<Tensor<2>> = views
        .iter()
        .map(|v| {
            let m: Vec<f32> = v.mask.as_raw().iter().map(|&x| if x > 127 { 1.0 } else { 0.0 }).collect();
            Tensor::from_data(TensorData::new(m, [v.mask.height() as usize, v.mask.width() as usize]), device)
        })
        .collect();
    let halves: Vec<Option<Tensor<2>>> = masks.iter().map(half_mask).collect();
    // Projected pixels to half-resolution pixels (depth kept).
    let to_half = Tensor::<1>::from_floats([0.5, 0.5, 1.0], device).reshape([1, 3]);
    let landmark_data: Vec<Option<LandmarkTensors>> = views
        .iter()
        .map(|v| {
            (!v.landmarks.is_empty()).then(|| {
                let idx = index_tensor(v.landmarks.iter().map(|(i, _)| *i as i64).collect(), device);
                let tgt = matrix(v.landmarks.iter().flat_map(|(_, p)| [p.x, p.y]).collect(), v.landmarks.len(), 2, device);
                (idx, tgt)
            })
        })
        .collect();
    let (mut best, mut best_step, mut losses) = ((f32::INFINITY, params.clone()), 0, Vec::with_capacity(steps));
    for step in 0..steps {
        let decay = 0.5 * (1.0 + (std::f32::consts::PI * step as f32 / steps.max(1) as f32).cos());
        let w_arap = weights.arap_end + (weights.arap - weights.arap_end) * decay;
        let w_norm = weights.normal_end + (weights.normal - weights.normal_end) * decay;
        // Coarse to fine: a wide silhouette first reaches mask pixels far from the template.
        let sigma = sigma.1 + (sigma.0 - sigma.1) * decay;
        let p = Tensor::<2>::from_data(TensorData::new(params.clone(), [2 * n, 3]), device).require_grad();
        let omega = p.clone().slice([0..n, 0..3]);
        let trans = p.clone().slice([n..2 * n, 0..3]);
        let verts = deformer.deform(omega.clone(), trans.clone());
        let mut loss = (deformer.arap(omega, trans) / (extent * extent)) * w_arap
            + deformer.normal_consistency(verts.clone()) * w_norm;
        for (((v, mask), half), lm) in views.iter().zip(&masks).zip(&halves).zip(&landmark_data) {
            let pix = v.camera.project_tensor(verts.clone());
            let (w, h) = v.camera.size();
            let iou = match half {
                // A wide silhouette at half the resolution, with a quarter
                // of the sigma (the same blur), has each face visit a
                // quarter of the pixels: catalog IoU unchanged (docs/method.md).
                Some(half) if sigma >= HALF_FROM_SIGMA => {
                    let sil = soft_silhouette(pix.clone() * to_half.clone(), faces.clone(), h as usize / 2, w as usize / 2, sigma / 4.0);
                    iou_loss(sil, half.clone())
                }
                _ => iou_loss(soft_silhouette(pix.clone(), faces.clone(), h as usize, w as usize, sigma), mask.clone()),
            };
            loss = loss + iou * weights.silhouette;
            loss = loss + outside_frame(pix.clone(), w, h, device) * OUTSIDE_WEIGHT;
            if let Some((idx, tgt)) = lm {
                let m = idx.dims()[0];
                // Distances in pixels of a 512-pixel image, as the paper's weight assumes.
                let to512 = 512.0 / w.max(h) as f32;
                let xy = pix.select(0, idx.clone()).slice([0..m, 0..2]);
                loss = loss + ((xy - tgt.clone()) * to512).powf_scalar(2.0).sum_dim(1).mean() * weights.landmarks;
            }
        }
        let value = values(loss.clone())[0];
        losses.push(value);
        if !value.is_finite() {
            break;
        }
        if value < best.0 {
            best = (value, params.clone());
            best_step = step;
        }
        let grads = loss.backward();
        let g = values(p.grad(&grads).expect("parameters have a gradient"));
        // The step size decays with the same cosine: late steps refine
        // instead of random-walking the nodes the silhouette does not see.
        let scaled: Vec<f32> = lr.iter().map(|l| l * (LR_END + (1.0 - LR_END) * decay)).collect();
        adam.step(&mut params, &g, &scaled);
        progress(step, value);
    }
    let p = Tensor::<2>::from_data(TensorData::new(best.1, [2 * n, 3]), device);
    let verts = deformer.deform(p.clone().slice([0..n, 0..3]), p.slice([n..2 * n, 0..3]));
    let positions = values(verts).chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect();
    Fitted { positions, losses, best_step }
}
