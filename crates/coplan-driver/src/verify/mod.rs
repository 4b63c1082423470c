//! Verifying an emitted program without the planner (`coplanc verify`).
//!
//! The JSON replay file names the robots (with base poses and tool
//! transforms), the obstacles, the object with its grasps and the timed
//! samples. [`verify_input`] refuses a degenerate program (no rate, fewer
//! than two samples, missing joints, numbers that are not finite) and, when
//! a task is given, one not built from it (task name and `task_sha256`).
//! It finds the cell on the search path whose robots and obstacles are the
//! program's (for the robots' URDF models, joint limits and tool shapes: the
//! program's own limits are never used). A CSV must have a row per sample, a
//! RAIL program the JSON's samples and compliant part. Then it checks the
//! samples under test in time order:
//!
//! 0. the times increase;
//! 1. joint positions within their limits;
//! 2. no sample "teleports" (a joint moving more than twice what its
//!    velocity limit allows in the interval);
//! 3. joint velocities and accelerations (finite differences of the
//!    positions, which a continuous motion within its limits never exceeds)
//!    within their limits, with a tolerance for the printed decimals;
//! 4. the closed chain: both effector poses agree with the grasps within
//!    0.1 mm and 0.01° (a grasp with several entries is a path of the tool
//!    along the object: the nearest point of that path counts);
//! 5. no collision (guard layer 0), checked between samples at a resolution
//!    where no point moves more than 1 mm (joint-space interpolation,
//!    bounded with the robots' radii of action); the minimum clearance over
//!    the samples is reported, with the samples inside the cell's guard layer;
//! 6. START: the first sample holds the object at the program's start pose;
//!    GOAL: the last one at the first transform of the result record (the
//!    object relation's).
//!
//! The first violation is reported with its time, robot and joint or pair.
//! `docs/security.md` says what this guarantees and what not.
//!
//! A CSV's `phase,guard` columns and a RAIL program's compliance blocks,
//! monitors, conditions and phases must be the JSON's. What only the
//! controller decides at run time — set-points, tracked DOF, monitors, the
//! end of a guarded move — is not checked but listed in the report
//! ([`VerifyReport::run_time`]): the samples are the program's nominal part.

mod cell;
mod checks;
mod formats;
mod grasp_path;
mod read;
mod replay;
mod report;
mod shape;
mod task;

use std::path::Path;

use coplan_world::CellSearchPath;

pub use cell::{find_cell, iso};
pub use checks::verify_samples;
pub use formats::{PRINTED_ROUNDING, csv_row_count, rail_samples, same_samples};
pub use read::{PositionSample, program_samples, rail_matches_csv, read_csv, read_program_json};
pub use replay::{Replay, ReplayScratch};
pub use report::{
    RunTimeCondition, RunTimeKind, VerifyError, VerifyReport, Violation, run_time_conditions,
};
pub use shape::{check_program_shape, check_samples_shape};
pub use task::{TaskIdentity, check_belongs, task_sha256};

/// Position tolerance of the closed chain and START/GOAL (m).
pub const CHAIN_POSITION_TOLERANCE_M: f64 = 1e-4;
/// Angle tolerance of the closed chain and START/GOAL (rad): 0.01°.
pub const CHAIN_ANGLE_TOLERANCE_RAD: f64 = 0.01 * std::f64::consts::PI / 180.0;
/// Collision-check resolution: no point moves more than this between checks (m).
pub const COLLISION_RESOLUTION_M: f64 = 1e-3;

/// Where the samples under test come from.
#[derive(Clone, Debug, PartialEq)]
pub enum SampleSource {
    /// The JSON program's own samples.
    Json,
    /// A CSV joint stream of the JSON program (its text).
    Csv(String),
    /// A RAIL program of the JSON program (its text).
    Rail(String),
}

/// What `coplanc verify` is given: a JSON program, the file whose samples
/// are checked (the JSON itself, or a CSV or RAIL file with the JSON next to
/// it), and optionally the task the program must belong to.
#[derive(Clone, Debug, PartialEq)]
pub struct VerifyInput {
    /// The JSON file's text.
    pub json: String,
    /// The samples under test.
    pub source: SampleSource,
    /// The task the program must have been built from, when one is given.
    pub task: Option<TaskIdentity>,
}

/// Verifies one input: the program must be well formed (and belong to the
/// task, when one is given); a CSV must have a row per sample, a RAIL
/// program the JSON's samples; then the samples under test are checked
/// against the limits of the URDF and cell.
pub fn verify_input(
    input: &VerifyInput,
    search: &CellSearchPath,
    degrees: bool,
) -> Result<VerifyReport, VerifyError> {
    let program = read_program_json(&input.json)?;
    check_program_shape(&program)?;
    if let Some(task) = &input.task {
        check_belongs(&program, task)?;
    }
    let replay = Replay::new(&program, search)?;
    let (samples, eps, time_eps, mismatch) = match &input.source {
        SampleSource::Json => (program_samples(&program), 1e-12, 1e-15, None),
        SampleSource::Csv(csv) => {
            let rows = read_csv(csv, &program, degrees)?;
            let eps = if degrees {
                PRINTED_ROUNDING.to_radians()
            } else {
                PRINTED_ROUNDING
            };
            let mismatch = csv_row_count(&program, &rows);
            (rows, eps, PRINTED_ROUNDING, mismatch)
        }
        SampleSource::Rail(rail) => {
            let points = rail_samples(rail, &program)?;
            let mismatch = same_samples(&program, &points, "RAIL program");
            (points, PRINTED_ROUNDING, PRINTED_ROUNDING, mismatch)
        }
    };
    let mut report = match mismatch {
        Some(v) => VerifyReport::refused(&program, &replay.cell, samples.len(), v),
        None => {
            check_samples_shape(&program, &samples, "the file")?;
            verify_samples(&program, &samples, &replay, eps, time_eps)
        }
    };
    report.task_checked = input.task.is_some();
    Ok(report)
}

/// True when `text` is a coplan program (JSON whose `format` is
/// `coplan-program`), false for other JSON; an error when it is not JSON.
pub fn is_program_json(text: &str) -> Result<bool, VerifyError> {
    let v: serde_json::Value =
        serde_json::from_str(text).map_err(|e| VerifyError::Json(e.to_string()))?;
    Ok(v.get("format").and_then(|f| f.as_str()) == Some(coplan_codegen::JSON_FORMAT))
}

/// The JSON file that belongs to a CSV or RAIL file (`x.csv` → `x.json`).
pub fn json_next_to(csv: &Path) -> std::path::PathBuf {
    csv.with_extension("json")
}

#[cfg(test)]
mod tests;
