//! Moving tensors between a CPU backend and the plain-Rust kernels: one
//! generic host path that serves every CPU backend (Flex, NdArray).

use burn::backend::tensor::{FloatTensor, IntTensor};
use burn::backend::{Backend, TensorMetadata};
use burn::tensor::{read_sync, TensorData};
use glam::Vec3;

/// Reads a float tensor into a vector (and its shape).
pub fn floats<B: Backend>(t: FloatTensor<B>) -> (Vec<f32>, Vec<usize>) {
    let shape = t.shape().to_vec();
    let data = read_sync(B::float_into_data(t)).expect("read float tensor");
    (data.try_into_vec_as::<f32>().expect("f32 data"), shape)
}

/// Reads an int tensor into a vector.
pub fn ints<B: Backend>(t: IntTensor<B>) -> Vec<i64> {
    let data = read_sync(B::int_into_data(t)).expect("read int tensor");
    data.try_into_vec_as::<i64>().expect("i64 data")
}

/// Reads `[F, 3]` face indices.
pub fn faces<B: Backend>(t: IntTensor<B>) -> Vec<[u32; 3]> {
    ints::<B>(t).chunks_exact(3).map(|c| [c[0] as u32, c[1] as u32, c[2] as u32]).collect()
}

/// Reads `[V, 3]` vertex positions.
pub fn points<B: Backend>(t: FloatTensor<B>) -> Vec<Vec3> {
    floats::<B>(t).0.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect()
}

/// Writes a float tensor of `shape` on `device`.
pub fn float_tensor<B: Backend>(values: Vec<f32>, shape: &[usize], device: &B::Device) -> FloatTensor<B> {
    B::float_from_data(TensorData::new(values, shape.to_vec()), device)
}
