//! Rasterisation for cloth2tex: the camera convention shared by every
//! stage, a plain (non-differentiable) antialiased renderer for previews
//! and catalog-style images, and small 2D drawing helpers.

pub mod camera;
pub mod draw;
pub mod render;

pub use camera::OrthoCamera;
pub use render::{render, Material, RenderOptions};
