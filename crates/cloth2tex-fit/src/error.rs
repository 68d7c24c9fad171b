//! Why a fit cannot run.

/// Why a fit cannot run.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    /// Bad input files (the message names the file).
    #[error("{0}")]
    Input(String),
    /// The optimisation diverged.
    #[error("{0}")]
    Diverged(String),
}
