//! Backward passes: the ops under `Autodiff`. Gradients are computed by the
//! CPU kernels on whatever backend the forward ran on (read back to host).

use burn::backend::autodiff::checkpoint::{base::Checkpointer, strategy::CheckpointStrategy};
use burn::backend::autodiff::grads::Gradients;
use burn::backend::autodiff::ops::{Backward, Ops, OpsKind};
use burn::backend::autodiff::Autodiff;
use burn::backend::tensor::{FloatTensor, IntTensor};
use burn::backend::{Backend, TensorMetadata};

use super::host::{faces, float_tensor, floats, ints, points, HostTensors};
use super::{kernels, RasterBackend};

/// Registers `grad` for `node` when that parent is tracked.
fn give<B: Backend>(grads: &mut Gradients, node: Option<&burn::backend::autodiff::NodeId>, grad: impl FnOnce() -> FloatTensor<B>) {
    if let Some(id) = node {
        grads.register::<B>(*id, grad());
    }
}

#[derive(Debug)]
struct BaryBackward;

impl<B: HostTensors> Backward<B, 1> for BaryBackward {
    type State = (FloatTensor<B>, IntTensor<B>, IntTensor<B>);

    fn backward(self, ops: Ops<Self::State, 1>, grads: &mut Gradients, _: &mut Checkpointer) {
        let [node] = ops.parents;
        let grad = grads.consume::<B>(&ops.node);
        let (pos, f, ids) = ops.state;
        give::<B>(grads, node.as_ref().map(|n| &n.id), || {
            let (device, vshape, w) = (pos.device(), pos.shape().to_vec(), ids.shape()[1]);
            let g = kernels::bary_backward(&points::<B>(&pos), &faces::<B>(&f), &ints::<B>(&ids), w, &floats::<B>(&grad).0);
            float_tensor::<B>(g, &vshape, &device)
        });
    }
}

#[derive(Debug)]
struct InterpolateBackward;

impl<B: HostTensors> Backward<B, 2> for InterpolateBackward {
    type State = (FloatTensor<B>, FloatTensor<B>, IntTensor<B>, IntTensor<B>);

    fn backward(self, ops: Ops<Self::State, 2>, grads: &mut Gradients, _: &mut Checkpointer) {
        let [node_attr, node_bary] = ops.parents;
        let grad = grads.consume::<B>(&ops.node);
        let (attr, bary, af, ids) = ops.state;
        let device = attr.device();
        let (bshape, (a, ashape)) = (bary.shape().to_vec(), floats::<B>(&attr));
        let (ga, gb) = kernels::interpolate_backward(
            &a,
            ashape[1],
            &faces::<B>(&af),
            &ints::<B>(&ids),
            &floats::<B>(&bary).0,
            &floats::<B>(&grad).0,
            node_attr.is_some(),
        );
        give::<B>(grads, node_attr.as_ref().map(|n| &n.id), || float_tensor::<B>(ga, &ashape, &device));
        give::<B>(grads, node_bary.as_ref().map(|n| &n.id), || float_tensor::<B>(gb, &bshape, &device));
    }
}

#[derive(Debug)]
struct TextureBackward;

impl<B: HostTensors> Backward<B, 2> for TextureBackward {
    type State = (FloatTensor<B>, FloatTensor<B>);

    fn backward(self, ops: Ops<Self::State, 2>, grads: &mut Gradients, _: &mut Checkpointer) {
        let [node_tex, node_uv] = ops.parents;
        let grad = grads.consume::<B>(&ops.node);
        let (tex, uv) = ops.state;
        let device = tex.device();
        let ((t, ts), (u, us)) = (floats::<B>(&tex), floats::<B>(&uv));
        let (gt, gu) = kernels::texture_backward(&t, ts[1], ts[0], ts[2], &u, &floats::<B>(&grad).0);
        give::<B>(grads, node_tex.as_ref().map(|n| &n.id), || float_tensor::<B>(gt, &ts, &device));
        give::<B>(grads, node_uv.as_ref().map(|n| &n.id), || float_tensor::<B>(gu, &us, &device));
    }
}

#[derive(Debug)]
struct SilhouetteBackward;

impl<B: HostTensors> Backward<B, 1> for SilhouetteBackward {
    /// Positions, faces, height, width, sigma and the forward output.
    type State = (FloatTensor<B>, IntTensor<B>, usize, usize, f32, FloatTensor<B>);

    fn backward(self, ops: Ops<Self::State, 1>, grads: &mut Gradients, _: &mut Checkpointer) {
        let [node] = ops.parents;
        let grad = grads.consume::<B>(&ops.node);
        let (pos, f, h, w, sigma, alpha) = ops.state;
        give::<B>(grads, node.as_ref().map(|n| &n.id), || {
            let (device, vshape) = (pos.device(), pos.shape().to_vec());
            let g = kernels::soft_silhouette_backward(
                &points::<B>(&pos),
                &faces::<B>(&f),
                h,
                w,
                sigma,
                &floats::<B>(&alpha).0,
                &floats::<B>(&grad).0,
            );
            float_tensor::<B>(g, &vshape, &device)
        });
    }
}

impl<B: RasterBackend + HostTensors, C: CheckpointStrategy> RasterBackend for Autodiff<B, C> {
    fn rasterize(p: FloatTensor<Self>, f: IntTensor<Self>, h: usize, w: usize) -> (IntTensor<Self>, FloatTensor<Self>) {
        match BaryBackward.prepare::<C>([p.node()]).compute_bound().stateful() {
            OpsKind::Tracked(prep) => {
                let pos = p.primitive().clone();
                let (ids, bary) = <B as RasterBackend>::rasterize(pos.clone(), f.clone(), h, w);
                (ids.clone(), prep.finish((pos, f, ids), bary))
            }
            OpsKind::UnTracked(prep) => {
                let (ids, bary) = <B as RasterBackend>::rasterize(p.into_primitive(), f, h, w);
                (ids, prep.finish(bary))
            }
        }
    }

    fn interpolate(a: FloatTensor<Self>, b: FloatTensor<Self>, af: IntTensor<Self>, ids: IntTensor<Self>) -> FloatTensor<Self> {
        match InterpolateBackward.prepare::<C>([a.node(), b.node()]).compute_bound().stateful() {
            OpsKind::Tracked(prep) => {
                let (attr, bary) = (a.primitive().clone(), b.primitive().clone());
                let out = <B as RasterBackend>::interpolate(attr.clone(), bary.clone(), af.clone(), ids.clone());
                prep.finish((attr, bary, af, ids), out)
            }
            OpsKind::UnTracked(prep) => {
                prep.finish(<B as RasterBackend>::interpolate(a.into_primitive(), b.into_primitive(), af, ids))
            }
        }
    }

    fn texture(t: FloatTensor<Self>, uv: FloatTensor<Self>) -> FloatTensor<Self> {
        match TextureBackward.prepare::<C>([t.node(), uv.node()]).compute_bound().stateful() {
            OpsKind::Tracked(prep) => {
                let (tex, uv) = (t.primitive().clone(), uv.primitive().clone());
                let out = <B as RasterBackend>::texture(tex.clone(), uv.clone());
                prep.finish((tex, uv), out)
            }
            OpsKind::UnTracked(prep) => prep.finish(<B as RasterBackend>::texture(t.into_primitive(), uv.into_primitive())),
        }
    }

    fn soft_silhouette(p: FloatTensor<Self>, f: IntTensor<Self>, h: usize, w: usize, sigma: f32) -> FloatTensor<Self> {
        match SilhouetteBackward.prepare::<C>([p.node()]).compute_bound().stateful() {
            OpsKind::Tracked(prep) => {
                let pos = p.primitive().clone();
                let out = <B as RasterBackend>::soft_silhouette(pos.clone(), f.clone(), h, w, sigma);
                prep.finish((pos, f, h, w, sigma, out.clone()), out)
            }
            OpsKind::UnTracked(prep) => prep.finish(<B as RasterBackend>::soft_silhouette(p.into_primitive(), f, h, w, sigma)),
        }
    }
}
