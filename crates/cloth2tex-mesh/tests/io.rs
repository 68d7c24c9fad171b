//! OBJ, GLB and labelme round trips, and bring-your-own templates.

use std::path::PathBuf;

use cloth2tex_mesh::labelme::{read_labelme, write_labelme};
use cloth2tex_mesh::{io, landmarks, template::panels_by_island, BuildOptions, Landmarks, Template};
use cloth2tex_test_support::tmp;
use glam::Vec2;

/// `../shared/templates-foreign/tshirt_artist.obj`, if the shared folder is beside the repo.
fn artist_obj() -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/templates-foreign/tshirt_artist.obj");
    if p.is_file() {
        Some(p)
    } else {
        eprintln!("SKIPPED: {} not found (the shared folder must sit beside the repo)", p.display());
        None
    }
}

#[test]
fn obj_round_trip_keeps_positions_uvs_and_faces() {
    let t = Template::builtin("polo", &BuildOptions::default()).unwrap();
    let dir = tmp("obj");
    io::obj::write(&t.mesh, &dir, "garment", Some("texture.png")).unwrap();
    let back = io::obj::read(&dir.join("garment.obj")).unwrap();
    // Vertex numbering is the file's (landmark files rely on it).
    assert_eq!(back.faces, t.mesh.faces);
    assert_eq!(back.vertex_count(), t.mesh.vertex_count());
    for f in 0..t.mesh.face_count() {
        for (a, b) in back.triangle(f).iter().zip(t.mesh.triangle(f)) {
            assert!(a.distance(b) < 1e-6, "face {f}");
        }
        for (a, b) in back.uv_triangle(f).iter().zip(t.mesh.uv_triangle(f)) {
            assert!(a.distance(b) < 1e-6, "face {f}");
        }
    }
    // Welding survives: the same 3D vertex on both sides of a seam.
    assert_eq!(cloth2tex_mesh::quality::measure(&back).non_manifold_edges, 0);
    let mtl = std::fs::read_to_string(dir.join("garment.mtl")).unwrap();
    assert!(mtl.contains("map_Kd texture.png"));
}

#[test]
fn glb_round_trip_keeps_geometry_texture_and_morph_targets() {
    let t = Template::builtin("trousers", &BuildOptions { vertices: 3000, ..Default::default() }).unwrap();
    let dir = tmp("glb");
    let mut png = Vec::new();
    image::RgbaImage::from_pixel(8, 8, image::Rgba([200, 10, 10, 255]))
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    let path = dir.join("garment.glb");
    io::glb::write(&path, &t.mesh, &t.blendshapes, Some(&png)).unwrap();
    let (doc, buffers, images) = gltf::import(&path).unwrap();
    let mesh = doc.meshes().next().unwrap();
    let prim = mesh.primitives().next().unwrap();
    let reader = prim.reader(|b| Some(&buffers[b.index()]));
    let positions: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
    let uvs: Vec<[f32; 2]> = reader.read_tex_coords(0).unwrap().into_f32().collect();
    let indices: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
    assert_eq!(indices.len(), 3 * t.mesh.face_count());
    // Seams split vertices: one glTF vertex per distinct (position, uv) pair.
    assert!(positions.len() > t.mesh.vertex_count() && positions.len() <= t.mesh.uvs.len());
    for (f, face) in t.mesh.faces.iter().enumerate() {
        for k in 0..3 {
            let g = indices[3 * f + k] as usize;
            let p = t.mesh.positions[face[k] as usize];
            assert!(glam::Vec3::from(positions[g]).distance(p) < 1e-6);
            let uv = t.mesh.uvs[t.mesh.face_uvs[f][k] as usize];
            assert!((uvs[g][0] - uv.x).abs() < 1e-6 && (uvs[g][1] - (1.0 - uv.y)).abs() < 1e-6);
        }
    }
    let targets: Vec<_> = reader.read_morph_targets().collect();
    assert_eq!(targets.len(), t.blendshapes.len());
    let names = mesh.extras().as_ref().map(|e| e.get().to_string()).unwrap_or_default();
    for b in &t.blendshapes {
        assert!(names.contains(&b.name), "target name {} missing in {names}", b.name);
    }
    assert_eq!(images.len(), 1);
    assert_eq!((images[0].width, images[0].height), (8, 8));
}

#[test]
fn foreign_template_loads_with_landmarks_and_graph() {
    let Some(obj) = artist_obj() else { return };
    let reference = Template::builtin("tshirt", &BuildOptions::default()).unwrap();
    let mesh = io::obj::read(&obj).unwrap();
    assert_eq!(mesh.vertex_count(), 8523);
    // Vertex 0 is the file's first `v` line.
    assert!(mesh.positions[0].distance(glam::Vec3::new(0.205096, 0.016998, -0.007173)) < 1e-6);
    assert_eq!(mesh.face_count(), 16039);
    let panels = panels_by_island(&mesh);
    let suggested = landmarks::transfer(&reference.mesh, &reference.landmarks, &mesh, &panels);
    assert_eq!(suggested.front.len(), reference.landmarks.front.len());
    let dir = tmp("foreign");
    let lm_path = dir.join("landmarks.json");
    suggested.save(&lm_path).unwrap();
    assert_eq!(Landmarks::load(&lm_path, mesh.vertex_count()).unwrap(), suggested);

    let t = Template::from_obj(&obj, &lm_path, &BuildOptions::default()).unwrap();
    assert_eq!(t.graph.nodes.len(), 8523 / 20);
    for v in 0..t.mesh.vertex_count() {
        let total: f32 = t.graph.bindings(v).map(|(_, w)| w).sum();
        assert!((total - 1.0).abs() < 1e-4, "vertex {v} unbound");
    }
    // Suggested landmarks sit where the names say: image-left shoulder of the
    // front view at world -x, of the back view at +x; shoulders above hems.
    let p = |lm: &std::collections::BTreeMap<String, u32>, l: &str| t.mesh.positions[lm[l] as usize];
    assert!(p(&t.landmarks.front, "lso").x < 0.0 && p(&t.landmarks.back, "lso").x > 0.0);
    assert!(p(&t.landmarks.front, "lso").y > p(&t.landmarks.front, "lh").y);
}

#[test]
fn broken_inputs_give_errors_that_name_the_file() {
    let dir = tmp("broken");
    let obj = dir.join("broken.obj");
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nf 1 2 7\n").unwrap();
    let err = io::obj::read(&obj).unwrap_err().to_string();
    assert!(err.contains("broken.obj"), "{err}");
    let missing = io::obj::read(&dir.join("nope.obj")).unwrap_err().to_string();
    assert!(missing.contains("nope.obj") && missing.contains("no such file"), "{missing}");
    let folder = io::obj::read(&dir).unwrap_err().to_string();
    assert!(folder.contains("broken") && folder.contains("is a folder"), "{folder}");

    let t = Template::builtin("skirt", &BuildOptions { vertices: 1000, ..Default::default() }).unwrap();
    io::obj::write(&t.mesh, &dir, "skirt", None).unwrap();
    let lm = dir.join("lm.json");
    std::fs::write(&lm, r#"{"front": {"lw": 999999}, "back": {}}"#).unwrap();
    let err = Template::from_obj(&dir.join("skirt.obj"), &lm, &BuildOptions::default()).unwrap_err().to_string();
    assert!(err.contains("lm.json") && err.contains("999999"), "{err}");
    std::fs::write(&lm, "not json").unwrap();
    let err = Template::from_obj(&dir.join("skirt.obj"), &lm, &BuildOptions::default()).unwrap_err().to_string();
    assert!(err.contains("lm.json"), "{err}");
}

#[test]
fn landmarks_round_trip_through_labelme_and_bad_ones_are_named() {
    let lm = tmp("labelme").join("lm.json");
    let pts = [("lso".to_string(), Vec2::new(3.0, 4.0)), ("rso".to_string(), Vec2::new(30.0, 4.0))].into_iter().collect();
    write_labelme(&lm, &pts, "photo.png", 40, 30).unwrap();
    assert_eq!(read_labelme(&lm, 40, 30, &mut |_| {}).unwrap(), pts);
    let err = read_labelme(&lm, 20, 30, &mut |_| {}).unwrap_err().to_string();
    assert!(err.contains("lm.json") && err.contains("outside"), "{err}");
    std::fs::write(&lm, r#"{"shapes": [{"label": "elbowish", "points": [[1, 2]]}]}"#).unwrap();
    let mut seen = Vec::new();
    assert!(read_labelme(&lm, 40, 30, &mut |m| seen.push(m)).unwrap().is_empty());
    assert!(seen[0].contains("unknown landmark label `elbowish`"));
    let folder = read_labelme(lm.parent().unwrap(), 40, 30, &mut |_| {}).unwrap_err().to_string();
    assert!(folder.contains("labelme") && folder.contains("is a folder, not a landmarks file"), "{folder}");
    let missing = read_labelme(&lm.with_file_name("nope.json"), 40, 30, &mut |_| {}).unwrap_err().to_string();
    assert!(missing.contains("nope.json") && missing.contains("no such file"), "{missing}");
}

#[test]
fn a_repeated_landmark_label_is_warned_about() {
    let lm = tmp("labels").join("lm.json");
    std::fs::write(&lm, r#"{"shapes": [{"label": "lso", "points": [[1, 2]]}, {"label": "lso", "points": [[5, 6]]}]}"#).unwrap();
    let mut said = Vec::new();
    let got = read_labelme(&lm, 40, 30, &mut |m| said.push(m)).unwrap();
    assert_eq!(got["lso"], Vec2::new(5.0, 6.0));
    assert!(said.iter().any(|m| m.contains("lm.json") && m.contains("`lso` appears more than once")), "{said:?}");
}
