//! The plannability verdict that `check` and `plan` share.
//!
//! The semantic phase decides whether a task is in the planner's class by
//! its structure (`CP5001`, no cell needed). Past that, [`planning_verdict`]
//! does what `plan` does before its search, with the same code: it builds
//! the planning problem ([`PlanningTask::new`]: `CP5005` for a constraint the
//! problem cannot express, `CP5006` for a world that cannot be built) and
//! lets the planner check START and GOAL in every composite kinematic state
//! ([`PlanningTask::endpoint_diagnostics`]: `CP5002`, `CP5003`, with the
//! reach of an arm that cannot get there). So `check` refuses exactly what
//! `plan` would refuse before searching.

use std::sync::atomic::AtomicBool;

use coplan_diagnostics::Diagnostic;
use coplan_plan::{PlanStatus, ProblemError, Termination};
use coplan_sema::ir::TaskIr;
use coplan_world::Cell;

use super::{PlanningTask, codes};

impl PlanningTask {
    /// The planner's own check of START and GOAL before its search: the
    /// planner runs with a budget of no world queries past that check, so
    /// it validates START (and GOAL) in every planner state and stops.
    /// Empty when some state admits both. A prescribed object motion is
    /// followed instead (`CP5002`, `CP5010`).
    pub fn endpoint_diagnostics(&self) -> Vec<Diagnostic> {
        if let Some(motion) = &self.trajectory {
            // A prescribed motion is not searched: following it is the check.
            return crate::build::follow::follow(self, motion, &AtomicBool::new(false)).diagnostics;
        }
        let mut options = self.default_options();
        options.termination = Termination::checks(0);
        let Ok(mut world) = self.world() else {
            return vec![self.problem_refused(&ProblemError::NoKinematicStates)];
        };
        let cancel = AtomicBool::new(false);
        match coplan_plan::plan(&self.problem, &mut world, &options, 0, &cancel) {
            Ok(r) => match r.status {
                PlanStatus::StartInvalid { .. } | PlanStatus::GoalInvalid { .. } => {
                    self.failure_diagnostics(&r.status, None)
                }
                _ => Vec::new(),
            },
            Err(e) => vec![self.problem_refused(&e)],
        }
    }

    /// `CP5006` at the object relation: the planner refuses the problem.
    pub fn problem_refused(&self, e: &ProblemError) -> Diagnostic {
        Diagnostic::error(
            codes::SETUP_ERROR.code,
            self.sources.object_relation,
            format!("the planner refuses the problem: {e}"),
        )
    }
}

/// What the planner refuses of a checked task before its search, in `cell`:
/// nothing for a task outside the class (the semantic phase said so), else
/// the diagnostics of the problem's construction or of START/GOAL.
pub fn planning_verdict(ir: &TaskIr, cell: Cell) -> Vec<Diagnostic> {
    if !ir.plannability.is_plannable() {
        return Vec::new();
    }
    match PlanningTask::new(ir, cell) {
        Ok(task) => task.endpoint_diagnostics(),
        Err(diagnostics) => diagnostics,
    }
}
