//! `cloth2tex`: the command line. It parses arguments and calls the
//! library crates; every failure is one line on stderr and a non-zero exit.

mod bench;
mod fit_cmd;
mod output;
mod pictures;
mod render_cmd;
mod synthetic;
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
    /// Render a template with a texture into catalog-style front/back images.
    Render(render_cmd::RenderArgs),
    /// Benchmarks that print measured figures.
    #[command(subcommand)]
    Bench(bench::BenchCommand),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Templates(cmd) => templates_cmd::run(cmd),
        Command::Bench(cmd) => bench::run(cmd),
        Command::Fit(args) => fit_cmd::run(args),
        Command::Render(args) => render_cmd::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let chain: Vec<String> = e.chain().map(|c| c.to_string()).collect();
            eprintln!("error: {}", chain.join(": "));
            ExitCode::FAILURE
        }
    }
}
