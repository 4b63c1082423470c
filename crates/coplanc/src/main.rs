//! `coplanc`: the command-line front end of coplan.
//!
//! Exit codes: 0 clean, 1 diagnostics with errors (or `fmt --check` found
//! unformatted files), 2 usage or I/O error.

mod cmd;
mod output;
mod progress;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

const AFTER_HELP: &str = "\
Exit codes:
  0  clean: no errors (warnings and information may have been printed)
  1  the input has errors (diagnostics were printed), or `fmt --check` found files to reformat
  2  usage error, or a file could not be read or written

Colours follow the terminal; set NO_COLOR or pass --color never to turn them off.";

/// The coplan compiler for cooperating-manipulator tasks.
#[derive(Debug, Parser)]
#[command(name = "coplanc", version, about, after_help = AFTER_HELP, propagate_version = true)]
struct Cli {
    /// When to colour output.
    #[arg(long, global = true, value_enum, default_value_t = output::ColorChoice::Auto)]
    color: output::ColorChoice,
    /// A directory of cells (ENVIRONMENTs) searched before the `coplan.toml`
    /// directories and the shipped cells; may be given several times.
    #[arg(long = "cell-path", global = true, value_name = "DIR")]
    cell_path: Vec<std::path::PathBuf>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Check task files: syntax, names, graph, types and units, consistency.
    Check(cmd::check::Args),
    /// Format task files in the canonical layout.
    Fmt(cmd::fmt::Args),
    /// Print the syntax tree of a task file (for debugging grammars).
    Parse(cmd::parse::Args),
    /// Draw the relation graph of a task (closed chains highlighted).
    Graph(cmd::graph::Args),
    /// Explain a diagnostic code, or print the documentation of all codes.
    Explain(cmd::explain::Args),
    /// Plan a task: a synchronous, collision-free path for both arms.
    Plan(cmd::plan::Args),
    /// Measure the free fraction of a task's configuration space (thesis 6.8).
    Cspace(cmd::cspace::Args),
    /// Build tasks: plan, time-scale and write controller programs (RAIL, CSV, JSON).
    Build(cmd::build::Args),
    /// Verify emitted programs without the planner: limits, closed chain, collisions, START/GOAL.
    Verify(cmd::verify::Args),
    /// Write one self-contained HTML page: the cell in 3D and the planned motion.
    View(cmd::view::Args),
    /// Plan tasks many times and report the thesis's figures (6.8) side by side.
    Bench(cmd::bench::Args),
    /// Run the language server (LSP over stdio), as `coplan-lsp` does.
    Lsp(cmd::lsp::Args),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return match e.kind() {
                clap::error::ErrorKind::DisplayHelp | clap::error::ErrorKind::DisplayVersion => {
                    ExitCode::SUCCESS
                }
                _ => ExitCode::from(2),
            };
        }
    };
    let ctx = output::Context::new(cli.color, cli.cell_path);
    let result = match cli.command {
        Command::Check(args) => cmd::check::run(&ctx, args),
        Command::Fmt(args) => cmd::fmt::run(&ctx, args),
        Command::Parse(args) => cmd::parse::run(&ctx, args),
        Command::Graph(args) => cmd::graph::run(&ctx, args),
        Command::Explain(args) => cmd::explain::run(&ctx, args),
        Command::Lsp(args) => cmd::lsp::run(&ctx, args),
        Command::Plan(args) => cmd::plan::run(&ctx, args),
        Command::Cspace(args) => cmd::cspace::run(&ctx, args),
        Command::Bench(args) => cmd::bench::run(&ctx, args),
        Command::Build(args) => cmd::build::run(&ctx, args),
        Command::Verify(args) => cmd::verify::run(&ctx, args),
        Command::View(args) => cmd::view::run(&ctx, args),
    };
    match result {
        Ok(status) => ExitCode::from(status as u8),
        Err(e) => {
            eprintln!("coplanc: error: {e:#}");
            ExitCode::from(2)
        }
    }
}
