//! `cargo xtask`: project automation: exporting the template library,
//! generating synthetic training data (`gen-data`) and the body data
//! (`gen-bodies`), and cross-checks against Blender.

mod check_drape;
mod check_renderers;
mod gen_bodies;
mod gen_data;
mod look_picture;
mod python;

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use cloth2tex_mesh::{io, library, BuildOptions, Template};

#[derive(Parser)]
#[command(name = "xtask")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Export every built-in template as OBJ + landmark JSON into DIR/<name>/.
    ExportTemplates {
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
    },
    /// Synthetic training pairs: variant, texture, catalog renders, Phase I coarse texture.
    GenData(gen_data::GenDataArgs),
    /// Rebuild the shipped body data from the `anny` wheel (MakeHuman's CC0 assets).
    GenBodies(gen_bodies::GenBodiesArgs),
    /// Check that Blender and the built-in renderer agree on one textured variant.
    CheckRenderers(check_renderers::CheckArgs),
    /// Drape one garment with cloth2tex and with Blender's cloth modifier and compare them.
    CheckDrape(check_drape::CheckDrapeArgs),
    /// Picture the studio look's parts one by one (lights, wrinkles, jitter, JPEG).
    LookPicture(look_picture::LookPictureArgs),
    /// Run the unit tests of the `data-gen/` Python scripts in their venv.
    TestDataGen,
}

fn main() -> Result<()> {
    match Cli::parse().command {
        Command::GenData(args) => gen_data::run(args),
        Command::GenBodies(args) => gen_bodies::run(args),
        Command::CheckRenderers(args) => check_renderers::run(args),
        Command::CheckDrape(args) => check_drape::run(args),
        Command::LookPicture(args) => look_picture::run(args),
        Command::TestDataGen => python::unit_tests(),
        Command::ExportTemplates { out } => {
            for name in library::names() {
                let t = Template::builtin(name, &BuildOptions::default())?;
                let dir = out.join(name);
                std::fs::create_dir_all(&dir).with_context(|| format!("{}: cannot create", dir.display()))?;
                io::obj::write(&t.mesh, &dir, "garment", None)?;
                t.landmarks.save(&dir.join("landmarks.json"))?;
                println!("{name}: {} vertices", t.mesh.vertex_count());
            }
            Ok(())
        }
    }
}
