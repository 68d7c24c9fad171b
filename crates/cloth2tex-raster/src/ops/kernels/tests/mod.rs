//! Tests of the kernels beside them: their shortcuts, channel instances and
//! tables against plain references.

mod channels;
mod saturation;
mod shortcuts;
mod sigmoid;
