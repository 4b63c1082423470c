//! coplan-view: the 3D replay page of `coplanc view`.
//!
//! One self-contained HTML file shows a cell in 3D — both arms from their
//! URDF primitives, the tools, the obstacles, the object, named frames as
//! small axes — and plays a built program: play/pause, a time slider in real
//! time with the formal time beside it, speed, the object's path as a line,
//! START/GOAL ghosts, the intermediate goal spaces the planner's path passes
//! through (the program's planning record), the arms' kinematic states, the
//! minimum clearance over time with the closest pair at the cursor. For a
//! task without a build, the page shows the cell at START with START and GOAL.
//!
//! The link poses are computed here by forward kinematics, per displayed
//! frame (at most [`program::FRAMES_PER_SECOND`] per second and
//! [`program::MAX_FRAMES`] in all), so the page needs no kinematics of its
//! own. three.js draws them: the bundle `assets/viewer.js` is built from
//! `js/` by `js/build.sh` and committed (docs/view.md), so building this
//! crate needs no node.
//!
//! The page exposes its state as `window.coplanView` (docs/view.md) for the
//! browser test `tests/view/run.sh`.

mod bodies;
pub mod data;
pub mod page;
pub mod program;
mod task;

use std::path::Path;

use coplan_driver::diagnostics::Diagnostic;
use coplan_driver::verify::VerifyError;
use coplan_driver::world::CellSearchPath;

pub use data::ViewData;
pub use page::{embedded_data, html};
pub use program::program_view;
pub use task::task_view;

/// Why no page could be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ViewError {
    /// The task has errors (the diagnostics say which).
    #[error("the task has errors")]
    Diagnostics(Vec<Diagnostic>),
    /// The task names no ENVIRONMENT.
    #[error("the task names no ENVIRONMENT: there is no cell to show")]
    NoCell,
    /// The task's cell cannot be loaded.
    #[error("{0}")]
    Cell(String),
    /// The JSON program cannot be read or matched to a cell.
    #[error(transparent)]
    Program(#[from] VerifyError),
    /// The page data cannot be serialised.
    #[error("page data: {0}")]
    Json(#[from] serde_json::Error),
}

/// The page of a task file's text.
pub fn task_page(
    text: &str,
    task_path: Option<&Path>,
    search: &CellSearchPath,
) -> Result<String, ViewError> {
    Ok(html(&task_view(text, task_path, search)?)?)
}

/// The page of a JSON program (`coplanc build`'s `.json`).
pub fn program_page(json: &str, search: &CellSearchPath) -> Result<String, ViewError> {
    Ok(html(&program_view(json, search)?)?)
}
