use std::path::PathBuf;

use coplan_driver::Io as _;
use coplan_driver::diagnostics::Severity;
use coplan_driver::diagnostics::render::{self, Source};

use crate::output::{Context, Status};

/// `coplanc check`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Task files (`.coplan`).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Output format: `human` (rustc style) or `json` (see docs/diagnostics.md).
    #[arg(long, value_enum, default_value_t = Format::Human)]
    format: Format,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum Format {
    Human,
    Json,
}

pub fn run(ctx: &Context, args: Args) -> anyhow::Result<Status> {
    let mut status = Status::Clean;
    let mut checked = Vec::new();
    for path in &args.files {
        match ctx.io.read_text(path) {
            Ok(text) => {
                let analysis = match ctx.search(path) {
                    Ok(search) => coplan_driver::check_source_at(&text, Some(path), &search),
                    Err(e) => {
                        eprintln!("coplanc: error: {e}");
                        status = Status::Failure;
                        continue;
                    }
                };
                if analysis.has_errors() {
                    status = status.max(Status::Errors);
                }
                checked.push((path.display().to_string(), text, analysis.diagnostics));
            }
            Err(e) => {
                eprintln!("coplanc: error: {e}");
                status = Status::Failure;
            }
        }
    }
    match args.format {
        Format::Human => {
            let options = render::human::Options { color: ctx.color };
            let (mut errors, mut warnings) = (0, 0);
            for (path, text, diagnostics) in &checked {
                crate::out!(
                    "{}",
                    render::human::render_all(Source { path, text }, diagnostics, options)
                );
                errors += diagnostics
                    .iter()
                    .filter(|d| d.severity == Severity::Error)
                    .count();
                warnings += diagnostics
                    .iter()
                    .filter(|d| d.severity == Severity::Warning)
                    .count();
            }
            let files = checked.len();
            if errors == 0 && warnings == 0 {
                crate::outln!("checked {files} file(s): no errors");
            } else {
                crate::outln!("checked {files} file(s): {errors} error(s), {warnings} warning(s)");
            }
        }
        Format::Json => {
            let files: Vec<_> = checked
                .iter()
                .map(|(path, text, diagnostics)| (Source { path, text }, diagnostics.as_slice()))
                .collect();
            crate::outln!("{}", render::json::render_files(&files));
        }
    }
    Ok(status)
}
