//! A user's own body: an OBJ or glTF/GLB file (MakeHuman, Anny, VRoid
//! exports), standing in an A-pose, y up, facing +z.

use std::path::Path;

use glam::Vec3;

use crate::{Body, BodyLandmarks, BodyMesh, Error};

/// Units a body file may come in, told apart by its height: (name, metres per unit, tallest plausible height in units).
const UNITS: [(&str, f32, f32); 4] = [("m", 1.0, 2.6), ("dm", 0.1, 26.0), ("cm", 0.01, 260.0), ("mm", 0.001, 2600.0)];

/// Reads a body from `path` (`.obj`, `.glb` or `.gltf`), its landmarks from
/// `landmarks` (JSON) where given, else found on the mesh.
pub fn from_file(path: &Path, landmarks: Option<&Path>) -> Result<Body, Error> {
    let fail = |m: String| Error::File(format!("{}: {m}", path.display()));
    if !path.is_file() {
        return Err(fail("no such body file".into()));
    }
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let mut mesh = match ext.as_str() {
        "obj" => read_obj(path).map_err(fail)?,
        "glb" | "gltf" => read_gltf(path).map_err(fail)?,
        _ => return Err(fail("a body must be an .obj, .glb or .gltf file".into())),
    };
    if mesh.triangles.is_empty() {
        return Err(fail("the body has no faces".into()));
    }
    if mesh.positions.iter().any(|p| !p.is_finite()) {
        return Err(fail("the body has a vertex that is not a number".into()));
    }
    let (lo, hi) = mesh.bounds();
    let height = hi.y - lo.y;
    let Some((_, unit, _)) = UNITS.iter().find(|(_, unit, tallest)| height <= *tallest && height * unit >= 0.5) else {
        return Err(fail(format!("the body is {height} units tall along y: it must stand upright (y up)")));
    };
    for p in &mut mesh.positions {
        *p *= *unit;
    }
    mesh.stand_at_origin();
    let name = path.file_stem().map_or("body".into(), |s| s.to_string_lossy().into_owned());
    let marks = match landmarks {
        Some(file) => BodyLandmarks::load(file)?,
        None => BodyLandmarks::find(&mesh).map_err(|e| fail(format!("{e}; or give its landmarks in a JSON file (--body-landmarks)")))?,
    };
    let measurements = marks.measurements(&mesh);
    Ok(Body { name, mesh, landmarks: marks, measurements })
}

fn read_obj(path: &Path) -> Result<BodyMesh, String> {
    let opts = tobj::LoadOptions { triangulate: true, single_index: false, ..Default::default() };
    let (models, _) = tobj::load_obj(path, &opts).map_err(|e| format!("not a valid OBJ ({e})"))?;
    let mut mesh = BodyMesh::default();
    for model in models {
        let base = mesh.positions.len() as u32;
        mesh.positions.extend(model.mesh.positions.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])));
        mesh.triangles.extend(model.mesh.indices.chunks_exact(3).map(|c| [c[0] + base, c[1] + base, c[2] + base]));
    }
    check_indices(&mesh)?;
    Ok(mesh)
}

fn read_gltf(path: &Path) -> Result<BodyMesh, String> {
    let (doc, buffers, _) = gltf::import(path).map_err(|e| format!("not a valid glTF file ({e})"))?;
    let mut mesh = BodyMesh::default();
    let scene = doc.default_scene().or_else(|| doc.scenes().next()).ok_or("the glTF file has no scene")?;
    let mut stack: Vec<(gltf::Node, glam::Mat4)> = scene.nodes().map(|n| (n, glam::Mat4::IDENTITY)).collect();
    while let Some((node, parent)) = stack.pop() {
        let world = parent * glam::Mat4::from_cols_array_2d(&node.transform().matrix());
        if let Some(m) = node.mesh() {
            for prim in m.primitives().filter(|p| p.mode() == gltf::mesh::Mode::Triangles) {
                let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
                let Some(pos) = reader.read_positions() else {
                    continue;
                };
                let base = mesh.positions.len() as u32;
                mesh.positions.extend(pos.map(|p| world.transform_point3(Vec3::from_array(p))));
                let n = mesh.positions.len() as u32 - base;
                let idx: Vec<u32> = match reader.read_indices() {
                    Some(i) => i.into_u32().collect(),
                    None => (0..n).collect(),
                };
                mesh.triangles.extend(idx.chunks_exact(3).map(|c| [c[0] + base, c[1] + base, c[2] + base]));
            }
        }
        stack.extend(node.children().map(|c| (c, world)));
    }
    check_indices(&mesh)?;
    Ok(mesh)
}

fn check_indices(mesh: &BodyMesh) -> Result<(), String> {
    if mesh.triangles.iter().flatten().any(|&i| i as usize >= mesh.positions.len()) {
        return Err("a face refers to a vertex that does not exist".into());
    }
    Ok(())
}
