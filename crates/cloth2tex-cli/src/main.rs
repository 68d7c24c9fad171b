//! `cloth2tex`: the command line. It parses arguments and calls the
//! library crates; every failure is one line on stderr and a non-zero exit.

mod batch_cmd;
mod bench;
mod bodies_cmd;
mod drape_args;
mod drape_cmd;
mod eval_cmd;
mod fit_cmd;
mod inpaint_args;
mod item_lock;
mod lettering;
mod optimizer_arg;
mod page_args;
mod pictures;
mod ranges;
mod render_cmd;
mod templates_cmd;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Turns garment catalog photos into textured 3D garments.
#[derive(Parser)]
#[command(name = "cloth2tex", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Garment templates: list, export, suggest landmarks for your own mesh.
    #[command(subcommand)]
    Templates(templates_cmd::TemplatesCommand),
    /// Fit a garment template to a front/back photo pair: textured 3D garment out.
    Fit(fit_cmd::FitArgs),
    /// Drape a fitted garment (a folder `fit` wrote) on a body: try-on folder out.
    Drape(drape_cmd::DrapeCmdArgs),
    /// The built-in bodies: presets and their measurements.
    #[command(subcommand)]
    Bodies(bodies_cmd::BodiesCommand),
    /// Fit every pair of a manifest (CSV or JSONL), past failures, resumable, shardable.
    Batch(batch_cmd::BatchArgs),
    /// Render a template with a texture into catalog-style front/back images.
    Render(render_cmd::RenderArgs),
    /// Compare texture recovery and inpainting methods on a synthetic test set (and real pairs).
    Eval(eval_cmd::EvalArgs),
    /// Benchmarks that print measured figures.
    #[command(subcommand)]
    Bench(bench::BenchCommand),
}

/// Keeps freed memory in the process for reuse: by default glibc hands
/// large buffers (every image-sized tensor) back to the kernel on free and
/// pays page faults to zero fresh pages for the next one.
fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only changes allocator thresholds; called before any threads start.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 1 << 30);
        libc::mallopt(libc::M_TRIM_THRESHOLD, i32::MAX);
    }
}

fn main() -> ExitCode {
    keep_freed_memory();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Templates(cmd) => templates_cmd::run(cmd),
        Command::Bench(cmd) => bench::run(cmd),
        Command::Fit(args) => fit_cmd::run(args),
        Command::Drape(args) => drape_cmd::run(args),
        Command::Bodies(cmd) => bodies_cmd::run(cmd),
        Command::Render(args) => render_cmd::run(args),
        Command::Batch(args) => batch_cmd::run(args),
        Command::Eval(args) => eval_cmd::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", cloth2tex::staging::chain(&*e));
            ExitCode::FAILURE
        }
    }
}
