//! The RAIL-style program parser: the grammar of `docs/output-formats.md`,
//! one function per block, each reading its lines from `Lines`.

mod phases;

pub use phases::RailPhase;

use crate::{Dof, TaskFrameMount};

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
    /// `TCP robot (pose)`: where the task frame sits on a robot's tool.
    pub mount: Option<TaskFrameMount>,
}

/// The group move.
#[derive(Clone, Debug, PartialEq)]
pub struct RailMove {
    /// The paths after `ALONG`, in order.
    pub paths: Vec<String>,
    /// `(condition, reported name)` per `UNTIL`; `T = 1` appears as `("T = 1", "OK")`.
    pub until: Vec<(String, String)>,
    /// The `PHASE`s, in order (none in a program without phases).
    pub phases: Vec<RailPhase>,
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

    /// The line number of the line read last.
    fn last_line(&self) -> usize {
        self.pos
            .checked_sub(1)
            .and_then(|p| self.lines.get(p))
            .map_or(0, |l| l.0)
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
    let Header {
        task,
        rate_hz,
        duration_s,
        seed,
    } = header(&mut l)?;
    let mut statistics = Vec::new();
    while l.at("STATISTIC") {
        let (n, s) = l.keyword("STATISTIC")?;
        statistics.push(named_value(n, s)?);
    }
    let mut robots = Vec::new();
    while l.at("ROBOT") {
        robots.push(robot(&mut l)?);
    }
    if robots.is_empty() {
        return Err(err(l.peek().map_or(0, |p| p.0), "expected `ROBOT`"));
    }
    let decls = path_declarations(&mut l)?;
    let mut paths = Vec::new();
    while l.at("PATH") {
        paths.push(path(&mut l, &decls, &robots)?);
    }
    let mut compliance = Vec::new();
    while l.at("COMPLIANCE") {
        compliance.push(compliance_block(&mut l)?);
    }
    let monitors = monitors(&mut l)?;
    let conditions = conditions(&mut l)?;
    let moves = group_move(&mut l, &paths, &conditions, &monitors)?;
    let result = result_record(&mut l)?;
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
        moves,
        result,
    })
}

/// The first four lines of a program.
struct Header {
    task: String,
    rate_hz: f64,
    duration_s: f64,
    seed: u64,
}

/// `PROGRAM name`, `RATE r HZ`, `DURATION d S`, `SEED n`.
fn header(l: &mut Lines<'_>) -> Result<Header, RailParseError> {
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
    Ok(Header {
        task,
        rate_hz,
        duration_s,
        seed,
    })
}

/// `END what`.
fn end(l: &mut Lines<'_>, what: &str) -> Result<(), RailParseError> {
    let (n, end) = l.keyword("END")?;
    if end != what {
        return Err(err(n, format!("expected `END {what}`")));
    }
    Ok(())
}

/// A `ROBOT … END ROBOT` block.
fn robot(l: &mut Lines<'_>) -> Result<RailRobot, RailParseError> {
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
    end(l, "ROBOT")?;
    Ok(RailRobot {
        name,
        group,
        urdf_path,
        kinematic_state,
        base,
        tool,
        joints,
    })
}

/// `VAR p1 : path in group 1` and its continuation lines `p2 : path in group 2`.
fn path_declarations(l: &mut Lines<'_>) -> Result<Vec<(String, usize)>, RailParseError> {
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
    let (n, first) = l.keyword("VAR")?;
    let mut decls = vec![decl(n, first)?];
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
    Ok(decls)
}

/// A `PATH … END PATH` block of a declared path of a robot's group.
fn path(
    l: &mut Lines<'_>,
    decls: &[(String, usize)],
    robots: &[RailRobot],
) -> Result<RailPath, RailParseError> {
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
        let point = path_point(l, robot)?;
        if points
            .last()
            .is_some_and(|last| last.time_s >= point.time_s)
        {
            return Err(err(l.last_line(), "times must increase"));
        }
        points.push(point);
    }
    end(l, "PATH")?;
    Ok(RailPath {
        name,
        group,
        points,
    })
}

/// `AT t S (q…)` with the robot's joint count.
fn path_point(l: &mut Lines<'_>, robot: &RailRobot) -> Result<RailPoint, RailParseError> {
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
    Ok(RailPoint {
        time_s,
        positions_rad,
    })
}

/// A `COMPLIANCE … END COMPLIANCE` block.
fn compliance_block(l: &mut Lines<'_>) -> Result<RailCompliance, RailParseError> {
    let (n, head) = l.keyword("COMPLIANCE")?;
    let (relation, frame) = head
        .split_once(" IN FRAME ")
        .ok_or_else(|| err(n, "expected `COMPLIANCE <relation> IN FRAME <frame>`"))?;
    let mut c = RailCompliance {
        relation: ident(n, relation)?,
        task_frame: ident(n, frame)?,
        set_points: Vec::new(),
        track: Vec::new(),
        mount: None,
    };
    loop {
        let (n, s) = l.next("`END COMPLIANCE`")?;
        if s == "END COMPLIANCE" {
            break;
        }
        if let Some(rest) = rest_after(s, "TCP") {
            c.mount = Some(phases::mount(n, rest)?);
        } else if s.starts_with("TRACK") {
            c.track.push(dof_call(n, s, "TRACK")?);
        } else {
            c.set_points.push(set_point(n, s)?);
        }
    }
    Ok(c)
}

/// `FORCE(dof) op value N` or `TORQUE(dof) op value Nm`.
fn set_point(n: usize, s: &str) -> Result<RailSetPoint, RailParseError> {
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
    let op =
        crate::CompareOp::parse(op).ok_or_else(|| err(n, format!("unknown operator `{op}`")))?;
    Ok(RailSetPoint {
        dof,
        op,
        value: number(n, value)?,
    })
}

/// `MONITOR name ON relation : condition` lines.
fn monitors(l: &mut Lines<'_>) -> Result<Vec<(String, String, String)>, RailParseError> {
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
    Ok(monitors)
}

/// `CONDITION name : expression` lines.
fn conditions(l: &mut Lines<'_>) -> Result<Vec<(String, String)>, RailParseError> {
    let mut conditions = Vec::new();
    while l.at("CONDITION") {
        let (n, s) = l.keyword("CONDITION")?;
        let (name, expr) = s
            .split_once(" : ")
            .ok_or_else(|| err(n, "expected `CONDITION <name> : <expression>`"))?;
        conditions.push((ident(n, name)?, expr.trim().to_string()));
    }
    Ok(conditions)
}

/// `MOVE ALONG p1, ALONG p2, SIMULTANEOUS` (possibly over several lines),
/// its `UNTIL` lines and `END MOVE`.
fn group_move(
    l: &mut Lines<'_>,
    paths: &[RailPath],
    conditions: &[(String, String)],
    monitors: &[(String, String, String)],
) -> Result<RailMove, RailParseError> {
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
    let phases = move_phases(l, paths, monitors)?;
    let mut until = Vec::new();
    loop {
        let (n, s) = l.next("`END MOVE`")?;
        if s == "END MOVE" {
            break;
        }
        until.push(until_line(n, s, conditions)?);
    }
    Ok(RailMove {
        paths: move_paths,
        until,
        phases,
    })
}

/// The `PHASE`s at the start of the group move, covering the points of the paths.
fn move_phases(
    l: &mut Lines<'_>,
    paths: &[RailPath],
    monitors: &[(String, String, String)],
) -> Result<Vec<RailPhase>, RailParseError> {
    let points = paths.first().map_or(&[][..], |p| &p.points[..]);
    let monitor_names: Vec<String> = monitors.iter().map(|m| m.0.clone()).collect();
    let mut out = Vec::new();
    while let Some((n, s)) = l.peek().filter(|(_, s)| rest_after(s, "PHASE").is_some()) {
        l.pos += 1;
        let first = out.is_empty();
        out.push(phases::phase(l, n, s, first, points, &monitor_names)?);
    }
    phases::check_cover(&out, points.len(), l.last_line())?;
    Ok(out)
}

/// `UNTIL condition REPORT name`, the condition `T = 1` or a declared one.
fn until_line(
    n: usize,
    s: &str,
    conditions: &[(String, String)],
) -> Result<(String, String), RailParseError> {
    let rest = rest_after(s, "UNTIL")
        .ok_or_else(|| err(n, format!("expected `UNTIL` or `END MOVE`, found `{s}`")))?;
    let (cond, report) = rest
        .rsplit_once(" REPORT ")
        .ok_or_else(|| err(n, "expected `UNTIL <condition> REPORT <name>`"))?;
    let cond = cond.trim().to_string();
    if cond != "T = 1" && !conditions.iter().any(|c| c.0 == cond) {
        return Err(err(n, format!("`UNTIL {cond}` names no condition")));
    }
    Ok((cond, report.trim().to_string()))
}

/// The `RES … END RES` block.
fn result_record(l: &mut Lines<'_>) -> Result<RailResult, RailParseError> {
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
    end(l, "RES")?;
    Ok(RailResult {
        condition,
        transforms,
        sensors,
    })
}
