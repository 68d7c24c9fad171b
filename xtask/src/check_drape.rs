//! `cargo xtask check-drape`: cloth2tex's cloth simulation and Blender's
//! cloth modifier drape the same garment on the same body, from the same
//! start, with the same rest state (the cut pattern, as a shape key),
//! belt and fabric; the two draped garments are compared vertex by vertex
//! and pictured side by side.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};
use cloth2tex_mesh::{io, Mesh, Panel, Template};
use cloth2tex_raster::{render, Material, OrthoCamera, RenderOptions, Shading};
use cloth2tex_tryon::{drape, DrapeOptions};
use glam::{Vec2, Vec3};
use image::{Rgba, RgbaImage};

use crate::python::{blender, data_gen_dir, run_checked};

/// Arguments of `cargo xtask check-drape`.
#[derive(clap::Args)]
pub struct CheckDrapeArgs {
    /// Work folder (kept: the meshes, Blender's result, the picture).
    #[arg(long)]
    out: PathBuf,
    /// Template.
    #[arg(long, default_value = "tshirt")]
    template: String,
    /// Preset body.
    #[arg(long, default_value = "female-m")]
    body: String,
    /// Vertices of the template (fewer: a faster Blender run).
    #[arg(long, default_value_t = 8000)]
    vertices: usize,
}

/// Largest mean distance between the two draped garments accepted (metres).
const MAX_MEAN: f32 = 0.015;
/// Largest 95th-percentile distance accepted (metres).
const MAX_P95: f32 = 0.04;
/// Blender's frame rate for the run, and its cloth steps per frame.
const FPS: u32 = 30;
const QUALITY: u32 = 15;
/// Blender's stiffness of stretch, compression and shear (its units; high:
/// close to cloth2tex's inextensible edges), and of bending.
const STIFFNESS: f32 = 80.0;
const BENDING: f32 = 0.5;
/// Blender's mass per vertex (kg): its default. With the small true masses
/// of an 8k-vertex garment (a fraction of a gram each) its collision
/// response lifts the cloth off the body; the drape's shape depends on
/// the weight over the stiffness, which `STIFFNESS` is chosen for.
const VERTEX_MASS: f32 = 0.3;
/// Blender's collision distance is the cloth's plus the body's: the body
/// keeps this much of cloth2tex's thickness (metres).
const BODY_THICKNESS: f32 = 0.001;
/// Blender's friction against the body (its 0-80 scale) and air damping.
const FRICTION: f32 = 5.0;
const AIR_DAMPING: f32 = 1.0;

/// Runs the check; fails when the garments are further apart than the targets.
pub fn run(args: CheckDrapeArgs) -> Result<()> {
    let template = Template::builtin(&args.template, &cloth2tex_mesh::BuildOptions { vertices: args.vertices, ..Default::default() })?;
    let body = cloth2tex_body::preset(&args.body)?;
    let options = DrapeOptions::default();
    let ours = drape(&template, None, [1.0, 1.0], &body, &options, &mut |_, _, _| {})?;
    println!(
        "cloth2tex: {} steps, {:.1} s, {:.1} mm deepest, stretch p95 {:.1}%",
        ours.outcome.steps,
        ours.seconds,
        ours.checks.deepest_penetration_m * 1e3,
        ours.checks.stretch_p95 * 100.0
    );
    let dir = &args.out;
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    let with = |positions: &[Vec3]| Mesh { positions: positions.to_vec(), ..template.mesh.clone() };
    io::obj::write(&with(&ours.start), dir, "garment_start", None)?;
    io::obj::write(&with(&ours.rest), dir, "garment_rest", None)?;
    io::obj::write(&with(&ours.positions), dir, "garment_cloth2tex", None)?;
    let body_mesh = Mesh {
        positions: body.mesh.positions.clone(),
        faces: body.mesh.triangles.clone(),
        uvs: vec![Vec2::ZERO],
        face_uvs: vec![[0; 3]; body.mesh.triangles.len()],
    };
    io::obj::write(&body_mesh, dir, "body", None)?;
    let m = &options.material;
    let seconds = ours.outcome.simulated_seconds + 1.0;
    let config = serde_json::json!({
        "pinned": ours.pinned_vertices,
        "frames": (seconds * FPS as f32).ceil() as u32,
        "fps": FPS,
        "quality": QUALITY,
        "vertex_mass": VERTEX_MASS,
        "cloth_thickness": m.thickness - BODY_THICKNESS,
        "body_thickness": BODY_THICKNESS,
        "self_thickness": m.self_thickness,
        "friction": FRICTION,
        "stiffness": STIFFNESS,
        "bending": BENDING,
        "air_damping": AIR_DAMPING,
    });
    std::fs::write(dir.join("drape.json"), serde_json::to_string_pretty(&config)?)?;
    let start = std::time::Instant::now();
    let script = data_gen_dir().join("drape_blender.py");
    run_checked(
        Command::new(blender()?).args(["--background", "--factory-startup", "--python"]).arg(&script).arg("--").arg(dir),
        "Blender's cloth simulation",
    )?;
    let theirs = read_vertices(&dir.join("garment_blender.obj"))?;
    if theirs.len() != ours.positions.len() {
        bail!("Blender returned {} vertices for {}", theirs.len(), ours.positions.len());
    }
    let mut d: Vec<f32> = ours.positions.iter().zip(&theirs).map(|(a, b)| a.distance(*b)).collect();
    d.sort_by(f32::total_cmp);
    let mean = d.iter().sum::<f32>() / d.len() as f32;
    let p95 = d[(d.len() - 1) * 95 / 100];
    let blender_cloth = cloth2tex_cloth::Cloth::new(theirs.clone(), template.mesh.faces.clone(), &ours.rest, m.density);
    let blender_checks = cloth2tex_cloth::check(&blender_cloth, &cloth2tex_cloth::Collider::new(&body.mesh.positions, &body.mesh.triangles, 0.008));
    println!(
        "Blender: {:.0} s, {:.1} mm deepest, stretch p95 {:.1}%, {} crossings",
        start.elapsed().as_secs_f64(),
        blender_checks.deepest_penetration_m * 1e3,
        blender_checks.stretch_p95 * 100.0,
        blender_checks.crossings
    );
    println!(
        "distance between the two drapes: mean {:.1} cm (target {:.1}), 95th percentile {:.1} cm (target {:.1})",
        mean * 100.0,
        MAX_MEAN * 100.0,
        p95 * 100.0,
        MAX_P95 * 100.0
    );
    let picture = dir.join("side_by_side.png");
    side_by_side(&with(&ours.positions), &with(&theirs), &body_mesh).save(&picture).with_context(|| format!("{}: cannot write", picture.display()))?;
    println!("wrote {}", picture.display());
    if mean > MAX_MEAN || p95 > MAX_P95 {
        bail!("the drapes differ by more than the targets (mean {:.1} cm, p95 {:.1} cm)", mean * 100.0, p95 * 100.0);
    }
    Ok(())
}

/// The `v` lines of an OBJ file.
fn read_vertices(path: &Path) -> Result<Vec<Vec3>> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}: Blender wrote no result", path.display()))?;
    text.lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| {
            let v: Vec<f32> = l.split_whitespace().map(str::parse).collect::<Result<_, _>>()?;
            Ok(Vec3::new(v[0], v[1], v[2]))
        })
        .collect()
}

/// Front and back of cloth2tex's drape (blue) beside Blender's (orange), on the body (grey).
fn side_by_side(ours: &Mesh, theirs: &Mesh, body: &Mesh) -> RgbaImage {
    let (w, h) = (256, 384);
    let mut out = RgbaImage::from_pixel(4 * w, h, Rgba([255; 4]));
    for (k, (garment, colour)) in [(ours, [60, 110, 200]), (theirs, [230, 130, 40])].into_iter().enumerate() {
        let palette = RgbaImage::from_fn(2, 1, |x, _| if x == 0 { Rgba([colour[0], colour[1], colour[2], 255]) } else { Rgba([190, 190, 190, 255]) });
        let mut scene = garment.clone();
        scene.uvs = vec![Vec2::new(0.25, 0.5), Vec2::new(0.75, 0.5)];
        scene.face_uvs = vec![[0; 3]; garment.faces.len()];
        let base = scene.positions.len() as u32;
        scene.positions.extend(&body.positions);
        scene.faces.extend(body.faces.iter().map(|f| f.map(|v| v + base)));
        scene.face_uvs.extend(body.faces.iter().map(|_| [1; 3]));
        let (lo, hi) = garment.bounds();
        let margin = Vec3::new(0.1, 0.1, 0.1);
        let opts = RenderOptions { material: Material::Texture(&palette), shading: Shading::Headlight, supersample: 2 };
        for (j, view) in Panel::BOTH.into_iter().enumerate() {
            let camera = OrthoCamera::framing(view, lo - margin, hi + margin, w, h, 0.02);
            let img = render(&scene, &camera, &opts);
            let x = (2 * j + k) as u32 * w;
            for (px, py, p) in img.enumerate_pixels() {
                let a = p[3] as f32 / 255.0;
                let c = |i: usize| (p[i] as f32 * a + 255.0 * (1.0 - a)) as u8;
                out.put_pixel(x + px, py, Rgba([c(0), c(1), c(2), 255]));
            }
        }
    }
    out
}
