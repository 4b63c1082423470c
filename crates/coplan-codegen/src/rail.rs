//! RAIL-style program text: emitter and parser.
//!
//! The syntax is the grammar of `docs/output-formats.md` ("RAIL-style
//! program"): line-oriented, one statement per line, `--` comments. Paths are
//! named `p1`, `p2`, … after their motion group (robot `i` moves in group
//! `i + 1`); the group move `MOVE ALONG p1, ALONG p2, SIMULTANEOUS` starts
//! and ends all robots together (thesis 3.2.2, Tsai's RAIL extension).

use askama::Template;

use crate::{
    CodegenError, Compliance, ControllerProgram, GuardedMove, Pose, fmt_number, render_error,
};

struct RobotView {
    name: String,
    group: usize,
    urdf: String,
    state: String,
    base: String,
    tool: String,
    joints: String,
}

struct PathView {
    name: String,
    points: Vec<String>,
}

struct ComplianceView {
    relation: String,
    frame: String,
    lines: Vec<String>,
}

#[derive(Template)]
#[template(path = "rail/program.rail", escape = "none")]
struct RailView {
    task: String,
    rate: String,
    duration: String,
    seed: u64,
    statistics: Vec<String>,
    robots: Vec<RobotView>,
    vars: Vec<String>,
    paths: Vec<PathView>,
    compliance: Vec<ComplianceView>,
    monitors: Vec<String>,
    conditions: Vec<String>,
    along: String,
    until: Vec<String>,
    res_notes: Vec<String>,
    tb: String,
    transforms: Vec<String>,
    sensors: Vec<String>,
}

fn tuple(values: impl IntoIterator<Item = f64>) -> String {
    let parts: Vec<String> = values.into_iter().map(fmt_number).collect();
    format!("({})", parts.join(", "))
}

fn pose(p: &Pose) -> String {
    tuple(p.to_array())
}

/// A double-quoted string with `\"` and `\\` escaped.
fn quoted(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        if c == '"' || c == '\\' {
            out.push('\\');
        }
        out.push(c);
    }
    out.push('"');
    out
}

/// The comment over the monitors of a program with phases.
const RUN_TIME_MONITORS: &str =
    "-- the controller watches these during the move and decides at run time when they hold";
/// The comment in the result record of a program with phases.
const RUN_TIME_RESULT: &str = "-- as planned: the controller records at run time the condition that ended the move, the transforms and the sensor values it reached";

/// The first lines of a compliance block of a program with phases: what the
/// controller does with it, and where the task frame sits on a tool.
fn compliance_preamble(c: &Compliance) -> Vec<String> {
    let mut lines = vec![
        "-- in the task frame: the controller's compliance moves these DOF at run time".to_string(),
    ];
    if let Some(m) = &c.mount {
        lines.push(format!("TCP {} {}", m.robot, pose(&m.tcp_from_task_frame)));
    }
    lines
}

/// The `PHASE` lines of the group move: one line per free or determined
/// phase, a block per guarded one (grammar in `docs/output-formats.md`).
/// A phase runs `FROM` the last sample of the phase before (the first
/// phase from the first sample) `TO` its own last sample.
fn phase_lines(program: &ControllerProgram) -> Vec<String> {
    let time = |k: usize| fmt_number(program.trajectory.samples[k].time_s);
    let mut lines = Vec::new();
    for p in &program.phases {
        lines.push(format!(
            "PHASE {} ON {} {} FROM {} S TO {} S",
            p.name,
            p.relation,
            p.keyword(),
            time(p.first_sample.saturating_sub(1)),
            time(p.last_sample)
        ));
        let Some(g) = p.guarded() else { continue };
        lines.push(guarded_comment(g));
        for a in &g.advanced {
            let (speed, length) = if a.dof.is_rotational() {
                ("RAD/S", "RAD")
            } else {
                ("M/S", "M")
            };
            lines.push(format!(
                "  ADVANCE {} AT {} {speed} GUARD {} {length}",
                a.dof.as_str(),
                fmt_number(a.speed),
                fmt_number(a.guard)
            ));
        }
        lines.extend(g.until.iter().map(|m| format!("  UNTIL {m}")));
        lines.push("END PHASE".to_string());
    }
    lines
}

/// The comment of a guarded phase: who ends it, and when.
fn guarded_comment(g: &GuardedMove) -> String {
    if g.until.is_empty() {
        "  -- guarded move: the controller stops it at run time at the guard".to_string()
    } else {
        format!(
            "  -- guarded move: the controller ends it at run time when {} holds, at the latest at the guard",
            g.until.join(" or ")
        )
    }
}

/// A compliance block: its set-points and tracked DOF, after the preamble
/// of a program with phases.
fn compliance_view(c: &Compliance, sensor_guided: bool) -> ComplianceView {
    let mut lines = if sensor_guided {
        compliance_preamble(c)
    } else {
        Vec::new()
    };
    lines.extend(c.set_points.iter().map(|p| {
        let (kind, unit) = if p.dof.is_rotational() {
            ("TORQUE", "Nm")
        } else {
            ("FORCE", "N")
        };
        format!(
            "{kind}({}) {} {} {unit}",
            p.dof.as_str(),
            p.op.as_str(),
            fmt_number(p.value)
        )
    }));
    lines.extend(c.track.iter().map(|d| format!("TRACK({})", d.as_str())));
    ComplianceView {
        relation: c.relation.clone(),
        frame: c.task_frame.clone(),
        lines,
    }
}

/// The RAIL-style program text (grammar in `docs/output-formats.md`).
pub fn emit_rail(program: &ControllerProgram) -> Result<String, CodegenError> {
    program.validate()?;
    let samples = &program.trajectory.samples;
    let duration = samples.last().map(|s| s.time_s).unwrap_or(0.0);
    let robots = program
        .robots
        .iter()
        .enumerate()
        .map(|(i, r)| RobotView {
            name: r.name.clone(),
            group: i + 1,
            urdf: quoted(&r.urdf_path),
            state: quoted(&r.kinematic_state),
            base: pose(&r.world_from_base),
            tool: pose(&r.flange_from_tool),
            joints: r
                .joints
                .iter()
                .map(|j| j.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        })
        .collect();
    let n = program.robots.len();
    let vars = (1..=n)
        .map(|g| format!("p{g} : path in group {g}"))
        .collect();
    let paths = (0..n)
        .map(|i| PathView {
            name: format!("p{}", i + 1),
            points: samples
                .iter()
                .map(|s| {
                    format!(
                        "AT {} S {}",
                        fmt_number(s.time_s),
                        tuple(s.positions_rad[i].iter().copied())
                    )
                })
                .collect(),
        })
        .collect();
    let sensor_guided = !program.phases.is_empty();
    let compliance = program
        .compliance
        .iter()
        .map(|c| compliance_view(c, sensor_guided))
        .collect();
    let mut monitors: Vec<String> = program
        .monitors
        .iter()
        .map(|m| {
            format!(
                "MONITOR {} ON {} : {}",
                m.name,
                m.relation,
                m.condition.trim()
            )
        })
        .collect();
    if sensor_guided && !monitors.is_empty() {
        monitors.insert(0, RUN_TIME_MONITORS.to_string());
    }
    let conditions = program
        .conditions
        .iter()
        .map(|c| format!("CONDITION {} : {}", c.name, c.expression.trim()))
        .collect();
    let along = (1..=n)
        .map(|g| format!("ALONG p{g}"))
        .collect::<Vec<_>>()
        .join(",\n     ");
    let mut until = phase_lines(program);
    until.extend(
        program
            .conditions
            .iter()
            .map(|c| format!("UNTIL {0} REPORT {0}", c.name)),
    );
    until.push("UNTIL T = 1 REPORT OK".to_string());
    let view = RailView {
        task: program.task.clone(),
        rate: fmt_number(program.trajectory.rate_hz),
        duration: fmt_number(duration),
        seed: program.statistics.seed,
        statistics: program
            .statistics
            .entries
            .iter()
            .map(|s| format!("{} = {} {}", s.name, fmt_number(s.value), s.unit))
            .collect(),
        robots,
        vars,
        paths,
        compliance,
        monitors,
        conditions,
        along,
        until,
        res_notes: if sensor_guided {
            vec![RUN_TIME_RESULT.to_string()]
        } else {
            Vec::new()
        },
        tb: program.result.condition.clone(),
        transforms: program
            .result
            .relations
            .iter()
            .map(|r| format!("{} {}", r.relation, pose(&r.pose)))
            .collect(),
        sensors: program
            .result
            .sensors
            .iter()
            .map(|s| format!("{} = {} {}", s.name, fmt_number(s.value), s.unit))
            .collect(),
    };
    let mut text = view.render().map_err(render_error("RAIL"))?;
    // The grammar ends every line, `END RES` included, with a line end.
    if !text.ends_with('\n') {
        text.push('\n');
    }
    Ok(text)
}

mod parse;

pub use parse::{
    RailCompliance, RailMove, RailParseError, RailPath, RailPhase, RailPoint, RailProgram,
    RailResult, RailRobot, RailSetPoint, parse,
};
