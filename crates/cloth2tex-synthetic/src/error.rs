//! Why a synthetic pair cannot be made or written.

use std::path::PathBuf;

use crate::SHAPE_DRAWS;

/// Why a synthetic pair cannot be made or written: each message names the
/// template or the file, and the problem.
#[derive(Debug, thiserror::Error)]
pub enum SyntheticError {
    /// A bad template name or blendshape weight, a template that does not
    /// build, or a mesh file that cannot be written (the mesh crate's message).
    #[error(transparent)]
    Template(#[from] cloth2tex_mesh::Error),
    /// No shape drawn from the seed builds a valid template.
    #[error("{template}: no valid shape in {SHAPE_DRAWS} draws from seed {seed}")]
    NoShape {
        /// The template's name.
        template: String,
        /// The seed of the draws.
        seed: u64,
        /// Why the last draw did not build.
        #[source]
        last: cloth2tex_mesh::Error,
    },
    /// A file cannot be written.
    #[error("{}: cannot write", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
    /// An image cannot be written.
    #[error("{}: cannot write", path.display())]
    Image {
        /// The image file.
        path: PathBuf,
        /// What went wrong.
        source: image::ImageError,
    },
    /// The known texture cannot be written into the pair's folder.
    #[error("{}: cannot write texture.png", dir.display())]
    Texture {
        /// The pair's folder.
        dir: PathBuf,
        /// What went wrong.
        source: image::ImageError,
    },
}
