//! `coplanc view`: one self-contained HTML page with the cell in 3D and the
//! planned motion (docs/view.md).

use std::path::{Path, PathBuf};

use coplan_driver::Io as _;
use coplan_driver::diagnostics::render::{self, Source};
use coplan_view::ViewError;

use crate::output::{Context, Status};

/// `coplanc view`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A task file (`.coplan`: the cell at START), a program (`coplanc
    /// build`'s `.json`) or a build directory holding one program.
    input: PathBuf,
    /// The page to write.
    #[arg(short = 'o', long = "out", default_value = "view.html")]
    out: PathBuf,
}

/// The JSON programs in a build directory, sorted.
fn programs_in(ctx: &Context, dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().and_then(|x| x.to_str()) == Some("json"))
        .filter(|p| {
            ctx.io
                .read_text(p)
                .is_ok_and(|t| t.contains("\"format\": \"coplan-program\""))
        })
        .collect();
    found.sort();
    Ok(found)
}

/// The program file a directory argument stands for.
fn program_of_dir(ctx: &Context, dir: &Path) -> anyhow::Result<PathBuf> {
    let found = programs_in(ctx, dir)?;
    match found.as_slice() {
        [one] => Ok(one.clone()),
        [] => anyhow::bail!("`{}` holds no coplan program (.json)", dir.display()),
        many => anyhow::bail!(
            "`{}` holds {} programs: name one of {}",
            dir.display(),
            many.len(),
            many.iter()
                .map(|p| format!("`{}`", p.display()))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

pub fn run(ctx: &Context, args: Args) -> anyhow::Result<Status> {
    let input = if args.input.is_dir() {
        program_of_dir(ctx, &args.input)?
    } else {
        args.input.clone()
    };
    let text = ctx.io.read_text(&input)?;
    let search = ctx.search(&input)?;
    let shown = input.display().to_string();
    let is_task = input.extension().and_then(|x| x.to_str()) != Some("json");
    // A task's real variables take the project's values, as in `plan` and `build`.
    let text = if is_task {
        coplan_driver::build::with_project_values(&text, Some(&input), &search).0
    } else {
        text
    };
    let page = if is_task {
        coplan_view::task_page(&text, Some(&input), &search)
    } else {
        coplan_view::program_page(&text, &search)
    };
    let page = match page {
        Ok(page) => page,
        Err(ViewError::Diagnostics(diagnostics)) => {
            let options = render::human::Options { color: ctx.color };
            let source = Source {
                path: &shown,
                text: &text,
            };
            crate::out!(
                "{}",
                render::human::render_all(source, &diagnostics, options)
            );
            crate::outln!("{shown}: no page written");
            return Ok(Status::Errors);
        }
        Err(e) => anyhow::bail!("{shown}: {e}"),
    };
    std::fs::write(&args.out, &page)
        .map_err(|e| anyhow::anyhow!("cannot write `{}`: {e}", args.out.display()))?;
    crate::outln!(
        "{shown}: wrote {} ({:.2} MB)",
        args.out.display(),
        page.len() as f64 / 1e6
    );
    Ok(Status::Clean)
}
