//! `check` and `plan` agree on every task of `tasks/` and `tasks/invalid/`:
//! `check` refuses a task (not plannable, or `CP5002`/`CP5003`/`CP5005`/
//! `CP5006`) exactly when planning it would stop before the search, and
//! with the same diagnostics. The planning side here is the planner's path
//! itself: the problem built from the checked IR, then `PlanningTask::plan`
//! with a budget of no world queries past START/GOAL validation.

use std::path::Path;
use std::sync::atomic::AtomicBool;

use coplan_driver::bridge::{self, PlanningTask};
use coplan_driver::diagnostics::Diagnostic;
use coplan_driver::planner::{PlanStatus, Termination};
use coplan_driver::world::CellSearchPath;

mod corpus;

/// The codes of the planner's verdict before its search.
const VERDICT: [&str; 7] = [
    "CP5002", "CP5003", "CP5005", "CP5006", "CP5020", "CP5021", "CP5022",
];

/// What planning refuses before its search: `None` when it would search
/// (or the task never reaches the planner: errors before planning, not in
/// the class, no cell).
fn refused_by_plan(path: &Path, a: &coplan_driver::Analysis) -> Option<Vec<Diagnostic>> {
    let ir = a.ir.as_ref()?;
    let before: Vec<Diagnostic> = a
        .diagnostics
        .iter()
        .filter(|d| !VERDICT.contains(&d.code.code))
        .cloned()
        .collect();
    if coplan_driver::diagnostics::has_errors(&before) || !ir.plannability.is_plannable() {
        return None;
    }
    a.environment.as_ref()?;
    let cell = bridge::load_cell(
        ir.environment.as_deref()?,
        Some(path),
        &CellSearchPath::new(),
    )
    .ok()?;
    let task = match PlanningTask::new(ir, cell) {
        Ok(t) => t,
        Err(d) => return Some(d),
    };
    let mut options = task.default_options();
    options.termination = Termination::checks(0);
    let r = task.plan(&options, 0, &AtomicBool::new(false)).unwrap();
    match r.status {
        PlanStatus::StartInvalid { .. } | PlanStatus::GoalInvalid { .. } => {
            Some(task.failure_diagnostics(&r.status, None))
        }
        _ => None,
    }
}

#[test]
fn check_refuses_exactly_what_plan_refuses_before_searching() {
    let search = CellSearchPath::new();
    let mut failures = Vec::new();
    let mut refused = 0;
    for path in [corpus::task_files(""), corpus::invalid_files()].concat() {
        let text = std::fs::read_to_string(&path).unwrap();
        let a = coplan_driver::check_source_at(&text, Some(&path), &search);
        let from_check: Vec<&Diagnostic> = a
            .diagnostics
            .iter()
            .filter(|d| VERDICT.contains(&d.code.code))
            .collect();
        let from_plan = refused_by_plan(&path, &a).unwrap_or_default();
        if !from_plan.is_empty() {
            refused += 1;
        }
        if from_check != from_plan.iter().collect::<Vec<_>>() {
            failures.push(format!(
                "{}:\n  check {:?}\n  plan  {:?}",
                path.display(),
                from_check.iter().map(|d| &d.message).collect::<Vec<_>>(),
                from_plan.iter().map(|d| &d.message).collect::<Vec<_>>()
            ));
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
    assert!(refused >= 18, "only {refused} tasks refused by the planner");
}
