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
    /// An ENVIRONMENT that names no cell is a warning, not an error (checking tasks without their cells).
    #[arg(long)]
    allow_unknown_environment: bool,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum Format {
    Human,
    Json,
}

pub fn run(ctx: &Context, args: Args) -> anyhow::Result<Status> {
    let options = coplan_driver::CheckOptions {
        allow_unknown_environment: args.allow_unknown_environment,
    };
    let mut status = Status::Clean;
    let mut checked = Vec::new();
    // Files that could not be checked, with why (reported, never counted as checked).
    let mut failed: Vec<(String, String)> = Vec::new();
    for path in &args.files {
        match ctx.io.read_text(path) {
            Ok(text) => {
                let analysis = match ctx.search(path) {
                    Ok(search) => {
                        coplan_driver::check_source_with(&text, Some(path), &search, options)
                    }
                    Err(e) => {
                        eprintln!("coplanc: error: {e}");
                        status = Status::Failure;
                        failed.push((path.display().to_string(), e.to_string()));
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
                failed.push((path.display().to_string(), e.to_string()));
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
            crate::outln!("{}", summary(checked.len(), errors, warnings, failed.len()));
        }
        Format::Json => {
            let files: Vec<_> = checked
                .iter()
                .map(|(path, text, diagnostics)| (Source { path, text }, diagnostics.as_slice()))
                .collect();
            let failures: Vec<(&str, &str)> = failed
                .iter()
                .map(|(p, e)| (p.as_str(), e.as_str()))
                .collect();
            crate::outln!(
                "{}",
                render::json::render_files_and_failures(&files, &failures)
            );
        }
    }
    Ok(status)
}

/// The last line of the human output.
fn summary(files: usize, errors: usize, warnings: usize, unreadable: usize) -> String {
    let findings = if errors == 0 && warnings == 0 {
        "no errors".to_string()
    } else {
        format!("{errors} error(s), {warnings} warning(s)")
    };
    match (files, unreadable) {
        (_, 0) => format!("checked {files} file(s): {findings}"),
        (0, _) => format!("no file checked: {unreadable} file(s) could not be checked"),
        _ => format!(
            "checked {files} file(s): {findings}; {unreadable} more file(s) could not be checked"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::summary;

    #[test]
    fn the_summary_never_calls_an_unchecked_file_clean() {
        assert_eq!(summary(2, 0, 0, 0), "checked 2 file(s): no errors");
        assert_eq!(
            summary(0, 0, 0, 1),
            "no file checked: 1 file(s) could not be checked"
        );
        assert_eq!(
            summary(1, 0, 0, 2),
            "checked 1 file(s): no errors; 2 more file(s) could not be checked"
        );
        assert_eq!(
            summary(1, 2, 1, 0),
            "checked 1 file(s): 2 error(s), 1 warning(s)"
        );
    }
}
