//! Mesh files: Wavefront OBJ (+ MTL) and binary glTF.

pub mod glb;
pub mod obj;
