//! What verification finds: the first [`Violation`] of a program's samples,
//! the [`VerifyError`]s that stop it from being checked at all, the
//! [`VerifyReport`] of a run, and the [`RunTimeCondition`]s it lists but
//! cannot check (the controller decides them).

/// The first violation found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Violation {
    /// A joint beyond its position limit.
    #[error(
        "t = {time_s:.4} s: `{robot}` joint `{joint}` at {value:.6} rad beyond its limit {limit:.6} rad"
    )]
    PositionLimit {
        /// Time (s).
        time_s: f64,
        /// Robot.
        robot: String,
        /// Joint.
        joint: String,
        /// Value (rad).
        value: f64,
        /// Limit (rad).
        limit: f64,
    },
    /// A sample jumps.
    #[error(
        "t = {time_s:.4} s: `{robot}` joint `{joint}` jumps {delta_rad:.6} rad in {dt_s:.6} s (teleporting sample; its velocity limit allows {allowed_rad:.6} rad)"
    )]
    Jump {
        /// Time (s).
        time_s: f64,
        /// Robot.
        robot: String,
        /// Joint.
        joint: String,
        /// The step (rad).
        delta_rad: f64,
        /// The interval (s).
        dt_s: f64,
        /// What the velocity limit allows (rad).
        allowed_rad: f64,
    },
    /// A velocity beyond its limit.
    #[error(
        "t = {time_s:.4} s: `{robot}` joint `{joint}` velocity {value:.6} rad/s beyond its limit {limit:.6} rad/s"
    )]
    VelocityLimit {
        /// Time (s).
        time_s: f64,
        /// Robot.
        robot: String,
        /// Joint.
        joint: String,
        /// |velocity| (rad/s).
        value: f64,
        /// Limit (rad/s).
        limit: f64,
    },
    /// An acceleration beyond its limit.
    #[error(
        "t = {time_s:.4} s: `{robot}` joint `{joint}` acceleration {value:.6} rad/s² beyond its limit {limit:.6} rad/s²"
    )]
    AccelerationLimit {
        /// Time (s).
        time_s: f64,
        /// Robot.
        robot: String,
        /// Joint.
        joint: String,
        /// |acceleration| (rad/s²).
        value: f64,
        /// Limit (rad/s²).
        limit: f64,
    },
    /// The closed chain is broken.
    #[error(
        "t = {time_s:.4} s: closed chain broken: `{robot}` is {position_mm:.4} mm and {angle_deg:.4}° off its grasp of `{object}`"
    )]
    ClosedChain {
        /// Time (s).
        time_s: f64,
        /// The robot whose effector is off.
        robot: String,
        /// The object.
        object: String,
        /// Position error (mm).
        position_mm: f64,
        /// Angle error (°).
        angle_deg: f64,
    },
    /// Two bodies collide.
    #[error("t = {time_s:.4} s: collision: `{a}` with `{b}`")]
    Collision {
        /// Time (s).
        time_s: f64,
        /// One body.
        a: String,
        /// The other.
        b: String,
    },
    /// START or GOAL is not met.
    #[error(
        "t = {time_s:.4} s: {which} not met: the object is {position_mm:.4} mm and {angle_deg:.4}° away"
    )]
    Endpoint {
        /// `START` or `GOAL`.
        which: &'static str,
        /// Time (s).
        time_s: f64,
        /// Position error (mm).
        position_mm: f64,
        /// Angle error (°).
        angle_deg: f64,
    },
    /// A sample repeats the time of the one before.
    #[error("sample {index}: time {time_s} s does not increase")]
    TimeNotIncreasing {
        /// Sample index.
        index: usize,
        /// Its time.
        time_s: f64,
    },
    /// A sample is earlier than the one before.
    #[error("sample {index}: time goes backwards, from {previous_s} s to {time_s} s")]
    TimeBackwards {
        /// Sample index.
        index: usize,
        /// The time of the sample before (s).
        previous_s: f64,
        /// Its time (s).
        time_s: f64,
    },
    /// A CSV or RAIL file is not the JSON program's (rows, samples, values).
    #[error("{message}")]
    FormatMismatch {
        /// What differs.
        message: String,
    },
}

/// Why a program could not be verified at all.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum VerifyError {
    /// The JSON is not a coplan program.
    #[error("not a coplan program: {0}")]
    Json(String),
    /// The CSV does not fit the program.
    #[error("line {line}: {message}")]
    Csv {
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// No cell on the search path has the program's robots and obstacles.
    #[error("no cell on the search path has the robots {robots} and the obstacles of the program")]
    NoCell {
        /// The robot names.
        robots: String,
    },
    /// The program is not a two-arm program with one held object.
    #[error("unsupported program: {0}")]
    Unsupported(String),
    /// The program has no motion to verify (no rate, fewer than two samples,
    /// missing joints, numbers that are not finite).
    #[error("degenerate program: {0}")]
    Degenerate(String),
    /// The program does not belong to the task it is checked against.
    #[error("not this task's program: {0}")]
    OtherTask(String),
    /// The RAIL program does not parse or is not the JSON program's.
    #[error("RAIL program: {0}")]
    Rail(String),
}

/// What [`verify_input`](super::verify_input) checked.
#[derive(Clone, Debug, PartialEq)]
pub struct VerifyReport {
    /// The task.
    pub task: String,
    /// The cell used.
    pub cell: String,
    /// Samples checked.
    pub samples: usize,
    /// Duration (s).
    pub duration_s: f64,
    /// Collision checks made.
    pub collision_checks: usize,
    /// Largest closed-chain error (mm).
    pub max_chain_error_mm: f64,
    /// Smallest distance between any tested pair of bodies over the samples
    /// (mm; infinite when the scene tests no pairs).
    pub min_clearance_mm: f64,
    /// When the smallest distance occurs (s).
    pub min_clearance_at_s: f64,
    /// The cell's guard layer `d_schutz` (mm), which the planner keeps.
    pub guard_layer_mm: f64,
    /// Samples whose clearance is below the guard layer (no contact).
    pub samples_inside_guard_layer: usize,
    /// Whether the program was checked against its task (name and hash).
    pub task_checked: bool,
    /// What only the controller decides at run time (the program's
    /// monitors, set-points, tracked DOF and guarded ends): listed, not checked.
    pub run_time: Vec<RunTimeCondition>,
    /// The first violation, if any.
    pub violation: Option<Violation>,
}

/// What a run-time condition is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunTimeKind {
    /// A single termination condition the controller watches.
    Monitor,
    /// A force/torque set-point or bound in a task frame.
    SetPoint,
    /// A DOF the controller's compliance keeps on the geometric model.
    Track,
    /// The end of a guarded move.
    GuardedEnd,
}

/// One condition of a program that only the controller can decide at run
/// time; the samples are its nominal part.
#[derive(Clone, Debug, PartialEq)]
pub struct RunTimeCondition {
    /// What it is.
    pub kind: RunTimeKind,
    /// The relation (for a guarded end: the phase's).
    pub relation: String,
    /// The condition in words (`FORCE(TZ) > 10 N`, `TZ at 3 mm/s …`).
    pub text: String,
}

impl std::fmt::Display for RunTimeCondition {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let what = match self.kind {
            RunTimeKind::Monitor => "monitor",
            RunTimeKind::SetPoint => "set-point",
            RunTimeKind::Track => "tracked",
            RunTimeKind::GuardedEnd => "guarded end",
        };
        write!(f, "{what} on `{}`: {}", self.relation, self.text)
    }
}

/// The program's run-time conditions, in program order: each compliance
/// entry's set-points and tracked DOF, the monitors, each guarded phase's end.
pub fn run_time_conditions(program: &coplan_codegen::ControllerProgram) -> Vec<RunTimeCondition> {
    let item = |kind, relation: &str, text: String| RunTimeCondition {
        kind,
        relation: relation.to_string(),
        text,
    };
    let mut out = Vec::new();
    for c in &program.compliance {
        for p in &c.set_points {
            let (kind, unit) = if p.dof.is_rotational() {
                ("TORQUE", "Nm")
            } else {
                ("FORCE", "N")
            };
            let text = format!(
                "{kind}({}) {} {} {unit} in frame `{}`",
                p.dof,
                p.op.as_str(),
                p.value,
                c.task_frame
            );
            out.push(item(RunTimeKind::SetPoint, &c.relation, text));
        }
        for d in &c.track {
            let text = format!("TRACK({d}) in frame `{}`", c.task_frame);
            out.push(item(RunTimeKind::Track, &c.relation, text));
        }
    }
    for m in &program.monitors {
        let text = format!("`{}`: {}", m.name, m.condition);
        out.push(item(RunTimeKind::Monitor, &m.relation, text));
    }
    for p in &program.phases {
        if let Some(g) = p.guarded() {
            out.push(item(
                RunTimeKind::GuardedEnd,
                &p.relation,
                guarded_end(&p.name, g),
            ));
        }
    }
    out
}

/// A guarded phase's end in words.
fn guarded_end(phase: &str, g: &coplan_codegen::GuardedMove) -> String {
    let advances: Vec<String> = g
        .advanced
        .iter()
        .map(|a| {
            let (speed, length) = if a.dof.is_rotational() {
                ("rad/s", "rad")
            } else {
                ("m/s", "m")
            };
            format!(
                "{} at {} {speed} for at most {} {length}",
                a.dof, a.speed, a.guard
            )
        })
        .collect();
    let until = if g.until.is_empty() {
        "at the guard".to_string()
    } else {
        format!(
            "when {} holds, at the latest at the guard",
            g.until.join(" or ")
        )
    };
    format!(
        "phase `{phase}` advances {}; it ends {until}",
        advances.join(", ")
    )
}

impl VerifyReport {
    /// An empty report of `samples` samples of `program` in the cell of `cell`.
    pub fn new(
        program: &coplan_codegen::ControllerProgram,
        cell: &coplan_world::Cell,
        samples: usize,
    ) -> VerifyReport {
        VerifyReport {
            task: program.task.clone(),
            cell: cell.name.clone(),
            samples,
            duration_s: 0.0,
            collision_checks: 0,
            max_chain_error_mm: 0.0,
            min_clearance_mm: f64::INFINITY,
            min_clearance_at_s: 0.0,
            guard_layer_mm: cell.guard_layer_m * 1000.0,
            samples_inside_guard_layer: 0,
            task_checked: false,
            run_time: run_time_conditions(program),
            violation: None,
        }
    }

    /// The report of samples refused before any check: `violation` says why.
    pub fn refused(
        program: &coplan_codegen::ControllerProgram,
        cell: &coplan_world::Cell,
        samples: usize,
        violation: Violation,
    ) -> VerifyReport {
        VerifyReport {
            violation: Some(violation),
            ..VerifyReport::new(program, cell, samples)
        }
    }
}
