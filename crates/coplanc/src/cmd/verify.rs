//! `coplanc verify`: re-checks emitted programs without the planner.
//!
//! Each JSON program is checked on its own samples; a CSV or RAIL file is
//! read with the JSON of the same stem next to it, compared with it and
//! checked on its own samples. A directory stands for every program in it,
//! recognised by parsing, with the CSV and RAIL files of each.

use std::path::{Path, PathBuf};

use coplan_driver::Io as _;
use coplan_driver::verify::{self, SampleSource, TaskIdentity, VerifyInput, VerifyReport};

use crate::output::{Context, Status};

/// `coplanc verify`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Program files (`.json`, or a `.csv` or `.rail` with its `.json` next
    /// to it) or directories (every program in them with its CSV and RAIL files).
    #[arg(required = true)]
    paths: Vec<PathBuf>,
    /// The CSV joint columns are in degrees.
    #[arg(long)]
    degrees: bool,
    /// The task file the programs must have been built from (same task name,
    /// same text): a program of another task or of an edited task is refused.
    #[arg(long, value_name = "FILE")]
    task: Option<PathBuf>,
}

/// One file to verify, or why a file found cannot be.
enum Item {
    File(PathBuf),
    Unusable(PathBuf, String),
}

fn extension(path: &Path) -> Option<&str> {
    path.extension().and_then(|x| x.to_str())
}

/// The programs of `dir` (the `.json` files that parse as coplan programs),
/// each followed by its CSV and RAIL files; a `.json` that is no JSON at all
/// (a program cut short, say) and a CSV or RAIL file without its program are
/// unusable.
fn items_in(ctx: &Context, dir: &Path) -> anyhow::Result<Vec<Item>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|f| f.is_file())
        .collect();
    files.sort();
    let mut out = Vec::new();
    let mut programs = 0;
    for f in &files {
        match extension(f) {
            Some("json") => match ctx.io.read_text(f).map(|t| verify::is_program_json(&t)) {
                Ok(Ok(true)) => {
                    programs += 1;
                    out.push(Item::File(f.clone()));
                    for ext in ["csv", "rail"] {
                        let other = f.with_extension(ext);
                        if other.is_file() {
                            out.push(Item::File(other));
                        }
                    }
                }
                Ok(Ok(false)) => {}
                Ok(Err(e)) => out.push(Item::Unusable(f.clone(), e.to_string())),
                Err(e) => out.push(Item::Unusable(f.clone(), e.to_string())),
            },
            Some("csv" | "rail") if !verify::json_next_to(f).is_file() => out.push(Item::Unusable(
                f.clone(),
                format!(
                    "no program `{}` next to it",
                    verify::json_next_to(f).display()
                ),
            )),
            _ => {}
        }
    }
    if programs == 0 {
        out.push(Item::Unusable(
            dir.to_path_buf(),
            "no coplan program (`.json`) in this directory".into(),
        ));
    }
    Ok(out)
}

fn items(ctx: &Context, paths: &[PathBuf]) -> anyhow::Result<Vec<Item>> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            out.extend(items_in(ctx, p)?);
        } else {
            out.push(Item::File(p.clone()));
        }
    }
    Ok(out)
}

fn input(ctx: &Context, path: &Path, task: Option<&TaskIdentity>) -> anyhow::Result<VerifyInput> {
    let (json, source) = match extension(path) {
        Some("csv") => (
            verify::json_next_to(path),
            SampleSource::Csv(ctx.io.read_text(path)?),
        ),
        Some("rail") => (
            verify::json_next_to(path),
            SampleSource::Rail(ctx.io.read_text(path)?),
        ),
        _ => (path.to_path_buf(), SampleSource::Json),
    };
    Ok(VerifyInput {
        json: ctx.io.read_text(&json)?,
        source,
        task: task.cloned(),
    })
}

fn ok_line(shown: &str, report: &VerifyReport) -> String {
    let mut line = format!(
        "{shown}: ok: {} samples, {:.3} s, {} collision checks (≤ 1 mm apart), closed chain within {:.4} mm, minimum clearance {:.2} mm",
        report.samples,
        report.duration_s,
        report.collision_checks,
        report.max_chain_error_mm,
        report.min_clearance_mm,
    );
    if report.samples_inside_guard_layer > 0 {
        line.push_str(&format!(
            " ({} samples inside the cell's {:.1} mm guard layer)",
            report.samples_inside_guard_layer, report.guard_layer_mm
        ));
    }
    line.push_str(&format!(", cell `{}`", report.cell));
    if report.task_checked {
        line.push_str(", built from the given task");
    }
    line
}

fn task_identity(ctx: &Context, task: &Path) -> anyhow::Result<TaskIdentity> {
    let text = ctx.io.read_text(task)?;
    let search = ctx.search(task)?;
    Ok(TaskIdentity::of(&text, Some(task), &search))
}

pub fn run(ctx: &Context, args: Args) -> anyhow::Result<Status> {
    let task = args
        .task
        .as_deref()
        .map(|t| task_identity(ctx, t))
        .transpose()?;
    let mut status = Status::Clean;
    for item in items(ctx, &args.paths)? {
        let path = match item {
            Item::File(p) => p,
            Item::Unusable(p, why) => {
                crate::outln!("{}: cannot verify: {why}", p.display());
                status = Status::Failure;
                continue;
            }
        };
        let shown = path.display().to_string();
        let search = ctx.search(&path)?;
        let outcome = input(ctx, &path, task.as_ref())
            .and_then(|i| Ok(verify::verify_input(&i, &search, args.degrees)?));
        match outcome {
            Ok(report) => {
                match &report.violation {
                    None => crate::outln!("{}", ok_line(&shown, &report)),
                    Some(v) => {
                        crate::outln!("{shown}: violation: {v}");
                        status = status.max(Status::Errors);
                    }
                }
                for c in &report.run_time {
                    crate::outln!("  decided by the controller at run time: {c}");
                }
            }
            Err(e) => {
                crate::outln!("{shown}: cannot verify: {e}");
                status = Status::Failure;
            }
        }
    }
    Ok(status)
}
