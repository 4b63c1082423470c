//! `coplanc build`: task files → controller programs (RAIL, CSV, JSON, plots).

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use coplan_driver::Io as _;
use coplan_driver::build::{self, BuildOptions, Built, RunControl};
use coplan_driver::diagnostics::render::{self, Source};

use super::report::{REPORT_NAME, report_page};
use crate::output::{Context, Status};
use crate::progress::Spinner;

/// `coplanc build`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The task files (`.coplan`).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Output directory (created when missing).
    #[arg(short = 'o', long = "out", default_value = ".")]
    out: PathBuf,
    /// Formats to write, comma-separated: rail, csv, json.
    #[arg(long, value_delimiter = ',', default_value = "rail,csv,json")]
    format: Vec<String>,
    /// A value for a real variable, in the language's units (mm, degrees, N …); repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Seed of the planner's random numbers.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Controller rate, Hz.
    #[arg(long, default_value_t = coplan_driver::build::default_rate_hz())]
    rate: f64,
    /// Also write an SVG plot per robot (joint positions, velocities and accelerations with their limits).
    #[arg(long)]
    plot: bool,
    /// CSV joint columns in degrees instead of radians.
    #[arg(long)]
    degrees: bool,
    /// Wall-clock guard of the planner, milliseconds (a run that reaches it fails).
    #[arg(long, default_value_t = 120_000)]
    budget_ms: u64,
    /// Write the time-scaling problems (path, limits, constraints) with coplan's
    /// result as JSON, for `tests/toppra_compare.py`.
    #[arg(long, value_name = "FILE")]
    export_scaling: Option<PathBuf>,
    /// Also write `report.html` next to the programs: the relation graph, the
    /// 3D replay, the joint plots, the planning statistics, the verification
    /// and the thesis's figures (one task file only).
    #[arg(long)]
    report: bool,
    /// No progress spinner on stderr (it is drawn only on a terminal anyway).
    #[arg(long, short = 'q')]
    quiet: bool,
    /// Threads of the planner's search. The program depends on the count
    /// (for a given seed), so the default is 1: the same bytes on every machine.
    #[arg(long, default_value_t = 1)]
    threads: usize,
}

fn parse_set(s: &str) -> Result<(String, f64), String> {
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| format!("`--set {s}`: expected NAME=VALUE"))?;
    let v: f64 = value
        .trim()
        .parse()
        .map_err(|_| format!("`--set {s}`: `{value}` is not a number"))?;
    if !v.is_finite() {
        return Err(format!("`--set {s}`: the value must be finite"));
    }
    Ok((name.trim().to_string(), v))
}

fn options_of(args: &Args) -> anyhow::Result<BuildOptions> {
    let mut formats = Vec::new();
    for f in &args.format {
        match build::Format::parse(f.trim()) {
            Some(x) => formats.push(x),
            None => anyhow::bail!("unknown format `{f}` (expected rail, csv, json)"),
        }
    }
    if !(args.rate.is_finite() && args.rate > 0.0) {
        anyhow::bail!("--rate must be a positive number of Hz");
    }
    let set = args
        .set
        .iter()
        .map(|s| parse_set(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(anyhow::Error::msg)?;
    Ok(BuildOptions {
        seed: args.seed,
        rate_hz: args.rate,
        time_budget: Duration::from_millis(args.budget_ms),
        set,
        formats,
        degrees: args.degrees,
        plot: args.plot,
        threads: args.threads.max(1),
        ..BuildOptions::default()
    })
}

/// The line `build` prints for a built task, naming the files written.
fn summary_line(shown: &str, built: &Built, rate_hz: f64, names: &[String]) -> String {
    let clearance = built
        .program
        .clearance
        .as_ref()
        .map_or_else(String::new, |c| {
            format!(
                ", clearance {:.2} mm (`{}`–`{}`, guard layer {:.2} mm)",
                c.min_distance_m * 1000.0,
                c.between[0],
                c.between[1],
                c.guard_layer_m * 1000.0
            )
        });
    let values: String = built
        .variables
        .iter()
        .map(|v| {
            let unit = v.unit.as_deref().map_or(String::new(), |u| format!(" {u}"));
            format!("\n  {} = {}{unit} (from {})", v.name, v.value, v.source)
        })
        .collect();
    format!(
        "{shown}: {} samples at {rate_hz} Hz, {:.3} s (fastest {:.3} s), {} path configurations, {}{clearance}; planned in {:.2} s{values}\n  wrote {}",
        built.program.trajectory.samples.len(),
        built.duration_s,
        built.fastest_duration_s,
        built.path_configs,
        built.kinematic_state,
        built.planning_time_s,
        names.join(", ")
    )
}

pub fn run(ctx: &Context, args: Args) -> anyhow::Result<Status> {
    let options = options_of(&args)?;
    if args.report && args.files.len() != 1 {
        anyhow::bail!(
            "--report takes one task file (the report is `{REPORT_NAME}` next to its programs)"
        );
    }
    let cancel = AtomicBool::new(false);
    let render_options = render::human::Options { color: ctx.color };
    let mut outputs: Vec<(PathBuf, String)> = Vec::new();
    let mut exports = Vec::new();
    let mut status = Status::Clean;
    let mut reports = Vec::new();
    let spinner = Spinner::new(args.quiet);
    for file in &args.files {
        let text = ctx.io.read_text(file)?;
        let shown = file.display().to_string();
        let search = ctx.search(file)?;
        spinner.phase(&shown, "checking");
        let control = RunControl {
            cancel: &cancel,
            progress: &|p| spinner.phase(&shown, p.as_str()),
        };
        let outcome = build::build_source_with(&text, Some(file), &search, &options, control);
        let report = match &outcome {
            Ok(built) if args.report => {
                spinner.phase(&shown, "report");
                let stem = build::output_stem(Some(file), None);
                Some(report_page(built, file, &search, &stem)?)
            }
            _ => None,
        };
        // The results go to stdout; the spinner stays out of their lines.
        spinner.suspend(|| match outcome {
            Ok(built) => {
                if !built.warnings.is_empty() {
                    let source = Source {
                        path: &shown,
                        text: &built.text,
                    };
                    crate::out!(
                        "{}",
                        render::human::render_all(source, &built.warnings, render_options)
                    );
                }
                let mut names: Vec<String> = built
                    .files
                    .iter()
                    .map(|f| args.out.join(&f.name).display().to_string())
                    .collect();
                if let Some(page) = report {
                    let path = args.out.join(REPORT_NAME);
                    names.push(path.display().to_string());
                    outputs.push((path, page));
                }
                reports.push(summary_line(&shown, &built, options.rate_hz, &names));
                for f in built.files {
                    outputs.push((args.out.join(&f.name), f.contents));
                }
                exports.push(serde_json::json!({
                    "problem": built.scaling,
                    "variables": built.variables,
                    "coplan": {
                        "fastest_duration_s": built.fastest_duration_s,
                        "certification_stretch": built.certification_stretch,
                        "scaling_ms": built.scaling_ms,
                    },
                }));
            }
            Err(failure) => {
                let source = Source {
                    path: &shown,
                    text: &failure.text,
                };
                crate::out!(
                    "{}",
                    render::human::render_all(source, &failure.diagnostics, render_options)
                );
                crate::outln!("{shown}: not built");
                status = Status::Errors;
            }
        });
    }
    spinner.finish();
    if status != Status::Clean {
        crate::outln!("nothing written");
        return Ok(status);
    }
    if let Some(path) = &args.export_scaling {
        let mut s = serde_json::to_string_pretty(&exports)?;
        s.push('\n');
        outputs.push((path.clone(), s));
    }
    let files: Vec<(PathBuf, &[u8])> = outputs
        .iter()
        .map(|(p, s)| (p.clone(), s.as_bytes()))
        .collect();
    if let Err(e) = ctx.io.write_all(&files) {
        // About the output files, not a place in the task: no source snippet.
        crate::outln!(
            "error[{}]: cannot write `{}`: {}\n  = note: {}",
            build::OUTPUT_NOT_WRITABLE.code.code,
            e.path.display(),
            e.source,
            e.changed_note()
        );
        return Ok(Status::Failure);
    }
    for r in reports {
        crate::outln!("{r}");
    }
    Ok(Status::Clean)
}
