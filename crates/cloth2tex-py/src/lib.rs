//! Python bindings of the `cloth2tex` library: the native module
//! `cloth2tex._native` behind the `cloth2tex` Python package
//! (`python/cloth2tex`), built by maturin with the `python` feature.
//! Without that feature the crate is empty, so `cargo test --workspace`
//! needs neither Python nor PyO3. Every call goes to the same library the
//! command line uses; images cross as raw bytes, which the Python side
//! turns into NumPy arrays.

#[cfg(feature = "python")]
mod native;
