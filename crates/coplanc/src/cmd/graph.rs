//! `coplanc graph FILE --format dot|mermaid|svg|json`.

use std::path::PathBuf;

use coplan_driver::Io as _;
use coplan_driver::diagnostics::render::{self, Source};
use coplan_driver::sema::render as pictures;

use crate::output::{Context, Status};

/// `coplanc graph`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The task file (`.coplan`).
    file: PathBuf,
    /// Output format: `dot` (Graphviz), `mermaid`, `svg` (laid out without
    /// Graphviz) or `json` (nodes, edges, closed chains).
    #[arg(long, value_enum, default_value_t = Format::Dot)]
    format: Format,
    /// Write to this file instead of standard output.
    #[arg(long, short)]
    output: Option<PathBuf>,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum Format {
    Dot,
    Mermaid,
    Svg,
    Json,
}

pub fn run(ctx: &Context, args: Args) -> anyhow::Result<Status> {
    let text = ctx.io.read_text(&args.file)?;
    let search = ctx.search(&args.file)?;
    let analysis = coplan_driver::check_source_at(&text, Some(&args.file), &search);
    let Some(ir) = &analysis.ir else {
        let path = args.file.display().to_string();
        let options = render::human::Options { color: false };
        let errors: Vec<_> = analysis
            .diagnostics
            .iter()
            .filter(|d| d.severity == coplan_driver::diagnostics::Severity::Error)
            .cloned()
            .collect();
        eprint!(
            "{}",
            render::human::render_all(
                Source {
                    path: &path,
                    text: &text
                },
                &errors,
                options
            )
        );
        eprintln!("coplanc: error: `{path}` has syntax errors; no graph drawn");
        return Ok(Status::Errors);
    };
    let picture = match args.format {
        Format::Dot => pictures::dot(ir),
        Format::Mermaid => pictures::mermaid(ir),
        Format::Svg => pictures::svg(ir),
        Format::Json => {
            let mut j = pictures::json(ir);
            j.push('\n');
            j
        }
    };
    match &args.output {
        Some(path) => ctx.io.write_atomic(path, picture.as_bytes())?,
        None => crate::out!("{picture}"),
    }
    Ok(Status::Clean)
}
