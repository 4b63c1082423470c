//! What verification finds: the first [`Violation`] of a program's samples,
//! the [`VerifyError`]s that stop it from being checked at all, and the
//! [`VerifyReport`] of a run.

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
    /// Times do not increase.
    #[error("sample {index}: time {time_s} s does not increase")]
    TimeNotIncreasing {
        /// Sample index.
        index: usize,
        /// Its time.
        time_s: f64,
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
}

/// What [`verify_input`] checked.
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
    /// The first violation, if any.
    pub violation: Option<Violation>,
}
