//! RAIL-style program text: emitter and parser.
//!
//! The syntax is the grammar of `docs/output-formats.md` ("RAIL-style
//! program"): line-oriented, one statement per line, `--` comments. Paths are
//! named `p1`, `p2`, … after their motion group (robot `i` moves in group
//! `i + 1`); the group move `MOVE ALONG p1, ALONG p2, SIMULTANEOUS` starts
//! and ends all robots together (seed 3.2.2, Tsai's RAIL extension).

use askama::Template;

use crate::{CodegenError, ControllerProgram, Dof, Pose, fmt_number, render_error};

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
    let compliance = program
        .compliance
        .iter()
        .map(|c| {
            let mut lines: Vec<String> = c
                .set_points
                .iter()
                .map(|p| {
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
                })
                .collect();
            lines.extend(c.track.iter().map(|d| format!("TRACK({})", d.as_str())));
            ComplianceView {
                relation: c.relation.clone(),
                frame: c.task_frame.clone(),
                lines,
            }
        })
        .collect();
    let monitors = program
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
    let conditions = program
        .conditions
        .iter()
        .map(|c| format!("CONDITION {} : {}", c.name, c.expression.trim()))
        .collect();
    let along = (1..=n)
        .map(|g| format!("ALONG p{g}"))
        .collect::<Vec<_>>()
        .join(",\n     ");
    let mut until: Vec<String> = program
        .conditions
        .iter()
        .map(|c| format!("UNTIL {0} REPORT {0}", c.name))
        .collect();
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
    view.render().map_err(render_error("RAIL"))
}

// ---------------------------------------------------------------- parser

/// A parse error: the 1-based line and what was wrong.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("line {line}: {message}")]
pub struct RailParseError {
    /// 1-based line number (0 for the end of the text).
    pub line: usize,
    /// What was expected or found.
    pub message: String,
}

/// A `ROBOT … END ROBOT` block.
#[derive(Clone, Debug, PartialEq)]
pub struct RailRobot {
    /// Robot name.
    pub name: String,
    /// Motion group.
    pub group: usize,
    /// URDF path.
    pub urdf_path: String,
    /// Kinematic state.
    pub kinematic_state: String,
    /// Base pose.
    pub base: [f64; 6],
    /// Tool transform.
    pub tool: [f64; 6],
    /// Joint names.
    pub joints: Vec<String>,
}

/// One `AT t S (q…)` point.
#[derive(Clone, Debug, PartialEq)]
pub struct RailPoint {
    /// Time (s).
    pub time_s: f64,
    /// Joint positions (rad).
    pub positions_rad: Vec<f64>,
}

/// A `PATH … END PATH` block with its declared group.
#[derive(Clone, Debug, PartialEq)]
pub struct RailPath {
    /// Path name.
    pub name: String,
    /// Group from the `VAR` declaration.
    pub group: usize,
    /// Points.
    pub points: Vec<RailPoint>,
}

/// A `FORCE`/`TORQUE` line of a compliance block.
#[derive(Clone, Debug, PartialEq)]
pub struct RailSetPoint {
    /// The DOF (`FORCE` for translations, `TORQUE` for rotations).
    pub dof: Dof,
    /// The operator.
    pub op: crate::CompareOp,
    /// The value (N or Nm).
    pub value: f64,
}

/// A `COMPLIANCE … END COMPLIANCE` block.
#[derive(Clone, Debug, PartialEq)]
pub struct RailCompliance {
    /// Relation.
    pub relation: String,
    /// Task frame.
    pub task_frame: String,
    /// Set-points and bounds.
    pub set_points: Vec<RailSetPoint>,
    /// Tracked DOF.
    pub track: Vec<Dof>,
}

/// The group move.
#[derive(Clone, Debug, PartialEq)]
pub struct RailMove {
    /// The paths after `ALONG`, in order.
    pub paths: Vec<String>,
    /// `(condition, reported name)` per `UNTIL`; `T = 1` appears as `("T = 1", "OK")`.
    pub until: Vec<(String, String)>,
}

/// The `RES … END RES` block.
#[derive(Clone, Debug, PartialEq)]
pub struct RailResult {
    /// `TB`.
    pub condition: String,
    /// `T relation (pose)` lines.
    pub transforms: Vec<(String, [f64; 6])>,
    /// `SI name = value unit` lines.
    pub sensors: Vec<(String, f64, String)>,
}

/// A parsed RAIL-style program.
#[derive(Clone, Debug, PartialEq)]
pub struct RailProgram {
    /// `PROGRAM` name.
    pub task: String,
    /// `RATE` (Hz).
    pub rate_hz: f64,
    /// `DURATION` (s).
    pub duration_s: f64,
    /// `SEED`.
    pub seed: u64,
    /// `STATISTIC name = value unit`.
    pub statistics: Vec<(String, f64, String)>,
    /// Robots.
    pub robots: Vec<RailRobot>,
    /// Paths.
    pub paths: Vec<RailPath>,
    /// Compliance blocks.
    pub compliance: Vec<RailCompliance>,
    /// `MONITOR name ON relation : condition`.
    pub monitors: Vec<(String, String, String)>,
    /// `CONDITION name : expression`.
    pub conditions: Vec<(String, String)>,
    /// The move.
    pub moves: RailMove,
    /// The result record.
    pub result: RailResult,
}

struct Lines<'a> {
    lines: Vec<(usize, &'a str)>,
    pos: usize,
}

impl<'a> Lines<'a> {
    fn new(text: &'a str) -> Lines<'a> {
        let lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with("--"))
            .collect();
        Lines { lines, pos: 0 }
    }

    fn peek(&self) -> Option<(usize, &'a str)> {
        self.lines.get(self.pos).copied()
    }

    fn next(&mut self, expected: &str) -> Result<(usize, &'a str), RailParseError> {
        let l = self.peek().ok_or_else(|| RailParseError {
            line: 0,
            message: format!("unexpected end of text, expected {expected}"),
        })?;
        self.pos += 1;
        Ok(l)
    }

    /// The next line, which must start with `keyword` followed by a space or the end; returns the rest.
    fn keyword(&mut self, keyword: &str) -> Result<(usize, &'a str), RailParseError> {
        let (n, l) = self.next(&format!("`{keyword}`"))?;
        match rest_after(l, keyword) {
            Some(rest) => Ok((n, rest)),
            None => Err(err(n, format!("expected `{keyword}`, found `{l}`"))),
        }
    }

    fn at(&self, keyword: &str) -> bool {
        self.peek()
            .is_some_and(|(_, l)| rest_after(l, keyword).is_some())
    }
}

fn rest_after<'a>(line: &'a str, keyword: &str) -> Option<&'a str> {
    let rest = line.strip_prefix(keyword)?;
    if rest.is_empty() {
        Some(rest)
    } else if rest.starts_with(' ') {
        Some(rest.trim_start())
    } else {
        None
    }
}

fn err(line: usize, message: impl Into<String>) -> RailParseError {
    RailParseError {
        line,
        message: message.into(),
    }
}

fn number(line: usize, s: &str) -> Result<f64, RailParseError> {
    let s = s.trim();
    let ok = !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_digit() || matches!(b, b'-' | b'.'));
    match s.parse::<f64>() {
        Ok(v) if ok && v.is_finite() => Ok(v),
        _ => Err(err(line, format!("expected a number, found `{s}`"))),
    }
}

fn integer(line: usize, s: &str) -> Result<u64, RailParseError> {
    s.trim()
        .parse::<u64>()
        .map_err(|_| err(line, format!("expected an integer, found `{s}`")))
}

fn ident(line: usize, s: &str) -> Result<String, RailParseError> {
    let s = s.trim();
    if crate::is_identifier(s) {
        Ok(s.to_string())
    } else {
        Err(err(line, format!("expected a name, found `{s}`")))
    }
}

/// `(a, b, …)` → numbers; the whole of `s` must be the tuple.
fn tuple_of(line: usize, s: &str) -> Result<Vec<f64>, RailParseError> {
    let inner = s
        .trim()
        .strip_prefix('(')
        .and_then(|r| r.strip_suffix(')'))
        .ok_or_else(|| err(line, format!("expected `(…)`, found `{s}`")))?;
    if inner.trim().is_empty() {
        return Ok(Vec::new());
    }
    inner.split(',').map(|p| number(line, p)).collect()
}

fn pose6(line: usize, s: &str) -> Result<[f64; 6], RailParseError> {
    let v = tuple_of(line, s)?;
    v.try_into()
        .map_err(|v: Vec<f64>| err(line, format!("a pose has 6 numbers, found {}", v.len())))
}

fn string_of(line: usize, s: &str) -> Result<String, RailParseError> {
    let s = s.trim();
    let inner = s
        .strip_prefix('"')
        .and_then(|r| r.strip_suffix('"'))
        .ok_or_else(|| err(line, format!("expected a quoted string, found `{s}`")))?;
    let mut out = String::new();
    let mut chars = inner.chars();
    while let Some(c) = chars.next() {
        match c {
            '\\' => match chars.next() {
                Some(e @ ('"' | '\\')) => out.push(e),
                _ => return Err(err(line, "bad escape in string")),
            },
            '"' => return Err(err(line, "unescaped `\"` in string")),
            c => out.push(c),
        }
    }
    Ok(out)
}

/// `name = value unit`.
fn named_value(line: usize, s: &str) -> Result<(String, f64, String), RailParseError> {
    let (name, rest) = s
        .split_once('=')
        .ok_or_else(|| err(line, "expected `name = value unit`"))?;
    let mut parts = rest.split_whitespace();
    let value = number(line, parts.next().unwrap_or(""))?;
    let unit = parts
        .next()
        .ok_or_else(|| err(line, "expected a unit"))?
        .to_string();
    if parts.next().is_some() {
        return Err(err(line, "unexpected text after the unit"));
    }
    Ok((ident(line, name)?, value, unit))
}

fn dof_call(line: usize, s: &str, kind: &str) -> Result<Dof, RailParseError> {
    s.strip_prefix(kind)
        .and_then(|r| r.strip_prefix('('))
        .and_then(|r| r.strip_suffix(')'))
        .and_then(Dof::parse)
        .ok_or_else(|| {
            err(
                line,
                format!("expected `{kind}(TX|TY|TZ|RX|RY|RZ)`, found `{s}`"),
            )
        })
}

/// Parses a RAIL-style program (the grammar of `docs/output-formats.md`) and
/// checks that every `ALONG` names a declared path, every path belongs to a
/// robot's group, and every point has that robot's joints with increasing times.
pub fn parse(text: &str) -> Result<RailProgram, RailParseError> {
    let mut l = Lines::new(text);
    let (n, task) = l.keyword("PROGRAM")?;
    let task = ident(n, task)?;
    let (n, rate) = l.keyword("RATE")?;
    let rate_hz = number(
        n,
        rate.strip_suffix("HZ")
            .ok_or_else(|| err(n, "expected `RATE <number> HZ`"))?,
    )?;
    let (n, d) = l.keyword("DURATION")?;
    let duration_s = number(
        n,
        d.strip_suffix('S')
            .ok_or_else(|| err(n, "expected `DURATION <number> S`"))?,
    )?;
    let (n, seed) = l.keyword("SEED")?;
    let seed = integer(n, seed)?;
    let mut statistics = Vec::new();
    while l.at("STATISTIC") {
        let (n, s) = l.keyword("STATISTIC")?;
        statistics.push(named_value(n, s)?);
    }
    let mut robots = Vec::new();
    while l.at("ROBOT") {
        let (n, head) = l.keyword("ROBOT")?;
        let (name, group) = head
            .split_once(" GROUP ")
            .ok_or_else(|| err(n, "expected `ROBOT <name> GROUP <n>`"))?;
        let name = ident(n, name)?;
        let group = integer(n, group)? as usize;
        let (n, u) = l.keyword("URDF")?;
        let urdf_path = string_of(n, u)?;
        let (n, st) = l.keyword("STATE")?;
        let kinematic_state = string_of(n, st)?;
        let (n, b) = l.keyword("BASE")?;
        let base = pose6(n, b)?;
        let (n, t) = l.keyword("TOOL")?;
        let tool = pose6(n, t)?;
        let (n, j) = l.keyword("JOINTS")?;
        let joints = if j.is_empty() {
            Vec::new()
        } else {
            j.split(',')
                .map(|x| ident(n, x))
                .collect::<Result<_, _>>()?
        };
        let (n, end) = l.keyword("END")?;
        if end != "ROBOT" {
            return Err(err(n, "expected `END ROBOT`"));
        }
        robots.push(RailRobot {
            name,
            group,
            urdf_path,
            kinematic_state,
            base,
            tool,
            joints,
        });
    }
    if robots.is_empty() {
        return Err(err(l.peek().map_or(0, |p| p.0), "expected `ROBOT`"));
    }
    // VAR p1 : path in group 1 / continuation lines `p2 : path in group 2`.
    let mut decls: Vec<(String, usize)> = Vec::new();
    let (n, first) = l.keyword("VAR")?;
    let decl = |n: usize, s: &str| -> Result<(String, usize), RailParseError> {
        let (name, rest) = s
            .split_once(':')
            .ok_or_else(|| err(n, "expected `<name> : path in group <n>`"))?;
        let g = rest
            .trim()
            .strip_prefix("path in group")
            .ok_or_else(|| err(n, "expected `path in group <n>`"))?;
        Ok((ident(n, name)?, integer(n, g)? as usize))
    };
    decls.push(decl(n, first)?);
    while let Some((n, s)) = l.peek() {
        if s.starts_with("PATH ")
            || s.starts_with("COMPLIANCE ")
            || s.starts_with("MONITOR ")
            || s.starts_with("CONDITION ")
            || s.starts_with("MOVE")
        {
            break;
        }
        l.pos += 1;
        decls.push(decl(n, s)?);
    }
    let mut paths = Vec::new();
    while l.at("PATH") {
        let (n, name) = l.keyword("PATH")?;
        let name = ident(n, name)?;
        let group = decls
            .iter()
            .find(|d| d.0 == name)
            .map(|d| d.1)
            .ok_or_else(|| err(n, format!("path `{name}` is not declared in VAR")))?;
        let robot = robots
            .iter()
            .find(|r| r.group == group)
            .ok_or_else(|| err(n, format!("no robot moves in group {group}")))?;
        let mut points: Vec<RailPoint> = Vec::new();
        while l.at("AT") {
            let (n, p) = l.keyword("AT")?;
            let (t, q) = p
                .split_once(" S ")
                .ok_or_else(|| err(n, "expected `AT <time> S (…)`"))?;
            let time_s = number(n, t)?;
            let positions_rad = tuple_of(n, q)?;
            if positions_rad.len() != robot.joints.len() {
                return Err(err(
                    n,
                    format!(
                        "{} positions for robot `{}` with {} joints",
                        positions_rad.len(),
                        robot.name,
                        robot.joints.len()
                    ),
                ));
            }
            if points.last().is_some_and(|last| last.time_s >= time_s) {
                return Err(err(n, "times must increase"));
            }
            points.push(RailPoint {
                time_s,
                positions_rad,
            });
        }
        let (n, end) = l.keyword("END")?;
        if end != "PATH" {
            return Err(err(n, "expected `END PATH`"));
        }
        paths.push(RailPath {
            name,
            group,
            points,
        });
    }
    let mut compliance = Vec::new();
    while l.at("COMPLIANCE") {
        let (n, head) = l.keyword("COMPLIANCE")?;
        let (relation, frame) = head
            .split_once(" IN FRAME ")
            .ok_or_else(|| err(n, "expected `COMPLIANCE <relation> IN FRAME <frame>`"))?;
        let mut c = RailCompliance {
            relation: ident(n, relation)?,
            task_frame: ident(n, frame)?,
            set_points: Vec::new(),
            track: Vec::new(),
        };
        loop {
            let (n, s) = l.next("`END COMPLIANCE`")?;
            if s == "END COMPLIANCE" {
                break;
            }
            if s.starts_with("TRACK") {
                c.track.push(dof_call(n, s, "TRACK")?);
                continue;
            }
            let parts: Vec<&str> = s.split_whitespace().collect();
            let [call, op, value, unit] = parts[..] else {
                return Err(err(
                    n,
                    format!(
                        "expected `FORCE(dof) op value N`, `TORQUE(dof) op value Nm` or `TRACK(dof)`, found `{s}`"
                    ),
                ));
            };
            let (kind, want) = if call.starts_with("FORCE") {
                ("FORCE", "N")
            } else {
                ("TORQUE", "Nm")
            };
            let dof = dof_call(n, call, kind)?;
            if dof.is_rotational() != (kind == "TORQUE") || unit != want {
                return Err(err(n, format!("`{call}` does not fit unit `{unit}`")));
            }
            let op = crate::CompareOp::parse(op)
                .ok_or_else(|| err(n, format!("unknown operator `{op}`")))?;
            c.set_points.push(RailSetPoint {
                dof,
                op,
                value: number(n, value)?,
            });
        }
        compliance.push(c);
    }
    let mut monitors = Vec::new();
    while l.at("MONITOR") {
        let (n, s) = l.keyword("MONITOR")?;
        let (head, cond) = s
            .split_once(" : ")
            .ok_or_else(|| err(n, "expected `MONITOR <name> ON <relation> : <condition>`"))?;
        let (name, rel) = head
            .split_once(" ON ")
            .ok_or_else(|| err(n, "expected `MONITOR <name> ON <relation> : <condition>`"))?;
        monitors.push((ident(n, name)?, ident(n, rel)?, cond.trim().to_string()));
    }
    let mut conditions = Vec::new();
    while l.at("CONDITION") {
        let (n, s) = l.keyword("CONDITION")?;
        let (name, expr) = s
            .split_once(" : ")
            .ok_or_else(|| err(n, "expected `CONDITION <name> : <expression>`"))?;
        conditions.push((ident(n, name)?, expr.trim().to_string()));
    }
    // MOVE ALONG p1, ALONG p2, SIMULTANEOUS (possibly over several lines).
    let (n0, first) = l.keyword("MOVE")?;
    let mut head = first.to_string();
    while !head.trim_end().ends_with("SIMULTANEOUS") {
        let (_, more) = l.next("`SIMULTANEOUS`")?;
        head.push(' ');
        head.push_str(more);
    }
    let items: Vec<&str> = head.split(',').map(str::trim).collect();
    let (last, alongs) = items
        .split_last()
        .ok_or_else(|| err(n0, "expected `ALONG`"))?;
    if *last != "SIMULTANEOUS" {
        return Err(err(
            n0,
            "expected `, SIMULTANEOUS` at the end of the group move",
        ));
    }
    let mut move_paths = Vec::new();
    for a in alongs {
        let p = a
            .strip_prefix("ALONG ")
            .ok_or_else(|| err(n0, format!("expected `ALONG <path>`, found `{a}`")))?;
        let p = ident(n0, p)?;
        if !paths.iter().any(|q| q.name == p) {
            return Err(err(n0, format!("`ALONG {p}` names no path")));
        }
        move_paths.push(p);
    }
    let mut until = Vec::new();
    loop {
        let (n, s) = l.next("`END MOVE`")?;
        if s == "END MOVE" {
            break;
        }
        let rest = rest_after(s, "UNTIL")
            .ok_or_else(|| err(n, format!("expected `UNTIL` or `END MOVE`, found `{s}`")))?;
        let (cond, report) = rest
            .rsplit_once(" REPORT ")
            .ok_or_else(|| err(n, "expected `UNTIL <condition> REPORT <name>`"))?;
        let cond = cond.trim().to_string();
        if cond != "T = 1" && !conditions.iter().any(|c: &(String, String)| c.0 == cond) {
            return Err(err(n, format!("`UNTIL {cond}` names no condition")));
        }
        until.push((cond, report.trim().to_string()));
    }
    l.keyword("RES")?;
    let (n, tb) = l.keyword("TB")?;
    let condition = if tb == "OK" {
        tb.to_string()
    } else {
        ident(n, tb)?
    };
    let mut transforms = Vec::new();
    while l.at("T") {
        let (n, s) = l.keyword("T")?;
        let (rel, p) = s
            .split_once(' ')
            .ok_or_else(|| err(n, "expected `T <relation> (pose)`"))?;
        transforms.push((ident(n, rel)?, pose6(n, p)?));
    }
    let mut sensors = Vec::new();
    while l.at("SI") {
        let (n, s) = l.keyword("SI")?;
        sensors.push(named_value(n, s)?);
    }
    let (n, end) = l.keyword("END")?;
    if end != "RES" {
        return Err(err(n, "expected `END RES`"));
    }
    if let Some((n, s)) = l.peek() {
        return Err(err(n, format!("unexpected `{s}` after `END RES`")));
    }
    Ok(RailProgram {
        task,
        rate_hz,
        duration_s,
        seed,
        statistics,
        robots,
        paths,
        compliance,
        monitors,
        conditions,
        moves: RailMove {
            paths: move_paths,
            until,
        },
        result: RailResult {
            condition,
            transforms,
            sensors,
        },
    })
}
