//! The ops on the CPU backends (Flex, NdArray): tensors read through the
//! host path, the kernels run on slices, results written back.

use burn::backend::tensor::{FloatTensor, IntTensor};
use burn::backend::{Flex, NdArray, TensorMetadata};

use super::host::{faces, float_tensor, floats, ints, points, HostTensors};
use super::{kernels, RasterBackend};

fn rasterize<B: HostTensors>(positions: FloatTensor<B>, f: IntTensor<B>, h: usize, w: usize) -> (IntTensor<B>, FloatTensor<B>) {
    let device = positions.device();
    let (face, bary) = kernels::raster_hard_bary(&points::<B>(&positions), &faces::<B>(&f), h, w);
    (B::int_from_data(burn::tensor::TensorData::new(face, [h, w]), &device), float_tensor::<B>(bary, &[h, w, 3], &device))
}

fn interpolate<B: HostTensors>(attr: FloatTensor<B>, bary: FloatTensor<B>, af: IntTensor<B>, ids: IntTensor<B>) -> FloatTensor<B> {
    let device = attr.device();
    let shape = ids.shape().to_vec();
    let (a, ashape) = floats::<B>(&attr);
    let c = ashape[1];
    let out = kernels::interpolate_forward(&a, c, &faces::<B>(&af), &ints::<B>(&ids), &floats::<B>(&bary).0);
    float_tensor::<B>(out, &[shape[0], shape[1], c], &device)
}

fn texture<B: HostTensors>(tex: FloatTensor<B>, uv: FloatTensor<B>) -> FloatTensor<B> {
    let device = tex.device();
    let (t, ts) = floats::<B>(&tex);
    let (u, mut us) = floats::<B>(&uv);
    let out = kernels::texture_forward(&t, ts[1], ts[0], ts[2], &u);
    *us.last_mut().expect("uv has a last axis") = ts[2];
    float_tensor::<B>(out, &us, &device)
}

fn soft_silhouette<B: HostTensors>(positions: FloatTensor<B>, f: IntTensor<B>, h: usize, w: usize, sigma: f32) -> FloatTensor<B> {
    let device = positions.device();
    let out = kernels::soft_silhouette_forward(&points::<B>(&positions), &faces::<B>(&f), h, w, sigma);
    float_tensor::<B>(out, &[h, w], &device)
}

macro_rules! cpu_backend {
    ($backend:ty) => {
        impl RasterBackend for $backend {
            fn rasterize(p: FloatTensor<Self>, f: IntTensor<Self>, h: usize, w: usize) -> (IntTensor<Self>, FloatTensor<Self>) {
                rasterize::<Self>(p, f, h, w)
            }
            fn interpolate(a: FloatTensor<Self>, b: FloatTensor<Self>, af: IntTensor<Self>, ids: IntTensor<Self>) -> FloatTensor<Self> {
                interpolate::<Self>(a, b, af, ids)
            }
            fn texture(t: FloatTensor<Self>, uv: FloatTensor<Self>) -> FloatTensor<Self> {
                texture::<Self>(t, uv)
            }
            fn soft_silhouette(p: FloatTensor<Self>, f: IntTensor<Self>, h: usize, w: usize, s: f32) -> FloatTensor<Self> {
                soft_silhouette::<Self>(p, f, h, w, s)
            }
        }
    };
}

cpu_backend!(Flex);
cpu_backend!(NdArray);
