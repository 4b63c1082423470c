//! `coplanc bench`: the figures of thesis 6.8 for the planning tasks, measured
//! over many seeds, next to the thesis's own.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use coplan_driver::diagnostics::render::{self, Source};
use coplan_driver::planner::PlanStatus;

use coplan_driver::plan::{PlanOptions, PlanRun, Summary, plan_task};

use super::plan::{Ablation, load};
use crate::output::{Context, Status};

/// The thesis's figures (dissertation 6.8: 40 runs per task; times in seconds
/// on the prototype, whose collision tests took 10–50 ms each).
#[derive(Debug, Clone, Copy)]
pub struct SeedFigures {
    /// The TASK name of the shipped task file.
    pub task: &'static str,
    /// The thesis's section.
    pub section: &'static str,
    /// Mean planning time, s.
    pub mean_s: f64,
    /// Shortest and longest planning time, s.
    pub min_max_s: Option<(f64, f64)>,
    /// Mean number of intermediate goal spaces.
    pub mean_subgoals: f64,
    /// Fewest and most intermediate goal spaces.
    pub min_max_subgoals: Option<(u32, u32)>,
    /// Free configuration space, percent (variance in percent).
    pub free_percent: (f64, f64),
}

/// Thesis 6.8.1–6.8.5.
pub const SEED_FIGURES: [SeedFigures; 5] = [
    SeedFigures {
        task: "Stange",
        section: "6.8.1",
        mean_s: 235.5,
        min_max_s: Some((68.0, 388.0)),
        mean_subgoals: 11.2,
        min_max_subgoals: Some((7, 14)),
        free_percent: (0.17, 0.03),
    },
    SeedFigures {
        task: "Stange_Tisch",
        section: "6.8.2",
        mean_s: 140.1,
        min_max_s: Some((35.0, 239.0)),
        mean_subgoals: 8.7,
        min_max_subgoals: Some((1, 12)),
        free_percent: (0.1, 0.016),
    },
    SeedFigures {
        task: "Platte",
        section: "6.8.3",
        mean_s: 86.4,
        min_max_s: Some((41.0, 145.0)),
        mean_subgoals: 1.5,
        min_max_subgoals: None,
        free_percent: (0.18, 0.013),
    },
    SeedFigures {
        task: "Transport",
        section: "6.8.4",
        mean_s: 22.97,
        min_max_s: Some((22.0, 24.0)),
        mean_subgoals: 0.0,
        min_max_subgoals: Some((0, 0)),
        free_percent: (0.14, 0.016),
    },
    SeedFigures {
        task: "Transport_aus_Kiste",
        section: "6.8.5",
        mean_s: 178.3,
        min_max_s: Some((53.0, 245.0)),
        mean_subgoals: 4.69,
        min_max_subgoals: Some((2, 6)),
        free_percent: (0.07, 0.007),
    },
];

/// The five planning tasks of thesis 6.8, as shipped.
const DEFAULT_TASKS: [&str; 5] = [
    "tasks/stange.coplan",
    "tasks/stange_tisch.coplan",
    "tasks/platte.coplan",
    "tasks/transport.coplan",
    "tasks/transport_aus_kiste.coplan",
];

/// `coplanc bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Task files (default: the five planning tasks of thesis 6.8 in `tasks/`).
    files: Vec<PathBuf>,
    /// Runs per task; run `i` uses seed `first_seed + i`.
    #[arg(long, default_value_t = 40)]
    runs: u64,
    /// Seed of the first run.
    #[arg(long, default_value_t = 0)]
    first_seed: u64,
    /// Wall-clock budget of one run, milliseconds.
    #[arg(long, default_value_t = 10_000)]
    budget_ms: u64,
    /// One JSON object per task (one per line) instead of the table.
    #[arg(long)]
    json: bool,
    /// Threads of each run's search (default: every core); 1 is the
    /// sequential planner, and a run is reproducible for its seed and count.
    #[arg(long)]
    threads: Option<usize>,
    #[command(flatten)]
    ablation: Ablation,
}

impl Args {
    fn threads(&self) -> usize {
        self.threads
            .unwrap_or_else(coplan_driver::parallel::all_cores)
            .max(1)
    }
}

#[derive(Debug, Default)]
struct TaskFigures {
    task: String,
    file: String,
    runs: u64,
    successes: u64,
    times_ms: Vec<f64>,
    /// Planning time without the post-processing (the search alone).
    search_ms: Vec<f64>,
    subgoals: Vec<u64>,
    checks: Vec<u64>,
    /// The checks of all threads of a solved run together.
    all_checks: Vec<u64>,
    motion_checks: Vec<u64>,
    /// Per solved run, its checks by phase.
    phases: Vec<coplan_driver::planner::PhaseChecks>,
    efficiency: Vec<f64>,
    path_length_m: Vec<f64>,
    worst_seed: Option<u64>,
    failures: Vec<(u64, String)>,
}

fn mean(v: &[f64]) -> f64 {
    Summary::of(v).mean
}

fn median(v: &[f64]) -> f64 {
    Summary::of(v).median
}

fn min(v: &[f64]) -> f64 {
    Summary::of(v).min
}

fn max(v: &[f64]) -> f64 {
    Summary::of(v).max
}

pub fn run(ctx: &Context, args: Args) -> anyhow::Result<Status> {
    let files: Vec<PathBuf> = if args.files.is_empty() {
        DEFAULT_TASKS.iter().map(PathBuf::from).collect()
    } else {
        args.files.clone()
    };
    let mut prepared = Vec::new();
    let mut status = Status::Clean;
    for f in &files {
        let (text, task) = load(ctx, f)?;
        let shown = f.display().to_string();
        match task {
            Ok(t) => prepared.push((shown, text, t)),
            Err(diagnostics) => {
                let options = render::human::Options { color: ctx.color };
                eprint!(
                    "{}",
                    render::human::render_all(
                        Source {
                            path: &shown,
                            text: &text
                        },
                        &diagnostics,
                        options
                    )
                );
                eprintln!("coplanc: {shown} cannot be planned; skipped");
                status = Status::Errors;
            }
        }
    }
    // A progress bar on stderr (drawn only on a terminal): 200 runs of up to
    // the budget each can take a while in a debug build.
    let total = args.runs * prepared.len() as u64;
    let bar = indicatif::ProgressBar::new(total);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} {prefix:>20} [{bar:30}] {pos}/{len} runs {elapsed_precise}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    let budget = Duration::from_millis(args.budget_ms);
    let cancel = AtomicBool::new(false);
    let mut all = Vec::new();
    for (shown, text, task) in &prepared {
        let name = task_name(text).unwrap_or_else(|| shown.clone());
        bar.set_prefix(name.clone());
        let mut fig = TaskFigures {
            task: name,
            file: shown.clone(),
            runs: args.runs,
            ..TaskFigures::default()
        };
        let mut worst = f64::NEG_INFINITY;
        for i in 0..args.runs {
            let seed = args.first_seed + i;
            let options = PlanOptions {
                time_budget: budget,
                seed,
                switches: args.ablation.switches(),
                threads: args.threads(),
            };
            let PlanRun {
                result: r,
                diagnostics,
                all_checks,
                ..
            } = plan_task(task, &options, &cancel)?;
            let ms = r.stats.planning_time_s * 1000.0;
            fig.search_ms
                .push(ms - r.stats.post_process_time_s * 1000.0);
            if ms > worst {
                worst = ms;
                fig.worst_seed = Some(seed);
            }
            match (&r.status, &r.path) {
                (PlanStatus::Solved, Some(path)) => {
                    fig.successes += 1;
                    fig.times_ms.push(ms);
                    fig.subgoals.push(r.stats.intermediate_goal_spaces);
                    fig.checks.push(r.stats.validity_checks);
                    fig.all_checks.push(all_checks);
                    fig.motion_checks.push(r.stats.motion_checks);
                    fig.phases.push(r.stats.phase_checks);
                    fig.path_length_m.push(r.stats.path_length_m);
                    let ideal = task.traversal_checks(path) as f64;
                    fig.efficiency
                        .push(ideal / r.stats.validity_checks.max(1) as f64);
                }
                _ => {
                    let why = diagnostics
                        .first()
                        .map_or("failed".to_string(), |d| d.message.clone());
                    fig.failures.push((seed, why));
                    fig.times_ms.push(ms);
                }
            }
            bar.inc(1);
        }
        if fig.successes < fig.runs {
            status = Status::Errors;
        }
        all.push(fig);
    }
    bar.finish_and_clear();
    if args.json {
        for f in &all {
            crate::outln!("{}", serde_json::to_string(&json(f, &args))?);
        }
    } else {
        crate::out!("{}", table(&all, &args));
    }
    Ok(status)
}

fn task_name(text: &str) -> Option<String> {
    let parse = coplan_driver::syntax::parse(text);
    parse.ast.name.as_ref().map(|n| n.text.clone())
}

fn seed_for(task: &str) -> Option<&'static SeedFigures> {
    SEED_FIGURES
        .iter()
        .find(|s| s.task.eq_ignore_ascii_case(task))
}

fn json(f: &TaskFigures, args: &Args) -> serde_json::Value {
    let sub: Vec<f64> = f.subgoals.iter().map(|&v| v as f64).collect();
    let checks: Vec<f64> = f.checks.iter().map(|&v| v as f64).collect();
    let all_checks: Vec<f64> = f.all_checks.iter().map(|&v| v as f64).collect();
    let motion: Vec<f64> = f.motion_checks.iter().map(|&v| v as f64).collect();
    let seed = seed_for(&f.task);
    serde_json::json!({
        "threads": args.threads(),
        "median_checks_all_threads": median(&all_checks),
        "task": f.task,
        "file": f.file,
        "options": args.ablation.switches().label(),
        "budget_ms": args.budget_ms,
        "runs": f.runs,
        "successes": f.successes,
        "median_ms": median(&f.times_ms),
        "median_search_ms": median(&f.search_ms),
        "mean_ms": mean(&f.times_ms),
        "min_ms": min(&f.times_ms),
        "max_ms": max(&f.times_ms),
        "worst_seed": f.worst_seed,
        "mean_subgoals": mean(&sub),
        "min_subgoals": f.subgoals.iter().min(),
        "max_subgoals": f.subgoals.iter().max(),
        "median_checks": median(&checks),
        "median_motion_checks": median(&motion),
        "median_phase_checks": phase_medians(f),
        "check_efficiency": median(&f.efficiency),
        "mean_path_length_m": mean(&f.path_length_m),
        "failures": f.failures.iter().map(|(s, w)| serde_json::json!({"seed": s, "why": w})).collect::<Vec<_>>(),
        "seed_section": seed.map(|s| s.section),
        "seed_mean_s": seed.map(|s| s.mean_s),
        "seed_min_s": seed.and_then(|s| s.min_max_s.map(|m| m.0)),
        "seed_max_s": seed.and_then(|s| s.min_max_s.map(|m| m.1)),
        "seed_mean_subgoals": seed.map(|s| s.mean_subgoals),
        "seed_free_percent": seed.map(|s| s.free_percent.0),
    })
}

/// Per phase of the solved runs, the median validity and motion checks.
fn phase_medians(f: &TaskFigures) -> serde_json::Value {
    let mut out = serde_json::Map::new();
    let Some(first) = f.phases.first() else {
        return out.into();
    };
    for (k, (name, _)) in first.named().iter().enumerate() {
        let of = |pick: fn(&coplan_driver::planner::Checks) -> u64| -> f64 {
            let v: Vec<f64> = f
                .phases
                .iter()
                .map(|p| pick(&p.named()[k].1) as f64)
                .collect();
            median(&v)
        };
        out.insert(
            (*name).to_string(),
            serde_json::json!({"validity": of(|c| c.validity), "motion": of(|c| c.motion)}),
        );
    }
    out.into()
}

fn table(all: &[TaskFigures], args: &Args) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} runs per task, seeds {}..{}, budget {} ms, {}, {} thread(s)",
        args.runs,
        args.first_seed,
        args.first_seed + args.runs.saturating_sub(1),
        args.budget_ms,
        args.ablation.switches().label(),
        args.threads()
    );
    let _ = writeln!(
        out,
        "| task | ok | median ms | search median ms | mean ms | min ms | max ms (seed) | subgoals mean (min–max) | median checks | check eff. | thesis (6.8): mean s (min–max) | thesis subgoals |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for f in all {
        let sub: Vec<f64> = f.subgoals.iter().map(|&v| v as f64).collect();
        let checks: Vec<f64> = f.checks.iter().map(|&v| v as f64).collect();
        let (seed_t, seed_s) = match seed_for(&f.task) {
            Some(s) => (
                match s.min_max_s {
                    Some((a, b)) => format!("{} {} ({a}–{b})", s.section, s.mean_s),
                    None => format!("{} {}", s.section, s.mean_s),
                },
                match s.min_max_subgoals {
                    Some((a, b)) => format!("{} ({a}–{b})", s.mean_subgoals),
                    None => format!("{}", s.mean_subgoals),
                },
            ),
            None => ("–".into(), "–".into()),
        };
        let _ = writeln!(
            out,
            "| {} | {}/{} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} ({}) | {:.2} ({}–{}) | {:.0} | {:.2} | {} | {} |",
            f.task,
            f.successes,
            f.runs,
            median(&f.times_ms),
            median(&f.search_ms),
            mean(&f.times_ms),
            min(&f.times_ms),
            max(&f.times_ms),
            f.worst_seed.map_or("–".into(), |s| s.to_string()),
            mean(&sub),
            f.subgoals.iter().min().copied().unwrap_or(0),
            f.subgoals.iter().max().copied().unwrap_or(0),
            median(&checks),
            median(&f.efficiency),
            seed_t,
            seed_s
        );
    }
    for f in all {
        if let Some((seed, why)) = f.failures.first() {
            let seeds: Vec<String> = f.failures.iter().map(|(s, _)| s.to_string()).collect();
            let _ = writeln!(
                out,
                "{}: {} failed run(s) (seeds {}); seed {seed}: {why}",
                f.task,
                f.failures.len(),
                seeds.join(" ")
            );
        }
    }
    out
}
