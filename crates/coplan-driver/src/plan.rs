//! Planning a task: the seam between the front ends (`coplan-lsp` on save,
//! later `coplanc plan`/`build`) and the planner bridge (`coplan-world` ↔
//! `coplan-plan`).
//!
//! [`plan_source`] checks a task text and, when it is inside the planner's
//! class, plans it within a time budget, watching a cancellation flag. The
//! planner bridge is not part of the driver yet: until it is, a plannable task
//! gives [`PlanOutcome::Unavailable`], and everything around it (background
//! execution, progress, cancellation, publishing the outcome) is already in
//! place and tested. What the bridge fills in is listed on [`plan_analysis`].

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use coplan_diagnostics::{Code, CodeInfo, Diagnostic, Severity, Span};
use coplan_sema::ir::{Plannability, TaskIr};
use coplan_world::CellSearchPath;

use crate::Analysis;

/// The outcome of a planning run, reported at the object relation.
pub const PLAN_OUTCOME: CodeInfo = CodeInfo {
    code: Code {
        code: "CP5100",
        name: "plan-outcome",
    },
    severity: Severity::Info,
    summary: "What the planner did with the task: planned (with time, intermediate goal spaces and kinematic states), not planned, or not available.",
    why: "The language server plans a task on save and reports the outcome where the task's object relation is; `coplanc plan` prints the same.",
    example: "Transport : START : (94, -112, 1027, 0, 0, 0) AND GOAL : (94, 900, 1027, 0, 0, 0)",
    fix: "Nothing to fix for a success; for a failure see the diagnostics of the planning phase at the relations they name.",
};

/// The codes of the planning seam.
pub const CODES: &[CodeInfo] = &[PLAN_OUTCOME];

/// How to plan.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanOptions {
    /// Wall-clock budget of one run.
    pub time_budget: Duration,
    /// The seed of the planner's random numbers (runs are reproducible).
    pub seed: u64,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            time_budget: Duration::from_secs(10),
            seed: 0,
        }
    }
}

/// What a successful run found.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanReport {
    /// Wall-clock planning time.
    pub planning_time: Duration,
    /// Intermediate goal spaces created by the global strategy.
    pub intermediate_goal_spaces: usize,
    /// The composite kinematic states of the path, in order (e.g. `Puma_1: right/up/noflip`).
    pub kinematic_states: Vec<String>,
    /// Nodes of the planner's graphs.
    pub nodes: usize,
    /// Where to report (the object–world relation).
    pub anchor: Span,
}

/// The outcome of [`plan_source`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum PlanOutcome {
    /// A path was found.
    Planned(PlanReport),
    /// The planner ran and failed; the diagnostics point at the responsible
    /// relations (START invalid in every kinematic state with the reasons,
    /// GOAL invalid, budget exhausted).
    Failed {
        /// The planning-phase diagnostics (`CP5xxx`).
        diagnostics: Vec<Diagnostic>,
    },
    /// The task was not planned: it has errors, or it is outside the
    /// planner's class (the check diagnostics say why).
    NotPlanned {
        /// Why, in one line.
        reason: String,
        /// Where to report.
        anchor: Span,
    },
    /// The run was cancelled (the document changed); nothing to report.
    Cancelled,
    /// The task is plannable but no planner is available in this build.
    Unavailable {
        /// Why.
        reason: String,
        /// Where to report (the object–world relation).
        anchor: Span,
    },
}

impl PlanOutcome {
    /// One line for a code lens or a status bar.
    pub fn summary(&self) -> String {
        match self {
            PlanOutcome::Planned(r) => format!(
                "planned in {:.2} s: {} intermediate goal space(s), kinematic states {}",
                r.planning_time.as_secs_f64(),
                r.intermediate_goal_spaces,
                if r.kinematic_states.is_empty() {
                    "-".to_string()
                } else {
                    r.kinematic_states.join(" → ")
                }
            ),
            PlanOutcome::Failed { diagnostics } => match diagnostics.first() {
                Some(d) => format!("planning failed: {}", d.message),
                None => "planning failed".to_string(),
            },
            PlanOutcome::NotPlanned { reason, .. } => format!("not planned: {reason}"),
            PlanOutcome::Cancelled => "planning cancelled".to_string(),
            PlanOutcome::Unavailable { reason, .. } => format!("not planned: {reason}"),
        }
    }

    /// The diagnostics that report the outcome (an information at the
    /// object relation, or the failure's diagnostics).
    pub fn diagnostics(&self) -> Vec<Diagnostic> {
        let info = |anchor: Span, msg: String| {
            vec![Diagnostic::new(
                PLAN_OUTCOME.code,
                Severity::Info,
                anchor,
                msg,
            )]
        };
        match self {
            PlanOutcome::Planned(r) => info(r.anchor, self.summary()),
            PlanOutcome::Failed { diagnostics } => diagnostics.clone(),
            PlanOutcome::NotPlanned { anchor, .. } | PlanOutcome::Unavailable { anchor, .. } => {
                info(*anchor, self.summary())
            }
            PlanOutcome::Cancelled => Vec::new(),
        }
    }
}

/// Checks and plans one task text (see [`plan_analysis`]). Runs on the
/// caller's thread; front ends run it in the background.
pub fn plan_source(
    text: &str,
    task_path: Option<&Path>,
    search: &CellSearchPath,
    options: &PlanOptions,
    cancel: &AtomicBool,
) -> PlanOutcome {
    if cancel.load(Ordering::Relaxed) {
        return PlanOutcome::Cancelled;
    }
    let analysis = crate::check_source_at(text, task_path, search);
    plan_analysis(&analysis, options, cancel)
}

/// Plans a checked task.
///
/// What the planner bridge fills in (the only place that changes):
/// 1. from `analysis.ir.plannability` (a [`coplan_sema::ir::PlanningSpec`])
///    and the cell loaded for `analysis.environment`, build the planning
///    problem (`coplan-world`'s two-arm closed-chain validity checker and
///    motion validator, goal space from the GOAL or the time-dependent
///    effector relation);
/// 2. run `coplan-plan` with `options.time_budget`, `options.seed` and a
///    termination condition that also stops when `cancel` becomes true
///    (return [`PlanOutcome::Cancelled`] then);
/// 3. map the status: success → [`PlanOutcome::Planned`] with the planning
///    time, the number of intermediate goal spaces, the kinematic states along
///    the path and the anchor [`anchor`] gives; invalid START/GOAL or budget
///    exhausted → [`PlanOutcome::Failed`] with `CP5xxx` diagnostics at the
///    responsible relation naming the colliding link pairs or the joint at
///    its limit per kinematic state;
/// 4. register its codes (and [`CODES`]) in [`crate::all_codes`] and
///    regenerate `docs/diagnostics.md`.
pub fn plan_analysis(
    analysis: &Analysis,
    _options: &PlanOptions,
    cancel: &AtomicBool,
) -> PlanOutcome {
    if cancel.load(Ordering::Relaxed) {
        return PlanOutcome::Cancelled;
    }
    let Some(ir) = &analysis.ir else {
        return PlanOutcome::NotPlanned {
            reason: "the task has syntax errors".into(),
            anchor: first_line(analysis),
        };
    };
    let anchor = anchor(ir).unwrap_or_else(|| first_line(analysis));
    if analysis.has_errors() {
        return PlanOutcome::NotPlanned {
            reason: "the task has errors".into(),
            anchor,
        };
    }
    match &ir.plannability {
        Plannability::NotPlannable { reasons } => PlanOutcome::NotPlanned {
            reason: reasons
                .first()
                .map_or("outside the planner's class".to_string(), |(r, _)| {
                    r.describe().to_string()
                }),
            anchor,
        },
        Plannability::Plannable(_) => {
            if analysis.environment.is_none() {
                return PlanOutcome::NotPlanned {
                    reason: format!(
                        "the cell `{}` was not found",
                        ir.environment.as_deref().unwrap_or("?")
                    ),
                    anchor,
                };
            }
            PlanOutcome::Unavailable {
                reason: "the task is plannable, but this build has no planner bridge yet".into(),
                anchor,
            }
        }
    }
}

/// Where a plan outcome is reported: the name of the object–world relation
/// of a plannable task, else the first relation's edge.
pub fn anchor(ir: &TaskIr) -> Option<Span> {
    match &ir.plannability {
        Plannability::Plannable(spec) => {
            ir.relations.get(spec.object_relation).map(|r| r.edge_span)
        }
        Plannability::NotPlannable { reasons } => reasons
            .first()
            .map(|(_, s)| *s)
            .or_else(|| ir.relations.first().map(|r| r.edge_span)),
    }
}

fn first_line(analysis: &Analysis) -> Span {
    analysis
        .parse
        .ast
        .name
        .as_ref()
        .map_or(Span::empty(0), |n| n.span)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn transport() -> String {
        std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../tasks/transport.coplan"
        ))
        .unwrap()
    }

    #[test]
    fn plannable_task_reports_the_missing_bridge_at_its_object_relation() {
        let text = transport();
        let out = plan_source(
            &text,
            None,
            &CellSearchPath::new(),
            &PlanOptions::default(),
            &AtomicBool::new(false),
        );
        let PlanOutcome::Unavailable { anchor, .. } = &out else {
            panic!("{out:?}");
        };
        assert!(text[anchor.start..anchor.end].starts_with("Transport"));
        let d = out.diagnostics();
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].code.code, "CP5100");
    }

    #[test]
    fn cancelled_before_start_reports_nothing() {
        let out = plan_source(
            &transport(),
            None,
            &CellSearchPath::new(),
            &PlanOptions::default(),
            &AtomicBool::new(true),
        );
        assert_eq!(out, PlanOutcome::Cancelled);
        assert!(out.diagnostics().is_empty());
    }

    #[test]
    fn broken_task_is_not_planned() {
        let out = plan_source(
            "TASK: T\nGRAPH:\n  X : -> \n",
            None,
            &CellSearchPath::new(),
            &PlanOptions::default(),
            &AtomicBool::new(false),
        );
        assert!(matches!(out, PlanOutcome::NotPlanned { .. }), "{out:?}");
    }
}
