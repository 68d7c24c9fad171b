//! Rasterisation on plain slices, for code that does without burn tensors:
//! the hard raster with its barycentrics, forward interpolation and the
//! bilinear lookup (automatic scaling, texture baking, IoU), and the soft
//! silhouette with its backward pass (silhouette matching, which computes
//! its own gradients). The same kernels the differentiable ops run on the
//! CPU, so what these give is what the ops give.
//!
//! Positions are `(x, y, depth)` per vertex in pixel units (as a camera's
//! `project` gives them), pixel centres at half-integers, smaller depth
//! nearer; faces index the positions; face id [`BACKGROUND`] marks a pixel
//! that no face covers.

pub use crate::ops::kernels::{
    interpolate_forward, raster_coverage, raster_hard, raster_hard_bary, soft_silhouette_backward, soft_silhouette_forward, Bilinear, BACKGROUND,
};
