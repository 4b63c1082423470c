use std::path::PathBuf;

use coplan_driver::Io as _;

use crate::output::{Context, Status};

/// `coplanc fmt`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Task files to format in place (written atomically).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Do not write: list the files that would change and exit 1 if any would.
    #[arg(long)]
    check: bool,
}

pub fn run(ctx: &Context, args: Args) -> anyhow::Result<Status> {
    let mut status = Status::Clean;
    for path in &args.files {
        let text = match ctx.io.read_text(path) {
            Ok(text) => text,
            Err(e) => {
                eprintln!("coplanc: error: {e}");
                status = Status::Failure;
                continue;
            }
        };
        let formatted = match coplan_driver::format_source(&text) {
            Ok(f) => f,
            Err(e) => {
                eprintln!(
                    "coplanc: error: {}: {e} (run `coplanc check {}`)",
                    path.display(),
                    path.display()
                );
                status = status.max(Status::Errors);
                continue;
            }
        };
        if formatted == text {
            continue;
        }
        if args.check {
            crate::outln!("would reformat {}", path.display());
            status = status.max(Status::Errors);
        } else if let Err(e) = ctx.io.write_atomic(path, formatted.as_bytes()) {
            eprintln!("coplanc: error: {e}");
            status = Status::Failure;
        } else {
            crate::outln!("formatted {}", path.display());
        }
    }
    Ok(status)
}
