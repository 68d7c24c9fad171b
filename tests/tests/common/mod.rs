//! Helpers for driving the real `cloth2tex` binary.

// Each test file uses a part of these.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// Builds every binary and example of the workspace once (same profile,
/// target folder and feature set as `cargo test --workspace`, so the
/// dependencies compiled for the tests are reused, burn included) and
/// returns the path of binary `bin`.
pub fn build(bin: &str) -> PathBuf {
    static BUILT: OnceLock<PathBuf> = OnceLock::new();
    let profile_dir = BUILT.get_or_init(|| {
        let exe = std::env::current_exe().expect("test binary path");
        let profile_dir = exe.parent().and_then(Path::parent).expect("target/<profile>").to_path_buf();
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let mut cmd = Command::new(cargo);
        cmd.args(["build", "--quiet", "--workspace", "--bins", "--examples"]);
        let release = profile_dir.file_name().is_some_and(|n| n == "release");
        cmd.args(["--profile", if release { "release" } else { "test" }]);
        let status = cmd.current_dir(env!("CARGO_MANIFEST_DIR")).status().expect("run cargo build");
        assert!(status.success(), "building the workspace's binaries failed");
        profile_dir
    });
    profile_dir.join(bin)
}

/// Path of example `name` (built with the binaries).
pub fn example(name: &str) -> PathBuf {
    build("examples").join(name)
}

/// Path of the `cloth2tex` binary, built once if it is missing or stale.
pub fn binary() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| build("cloth2tex"))
}

/// Path of the `xtask` binary, built once if it is missing or stale.
pub fn xtask() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| build("xtask"))
}

/// Whether Blender runs here (`$BLENDER` or `blender` on the PATH); says
/// SKIPPED when it does not.
pub fn blender_available(test: &str) -> bool {
    let exe = std::env::var_os("BLENDER").unwrap_or_else(|| "blender".into());
    let ok = Command::new(&exe).arg("--version").output().is_ok_and(|o| o.status.success());
    if !ok {
        eprintln!("SKIPPED {test}: Blender not found (apt-get install -y --no-install-recommends blender)");
    }
    ok
}

/// Runs the binary with `args`.
pub fn run(args: &[&str]) -> Output {
    Command::new(binary()).args(args).output().expect("run cloth2tex")
}

pub use cloth2tex_test_support::tmp;

/// The repository's `../shared` folder, if present.
pub fn shared() -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared");
    if p.is_dir() {
        Some(p)
    } else {
        eprintln!("SKIPPED: {} not found (the shared folder must sit beside the repo)", p.display());
        None
    }
}

/// The JSON file at `path`, parsed.
pub fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

/// Asserts a failed run with a one-line error mentioning every `needle`.
pub fn assert_fails_with(out: &Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "expected failure, got success; stderr: {err}");
    assert_eq!(err.trim().lines().count(), 1, "error should be one line: {err}");
    for n in needles {
        assert!(err.contains(n), "error `{}` should mention `{n}`", err.trim());
    }
}

/// Renders a catalog-style pair of built-in `template` (`size` pixels, a
/// flat texture) into `dir/pair` and returns that folder.
pub fn rendered_pair(dir: &Path, template: &str, size: u32) -> PathBuf {
    let tex = dir.join("tex.png");
    image::RgbaImage::from_pixel(32, 32, image::Rgba([200, 40, 60, 255])).save(&tex).unwrap();
    let pair = dir.join("pair");
    let out = run(&["render", "--template", template, "--texture", tex.to_str().unwrap(), "--size", &size.to_string(), "--out", pair.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    pair
}

/// Checks the glTF file at `path` with the Khronos glTF validator and
/// asserts no errors and no warnings. The validator is the npm package
/// `gltf-validator`, looked up in [`node_modules`]; says SKIPPED where
/// Node or the package is missing.
pub fn assert_valid_gltf(path: &Path) {
    let modules = node_modules();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("gltf/validate.js");
    let mut cmd = Command::new("node");
    cmd.arg(&script).arg(path);
    if let Some(m) = &modules {
        cmd.env("NODE_PATH", m);
    }
    let Ok(out) = cmd.output() else {
        eprintln!("SKIPPED glTF validation of {}: Node not found (apt-get install nodejs)", path.display());
        return;
    };
    if out.status.code() == Some(2) {
        eprintln!("SKIPPED glTF validation of {}: {}", path.display(), String::from_utf8_lossy(&out.stderr).trim());
        return;
    }
    assert!(out.status.success(), "validating {}: {}", path.display(), String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).expect("the validator's summary");
    assert_eq!((report["errors"].as_u64(), report["warnings"].as_u64()), (Some(0), Some(0)), "{}: {}", path.display(), report["messages"]);
}

/// Checks the USDZ package at `usdz` with Pixar's USD (`usd-core`, through
/// `tests/usd/check_usdz.py` run by [`python`]): no error or warning from
/// any registered validator, stored files, metres and Y up; and its last
/// mesh against the GLB at `glb` (a scene of the same meshes, in order):
/// the same triangles, the same UV at every corner, the same texture bytes.
/// Says SKIPPED where `usd-core` is missing.
pub fn assert_valid_usdz(usdz: &Path, glb: &Path) {
    let (doc, buffers, _) = gltf::import(glb).unwrap_or_else(|e| panic!("{}: {e}", glb.display()));
    let png = usdz.with_extension("glb-texture.png");
    let image = doc.images().next().map(|i| match i.source() {
        gltf::image::Source::View { view, .. } => buffers[view.buffer().index()][view.offset()..view.offset() + view.length()].to_vec(),
        gltf::image::Source::Uri { .. } => panic!("{}: the texture is not embedded", glb.display()),
    });
    std::fs::write(&png, image.unwrap_or_default()).unwrap();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("usd/check_usdz.py");
    let out = match Command::new(python()).arg(&script).arg(usdz).arg(&png).output() {
        Ok(out) if out.status.code() != Some(2) => out,
        Ok(out) => return eprintln!("SKIPPED USD validation of {}: {}", usdz.display(), String::from_utf8_lossy(&out.stderr).trim()),
        Err(e) => return eprintln!("SKIPPED USD validation of {}: no Python ({e})", usdz.display()),
    };
    assert!(out.status.success(), "checking {}: {}", usdz.display(), String::from_utf8_lossy(&out.stderr));
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).expect("the checker's JSON");
    assert!(r["validators"].as_u64().unwrap() > 20, "usd-core registers its validators: {}", r["validators"]);
    assert_eq!(r["problems"].as_array().unwrap().len(), 0, "{}: {}", usdz.display(), r["problems"]);
    assert_eq!((r["stored"].as_bool(), r["meters_per_unit"].as_f64(), r["up_axis"].as_str()), (Some(true), Some(1.0), Some("Y")));
    let meshes = r["meshes"].as_array().unwrap();
    assert_eq!(meshes.len(), doc.meshes().count(), "{}: one mesh per GLB mesh", usdz.display());
    // The textured garment, last in both.
    let (usd, gltf_mesh) = (meshes.last().unwrap(), doc.meshes().last().unwrap());
    let prim = gltf_mesh.primitives().next().unwrap();
    let reader = prim.reader(|b| Some(&buffers[b.index()]));
    let indices: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
    let uvs: Vec<[f32; 2]> = reader.read_tex_coords(0).unwrap().into_f32().collect();
    assert_eq!(usd["faces"].as_u64().unwrap() as usize * 3, indices.len(), "the same triangles");
    let corners = usd["uvs"].as_array().unwrap();
    assert_eq!(corners.len(), indices.len(), "a UV per corner");
    for (c, &i) in corners.iter().zip(&indices) {
        let (u, v) = (c[0].as_f64().unwrap() as f32, c[1].as_f64().unwrap() as f32);
        // glTF's v runs down, USD's up.
        assert!((u - uvs[i as usize][0]).abs() < 1e-6 && (1.0 - v - uvs[i as usize][1]).abs() < 1e-6, "UV {c} vs {:?}", uvs[i as usize]);
    }
    let positions: std::collections::BTreeSet<[u32; 3]> = reader.read_positions().unwrap().map(|p| p.map(f32::to_bits)).collect();
    assert_eq!(usd["points"].as_u64().unwrap() as usize, positions.len(), "the GLB's vertices, welded where UV seams split them");
    assert_eq!(usd["texture_matches"], true, "{}: the texture is the GLB's", usdz.display());
}

/// The Python that has `usd-core` and `ezdxf`: `$CLOTH2TEX_PYTHON`, else
/// that of `~/.cache/cloth2tex-py`, the virtual environment `.ci/run`
/// makes, else `python3`.
pub fn python() -> PathBuf {
    std::env::var_os("CLOTH2TEX_PYTHON").map(PathBuf::from).unwrap_or_else(|| {
        let venv = std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache/cloth2tex-py/bin/python"));
        venv.filter(|p| p.is_file()).unwrap_or_else(|| "python3".into())
    })
}

/// The folder of Node packages the tests use (`gltf-validator`,
/// `playwright-core`, `@google/model-viewer`): `$CLOTH2TEX_NODE_MODULES`,
/// else `~/.cache/cloth2tex-node/node_modules`, where `.ci/run` installs them.
pub fn node_modules() -> Option<PathBuf> {
    std::env::var_os("CLOTH2TEX_NODE_MODULES")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache/cloth2tex-node/node_modules")))
}

/// Opens `page` in headless Chromium (`tests/browser/check_page.js`) and
/// returns its findings (`broken` images, console `errors`, whether the
/// `viewer` loaded) and a screenshot of the first element matching
/// `selector`; `None`, saying SKIPPED, where Node, `playwright-core` or
/// Chromium is missing.
pub fn check_page(page: &Path, selector: &str) -> Option<(serde_json::Value, image::RgbaImage)> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("browser/check_page.js");
    let (shot, element) = (page.with_extension("page.png"), page.with_extension("element.png"));
    let mut cmd = Command::new("node");
    cmd.arg(&script).arg(page).arg(&shot).arg(selector).arg(&element);
    if let Some(m) = node_modules() {
        cmd.env("NODE_PATH", m);
    }
    let Ok(out) = cmd.output() else {
        eprintln!("SKIPPED browser check of {}: Node not found", page.display());
        return None;
    };
    if out.status.code() == Some(2) {
        eprintln!("SKIPPED browser check of {}: {}", page.display(), String::from_utf8_lossy(&out.stderr).trim());
        return None;
    }
    assert!(out.status.success(), "browser check of {}: {}", page.display(), String::from_utf8_lossy(&out.stderr));
    let found: serde_json::Value = serde_json::from_slice(&out.stdout).expect("the checker's JSON");
    assert!(found["broken"].as_array().is_some_and(|b| b.is_empty()), "{}: broken images {}", page.display(), found["broken"]);
    assert!(found["errors"].as_array().is_some_and(|e| e.is_empty()), "{}: console errors {}", page.display(), found["errors"]);
    let img = image::open(&element).unwrap_or_else(|e| panic!("{}: no screenshot of `{selector}` ({e})", page.display())).to_rgba8();
    Some((found, img))
}

/// Share of the pixels of `img` that are clearly coloured (not white, grey or black).
pub fn coloured_share(img: &image::RgbaImage) -> f64 {
    let coloured = img.pixels().filter(|p| p.0[..3].iter().max().unwrap() - p.0[..3].iter().min().unwrap() > 60).count();
    coloured as f64 / (img.width() * img.height()).max(1) as f64
}

/// Reads `dir/pattern.dxf` back with `ezdxf` (`tests/dxf/check_dxf.py`
/// run by [`python`]) and checks it against the fit in `dir` of built-in
/// template `category`: no audit error, millimetres, a closed cut line per
/// panel named as the panel, with an area within 1% of the panel's fabric
/// (each template pattern triangle times its fitted over its template area
/// in 3D, from `garment.obj`), and every seam equally long (2 mm) on the
/// two pieces it joins. Says SKIPPED where `ezdxf` is missing.
pub fn assert_valid_pattern(dir: &Path, category: &str) {
    let dxf = dir.join("pattern.dxf");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("dxf/check_dxf.py");
    let out = match Command::new(python()).arg(&script).arg(&dxf).output() {
        Ok(out) if out.status.code() != Some(2) => out,
        Ok(out) => return eprintln!("SKIPPED DXF read-back of {}: {}", dxf.display(), String::from_utf8_lossy(&out.stderr).trim()),
        Err(e) => return eprintln!("SKIPPED DXF read-back of {}: no Python ({e})", dxf.display()),
    };
    assert!(out.status.success(), "reading {}: {}", dxf.display(), String::from_utf8_lossy(&out.stderr));
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).expect("the checker's JSON");
    assert_eq!(r["audit_errors"].as_array().unwrap().len(), 0, "{}: {}", dxf.display(), r["audit_errors"]);
    assert_eq!(r["insunits"], 4, "millimetres");
    assert_eq!(r["style"]["Style Name"], category);
    let template = cloth2tex_mesh::Template::builtin(category, &Default::default()).unwrap();
    let fitted = cloth2tex_mesh::io::obj::read(&dir.join("garment.obj")).unwrap();
    assert_eq!(fitted.faces, template.mesh.faces, "garment.obj keeps the template's faces");
    let area = |p: [glam::Vec3; 3]| 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length();
    let flat = |p: [glam::Vec3; 3]| area(p.map(|q| q.truncate().extend(0.0)));
    let mut fabric = [0.0f64; 2];
    for f in 0..template.mesh.face_count() {
        let (t, q) = (template.mesh.triangle(f), fitted.triangle(f));
        let k = (template.face_panels[f] == cloth2tex_mesh::Panel::Back) as usize;
        fabric[k] += f64::from(flat(t) * area(q) / area(t).max(1e-12));
    }
    let pieces = r["pieces"].as_array().unwrap();
    assert_eq!(pieces.len(), 2, "{}: a front and a back", dxf.display());
    for (k, (piece, name)) in pieces.iter().zip(["FRONT", "BACK"]).enumerate() {
        assert_eq!(piece["text"]["Piece Name"], name);
        assert_eq!((piece["cut_lines"].as_u64(), piece["closed"].as_bool(), piece["grain_lines"].as_u64()), (Some(1), Some(true), Some(1)), "{name}: {piece}");
        let got = piece["area_mm2"].as_f64().unwrap() * 1e-6;
        assert!((got / fabric[k] - 1.0).abs() < 0.01, "{name}: {got:.4} m² in the DXF against {:.4} m² of fitted fabric", fabric[k]);
    }
    let (front, back) = (pieces[0]["seams_mm"].as_object().unwrap(), pieces[1]["seams_mm"].as_object().unwrap());
    let letters = |m: &serde_json::Map<String, serde_json::Value>| m.keys().cloned().collect::<std::collections::BTreeSet<_>>();
    assert!(!front.is_empty() && letters(front) == letters(back), "the same seams on both pieces: {front:?} / {back:?}");
    assert!(front.keys().all(|l| !l.starts_with("unlabelled")), "every sew line has its letter: {front:?}");
    for (label, l) in front {
        let (a, b) = (l.as_f64().unwrap(), back[label].as_f64().unwrap());
        assert!((a - b).abs() < 2.0, "seam {label}: {a:.1} mm on the front, {b:.1} mm on the back");
    }
}
