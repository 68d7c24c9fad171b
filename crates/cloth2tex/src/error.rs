//! The one error type of the library.

use cloth2tex_fit::FitError;
use cloth2tex_inpaint::ModelError;

/// Why a garment could not be made or written. Every message names the
/// file or folder and the problem.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input (photo, mask, landmarks, options) or a fit that failed.
    #[error(transparent)]
    Fit(#[from] FitError),
    /// A bad template (built-in name, own mesh or landmark file).
    #[error(transparent)]
    Template(#[from] cloth2tex_mesh::Error),
    /// The inpainting model could not be loaded.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A body that cannot be made or read.
    #[error(transparent)]
    Body(#[from] cloth2tex_body::Error),
    /// A garment that cannot be draped.
    #[error(transparent)]
    Drape(#[from] cloth2tex_tryon::Error),
    /// An input the crates below cannot tell is bad (the message names the file).
    #[error("{0}")]
    Input(String),
    /// An output could not be written (the message names the path).
    #[error("{0}")]
    Output(String),
}

impl Error {
    /// An output error about `path`.
    pub(crate) fn write(path: &std::path::Path, why: impl std::fmt::Display) -> Self {
        Error::Output(format!("{}: cannot write ({why})", path.display()))
    }
}
