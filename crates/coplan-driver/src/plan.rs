//! Planning a task: the seam between the front ends (`coplan-lsp` on save,
//! `coplanc plan` and `bench`) and the planner bridge (`coplan-world` ↔
//! `coplan-plan`).
//!
//! [`plan_task`] is the one way a prepared task is planned: the
//! [`PlannerSwitches`] of the command line become [`PlannerOptions`], the
//! planner plans and simplifies, and a failure gets its diagnostics.
//! [`Summary`] gives the bench's figures over seeds.
//!
//! [`plan_source`] checks a task text and, when it is inside the planner's
//! class, plans it within a time budget, watching a cancellation flag: the
//! cell of its ENVIRONMENT is loaded, [`crate::bridge::PlanningTask`] builds
//! the planning problem and the two-arm world, `coplan-plan` plans, and the
//! status becomes a [`PlanOutcome`] (a failure carries `CP5xxx` diagnostics at
//! the responsible relation).

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use coplan_diagnostics::{Code, CodeInfo, Diagnostic, Severity, Span};
use coplan_plan::{
    GoalMode, PlanResult, PlanStatus, PlannerOptions, ProblemError, Termination, Weighting,
};
use coplan_sema::ir::{Plannability, TaskIr};
use coplan_world::{CellSearchPath, Reason};

use crate::Analysis;
use crate::bridge::PlanningTask;
use crate::build::{Phase, RunControl};
use crate::parallel;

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
    /// Ablations and a check budget; the defaults plan as the planner does.
    pub switches: PlannerSwitches,
    /// Threads of the search ([`crate::parallel`]); 1 is the sequential
    /// planner.
    pub threads: usize,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            time_budget: Duration::from_secs(10),
            seed: 0,
            switches: PlannerSwitches::default(),
            threads: 1,
        }
    }
}

/// The planner switches of the command line and the bench: ablations of the
/// seed's claims and a check budget. The defaults are the planner's defaults.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PlannerSwitches {
    /// Intermediate goal configurations instead of goal spaces (thesis 6.4, 6.7.2).
    pub goal_configurations: bool,
    /// Fixed instead of adaptive weighting of the attraction (thesis 6.6.4).
    pub fixed_weighting: bool,
    /// No sliding along obstacles (thesis 6.6.2).
    pub no_sliding: bool,
    /// Sliding without the steps that drop coordinates of a colliding step.
    pub no_component_slides: bool,
    /// Sliding without repeating the last sliding step first.
    pub no_slide_continuation: bool,
    /// No shortcut simplification of the path.
    pub no_post_process: bool,
    /// Runs towards a goal space also from members already joined to it.
    pub all_reaches: bool,
    /// No turning connection after a failed connection inside a goal space.
    pub no_turning_connections: bool,
    /// No turning reach after a dead end mostly a rotation away.
    pub no_turning_reaches: bool,
    /// No intermediate goal spaces sampled near meeting points.
    pub no_meeting_samples: bool,
    /// Every kinematic state's graph gets the same share of the runs.
    pub equal_state_shares: bool,
    /// Also stop after this many world queries (validity plus guard-layer
    /// checks), a budget independent of the machine's speed.
    pub max_checks: Option<u64>,
}

impl PlannerSwitches {
    /// The planner options of `task` with these switches and the wall-clock
    /// `budget`.
    pub fn options(&self, task: &PlanningTask, budget: Duration) -> PlannerOptions {
        let mut o = task.default_options();
        o.termination = Termination::time(budget);
        if self.goal_configurations {
            o.global.goal_mode = GoalMode::Configurations;
        }
        if self.fixed_weighting {
            o.local.weighting = Weighting::Fixed(1.0);
        }
        o.local.sliding = !self.no_sliding;
        o.local.component_slides = !self.no_component_slides;
        o.local.slide_continuation = !self.no_slide_continuation;
        o.simplification.post_process = !self.no_post_process;
        o.global.skip_connected_reaches = !self.all_reaches;
        o.global.turning_connections = !self.no_turning_connections;
        o.global.turning_reaches = !self.no_turning_reaches;
        if self.no_meeting_samples {
            o.global.near_meeting_share = 0.0;
        }
        if self.equal_state_shares {
            o.global.state_share_exponent = 0.0;
        }
        o.termination.max_checks = self.max_checks;
        o
    }

    /// The budget a run stopped at, for its diagnostic: the wall clock in
    /// milliseconds, or `None` when the check budget ran out first (the
    /// diagnostic's note gives the checks).
    pub fn exhausted_budget_ms(&self, status: &PlanStatus<Reason>, budget_ms: f64) -> Option<f64> {
        match (status, self.max_checks) {
            (
                PlanStatus::BudgetExhausted {
                    validity_checks,
                    motion_checks,
                    ..
                },
                Some(max),
            ) if validity_checks + motion_checks >= max => None,
            _ => Some(budget_ms),
        }
    }

    /// The switches that are on, for reports ("defaults" when none is).
    pub fn label(&self) -> String {
        let flags = [
            (self.goal_configurations, "goal configurations"),
            (self.fixed_weighting, "fixed weighting"),
            (self.no_sliding, "no sliding"),
            (self.no_component_slides, "no component slides"),
            (self.no_slide_continuation, "no slide continuation"),
            (self.no_post_process, "no post-processing"),
            (self.all_reaches, "all reaches"),
            (self.no_turning_connections, "no turning connections"),
            (self.no_turning_reaches, "no turning reaches"),
            (self.no_meeting_samples, "no meeting samples"),
            (self.equal_state_shares, "equal state shares"),
        ];
        let mut v: Vec<String> = flags
            .iter()
            .filter(|(on, _)| *on)
            .map(|(_, name)| (*name).to_string())
            .collect();
        if let Some(n) = self.max_checks {
            v.push(format!("at most {n} checks"));
        }
        if v.is_empty() {
            "defaults".into()
        } else {
            v.join(", ")
        }
    }
}

/// One planning run of a prepared task: the planner's result and the
/// diagnostics of its failure (none when it solved the task).
#[derive(Debug)]
pub struct PlanRun {
    /// What the planner returned, its path simplified.
    pub result: PlanResult<Reason>,
    /// The planning-phase diagnostics (`CP5xxx`) of a failure.
    pub diagnostics: Vec<Diagnostic>,
    /// The threads the search ran on (parts of the planner states).
    pub threads: usize,
    /// The validity checks of the search on all threads together.
    pub all_checks: u64,
}

/// Plans a prepared task with `options` (budget, seed, switches) and
/// simplifies the path found: the one way every front end plans. A
/// prescribed object motion is followed instead of searched (solved with
/// no search, its statistics the checks the follower spent).
pub fn plan_task(
    task: &PlanningTask,
    options: &PlanOptions,
    cancel: &AtomicBool,
) -> Result<PlanRun, ProblemError> {
    plan_task_with(task, options, RunControl::quiet(cancel))
}

/// [`plan_task`], reporting each [`Phase`] (the search, the simplification)
/// to `control.progress` as it begins.
pub fn plan_task_with(
    task: &PlanningTask,
    options: &PlanOptions,
    control: RunControl<'_>,
) -> Result<PlanRun, ProblemError> {
    if let Some(curve) = &task.trajectory {
        (control.progress)(Phase::Planning);
        let f = crate::build::follow::follow(task, curve, control.cancel);
        let all_checks = f.result.stats.validity_checks;
        return Ok(PlanRun {
            result: f.result,
            diagnostics: f.diagnostics,
            threads: 1,
            all_checks,
        });
    }
    let planner = options.switches.options(task, options.time_budget);
    let search = plan_on_threads(task, &planner, options.seed, options.threads, control)?;
    let (result, threads, all_checks) = (search.result, search.parts, search.all_checks);
    let budget_ms = options.time_budget.as_millis() as f64;
    let diagnostics = task.failure_diagnostics(
        &result.status,
        options
            .switches
            .exhausted_budget_ms(&result.status, budget_ms),
    );
    Ok(PlanRun {
        result,
        diagnostics,
        threads,
        all_checks,
    })
}

/// The planner's search on `task`, then the simplification of the path it
/// found (what [`PlanningTask::plan`] does, with the same calls, so the
/// results are the same), reporting [`Phase::Planning`] and
/// [`Phase::Simplifying`] as they begin.
pub fn plan_in_phases(
    task: &PlanningTask,
    planner: &PlannerOptions,
    seed: u64,
    control: RunControl<'_>,
) -> Result<PlanResult<Reason>, ProblemError> {
    plan_on_threads(task, planner, seed, 1, control).map(|s| s.result)
}

/// [`plan_in_phases`] with the search on `threads` threads
/// ([`crate::parallel`]): the same result for the same seed and thread
/// count, and with one thread the sequential planner's.
pub fn plan_on_threads<'a>(
    task: &'a PlanningTask,
    planner: &PlannerOptions,
    seed: u64,
    threads: usize,
    control: RunControl<'_>,
) -> Result<parallel::Search<'a>, ProblemError> {
    (control.progress)(Phase::Planning);
    let mut search = parallel::search(task, planner, seed, threads, control.cancel)?;
    if search.result.path.is_some() {
        (control.progress)(Phase::Simplifying);
    }
    let mut fresh;
    let world = match search.world.as_mut() {
        Some(w) => w,
        None => {
            fresh = task.world().map_err(|_| ProblemError::NoKinematicStates)?;
            &mut fresh
        }
    };
    let searched = search.result.stats.validity_checks;
    coplan_plan::simplify(
        &search.problem,
        world,
        planner,
        seed,
        control.cancel,
        &mut search.result,
    );
    search.all_checks += search.result.stats.validity_checks - searched;
    Ok(search)
}

/// Mean, median, minimum and maximum of a series of figures (NaN, +∞ and −∞
/// for an empty one), for the bench.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// Arithmetic mean.
    pub mean: f64,
    /// Median (the mean of the two middle values of an even count).
    pub median: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

impl Summary {
    /// The summary of `values`.
    pub fn of(values: &[f64]) -> Summary {
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let median = match sorted.len() {
            0 => f64::NAN,
            n if n % 2 == 1 => sorted[n / 2],
            n => 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]),
        };
        let mean = if values.is_empty() {
            f64::NAN
        } else {
            values.iter().sum::<f64>() / values.len() as f64
        };
        Summary {
            mean,
            median,
            min: values.iter().copied().fold(f64::INFINITY, f64::min),
            max: values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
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
    /// Validity checks spent.
    pub validity_checks: u64,
    /// Length of the returned path in the planner's metric, m.
    pub path_length_m: f64,
    /// Configurations of the returned path.
    pub path_configs: usize,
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
    plan_analysis_at(&analysis, task_path, search, options, cancel)
}

/// [`plan_source`] with the values of the project's `[variables]` for the
/// task's real variables (as `coplanc plan` and `build` take them); the
/// outcome's places refer to `text` itself, with its variables.
pub fn plan_source_in_project(
    text: &str,
    task_path: Option<&Path>,
    search: &CellSearchPath,
    options: &PlanOptions,
    cancel: &AtomicBool,
) -> PlanOutcome {
    if cancel.load(Ordering::Relaxed) {
        return PlanOutcome::Cancelled;
    }
    let (_, analysis, edits) = crate::build::with_project_values_mapped(text, task_path, search);
    if edits != crate::build::ValueEdits::default()
        && analysis.has_errors()
        && !crate::check_source_at(text, task_path, search).has_errors()
    {
        // Errors only the values cause (a START out of reach): the document
        // itself checks clean, so they are the plan's to report.
        let diagnostics = analysis
            .diagnostics
            .iter()
            .filter(|d| d.severity == coplan_diagnostics::Severity::Error)
            .map(|d| {
                edits.diagnostic(d.clone().with_note(
                    "with the values of the project's `[variables]` for the task's real variables",
                ))
            })
            .collect();
        return PlanOutcome::Failed { diagnostics };
    }
    let outcome = plan_analysis_at(&analysis, task_path, search, options, cancel);
    outcome.onto_original(&edits)
}

impl PlanOutcome {
    /// The outcome with every place moved from the substituted text back
    /// onto the text the values were written into.
    fn onto_original(self, edits: &crate::build::ValueEdits) -> PlanOutcome {
        match self {
            PlanOutcome::Planned(mut r) => {
                r.anchor = edits.original(r.anchor);
                PlanOutcome::Planned(r)
            }
            PlanOutcome::Failed { diagnostics } => PlanOutcome::Failed {
                diagnostics: diagnostics
                    .into_iter()
                    .map(|d| edits.diagnostic(d))
                    .collect(),
            },
            PlanOutcome::NotPlanned { reason, anchor } => PlanOutcome::NotPlanned {
                reason,
                anchor: edits.original(anchor),
            },
            PlanOutcome::Unavailable { reason, anchor } => PlanOutcome::Unavailable {
                reason,
                anchor: edits.original(anchor),
            },
            PlanOutcome::Cancelled => PlanOutcome::Cancelled,
        }
    }
}

/// Plans a checked task, finding its cell in the shipped cells (see
/// [`plan_analysis_at`]).
pub fn plan_analysis(
    analysis: &Analysis,
    options: &PlanOptions,
    cancel: &AtomicBool,
) -> PlanOutcome {
    plan_analysis_at(analysis, None, &CellSearchPath::new(), options, cancel)
}

/// Plans a checked task: the cell of its ENVIRONMENT (found as `check` finds
/// it), the planning problem and world of [`crate::bridge::PlanningTask`],
/// `coplan-plan` with `options.time_budget` and `options.seed`, stopped when
/// `cancel` becomes true ([`PlanOutcome::Cancelled`]). Invalid START/GOAL and
/// an exhausted budget are [`PlanOutcome::Failed`] with `CP5xxx` diagnostics
/// at the responsible relation.
pub fn plan_analysis_at(
    analysis: &Analysis,
    task_path: Option<&Path>,
    search: &CellSearchPath,
    options: &PlanOptions,
    cancel: &AtomicBool,
) -> PlanOutcome {
    if cancel.load(Ordering::Relaxed) {
        return PlanOutcome::Cancelled;
    }
    let Some(ir) = &analysis.ir else {
        return PlanOutcome::NotPlanned {
            reason: "the task has syntax errors".into(),
            anchor: analysis.task_span(),
        };
    };
    let anchor = anchor(ir).unwrap_or_else(|| analysis.task_span());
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
            let env = ir.environment.as_deref().unwrap_or("?");
            if analysis.environment.is_none() {
                return PlanOutcome::NotPlanned {
                    reason: format!("the cell `{env}` was not found"),
                    anchor,
                };
            }
            let cell = match crate::bridge::load_cell(env, task_path, search) {
                Ok(c) => c,
                Err(e) => {
                    return PlanOutcome::NotPlanned {
                        reason: format!("the cell `{env}` cannot be loaded: {e}"),
                        anchor,
                    };
                }
            };
            let task = match crate::bridge::PlanningTask::new(ir, cell) {
                Ok(t) => t,
                Err(diagnostics) => return PlanOutcome::Failed { diagnostics },
            };
            let run = match plan_task(&task, options, cancel) {
                Ok(r) => r,
                Err(e) => {
                    return PlanOutcome::Failed {
                        diagnostics: vec![task.problem_refused(&e)],
                    };
                }
            };
            let result = &run.result;
            match (&result.status, &result.path) {
                (coplan_plan::PlanStatus::Solved, Some(path)) => PlanOutcome::Planned(PlanReport {
                    planning_time: Duration::from_secs_f64(result.stats.planning_time_s),
                    intermediate_goal_spaces: result.stats.intermediate_goal_spaces as usize,
                    kinematic_states: vec![task.state_name(path.state)],
                    nodes: result.stats.nodes as usize,
                    validity_checks: result.stats.validity_checks,
                    path_length_m: result.stats.path_length_m,
                    path_configs: path.configs.len(),
                    anchor,
                }),
                (coplan_plan::PlanStatus::Cancelled, _) => PlanOutcome::Cancelled,
                _ => PlanOutcome::Failed {
                    diagnostics: run.diagnostics,
                },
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
    fn plannable_task_is_planned_and_reported_at_its_object_relation() {
        // TRANSPORT plans at seed 0 (0.2 s in a release build); the budget
        // is a guard for slow debug builds, not the limit.
        let text = transport();
        let options = PlanOptions {
            time_budget: Duration::from_secs(120),
            seed: 0,
            ..PlanOptions::default()
        };
        let out = plan_source(
            &text,
            None,
            &CellSearchPath::new(),
            &options,
            &AtomicBool::new(false),
        );
        let PlanOutcome::Planned(report) = &out else {
            panic!("{out:?}");
        };
        assert!(text[report.anchor.start..report.anchor.end].starts_with("Transport"));
        assert!(report.validity_checks > 0 && report.path_configs > 1);
        let d = out.diagnostics();
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].code.code, "CP5100");
    }

    /// The phases of a planning run come in order, and reporting them
    /// changes nothing: the same path and figures as the planning task's own
    /// `plan` (wall-clock times aside).
    #[test]
    fn a_planning_run_reports_search_then_simplification_and_plans_the_same() {
        let text = transport();
        let search = CellSearchPath::new();
        let analysis = crate::check_source_at(&text, None, &search);
        let task = crate::bridge::prepare(&analysis, None, &search).unwrap();
        let options = PlanOptions {
            time_budget: Duration::from_secs(120),
            seed: 1,
            ..PlanOptions::default()
        };
        let cancel = AtomicBool::new(false);
        let seen = std::cell::RefCell::new(Vec::new());
        let control = RunControl {
            cancel: &cancel,
            progress: &|p| seen.borrow_mut().push(p),
        };
        let run = plan_task_with(&task, &options, control).unwrap();
        assert_eq!(seen.into_inner(), [Phase::Planning, Phase::Simplifying]);
        let planner = options.switches.options(&task, options.time_budget);
        let direct = task.plan(&planner, options.seed, &cancel).unwrap();
        assert_eq!(run.result.path, direct.path);
        let checks = |r: &PlanResult<Reason>| (r.stats.validity_checks, r.stats.motion_checks);
        assert_eq!(checks(&run.result), checks(&direct));
    }

    #[test]
    fn exhausted_budget_is_a_planning_error_at_the_goal() {
        let text = transport();
        let options = PlanOptions {
            time_budget: Duration::from_millis(1),
            seed: 1,
            ..PlanOptions::default()
        };
        let out = plan_source(
            &text,
            None,
            &CellSearchPath::new(),
            &options,
            &AtomicBool::new(false),
        );
        let PlanOutcome::Failed { diagnostics } = &out else {
            panic!("{out:?}");
        };
        assert_eq!(diagnostics[0].code.code, "CP5004");
        let s = diagnostics[0].span;
        assert!(text[s.start..s.end].starts_with("(94, 900"));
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
