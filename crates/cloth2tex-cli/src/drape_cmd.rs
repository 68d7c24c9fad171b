//! `cloth2tex drape`: a garment folder that `fit` wrote, draped on a body.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use cloth2tex::TryOn;

use crate::drape_args::{summary, with_progress, DrapeArgs};
use crate::page_args::PageArgs;

/// Arguments of `cloth2tex drape`.
#[derive(Args)]
#[command(after_help = "Examples:
  cloth2tex drape out/shirt --body female-m --out out/tryon
  cloth2tex drape out/shirt --body male --height 182 --chest 104 --waist 90 --out out/tryon
  cloth2tex drape out/shirt --body me.glb --garment-size L --out out/tryon")]
pub struct DrapeCmdArgs {
    /// The garment: a folder that `cloth2tex fit` wrote.
    dir: PathBuf,
    /// The body: a preset (`bodies list`), `female` or `male` built to
    /// --height/--chest/--waist/--hips, or your own .obj/.glb/.gltf
    /// standing in an A-pose (y up, facing +z).
    #[arg(long)]
    body: String,
    /// The body and the garment's size.
    #[command(flatten)]
    drape: DrapeArgs,
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
    /// The HTML page.
    #[command(flatten)]
    page: PageArgs,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// Runs `cloth2tex drape`.
pub fn run(args: DrapeCmdArgs) -> Result<()> {
    let options = args.drape.options()?;
    let body = args.drape.body(&args.body)?;
    let mut tryon = with_progress(args.quiet, |progress| TryOn::from_folder(&args.dir, &body, &options, progress))?;
    tryon.page = args.page.page();
    tryon.save(&args.out)?;
    if !args.quiet {
        println!("{}", summary(&tryon));
        println!("wrote {}", args.out.display());
    }
    Ok(())
}
