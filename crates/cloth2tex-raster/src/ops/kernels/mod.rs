//! The CPU kernels behind the differentiable ops: plain Rust on slices,
//! shared by every CPU backend (one host path for Flex and NdArray), one
//! file per op.
//!
//! Vertex positions are in pixel units after the camera transform:
//! `(x, y, depth)` per vertex, pixel centres at half-integers, smaller depth
//! nearer. Faces index vertices. Background pixels have face id -1.

mod interpolate;
mod parallel;
mod raster;
mod soft_silhouette;
mod texture;

pub use interpolate::{interpolate_backward, interpolate_forward};
pub use raster::{bary_backward, centre_span, raster_coverage, raster_hard, raster_hard_bary, BACKGROUND};
pub use soft_silhouette::{soft_silhouette_backward, soft_silhouette_forward};
// The soft silhouette's cut-off, shared with the GPU kernel.
#[cfg(feature = "wgpu")]
pub use soft_silhouette::soft_cutoff;
pub use texture::{texture_backward, texture_forward, Bilinear};

/// The exact silhouette, the reference of the GPU kernel's tests.
#[cfg(test)]
pub use soft_silhouette::soft_silhouette_exact;

#[cfg(test)]
mod tests;
