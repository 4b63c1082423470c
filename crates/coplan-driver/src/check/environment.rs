//! Finding the cell of a task's ENVIRONMENT, and what `check` says when
//! there is none: `CP1010 unknown-environment` (an error, a warning with
//! [`CheckOptions::allow_unknown_environment`](super::CheckOptions)) with the
//! closest cell on the search path, or `CP4001 cell-error` for a cell that
//! exists but does not load.

use std::path::Path;

use coplan_diagnostics::{Diagnostic, Severity};
use coplan_sema::codes::UNKNOWN_ENVIRONMENT;
use coplan_syntax::ast::Ident;
use coplan_world::{Cell, CellError, CellSearchPath};

use super::CELL_ERROR;

/// At most this many cell names are listed when none is close to the name.
const LISTED_CELLS: usize = 8;

/// The cell the ENVIRONMENT `name` names, or the diagnostic that says why
/// there is none. `task_path` (when known) adds the task's directory and its
/// `coplan.toml` to `search`.
pub(super) fn find_cell(
    name: &Ident,
    task_path: Option<&Path>,
    search: &CellSearchPath,
    unknown_severity: Severity,
) -> Result<Cell, Box<Diagnostic>> {
    let search = match task_path.and_then(Path::parent) {
        Some(dir) => {
            let dir = if dir.as_os_str().is_empty() {
                Path::new(".")
            } else {
                dir
            };
            search.clone().discover_from(dir)
        }
        None => Ok(search.clone()),
    };
    let search = search.map_err(|e| Box::new(cell_error(name, &e)))?;
    let found = search.load(&name.text);
    found.map_err(|e| {
        Box::new(match e {
            CellError::NotFound { searched, .. } => {
                let message = format!("no cell named `{}` in the cell search path", name.text);
                let d = unknown(name, unknown_severity, message, &search);
                if searched.is_empty() {
                    d
                } else {
                    d.with_note(format!("searched: {}", searched.join(", ")))
                }
            }
            CellError::InvalidName { reason, .. } => {
                let message = format!("`{}` cannot name a cell: {reason}", name.text);
                unknown(name, unknown_severity, message, &search)
            }
            e => cell_error(name, &e),
        })
    })
}

/// `CP1010` at the name, with the closest cell of the search path as the
/// fix, or the list of cells when none is close.
fn unknown(
    name: &Ident,
    severity: Severity,
    message: String,
    search: &CellSearchPath,
) -> Diagnostic {
    let cells = search.cell_names();
    let mut d = Diagnostic::new(UNKNOWN_ENVIRONMENT.code, severity, name.span, message);
    match coplan_syntax::suggest::did_you_mean(&name.text, cells.iter().map(String::as_str)) {
        Some(s) => {
            d = d
                .with_help(format!("did you mean the cell `{s}`?"))
                .with_suggestion(format!("replace with `{s}`"), name.span, s);
        }
        None if cells.is_empty() => {
            d = d.with_help("no cell is on the search path: add its directory with `--cell-path DIR` or `[cells] path` in `coplan.toml`");
        }
        None => {
            let shown: Vec<String> = cells
                .iter()
                .take(LISTED_CELLS)
                .map(|c| format!("`{c}`"))
                .collect();
            let more = cells.len().saturating_sub(LISTED_CELLS);
            let tail = if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            };
            d = d.with_help(format!(
                "the cells on the search path are {}{tail}",
                shown.join(", ")
            ));
        }
    }
    d.with_note(
        "effectors, objects and named frames were not checked against a cell; \
         `coplanc check --allow-unknown-environment` checks tasks without their cells",
    )
}

fn cell_error(name: &Ident, e: &CellError) -> Diagnostic {
    Diagnostic::error(
        CELL_ERROR.code,
        name.span,
        format!("the cell `{}` cannot be loaded: {e}", name.text),
    )
}
