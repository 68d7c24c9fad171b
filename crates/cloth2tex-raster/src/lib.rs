//! Rasterisation for cloth2tex: the camera convention shared by every
//! stage; differentiable primitives as burn custom ops (`rasterize`,
//! `interpolate`, `texture`, `soft_silhouette`) with their own backward
//! passes; their non-differentiable versions on slices ([`plain`]); a plain
//! antialiased renderer for previews and catalog-style images; and small 2D
//! drawing helpers.

pub mod api;
pub mod camera;
mod check;
pub mod draw;
pub mod ops;
pub mod plain;
pub mod render;
pub mod studio;
pub mod uv;

pub use api::{faces_tensor, interpolate, rasterize, soft_silhouette, texture, Raster};
pub use camera::{OrthoCamera, PerspectiveCamera, Projection};
pub use render::{render, Material, RenderOptions, Shading};
pub use studio::{Light, StudioLights};
pub use uv::UvRaster;
