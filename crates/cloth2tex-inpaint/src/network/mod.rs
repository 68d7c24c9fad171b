//! The Pix2PixHD inpainting network: generator, multiscale discriminator,
//! the tensors they take, and the trained model's file format.

pub mod discriminator;
pub mod features;
pub mod generator;
pub mod model;
