//! `coplanc verify`: re-checks emitted programs without the planner.

use std::path::{Path, PathBuf};

use coplan_driver::Io as _;
use coplan_driver::verify::{self, VerifyInput};

use crate::output::{Context, Status};

/// `coplanc verify`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Program files (`.json`, or a `.csv` with its `.json` next to it) or
    /// directories (every `.json` program in them, and every `.csv` with a `.json`).
    #[arg(required = true)]
    paths: Vec<PathBuf>,
    /// The CSV joint columns are in degrees.
    #[arg(long)]
    degrees: bool,
}

fn inputs(paths: &[PathBuf]) -> anyhow::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(p)?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| {
                    let ext = f.extension().and_then(|x| x.to_str());
                    ext == Some("json") || (ext == Some("csv") && verify::json_next_to(f).is_file())
                })
                .collect();
            found.sort();
            out.extend(found);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

fn is_program(ctx: &Context, path: &Path) -> bool {
    ctx.io
        .read_text(path)
        .map(|t| t.contains("\"format\": \"coplan-program\""))
        .unwrap_or(false)
}

pub fn run(ctx: &Context, args: Args) -> anyhow::Result<Status> {
    let mut status = Status::Clean;
    for path in inputs(&args.paths)? {
        let search = ctx.search(&path)?;
        let shown = path.display().to_string();
        let is_csv = path.extension().and_then(|x| x.to_str()) == Some("csv");
        if !is_csv && args.paths.iter().any(|p| p.is_dir()) && !is_program(ctx, &path) {
            continue;
        }
        let input = if is_csv {
            let json = verify::json_next_to(&path);
            VerifyInput {
                json: ctx.io.read_text(&json)?,
                csv: Some(ctx.io.read_text(&path)?),
            }
        } else {
            VerifyInput {
                json: ctx.io.read_text(&path)?,
                csv: None,
            }
        };
        match verify::verify_input(&input, &search, args.degrees) {
            Ok(report) => match &report.violation {
                None => crate::outln!(
                    "{shown}: ok: {} samples, {:.3} s, {} collision checks (≤ 1 mm apart), closed chain within {:.4} mm, cell `{}`",
                    report.samples,
                    report.duration_s,
                    report.collision_checks,
                    report.max_chain_error_mm,
                    report.cell
                ),
                Some(v) => {
                    crate::outln!("{shown}: violation: {v}");
                    status = status.max(Status::Errors);
                }
            },
            Err(e) => {
                crate::outln!("{shown}: cannot verify: {e}");
                status = Status::Failure;
            }
        }
    }
    Ok(status)
}
