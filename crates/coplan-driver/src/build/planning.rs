//! The planning call of a build: the planner with the build's seed and
//! budgets (or, for a prescribed object motion, the follower of `follow`),
//! its path, the path's kinematic states and the task's two robots.

use coplan_diagnostics::{Diagnostic, Span};
use coplan_plan::{PlanStatus, Termination};
use coplan_world::KinematicState;

use super::{Arms, BuildOptions, RunControl};
use crate::bridge::{self, PlanningTask};

/// A solved planning problem.
pub(crate) struct Planned {
    /// The planner's path.
    pub path: coplan_plan::Path,
    /// The planner's figures.
    pub stats: coplan_plan::PlanStats,
    /// Both arms' kinematic states along the path.
    pub states: [KinematicState; 2],
    /// True when the path follows a prescribed motion: its samples lie on
    /// the motion and are not smoothed.
    pub followed: bool,
}

/// Plans the task with the build's seed, check budget and wall-clock guard,
/// reporting the planner's phases to `control`.
pub(crate) fn plan(
    task: &PlanningTask,
    options: &BuildOptions,
    control: RunControl<'_>,
    anchor: Span,
) -> Result<Planned, Vec<Diagnostic>> {
    let setup_error = |message: String| {
        vec![Diagnostic::error(
            bridge::codes::SETUP_ERROR.code,
            anchor,
            message,
        )]
    };
    let mut planner = task.default_options();
    planner.termination = Termination {
        max_time: Some(options.time_budget),
        max_checks: Some(options.max_checks),
        ..Termination::time(options.time_budget)
    };
    let followed = task.trajectory.is_some();
    let result = match &task.trajectory {
        Some(curve) => {
            (control.progress)(super::Phase::Planning);
            let f = super::follow::follow(task, curve, control.cancel);
            if !f.diagnostics.is_empty() {
                return Err(f.diagnostics);
            }
            f.result
        }
        None => {
            crate::plan::plan_on_threads(task, &planner, options.seed, options.threads, control)
                .map_err(|e| setup_error(format!("the planner refuses the problem: {e}")))?
                .result
        }
    };
    let path = match (&result.status, result.path) {
        (PlanStatus::Solved, Some(p)) => p,
        (status, _) => {
            let mut d =
                task.failure_diagnostics(status, Some(options.time_budget.as_secs_f64() * 1000.0));
            if d.is_empty() {
                d = setup_error("planning did not finish (cancelled)".into());
            }
            return Err(d);
        }
    };
    let states = task
        .kinematic_states(path.state)
        .ok_or_else(|| setup_error("the planner returned an unknown kinematic state".into()))?;
    Ok(Planned {
        path,
        stats: result.stats,
        states,
        followed,
    })
}

/// The task's two robots in the cell.
pub(crate) fn arms<'a>(task: &'a PlanningTask, anchor: Span) -> Result<Arms<'a>, Vec<Diagnostic>> {
    let cells: Vec<&coplan_world::CellRobot> = task
        .robots
        .iter()
        .filter_map(|n| task.cell.robot(n))
        .collect();
    <Arms<'a>>::try_from(cells).map_err(|_| {
        vec![Diagnostic::error(
            bridge::codes::SETUP_ERROR.code,
            anchor,
            "the task's robots are not in the cell",
        )]
    })
}
