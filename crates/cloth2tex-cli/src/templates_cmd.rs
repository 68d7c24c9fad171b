//! `cloth2tex templates ...`: list, export, landmark pictures and landmark suggestion.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::{Subcommand, ValueEnum};
use cloth2tex::staging::{save_png, staged};
use cloth2tex_fit::write_labelme;
use cloth2tex_mesh::{io, landmarks, library, BuildOptions, Template};
use serde::Serialize;

use crate::pictures;

/// Template subcommands.
#[derive(Subcommand)]
pub enum TemplatesCommand {
    /// Print every built-in template (name, vertices, faces, graph nodes, landmarks, blendshapes).
    List {
        /// Print a JSON array instead of a table.
        #[arg(long)]
        json: bool,
        /// Vertex budget to build with.
        #[arg(long, default_value_t = cloth2tex_mesh::template::DEFAULT_VERTICES, value_parser = crate::ranges::count(100, 200_000))]
        vertices: usize,
    },
    /// Write a template's mesh, landmarks, UV layout picture and preview picture.
    Export {
        /// Built-in category (see `templates list`); omit with --obj.
        name: Option<String>,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Mesh format.
        #[arg(long, value_enum, default_value_t = Format::Obj)]
        format: Format,
        /// Vertex budget of a built-in template.
        #[arg(long, default_value_t = cloth2tex_mesh::template::DEFAULT_VERTICES, value_parser = crate::ranges::count(100, 200_000))]
        vertices: usize,
        /// Deformation-graph nodes per vertex.
        #[arg(long, default_value_t = cloth2tex_mesh::graph::DEFAULT_K, value_parser = crate::ranges::count(1, 32))]
        k: usize,
        /// Your own template mesh instead of a built-in one (needs --landmarks).
        #[arg(long, requires = "landmarks", conflicts_with = "name")]
        obj: Option<PathBuf>,
        /// Landmark JSON of --obj: {"front": {label: vertex}, "back": {...}}.
        #[arg(long)]
        landmarks: Option<PathBuf>,
    },
    /// Picture a category's landmarks (front and back, labelled) and write a
    /// labelme file of its labels to start your own photos' from.
    Landmarks {
        /// Built-in category (see `templates list`).
        name: String,
        /// The picture (PNG).
        #[arg(long)]
        out: PathBuf,
        /// Also write a labelme JSON of the front view's labels, placed as on
        /// the picture's front half (512 x 512): move them onto your photo.
        #[arg(long, value_name = "FILE")]
        labelme: Option<PathBuf>,
    },
    /// Suggest a landmark JSON for your own mesh by transfer from a built-in template.
    SuggestLandmarks {
        /// Your template mesh (OBJ with UVs).
        #[arg(long)]
        obj: PathBuf,
        /// The built-in category it resembles.
        #[arg(long)]
        like: String,
        /// Where to write the landmark JSON.
        #[arg(long)]
        out: PathBuf,
    },
}

/// Side of each view of the landmark picture (pixels).
const LANDMARK_PICTURE: u32 = 512;

/// Mesh file formats.
#[derive(Clone, Copy, ValueEnum)]
pub enum Format {
    /// Wavefront OBJ + MTL.
    Obj,
    /// Binary glTF with morph targets.
    Glb,
}

#[derive(Serialize)]
struct Row {
    name: String,
    vertices: usize,
    faces: usize,
    nodes: usize,
    landmarks: usize,
    blendshapes: usize,
}

/// Runs a template subcommand.
pub fn run(cmd: TemplatesCommand) -> Result<()> {
    match cmd {
        TemplatesCommand::List { json, vertices } => list(json, vertices),
        TemplatesCommand::Export { name, out, format, vertices, k, obj, landmarks } => {
            let opts = BuildOptions { vertices, k, ..Default::default() };
            let template = match (&name, &obj, &landmarks) {
                (Some(n), None, _) => Template::builtin(n, &opts)?,
                (None, Some(o), Some(l)) => Template::from_obj(o, l, &opts)?,
                _ => bail!("give a template name, or --obj with --landmarks"),
            };
            export(&template, &out, format)
        }
        TemplatesCommand::Landmarks { name, out, labelme } => {
            let t = Template::builtin(&name, &BuildOptions::default())?;
            let (picture, front) = pictures::landmarks(&t, LANDMARK_PICTURE);
            picture.save(&out).with_context(|| format!("{}: cannot write", out.display()))?;
            if let Some(path) = &labelme {
                write_labelme(path, &front, "front.jpg", LANDMARK_PICTURE, LANDMARK_PICTURE).with_context(|| format!("{}: cannot write", path.display()))?;
            }
            println!("wrote the {} landmarks of {} to {}", front.len().max(t.landmarks.back.len()), t.name, out.display());
            Ok(())
        }
        TemplatesCommand::SuggestLandmarks { obj, like, out } => {
            let reference = Template::builtin(&like, &BuildOptions::default())?;
            let mesh = io::obj::read(&obj)?;
            let panels = cloth2tex_mesh::template::panels_by_island(&mesh);
            let suggested = landmarks::transfer(&reference.mesh, &reference.landmarks, &mesh, &panels);
            suggested.save(&out)?;
            println!("wrote {} landmarks to {}", suggested.count(), out.display());
            Ok(())
        }
    }
}

fn list(json: bool, vertices: usize) -> Result<()> {
    let opts = BuildOptions { vertices, ..Default::default() };
    let rows = library::names()
        .into_iter()
        .map(|name| {
            let t = Template::builtin(name, &opts)?;
            Ok(Row {
                name: t.name.clone(),
                vertices: t.mesh.vertex_count(),
                faces: t.mesh.face_count(),
                nodes: t.graph.nodes.len(),
                landmarks: t.landmarks.front.len(),
                blendshapes: t.blendshapes.len(),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    if json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
        return Ok(());
    }
    println!("{:<12} {:>8} {:>7} {:>6} {:>9} {:>11}", "name", "vertices", "faces", "nodes", "landmarks", "blendshapes");
    for r in rows {
        println!(
            "{:<12} {:>8} {:>7} {:>6} {:>9} {:>11}",
            r.name, r.vertices, r.faces, r.nodes, r.landmarks, r.blendshapes
        );
    }
    Ok(())
}

fn export(t: &Template, out: &Path, format: Format) -> Result<()> {
    let texture = cloth2tex_raster::draw::checker_texture(1024, 32);
    staged(out, |dir| -> Result<()> {
        let save = |img: &image::RgbaImage, name: &str| {
            let path = dir.join(name);
            img.save(&path).with_context(|| format!("{}: cannot write", path.display()))
        };
        let png = save_png(&texture, &dir.join("texture.png"))?;
        match format {
            Format::Obj => io::obj::write(&t.mesh, dir, "garment", Some("texture.png"))?,
            Format::Glb => {
                io::glb::write(&dir.join("garment.glb"), &t.mesh, &t.blendshapes, Some(&png))?;
            }
        }
        t.landmarks.save(&dir.join("landmarks.json"))?;
        save(&pictures::uv_layout(t, 1024), "uv_layout.png")?;
        save(&pictures::preview(&t.mesh, &texture, 512), "preview.png")?;
        Ok(())
    })?;
    println!(
        "exported {} ({} vertices, {} faces) to {}",
        t.name,
        t.mesh.vertex_count(),
        t.mesh.face_count(),
        out.display()
    );
    Ok(())
}
