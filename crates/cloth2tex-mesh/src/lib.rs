//! Garment templates for cloth2tex: parametric sewing patterns turned into
//! fixed-topology meshes with two-panel UVs, named landmarks, a deformation
//! graph and blendshapes; the sewing pattern of a fitted garment; plus
//! OBJ, glTF, USDZ, DXF-AAMA and SVG input/output.

pub mod blendshapes;
pub mod cutout;
pub mod flatten;
pub mod graph;
pub mod inflate;
pub mod io;
pub mod labelme;
pub mod landmarks;
pub mod library;
pub mod mesh;
pub mod outline;
pub mod pattern;
pub mod quality;
pub mod topology;
pub mod spec;
pub mod template;
pub mod triangulate;
pub mod uv_layout;

pub use blendshapes::Blendshape;
pub use graph::DeformationGraph;
pub use landmarks::Landmarks;
pub use mesh::{Mesh, Panel};
pub use pattern::Pattern;
pub use spec::{Shape, TemplateSpec};
pub use template::{BuildOptions, Template};

use std::path::{Path, PathBuf};

/// Everything that can go wrong while building, reading or writing templates.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A bad template spec or shape parameter.
    #[error("{0}")]
    Spec(String),
    /// Meshing failed.
    #[error("{0}")]
    Mesh(String),
    /// A bad landmark file or landmark set.
    #[error("{0}")]
    Landmarks(String),
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What happened.
        source: std::io::Error,
    },
    /// A file was read but its content is not valid.
    #[error("{}: {message}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        message: String,
    },
}

impl Error {
    /// An IO error on `path`.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        Error::Io { path: path.to_path_buf(), source }
    }

    /// A content error in `path`.
    pub fn format(path: &Path, message: impl Into<String>) -> Self {
        Error::Format { path: path.to_path_buf(), message: message.into() }
    }
}
