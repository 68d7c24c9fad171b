//! `cargo xtask`: project automation. Today it exports the template library
//! (the first step of data generation); `gen-data` lands with its issue.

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
}

fn main() -> Result<()> {
    match Cli::parse().command {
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
