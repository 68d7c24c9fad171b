//! Moving tensors between a backend and the plain-Rust kernels: one generic
//! host path that serves every CPU backend (Flex, NdArray) and the backward
//! passes of the others. Flex keeps its tensors in host memory, so they are
//! borrowed in place; other backends copy them out.

use std::borrow::Cow;

use burn::backend::tensor::{FloatTensor, IntTensor};
use burn::backend::{Backend, Flex, NdArray, TensorMetadata};
use burn::tensor::{read_sync, TensorData};
use glam::Vec3;

/// How a backend's tensors reach the CPU kernels.
pub trait HostTensors: Backend {
    /// The values of a float tensor, row-major.
    fn host_floats(t: &FloatTensor<Self>) -> Cow<'_, [f32]> {
        Cow::Owned(copy_floats::<Self>(t))
    }

    /// The values of an int tensor, row-major.
    fn host_ints(t: &IntTensor<Self>) -> Cow<'_, [i64]> {
        Cow::Owned(copy_ints::<Self>(t))
    }
}

/// A copy of a float tensor's values.
fn copy_floats<B: Backend>(t: &FloatTensor<B>) -> Vec<f32> {
    read_sync(B::float_into_data(t.clone())).expect("read float tensor").try_into_vec_as::<f32>().expect("f32 data")
}

/// A copy of an int tensor's values.
fn copy_ints<B: Backend>(t: &IntTensor<B>) -> Vec<i64> {
    read_sync(B::int_into_data(t.clone())).expect("read int tensor").try_into_vec_as::<i64>().expect("i64 data")
}

/// Flex tensors are borrowed in place when contiguous and of the expected
/// element type.
impl HostTensors for Flex {
    fn host_floats(t: &FloatTensor<Self>) -> Cow<'_, [f32]> {
        t.as_slice::<f32>().map_or_else(|| Cow::Owned(copy_floats::<Self>(t)), Cow::Borrowed)
    }

    fn host_ints(t: &IntTensor<Self>) -> Cow<'_, [i64]> {
        t.as_slice::<i64>().map_or_else(|| Cow::Owned(copy_ints::<Self>(t)), Cow::Borrowed)
    }
}

impl HostTensors for NdArray {}

/// Reads a float tensor (and its shape).
pub fn floats<B: HostTensors>(t: &FloatTensor<B>) -> (Cow<'_, [f32]>, Vec<usize>) {
    (B::host_floats(t), t.shape().to_vec())
}

/// Reads an int tensor.
pub fn ints<B: HostTensors>(t: &IntTensor<B>) -> Cow<'_, [i64]> {
    B::host_ints(t)
}

/// Reads `[F, 3]` face indices.
pub fn faces<B: HostTensors>(t: &IntTensor<B>) -> Vec<[u32; 3]> {
    ints::<B>(t).chunks_exact(3).map(|c| [c[0] as u32, c[1] as u32, c[2] as u32]).collect()
}

/// Reads `[V, 3]` vertex positions.
pub fn points<B: HostTensors>(t: &FloatTensor<B>) -> Vec<Vec3> {
    B::host_floats(t).chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect()
}

/// Writes a float tensor of `shape` on `device`.
pub fn float_tensor<B: Backend>(values: Vec<f32>, shape: &[usize], device: &B::Device) -> FloatTensor<B> {
    B::float_from_data(TensorData::new(values, shape.to_vec()), device)
}
