//! Mesh files: Wavefront OBJ (+ MTL), binary glTF and USDZ; pattern
//! files: DXF-AAMA and SVG.

pub mod dxf;
pub mod glb;
pub mod obj;
mod stored_zip;
pub mod svg;
pub mod usdz;

use std::io::{Error, ErrorKind};
use std::path::Path;

use crate::blendshapes::Blendshape;
use crate::mesh::Mesh;

/// One mesh of a scene written by [`glb::write_scene`] or [`usdz::write_scene`].
pub struct Part<'a> {
    /// The node's and mesh's name.
    pub name: &'a str,
    /// The mesh (its UVs are written only with a texture).
    pub mesh: &'a Mesh,
    /// Named morph targets.
    pub blendshapes: &'a [Blendshape],
    /// PNG bytes of the texture of an unlit material (glTF:
    /// `KHR_materials_unlit`; USDZ: the texture as emitted light): the
    /// texture is baked from photos, which already hold the light.
    pub texture_png: Option<&'a [u8]>,
    /// Without a texture: the linear RGBA colour of a lit, rough material
    /// (none: no material).
    pub colour: Option<[f32; 4]>,
}

/// Checks that `path` is a file before it is read as `what` ("an OBJ
/// file", "an image file"): a folder is named as a folder, a missing path
/// as "no such file".
pub fn require_file(path: &Path, what: &str) -> Result<(), Error> {
    if path.is_dir() {
        return Err(Error::new(ErrorKind::IsADirectory, format!("is a folder, not {what}")));
    }
    if !path.is_file() {
        return Err(Error::new(ErrorKind::NotFound, "no such file"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_and_a_missing_path_are_told_apart() {
        let dir = std::env::temp_dir();
        assert_eq!(require_file(&dir, "an OBJ file").unwrap_err().to_string(), "is a folder, not an OBJ file");
        let missing = dir.join(format!("cloth2tex-missing-{}", std::process::id()));
        assert_eq!(require_file(&missing, "an OBJ file").unwrap_err().kind(), ErrorKind::NotFound);
        let file = dir.join(format!("cloth2tex-present-{}", std::process::id()));
        std::fs::write(&file, b"v 0 0 0\n").unwrap();
        assert!(require_file(&file, "an OBJ file").is_ok());
        std::fs::remove_file(&file).unwrap();
    }
}
