//! Controller programs from a plain [`ControllerProgram`]: RAIL-style text
//! with the group move `MOVE ALONG p1, ALONG p2, SIMULTANEOUS` (thesis 3.2.2),
//! CSV joint streams, JSON replay files and SVG plots.
//!
//! Templates live under `templates/<target>/` (askama, compiled in); the
//! JSON is serde's. Every emitter validates the program first
//! ([`ControllerProgram::validate`]) and returns a [`CodegenError`] instead
//! of panicking. Output is deterministic: numbers are printed with a fixed
//! number of decimals ([`DECIMALS`]), never with locale or hash order.
//!
//! The exact RAIL syntax is the grammar of `docs/output-formats.md`;
//! [`rail::parse`] reads it back.

#![forbid(unsafe_code)]

mod csv;
mod json;
mod model;
mod phase;
pub mod rail;
mod svg;

pub use csv::{AngleUnit, CsvOptions, emit_csv};
pub use json::{JSON_FORMAT, JSON_VERSION, emit_json};
pub use model::*;
pub use phase::{Advance, GuardedMove, Phase, PhaseKind, TaskFrameMount};
pub use rail::emit_rail;
pub use svg::emit_svg;

/// Decimals of every number in the RAIL and CSV outputs: 9 (nanoradians,
/// nanometres, nanoseconds), enough that parsing back reproduces the samples
/// to 5e-10.
pub const DECIMALS: usize = 9;

/// Why a program could not be emitted.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CodegenError {
    /// A name that must be an identifier is not one (or is the reserved `OK`).
    #[error("{what} `{name}` is not an identifier")]
    InvalidName {
        /// Which name.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// A text that must be one non-empty line is not.
    #[error("{what} `{text}` must be one non-empty line")]
    InvalidText {
        /// Which text.
        what: &'static str,
        /// The text.
        text: String,
    },
    /// The program has no robots.
    #[error("the program has no robots")]
    NoRobots,
    /// The trajectory has no samples.
    #[error("the trajectory has no samples")]
    NoSamples,
    /// A sample has a different number of robots than the program.
    #[error("sample {sample} has {what} for {found} robots; the program has {expected}")]
    RobotCountMismatch {
        /// The sample.
        sample: usize,
        /// Positions or velocities.
        what: &'static str,
        /// Robots of the program.
        expected: usize,
        /// Robots in the sample.
        found: usize,
    },
    /// A sample has a different number of joints for a robot than the robot has.
    #[error("sample {sample} has {found} {what} for robot `{robot}`, which has {expected} joints")]
    JointCountMismatch {
        /// The sample.
        sample: usize,
        /// Positions or velocities.
        what: &'static str,
        /// The robot.
        robot: String,
        /// Joints of the robot.
        expected: usize,
        /// Values in the sample.
        found: usize,
    },
    /// A number is NaN or infinite.
    #[error("a {what} is not finite{}", sample.map(|s| format!(" (sample {s})")).unwrap_or_default())]
    NonFinite {
        /// Which number.
        what: &'static str,
        /// The sample, if it is one.
        sample: Option<usize>,
    },
    /// Sample times do not start at 0 or do not increase.
    #[error(
        "sample {sample} is at {time_s} s after {previous_s} s; times must start at 0 and increase"
    )]
    TimeNotIncreasing {
        /// The sample.
        sample: usize,
        /// The time before (s).
        previous_s: f64,
        /// Its time (s).
        time_s: f64,
    },
    /// The phases do not cover the samples in order, or a guarded move is
    /// not well formed.
    #[error("phase `{phase}`: {message}")]
    InvalidPhase {
        /// The phase.
        phase: String,
        /// What is wrong.
        message: String,
    },
    /// A name that must name something of the program names nothing.
    #[error("{what} `{name}` is not in the program")]
    UnknownName {
        /// Which name.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// A robot index is out of range.
    #[error("there is no robot {index}; the program has {count}")]
    NoSuchRobot {
        /// The index asked for.
        index: usize,
        /// Robots in the program.
        count: usize,
    },
    /// Rendering failed (a template or serialisation error).
    #[error("rendering {target} failed: {message}")]
    Render {
        /// Which output.
        target: &'static str,
        /// The underlying error.
        message: String,
    },
}

/// The output formats of `coplanc build --format`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// RAIL-style program text.
    Rail,
    /// CSV joint stream.
    Csv,
    /// JSON replay file.
    Json,
}

impl Format {
    /// All formats, in the order `coplanc build` writes them.
    pub const ALL: [Format; 3] = [Format::Rail, Format::Csv, Format::Json];

    /// The file extension (`rail`, `csv`, `json`).
    pub fn extension(self) -> &'static str {
        match self {
            Format::Rail => "rail",
            Format::Csv => "csv",
            Format::Json => "json",
        }
    }

    /// Parses `rail`, `csv`, `json`.
    pub fn parse(s: &str) -> Option<Format> {
        Format::ALL.into_iter().find(|f| f.extension() == s)
    }

    /// Emits `program` in this format (CSV with `csv` options).
    pub fn emit(
        self,
        program: &ControllerProgram,
        csv: &CsvOptions,
    ) -> Result<String, CodegenError> {
        match self {
            Format::Rail => emit_rail(program),
            Format::Csv => emit_csv(program, csv),
            Format::Json => emit_json(program),
        }
    }
}

/// `x` with [`DECIMALS`] decimals; `-0` prints as `0`.
pub fn fmt_number(x: f64) -> String {
    fmt_decimals(x, DECIMALS)
}

fn fmt_decimals(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    if s.starts_with('-') && s[1..].bytes().all(|b| b == b'0' || b == b'.') {
        s[1..].to_string()
    } else {
        s
    }
}

fn render_error(target: &'static str) -> impl FnOnce(askama::Error) -> CodegenError {
    move |e| CodegenError::Render {
        target,
        message: e.to_string(),
    }
}
