//! Building a task: check → plan → time-scale → controller program → emit.
//!
//! [`build_source`] runs the whole pipeline on one task text; [`build_task`]
//! is the sequence of stages on a prepared task, one file each:
//!
//! 1. `set`: real variables get their values from `--set` (the number
//!    replaces every use in the text, so it takes the unit the language
//!    gives the place: mm for lengths, degrees for angles); a variable
//!    without a value is an error (`CP7001`) that names it;
//! 2. `planning`: the task is checked and prepared ([`crate::bridge::prepare`])
//!    and planned by `coplan-plan` with a fixed seed and a budget of world
//!    queries (runs are reproducible; the wall-clock budget only guards); a
//!    prescribed object motion is followed instead (`follow`), and its
//!    samples skip the smoothing of the next stage;
//! 3. `smoothing`, `path`: the planner's path is smoothed within the guard
//!    layer, and every configuration is solved in the path's composite
//!    kinematic state ([`coplan_world::TwoArmScene::check_with_grasps`] with
//!    the grasps at the configuration's formal time), which gives the
//!    joint path (both arms' joint vectors, each revolute joint continuous);
//! 4. `chain`, `limits`: samples are inserted where the motion between
//!    samples would leave the closed chain, the motion is turned by whole
//!    turns into the joint limits, and the rate limits and the task's
//!    real-time constraints are collected;
//! 5. `timing`: `coplan-time` scales the joint path (one monotone law for
//!    both arms under both robots' joint velocity and acceleration limits and
//!    the task's `SPEED`/`ACCELERATION` of the object and `DURATION`), the
//!    grid refined while the law needs a certification stretch;
//! 6. `program`, `result`, `object`: the [`coplan_codegen::ControllerProgram`]
//!    gets the samples, compliance settings from the force/torque set-points
//!    and `TRACK` DOF (in the relation's source frame), monitors from the
//!    single termination conditions, the overall conditions, the phases of
//!    the motion and where each task frame sits on a tool (`phases`), the result
//!    record (the object relation first), planning statistics, the cell's
//!    obstacles and the object with its grasps, and the planning record
//!    (`record`: the samples' formal time, the path's intermediate goal
//!    spaces) for replays;
//! 7. `emit`: the requested formats are emitted in memory; the front end
//!    writes them as one transaction ([`crate::Io::write_all`]).
//!
//! The caller hears of each stage as it begins ([`Phase`], through
//! [`RunControl`]), to show progress.
//!
//! `codes` holds the diagnostics of the build (`CP6xxx`, `CP7xxx`).
//! Nothing here reads a clock into the output: the same inputs and seed give
//! the same bytes.

mod chain;
mod clearance;
mod codes;
mod emit;
mod fixed;
pub(crate) mod follow;
mod limits;
mod object;
mod path;
mod phases;
mod planning;
mod program;
mod progress;
mod record;
mod result;
mod set;
mod smoothing;
mod timing;
mod values;

use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use coplan_codegen as cg;
use coplan_diagnostics::{Diagnostic, Severity, Span};
use coplan_sema::ir::TaskIr;
use coplan_time::ScalingProblem;
use coplan_world::CellSearchPath;

use crate::bridge::{self, PlanningTask};

pub use codes::{
    CODES, GRID_TOO_LARGE, GUARD_LAYER_NOT_KEPT, MISSING_LIMIT, OUTPUT_NOT_WRITABLE,
    PROGRAM_NOT_EMITTED, RATE_TOO_COARSE, SCALING_FAILED, TOO_MANY_SAMPLES, UNKNOWN_VARIABLE,
    UNSET_VARIABLE, UNSUPPORTED_REAL_TIME,
};
pub use emit::emit;
pub use program::cg_pose;
pub use progress::{Phase, RunControl};
pub use set::{ValueEdits, apply_set, apply_values};
pub use smoothing::{DENSIFY, SMOOTHING_ITERATIONS};
pub use timing::{
    CERTIFICATION_TARGET, GRID_PER_INTERVAL, GRID_PER_INTERVAL_MAX, MAX_GRID_SEGMENTS, MAX_SAMPLES,
    MIN_RATE_HZ,
};
pub use values::AssignedValue;
pub(crate) use values::describe_sources;

/// The task's two robots, in the task's order.
pub(crate) type Arms<'a> = [&'a coplan_world::CellRobot; 2];

/// How to build.
#[derive(Clone, Debug, PartialEq)]
pub struct BuildOptions {
    /// The planner's seed.
    pub seed: u64,
    /// Controller rate (Hz).
    pub rate_hz: f64,
    /// Wall-clock guard of the planner (a run that hits it fails).
    pub time_budget: Duration,
    /// Budget of world queries of the planner (deterministic).
    pub max_checks: u64,
    /// Values of real variables, in the language's units.
    pub set: Vec<(String, f64)>,
    /// The formats to emit.
    pub formats: Vec<cg::Format>,
    /// CSV columns in degrees.
    pub degrees: bool,
    /// An SVG plot per robot.
    pub plot: bool,
    /// Threads of the planner's search ([`crate::parallel`]); the program
    /// depends on the count, so the default is one.
    pub threads: usize,
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions {
            seed: 0,
            rate_hz: coplan_time::DEFAULT_RATE_HZ,
            time_budget: Duration::from_secs(60),
            max_checks: 200_000_000,
            set: Vec::new(),
            formats: cg::Format::ALL.to_vec(),
            degrees: false,
            plot: false,
            threads: 1,
        }
    }
}

/// One emitted file (name only; the caller picks the directory).
#[derive(Clone, Debug, PartialEq)]
pub struct OutputFile {
    /// File name, e.g. `transport.rail`, `transport.Puma_1.svg`.
    pub name: String,
    /// Its contents.
    pub contents: String,
}

/// A successful build.
#[derive(Clone, Debug)]
pub struct Built {
    /// The program.
    pub program: cg::ControllerProgram,
    /// The emitted files, in format order, then the plots.
    pub files: Vec<OutputFile>,
    /// The scaling problem (for `--export-scaling`).
    pub scaling: ScalingProblem,
    /// The scaled motion's fastest duration (s), before `DURATION` stretching.
    pub fastest_duration_s: f64,
    /// The duration (s).
    pub duration_s: f64,
    /// Certification stretch of the time law.
    pub certification_stretch: f64,
    /// `Puma_1 left/above/flip × Puma_2 …`.
    pub kinematic_state: String,
    /// Wall-clock planning time (s); not part of any program file.
    pub planning_time_s: f64,
    /// Wall-clock time of the time scaling (ms); not part of any program file.
    pub scaling_ms: f64,
    /// Path configurations of the planner.
    pub path_configs: usize,
    /// Warnings about the program (the guard layer not kept), against `text`.
    pub warnings: Vec<Diagnostic>,
    /// The text the warnings' spans refer to (the task with the `--set` values).
    pub text: String,
    /// The values of the task's real variables and where each came from.
    pub variables: Vec<AssignedValue>,
}

/// A failed build: the diagnostics, against `text` (the task with the
/// `--set` values filled in).
#[derive(Clone, Debug)]
pub struct BuildFailure {
    /// The text the spans refer to.
    pub text: String,
    /// The diagnostics (errors first).
    pub diagnostics: Vec<Diagnostic>,
}

fn errors_of(analysis: &crate::Analysis) -> Vec<Diagnostic> {
    analysis
        .diagnostics
        .iter()
        .filter(|d| d.severity == Severity::Error)
        .cloned()
        .collect()
}

/// The stem output files are named after (`tasks/transport.coplan` → `transport`).
pub fn output_stem(task_path: Option<&Path>, ir: Option<&TaskIr>) -> String {
    task_path
        .and_then(|p| p.file_stem())
        .map(|s| s.to_string_lossy().into_owned())
        .or_else(|| ir.and_then(|i| i.name.clone()))
        .unwrap_or_else(|| "task".into())
}

/// Builds one task text (see the module documentation).
pub fn build_source(
    text: &str,
    task_path: Option<&Path>,
    search: &CellSearchPath,
    options: &BuildOptions,
    cancel: &AtomicBool,
) -> Result<Built, BuildFailure> {
    build_source_with(text, task_path, search, options, RunControl::quiet(cancel))
}

/// [`build_source`], reporting each [`Phase`] to `control.progress`.
pub fn build_source_with(
    text: &str,
    task_path: Option<&Path>,
    search: &CellSearchPath,
    options: &BuildOptions,
    control: RunControl<'_>,
) -> Result<Built, BuildFailure> {
    let fail = |text: &str, diagnostics: Vec<Diagnostic>| BuildFailure {
        text: text.to_string(),
        diagnostics,
    };
    let analysis = crate::check_source_at(text, task_path, search);
    let errors = errors_of(&analysis);
    if !errors.is_empty() {
        return Err(fail(text, errors));
    }
    let stem = task_path
        .and_then(|p| p.file_stem())
        .and_then(|s| s.to_str());
    let project_file = values::project_of(task_path, search);
    let project = project_file.as_ref().map(|p| (p, stem));
    let (text, analysis, variables) = match apply_values(text, &analysis, &options.set, project) {
        Err(d) => return Err(fail(text, d)),
        Ok((None, variables)) => (text.to_string(), analysis, variables),
        Ok((Some(t), variables)) => {
            let a = crate::check_source_at(&t, task_path, search);
            (t, a, variables)
        }
    };
    let errors = errors_of(&analysis);
    if !errors.is_empty() {
        return Err(fail(&text, errors));
    }
    let task = bridge::prepare(&analysis, task_path, search).map_err(|d| fail(&text, d))?;
    let Some(ir) = analysis.ir.as_ref() else {
        return Err(fail(&text, analysis.diagnostics.clone()));
    };
    let anchor = crate::plan::anchor(ir).unwrap_or_else(|| analysis.task_span());
    let stem = output_stem(task_path, Some(ir));
    let mut built = build_task(&task, ir, &text, &stem, options, control, anchor)
        .map_err(|d| fail(&text, d))?;
    built.variables = variables;
    Ok(built)
}

/// The task text with the project's `[variables]` in place of its real
/// variables, and its analysis, for planning without a build (`coplanc
/// plan`); the text unchanged when the project gives no value or a bad one
/// (planning then reports the variable as before, a build says why).
pub fn with_project_values(
    text: &str,
    task_path: Option<&Path>,
    search: &CellSearchPath,
) -> (String, crate::Analysis) {
    let (text, analysis, _) = with_project_values_mapped(text, task_path, search);
    (text, analysis)
}

/// [`with_project_values`], with the edits that bring the substituted
/// text's spans back to `text` (for an editor, whose document keeps the
/// variables).
pub fn with_project_values_mapped(
    text: &str,
    task_path: Option<&Path>,
    search: &CellSearchPath,
) -> (String, crate::Analysis, ValueEdits) {
    let analysis = crate::check_source_at(text, task_path, search);
    let Some(project) = values::project_of(task_path, search) else {
        return (text.to_string(), analysis, ValueEdits::default());
    };
    let stem = task_path
        .and_then(|p| p.file_stem())
        .and_then(|s| s.to_str());
    match set::substitute(text, &analysis, &[], Some((&project, stem))) {
        Ok((Some((t, edits)), _)) => {
            let a = crate::check_source_at(&t, task_path, search);
            (t, a, edits)
        }
        _ => (text.to_string(), analysis, ValueEdits::default()),
    }
}

/// Plans, scales and emits a prepared task.
pub fn build_task(
    task: &PlanningTask,
    ir: &TaskIr,
    text: &str,
    stem: &str,
    options: &BuildOptions,
    control: RunControl<'_>,
    anchor: Span,
) -> Result<Built, Vec<Diagnostic>> {
    let progress = control.progress;
    timing::check_rate(options.rate_hz, anchor)?;
    let planned = planning::plan(task, options, control, anchor)?;
    progress(Phase::SolvingJoints);
    let arms = planning::arms(task, anchor)?;
    let states = planned.states;
    let configs = if planned.followed {
        planned.path.configs.clone()
    } else {
        smoothing::densify(
            &smoothing::smooth_path(task, states, &planned.path.configs, SMOOTHING_ITERATIONS),
            DENSIFY,
        )
    };
    let mut path = path::solve_joint_path(task, &arms, states, &configs, anchor)?;
    chain::refine_onto_chain(task, &arms, states, &mut path);
    limits::turn_into_limits(&arms, &mut path, anchor)?;
    chain::refine_spline_onto_chain(task, &arms, states, &mut path);
    let rate_limits = limits::rate_limits(task, &arms, anchor)?;
    let (constraints, duration_span) = limits::real_time_constraints(ir, anchor)?;
    progress(Phase::TimeScaling);
    let mut timed = timing::scale(timing::TimingInput {
        name: ir.name.clone().unwrap_or_else(|| stem.to_string()),
        limits: rate_limits,
        constraints,
        rate_hz: options.rate_hz,
        anchor,
        duration_span,
        path: &path,
        dof: arms.map(|a| a.robot.dof()),
    })?;
    let samples = std::mem::take(&mut timed.samples);
    let duration_s = samples.last().map_or(0.0, |s| s.time_s);
    let delivered = clearance::delivered_clearance(task, &arms, &samples, &timed.sample_formal);
    let warnings: Vec<Diagnostic> = delivered
        .iter()
        .filter_map(|c| clearance::guard_layer_warning(c, anchor))
        .collect();
    progress(Phase::Writing);
    let mut program = program::assemble(
        program::ProgramInput {
            task,
            ir,
            text,
            stem,
            options,
            arms: &arms,
            states,
            stats: &planned.stats,
            path_configs: planned.path.configs.len(),
            goal_spaces: &planned.path.goal_spaces,
            path: &path,
            timed: &timed,
        },
        samples,
    );
    program.clearance = delivered;
    let files = emit(&program, stem, options).map_err(|e| {
        vec![Diagnostic::error(
            PROGRAM_NOT_EMITTED.code,
            anchor,
            format!("the program cannot be emitted: {e}"),
        )]
    })?;
    Ok(Built {
        program,
        files,
        scaling: timed.scaling,
        fastest_duration_s: timed.fastest_s,
        duration_s,
        certification_stretch: timed.certification,
        kinematic_state: task.state_name(planned.path.state),
        planning_time_s: planned.stats.planning_time_s,
        scaling_ms: timed.scaling_ms,
        path_configs: planned.path.configs.len(),
        warnings,
        text: text.to_string(),
        variables: Vec::new(),
    })
}

#[cfg(test)]
mod tests;

/// The default controller rate (Hz), for front ends.
pub const fn default_rate_hz() -> f64 {
    coplan_time::DEFAULT_RATE_HZ
}

pub use coplan_codegen::Format;
