use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use coplan_driver::Io as _;
use coplan_driver::bridge::{self, PlanningTask};
use coplan_driver::build::{Phase, RunControl};
use coplan_driver::diagnostics::Diagnostic;
use coplan_driver::diagnostics::render::{self, Source};
use coplan_driver::plan::{PlanOptions, PlanRun, PlannerSwitches, plan_task_with};
use coplan_driver::planner::{PlanResult, PlanStatus};
use coplan_driver::world::Reason;

use crate::output::{Context, Status};
use crate::progress::Spinner;

/// `coplanc plan`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The task file (`.coplan`).
    file: PathBuf,
    /// Seed of the planner's random numbers (runs are reproducible).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Wall-clock budget, milliseconds.
    #[arg(long, default_value_t = 10_000)]
    budget_ms: u64,
    /// Print one JSON object instead of the human-readable report.
    #[arg(long)]
    json: bool,
    /// No progress spinner on stderr (it is drawn only on a terminal anyway).
    #[arg(long, short = 'q')]
    quiet: bool,
    /// Threads of the search (default: every core); 1 is the sequential
    /// planner, and a run is reproducible for its seed and thread count.
    #[arg(long)]
    threads: Option<usize>,
    #[command(flatten)]
    ablation: Ablation,
}

/// The ablation switches of the planner (seed claims under test).
#[derive(Debug, Clone, Copy, Default, clap::Args)]
pub struct Ablation {
    /// Intermediate goal configurations instead of goal spaces (thesis 6.4, 6.7.2).
    #[arg(long)]
    pub goal_configurations: bool,
    /// Fixed instead of adaptive weighting of the attraction (thesis 6.6.4).
    #[arg(long)]
    pub fixed_weighting: bool,
    /// No sliding along obstacles (thesis 6.6.2).
    #[arg(long)]
    pub no_sliding: bool,
    /// Sliding without the steps that drop coordinates of a colliding step
    /// (the thesis's side steps alone); beyond the thesis.
    #[arg(long)]
    pub no_component_slides: bool,
    /// Sliding without repeating the last sliding step first (every
    /// colliding step slides by the thesis's bisection and side steps);
    /// beyond the thesis.
    #[arg(long)]
    pub no_slide_continuation: bool,
    /// No shortcut post-processing of the path.
    #[arg(long)]
    pub no_post_process: bool,
    /// A run towards a goal space also from members that a path of the
    /// graph already joins to it (the thesis's connection to the N nearest
    /// spaces); beyond the thesis, such runs are skipped.
    #[arg(long)]
    pub all_reaches: bool,
    /// No turning connection after a failed connection inside a goal space
    /// (a run that first turns into the target's open coordinates with the
    /// others free); beyond the thesis.
    #[arg(long)]
    pub no_turning_connections: bool,
    /// No turning reach after a dead end mostly a rotation away from the
    /// start or goal (a run that first turns into its rotation with the
    /// translation free); beyond the thesis.
    #[arg(long)]
    pub no_turning_reaches: bool,
    /// No intermediate goal spaces sampled near meeting points (where two
    /// components of one goal space failed to connect); beyond the thesis.
    #[arg(long)]
    pub no_meeting_samples: bool,
    /// Every admissible kinematic state's graph gets the same share of the
    /// local-planner runs (the thesis's round robin, 6.7.3) instead of one
    /// that falls with the joint-limit repulsion at START.
    #[arg(long)]
    pub equal_state_shares: bool,
    /// Also stop after this many world queries (validity checks plus
    /// guard-layer checks): a budget that does not depend on the machine's
    /// speed or load, so that success counts compare across machines.
    #[arg(long, value_name = "N")]
    pub max_checks: Option<u64>,
}

impl Ablation {
    /// The switches as the driver takes them.
    pub fn switches(&self) -> PlannerSwitches {
        PlannerSwitches {
            goal_configurations: self.goal_configurations,
            fixed_weighting: self.fixed_weighting,
            no_sliding: self.no_sliding,
            no_component_slides: self.no_component_slides,
            no_slide_continuation: self.no_slide_continuation,
            no_post_process: self.no_post_process,
            all_reaches: self.all_reaches,
            no_turning_connections: self.no_turning_connections,
            no_turning_reaches: self.no_turning_reaches,
            no_meeting_samples: self.no_meeting_samples,
            equal_state_shares: self.equal_state_shares,
            max_checks: self.max_checks,
        }
    }
}

/// Reads, checks and prepares one task file; `Err` carries the text and the
/// diagnostics that say why it cannot be planned.
pub fn load(
    ctx: &Context,
    path: &Path,
) -> anyhow::Result<(String, Result<PlanningTask, Vec<Diagnostic>>)> {
    let text = ctx.io.read_text(path)?;
    let search = ctx.search(path)?;
    let (text, analysis) = coplan_driver::build::with_project_values(&text, Some(path), &search);
    let task = bridge::prepare(&analysis, Some(path), &search);
    Ok((text, task))
}

pub fn run(ctx: &Context, args: Args) -> anyhow::Result<Status> {
    let (text, task) = load(ctx, &args.file)?;
    let shown = args.file.display().to_string();
    let source = Source {
        path: &shown,
        text: &text,
    };
    let task = match task {
        Ok(t) => t,
        Err(diagnostics) => {
            report_diagnostics(ctx, source, &diagnostics, args.json);
            return Ok(Status::Errors);
        }
    };
    let options = PlanOptions {
        time_budget: Duration::from_millis(args.budget_ms),
        seed: args.seed,
        switches: args.ablation.switches(),
        threads: args
            .threads
            .unwrap_or_else(coplan_driver::parallel::all_cores)
            .max(1),
    };
    let cancel = AtomicBool::new(false);
    let spinner = Spinner::new(args.quiet);
    spinner.phase(&shown, "preparing");
    let control = RunControl {
        cancel: &cancel,
        progress: &|p: Phase| spinner.phase(&shown, p.as_str()),
    };
    let planned = plan_task_with(&task, &options, control);
    spinner.finish();
    let PlanRun {
        result,
        diagnostics,
        threads,
        all_checks,
    } = match planned {
        Ok(r) => r,
        Err(e) => anyhow::bail!("the planner refuses the problem: {e}"),
    };
    if args.json {
        let mut v = summary_json(&task, &result);
        v["file"] = shown.clone().into();
        v["seed"] = args.seed.into();
        v["budget_ms"] = args.budget_ms.into();
        v["threads"] = threads.into();
        v["validity_checks_all_threads"] = all_checks.into();
        v["options"] = options.switches.label().into();
        v["diagnostics"] = diagnostics_json(source, &diagnostics);
        crate::outln!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        if !diagnostics.is_empty() {
            let options = render::human::Options { color: ctx.color };
            crate::out!(
                "{}",
                render::human::render_all(source, &diagnostics, options)
            );
        }
        crate::out!("{}", human_summary(&shown, &task, &result, args.seed));
        if threads > 1 {
            crate::outln!(
                "  threads                   {threads} ({all_checks} checks on all of them)"
            );
        }
    }
    Ok(if matches!(result.status, PlanStatus::Solved) {
        Status::Clean
    } else {
        Status::Errors
    })
}

fn human_summary(file: &str, task: &PlanningTask, r: &PlanResult<Reason>, seed: u64) -> String {
    use std::fmt::Write as _;
    let s = &r.stats;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{file}: {} in {:.1} ms (seed {seed})",
        r.status.name(),
        s.planning_time_s * 1000.0
    );
    if let Some(p) = &r.path {
        let _ = writeln!(
            out,
            "  kinematic states          {}",
            task.state_name(p.state)
        );
        let _ = writeln!(
            out,
            "  path                      {} configurations, {:.3} m (before post-processing {:.3} m)",
            p.configs.len(),
            s.path_length_m,
            s.raw_path_length_m
        );
        let _ = writeln!(
            out,
            "  post-processing           {:.1} ms, {} checks",
            s.post_process_time_s * 1000.0,
            s.post_process_checks
        );
    }
    let near_meetings = if s.near_meeting_samples > 0 {
        format!(" ({} near meeting points)", s.near_meeting_samples)
    } else {
        String::new()
    };
    let _ = writeln!(
        out,
        "  intermediate goal spaces  {}{near_meetings}",
        s.intermediate_goal_spaces
    );
    let _ = writeln!(
        out,
        "  validity checks           {} (guard-layer checks {}, potential evaluations {})",
        s.validity_checks, s.motion_checks, s.potential_evaluations
    );
    let _ = writeln!(
        out,
        "  local plans               {} ({} arrived), {} sliding steps ({} continued, {} dropping coordinates)",
        s.local_plans,
        s.local_plans_arrived,
        s.sliding_steps,
        s.continued_slides,
        s.component_slides
    );
    let _ = writeln!(
        out,
        "  admissible states         {} of {}",
        s.admissible_states.len(),
        task.problem.states.len()
    );
    out
}

/// The figures of one run as JSON.
pub fn summary_json(task: &PlanningTask, r: &PlanResult<Reason>) -> serde_json::Value {
    let s = &r.stats;
    serde_json::json!({
        "task": task_name(task),
        "status": r.status.name(),
        "planning_time_ms": s.planning_time_s * 1000.0,
        "intermediate_goal_spaces": s.intermediate_goal_spaces,
        "meeting_points": s.meeting_points,
        "near_meeting_samples": s.near_meeting_samples,
        "turning_connections": s.turning_connections,
        "turning_connections_joined": s.turning_connections_joined,
        "turning_reaches": s.turning_reaches,
        "turning_reaches_arrived": s.turning_reaches_arrived,
        "validity_checks": s.validity_checks,
        "motion_checks": s.motion_checks,
        "potential_evaluations": s.potential_evaluations,
        "local_plans": s.local_plans,
        "sliding_steps": s.sliding_steps,
        "component_slides": s.component_slides,
        "continued_slides": s.continued_slides,
        "slide_backtracks": s.slide_backtracks,
        "nodes": s.nodes,
        "path_length_m": s.path_length_m,
        "raw_path_length_m": s.raw_path_length_m,
        "post_process_ms": s.post_process_time_s * 1000.0,
        "post_process_checks": s.post_process_checks,
        "path_configs": r.path.as_ref().map_or(0, |p| p.configs.len()),
        "kinematic_states": r.path.as_ref().map(|p| task.state_name(p.state)),
        "admissible_states": s.admissible_states.len(),
    })
}

/// The object relation's name stands for the task in reports when the IR is
/// gone; the bench passes the TASK name itself.
fn task_name(task: &PlanningTask) -> String {
    task.sources.object_relation_name.clone()
}

fn diagnostics_json(source: Source<'_>, diagnostics: &[Diagnostic]) -> serde_json::Value {
    let text = render::json::render_files(&[(source, diagnostics)]);
    serde_json::from_str(&text).unwrap_or(serde_json::Value::Null)
}

fn report_diagnostics(ctx: &Context, source: Source<'_>, diagnostics: &[Diagnostic], json: bool) {
    if json {
        let v = serde_json::json!({
            "file": source.path,
            "status": "not-planned",
            "diagnostics": diagnostics_json(source, diagnostics),
        });
        crate::outln!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        let options = render::human::Options { color: ctx.color };
        crate::out!(
            "{}",
            render::human::render_all(source, diagnostics, options)
        );
        crate::outln!("{}: not planned", source.path);
    }
}
