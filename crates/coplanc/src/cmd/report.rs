//! `coplanc build --report`: one self-contained HTML page of a build —
//! the task's relation graph, the 3D replay (the `coplanc view` page in an
//! `<iframe srcdoc>`), the joint plots against the limits (the `--plot`
//! SVGs), the planning statistics, the verification of the program and the
//! thesis's figures for the task. Nothing in it reads a clock: the same
//! build gives the same page.

use std::fmt::Write as _;
use std::path::Path;

use coplan_driver::build::{self, BuildOptions, Built, Format};
use coplan_driver::sema::render as pictures;
use coplan_driver::verify::{self, SampleSource, VerifyInput};
use coplan_driver::world::CellSearchPath;

use super::bench::{SEED_FIGURES, SeedFigures};

/// The report's file name, next to the programs.
pub const REPORT_NAME: &str = "report.html";

const STYLE: &str = "\
body{margin:0 auto;max-width:1100px;padding:8px 16px;font:14px system-ui,sans-serif;color:#222}\
h1{font-size:22px}h2{font-size:17px;margin-top:28px;border-bottom:1px solid #ccc}\
table{border-collapse:collapse}td,th{padding:2px 10px;border-bottom:1px solid #eee;text-align:left}\
td.n{text-align:right;font-variant-numeric:tabular-nums}\
iframe{width:100%;height:560px;border:1px solid #ccc}\
.ok{color:#176b2c}.bad{color:#a01818}figure{margin:8px 0}svg{max-width:100%;height:auto}";

/// The report page of `built`, the build of the task file `task_path`.
pub fn report_page(
    built: &Built,
    task_path: &Path,
    search: &CellSearchPath,
    stem: &str,
) -> anyhow::Result<String> {
    let program = &built.program;
    let json = program_json(built, stem)?;
    let mut body = String::new();
    let _ = writeln!(body, "<h1>{}</h1>", escape(&program.task));
    body.push_str(&summary(built));
    body.push_str("<h2>Relation graph</h2>\n");
    body.push_str(&graph_svg(built, task_path, search));
    body.push_str("<h2>Replay</h2>\n");
    let view = coplan_view::program_page(&json, search)?;
    let _ = writeln!(
        body,
        "<iframe title=\"3D replay\" srcdoc=\"{}\"></iframe>",
        escape(&view)
    );
    body.push_str("<h2>Joint positions, velocities and accelerations</h2>\n");
    body.push_str(&plots(built, stem)?);
    body.push_str("<h2>Planning statistics</h2>\n");
    body.push_str(&statistics(built));
    body.push_str("<h2>Verification</h2>\n");
    body.push_str(&verification(&json, search));
    body.push_str("<h2>The thesis's figures</h2>\n");
    body.push_str(&thesis_figures(&program.task));
    Ok(format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{} — coplan build report</title>\n<style>{STYLE}</style>\n</head>\n\
         <body>\n{body}</body>\n</html>\n",
        escape(&program.task)
    ))
}

/// The JSON program: the build's own file, or emitted here when `--format`
/// left it out.
fn program_json(built: &Built, stem: &str) -> anyhow::Result<String> {
    if let Some(f) = built.files.iter().find(|f| f.name.ends_with(".json")) {
        return Ok(f.contents.clone());
    }
    let options = BuildOptions {
        formats: vec![Format::Json],
        ..BuildOptions::default()
    };
    let files = build::emit(&built.program, stem, &options)?;
    files
        .into_iter()
        .next()
        .map(|f| f.contents)
        .ok_or_else(|| anyhow::anyhow!("no JSON program emitted"))
}

fn summary(built: &Built) -> String {
    let p = &built.program;
    let mut out = String::from("<table>\n");
    let mut row = |k: &str, v: String| {
        let _ = writeln!(out, "<tr><th>{k}</th><td>{}</td></tr>", escape(&v));
    };
    row("samples", p.trajectory.samples.len().to_string());
    row(
        "duration",
        format!(
            "{:.3} s (fastest {:.3} s)",
            built.duration_s, built.fastest_duration_s
        ),
    );
    row("kinematic states", built.kinematic_state.clone());
    row("path configurations", built.path_configs.to_string());
    if let Some(c) = &p.clearance {
        row(
            "clearance",
            format!(
                "{:.2} mm between `{}` and `{}` (guard layer {:.2} mm)",
                c.min_distance_m * 1000.0,
                c.between[0],
                c.between[1],
                c.guard_layer_m * 1000.0
            ),
        );
    }
    out.push_str("</table>\n");
    out
}

/// The relation graph with its closed chains (`coplanc graph --format svg`).
fn graph_svg(built: &Built, task_path: &Path, search: &CellSearchPath) -> String {
    let analysis = coplan_driver::check_source_at(&built.text, Some(task_path), search);
    match &analysis.ir {
        Some(ir) => format!("<figure>{}</figure>\n", inline_svg(&pictures::svg(ir))),
        None => "<p>no graph: the task does not parse</p>\n".into(),
    }
}

/// The `--plot` SVG of every robot.
fn plots(built: &Built, stem: &str) -> anyhow::Result<String> {
    let options = BuildOptions {
        formats: Vec::new(),
        plot: true,
        ..BuildOptions::default()
    };
    let mut out = String::new();
    for f in build::emit(&built.program, stem, &options)? {
        let _ = writeln!(out, "<figure>{}</figure>", inline_svg(&f.contents));
    }
    Ok(out)
}

/// An SVG document as an element inside HTML (without its XML declaration).
fn inline_svg(svg: &str) -> &str {
    match svg.strip_prefix("<?xml") {
        Some(rest) => rest.find("?>").map_or(svg, |i| rest[i + 2..].trim_start()),
        None => svg,
    }
}

fn statistics(built: &Built) -> String {
    let s = &built.program.statistics;
    let mut out = String::from(
        "<table id=\"statistics\">\n<tr><th>figure</th><th>value</th><th>unit</th></tr>\n",
    );
    let _ = writeln!(
        out,
        "<tr><td>seed</td><td class=\"n\">{}</td><td></td></tr>",
        s.seed
    );
    for e in &s.entries {
        let _ = writeln!(
            out,
            "<tr><td>{}</td><td class=\"n\">{}</td><td>{}</td></tr>",
            escape(&e.name),
            e.value,
            escape(&e.unit)
        );
    }
    out.push_str("</table>\n");
    out
}

/// `coplanc verify` on the program's own samples.
fn verification(json: &str, search: &CellSearchPath) -> String {
    let input = VerifyInput {
        json: json.to_string(),
        source: SampleSource::Json,
        task: None,
    };
    match verify::verify_input(&input, search, false) {
        Ok(r) => match &r.violation {
            None => format!(
                "<p class=\"ok\" id=\"verification\">ok: {} samples, {:.3} s, {} collision checks, \
                 closed chain within {:.4} mm, minimum clearance {:.2} mm at {:.3} s (cell `{}`)</p>\n",
                r.samples,
                r.duration_s,
                r.collision_checks,
                r.max_chain_error_mm,
                r.min_clearance_mm,
                r.min_clearance_at_s,
                escape(&r.cell)
            ),
            Some(v) => format!(
                "<p class=\"bad\" id=\"verification\">violation: {}</p>\n",
                escape(&v.to_string())
            ),
        },
        Err(e) => format!(
            "<p class=\"bad\" id=\"verification\">not verified: {}</p>\n",
            escape(&e.to_string())
        ),
    }
}

/// The thesis's figures of the task (dissertation 6.8), when it has them.
fn thesis_figures(task: &str) -> String {
    let Some(f) = SEED_FIGURES.iter().find(|f| f.task == task) else {
        return "<p>The thesis reports no figures for this task.</p>\n".into();
    };
    let SeedFigures {
        section,
        mean_s,
        min_max_s,
        mean_subgoals,
        min_max_subgoals,
        free_percent,
        ..
    } = f;
    let span = |m: Option<String>| m.map_or_else(String::new, |m| format!(" ({m})"));
    format!(
        "<table>\n<tr><th>section</th><td>{section}</td></tr>\n\
         <tr><th>planning time on the prototype</th><td>{mean_s} s{}</td></tr>\n\
         <tr><th>intermediate goal spaces</th><td>{mean_subgoals}{}</td></tr>\n\
         <tr><th>free configuration space</th><td>{} % (variance {} %)</td></tr>\n</table>\n\
         <p>Measure coplan's own over many seeds with <code>coplanc bench</code>.</p>\n",
        span(min_max_s.map(|(a, b)| format!("{a}–{b} s"))),
        span(min_max_subgoals.map(|(a, b)| format!("{a}–{b}"))),
        free_percent.0,
        free_percent.1,
    )
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
