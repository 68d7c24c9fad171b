//! `cargo xtask gen-bodies`: rebuilds the body data that `cloth2tex drape`
//! ships (`crates/cloth2tex-body/data/bodies.bin`) from the `anny` wheel
//! on PyPI (Apache-2.0 code, CC0 MakeHuman assets), with
//! `data-gen/make_bodies.py` (Python's standard library only).

use std::path::PathBuf;
use std::process::Command;

use anyhow::{Context, Result};

use crate::python::{data_gen_dir, run_checked};

/// The `anny` release the shipped data is made from.
pub const ANNY: &str = "anny==0.6.2";

/// Arguments of `cargo xtask gen-bodies`.
#[derive(clap::Args)]
pub struct GenBodiesArgs {
    /// Where to write the data (default: the file the binary embeds).
    #[arg(long)]
    out: Option<PathBuf>,
    /// A downloaded `anny` wheel to read instead of fetching it from PyPI.
    #[arg(long)]
    wheel: Option<PathBuf>,
}

/// Runs `cargo xtask gen-bodies`.
pub fn run(args: GenBodiesArgs) -> Result<()> {
    let repo = data_gen_dir().parent().context("data-gen has a parent")?.to_path_buf();
    let out = args.out.unwrap_or_else(|| repo.join("crates/cloth2tex-body/data/bodies.bin"));
    let wheel = match args.wheel {
        Some(w) => w,
        None => {
            let dir = std::env::temp_dir().join(format!("cloth2tex-anny-{}", std::process::id()));
            std::fs::create_dir_all(&dir)?;
            run_checked(Command::new("python3").args(["-m", "pip", "download", "--quiet", "--no-deps", ANNY, "-d"]).arg(&dir), "pip download anny")?;
            let found = std::fs::read_dir(&dir)?.filter_map(|e| e.ok().map(|e| e.path())).find(|p| p.extension().is_some_and(|e| e == "whl"));
            found.with_context(|| format!("{}: pip left no wheel", dir.display()))?
        }
    };
    let before = std::fs::read(&out).ok();
    run_checked(Command::new("python3").arg(data_gen_dir().join("make_bodies.py")).arg(&wheel).arg(&out), "make_bodies.py")?;
    let after = std::fs::read(&out).with_context(|| format!("{}: not written", out.display()))?;
    let same = before.as_deref() == Some(&after[..]);
    println!("wrote {} ({} bytes){}", out.display(), after.len(), if same { ", identical to the file it replaced" } else { "" });
    Ok(())
}
