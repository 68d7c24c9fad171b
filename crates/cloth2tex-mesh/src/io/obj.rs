//! Wavefront OBJ + MTL, read through `tobj`.

use std::fmt::Write as _;
use std::path::Path;

use glam::{Vec2, Vec3};

use crate::mesh::Mesh;
use crate::Error;

/// Writes `dir/<stem>.obj` and `dir/<stem>.mtl`; the material points at
/// `texture` (a file name beside them) when given.
pub fn write(mesh: &Mesh, dir: &Path, stem: &str, texture: Option<&str>) -> Result<(), Error> {
    let mut obj = String::with_capacity(mesh.vertex_count() * 64);
    let _ = writeln!(obj, "# cloth2tex garment\nmtllib {stem}.mtl\no {stem}");
    for p in &mesh.positions {
        let _ = writeln!(obj, "v {} {} {}", p.x, p.y, p.z);
    }
    for t in &mesh.uvs {
        let _ = writeln!(obj, "vt {} {}", t.x, t.y);
    }
    let _ = writeln!(obj, "usemtl garment\ns off");
    for (f, t) in mesh.faces.iter().zip(&mesh.face_uvs) {
        let _ = writeln!(obj, "f {}/{} {}/{} {}/{}", f[0] + 1, t[0] + 1, f[1] + 1, t[1] + 1, f[2] + 1, t[2] + 1);
    }
    let mut mtl = String::from("newmtl garment\nKa 0 0 0\nKd 1 1 1\nKs 0 0 0\nillum 1\n");
    if let Some(tex) = texture {
        let _ = writeln!(mtl, "map_Kd {tex}");
    }
    let (obj_path, mtl_path) = (dir.join(format!("{stem}.obj")), dir.join(format!("{stem}.mtl")));
    std::fs::write(&obj_path, obj).map_err(|e| Error::io(&obj_path, e))?;
    std::fs::write(&mtl_path, mtl).map_err(|e| Error::io(&mtl_path, e))
}

/// Reads an OBJ (all its objects merged, polygons triangulated). It must
/// have faces and texture coordinates.
pub fn read(path: &Path) -> Result<Mesh, Error> {
    super::require_file(path, "an OBJ file").map_err(|e| Error::io(path, e))?;
    let opts = tobj::LoadOptions { triangulate: true, single_index: false, ..Default::default() };
    let (models, _) = tobj::load_obj(path, &opts).map_err(|e| Error::format(path, format!("not a valid OBJ ({e})")))?;
    let mut mesh = Mesh::default();
    for model in models {
        let m = &model.mesh;
        let (pos_base, uv_base) = (mesh.positions.len() as u32, mesh.uvs.len() as u32);
        mesh.positions.extend(m.positions.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])));
        mesh.uvs.extend(m.texcoords.chunks_exact(2).map(|c| Vec2::new(c[0], c[1])));
        if m.texcoord_indices.len() != m.indices.len() {
            return Err(Error::format(path, format!("object `{}` has faces without texture coordinates", model.name)));
        }
        mesh.faces.extend(m.indices.chunks_exact(3).map(|c| [c[0] + pos_base, c[1] + pos_base, c[2] + pos_base]));
        mesh.face_uvs.extend(m.texcoord_indices.chunks_exact(3).map(|c| [c[0] + uv_base, c[1] + uv_base, c[2] + uv_base]));
    }
    if mesh.faces.is_empty() {
        return Err(Error::format(path, "the OBJ has no faces"));
    }
    restore_file_order(path, &mut mesh)?;
    let bad = |idx: &[[u32; 3]], n: usize| idx.iter().flatten().any(|&i| i as usize >= n);
    if bad(&mesh.faces, mesh.positions.len()) || bad(&mesh.face_uvs, mesh.uvs.len()) {
        return Err(Error::format(path, "a face refers to a vertex that does not exist"));
    }
    if mesh.positions.iter().any(|p| !p.is_finite()) {
        return Err(Error::format(path, "a vertex position is not a finite number"));
    }
    Ok(mesh)
}

/// tobj numbers vertices in order of first use; landmark files number them
/// in the order of the file's `v` lines. Puts positions back in file order
/// (matching exact coordinates) so that vertex indices mean what users expect.
fn restore_file_order(path: &Path, mesh: &mut Mesh) -> Result<(), Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut file_positions = Vec::new();
    for line in text.lines() {
        let mut it = line.split_whitespace();
        if it.next() == Some("v") {
            let c: Vec<f32> = it.take(3).filter_map(|x| x.parse().ok()).collect();
            if c.len() != 3 {
                return Err(Error::format(path, format!("bad vertex line `{line}`")));
            }
            file_positions.push(Vec3::new(c[0], c[1], c[2]));
        }
    }
    let key = |p: Vec3| p.to_array().map(f32::to_bits);
    let mut slots: std::collections::HashMap<[u32; 3], std::collections::VecDeque<u32>> = Default::default();
    for (i, p) in file_positions.iter().enumerate() {
        slots.entry(key(*p)).or_default().push_back(i as u32);
    }
    let mut remap = Vec::with_capacity(mesh.positions.len());
    for p in &mesh.positions {
        let slot = slots.get_mut(&key(*p)).and_then(|q| q.pop_front());
        remap.push(slot.ok_or_else(|| Error::format(path, "vertex positions could not be matched to the file"))?);
    }
    for f in &mut mesh.faces {
        *f = f.map(|i| remap[i as usize]);
    }
    mesh.positions = file_positions;
    Ok(())
}
