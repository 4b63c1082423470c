use std::path::PathBuf;

use coplan_driver::Io as _;
use coplan_driver::cspace::{CspaceOptions, CspaceReport, cspace_source};
use coplan_driver::diagnostics::render::{self, Source};

use crate::output::{Context, Status};

/// `coplanc cspace`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Plannable task files.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Sets of samples (the thesis: 10).
    #[arg(long, default_value_t = 10)]
    sets: usize,
    /// Object poses per set (the thesis: 50 000).
    #[arg(long, default_value_t = 50_000)]
    samples: usize,
    /// Seed of the random numbers.
    #[arg(long, default_value_t = 1995)]
    seed: u64,
    /// One JSON object per task instead of the table.
    #[arg(long)]
    json: bool,
}

/// The thesis's free-space figures (6.8, from 10 sets of 50 000 samples): the
/// free percentage of the configuration space and its variance.
const SEED_PERCENT: &[(&str, f64, f64)] = &[
    ("Stange", 0.17, 0.03),               // 6.8.1
    ("Stange_Tisch", 0.10, 0.016),        // 6.8.2
    ("Platte", 0.18, 0.013),              // 6.8.3
    ("Transport", 0.14, 0.016),           // 6.8.4
    ("Transport_aus_Kiste", 0.07, 0.007), // 6.8.5
];

pub fn run(ctx: &Context, args: Args) -> anyhow::Result<Status> {
    let options = CspaceOptions {
        sets: args.sets,
        samples_per_set: args.samples,
        seed: args.seed,
    };
    let mut status = Status::Clean;
    let mut reports: Vec<CspaceReport> = Vec::new();
    for path in &args.files {
        let text = match ctx.io.read_text(path) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("coplanc: error: {e}");
                status = Status::Failure;
                continue;
            }
        };
        let search = ctx.search(path)?;
        match cspace_source(&text, Some(path), &search, options) {
            Ok(report) => reports.push(report),
            Err(diagnostics) => {
                let name = path.display().to_string();
                crate::out!(
                    "{}",
                    render::human::render_all(
                        Source {
                            path: &name,
                            text: &text
                        },
                        &diagnostics,
                        render::human::Options { color: ctx.color }
                    )
                );
                status = status.max(Status::Errors);
            }
        }
    }
    if args.json {
        for r in &reports {
            crate::outln!("{}", serde_json::to_string(r)?);
        }
    } else if !reports.is_empty() {
        crate::outln!(
            "{:<22} {:>8} {:>10} {:>8} {:>10} {:>8} {:>7}",
            "task",
            "free %",
            "variance",
            "thesis %",
            "variance",
            "poses %",
            "states"
        );
        for r in &reports {
            let (seed, seed_var) = SEED_PERCENT
                .iter()
                .find(|(n, _, _)| *n == r.task)
                .map_or(("–".to_string(), "–".to_string()), |(_, p, v)| {
                    (format!("{p:.2}"), format!("{v:.3}"))
                });
            crate::outln!(
                "{:<22} {:>8.3} {:>10.4} {:>8} {:>10} {:>8.2} {:>7}",
                r.task,
                r.free_configurations_percent,
                r.free_configurations_variance_percent2,
                seed,
                seed_var,
                r.free_poses_percent,
                r.composite_states
            );
        }
        crate::outln!(
            "({} object poses per task; free % counts pose × formal time × composite kinematic state as the thesis does; variance over the sets in %²; poses %: object poses free in at least one state)",
            reports[0].samples
        );
    }
    Ok(status)
}
