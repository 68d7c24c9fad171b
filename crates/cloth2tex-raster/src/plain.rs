//! Non-differentiable rasterisation on plain slices, for the stages outside
//! the optimisation (automatic scaling, texture baking, IoU): the hard
//! raster with its barycentrics, forward interpolation and the bilinear
//! lookup. The same kernels the differentiable ops run on the CPU, so what
//! these give is what the ops' forward passes give.
//!
//! Positions are `(x, y, depth)` per vertex in pixel units (as a camera's
//! `project` gives them), pixel centres at half-integers, smaller depth
//! nearer; faces index the positions; face id [`BACKGROUND`] marks a pixel
//! that no face covers.

pub use crate::ops::kernels::{interpolate_forward, raster_hard, raster_hard_bary, Bilinear, BACKGROUND};
