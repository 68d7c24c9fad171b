//! The ops' inputs checked where they enter: a wrong shape or an index out
//! of range panics with a message that names the op, the argument, what it
//! must be and what it is (the kernels would misread it silently).

use burn::tensor::{Int, Tensor};

/// `positions` `[V, 3]`, `faces` `[F, 3]` indexing them, a non-empty image.
pub(crate) fn mesh(op: &str, positions: &Tensor<2>, faces: &Tensor<2, Int>, height: usize, width: usize) {
    let p = positions.dims();
    assert!(p[1] == 3, "{op}: `positions` must be [V, 3] (pixel x, pixel y, depth), got {p:?}");
    indices(op, "faces", faces, p[0], "`positions`");
    assert!(height > 0 && width > 0, "{op}: the image must be at least 1x1 pixels, got {height}x{width}");
}

/// `attributes` `[A, C]` with C >= 1, `attribute_faces` one `[F, 3]` row per
/// face of the raster, indexing the attributes.
pub(crate) fn attributes(attributes: &Tensor<2>, attribute_faces: &Tensor<2, Int>, raster_faces: usize) {
    let a = attributes.dims();
    assert!(a[1] >= 1, "interpolate: `attributes` must be [A, C] with at least one channel, got {a:?}");
    let f = attribute_faces.dims();
    assert!(
        f[0] == raster_faces,
        "interpolate: `attribute_faces` must have one row per face of the raster ([{raster_faces}, 3]), got {f:?}"
    );
    indices("interpolate", "attribute_faces", attribute_faces, a[0], "`attributes`");
}

/// `texture` `[TH, TW, C]` with C in 1..=4 and a texel at least, `uv` `[H, W, 2]`.
pub(crate) fn texture(texture: &Tensor<3>, uv: &Tensor<3>) {
    let t = texture.dims();
    assert!(
        t[0] >= 1 && t[1] >= 1 && (1..=4).contains(&t[2]),
        "texture: `texture` must be [TH, TW, C] with C in 1..=4 channels, got {t:?}"
    );
    let u = uv.dims();
    assert!(u[2] == 2, "texture: `uv` must be [H, W, 2] (u, v per pixel), got {u:?}");
}

/// `faces` (the argument `arg`) is `[F, 3]` with every index in `0..n`, the
/// rows of `of`.
fn indices(op: &str, arg: &str, faces: &Tensor<2, Int>, n: usize, of: &str) {
    let f = faces.dims();
    assert!(f[1] == 3, "{op}: `{arg}` must be [F, 3] (three indices per face), got {f:?}");
    if f[0] == 0 {
        return;
    }
    let (lo, hi) = (faces.clone().min().into_scalar::<i64>(), faces.clone().max().into_scalar::<i64>());
    assert!(lo >= 0 && (hi as u64) < n as u64, "{op}: `{arg}` must index the {n} rows of {of} (0..{n}), found indices {lo}..={hi}");
}
