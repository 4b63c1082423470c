//! Verifying an emitted program without the planner (`coplanc verify`).
//!
//! The JSON replay file names the robots (with base poses and tool
//! transforms), the obstacles, the object with its grasps and the timed
//! samples. [`verify_input`] finds the cell on the search path whose robots
//! and obstacles are the program's (for the robots' URDF models and tool
//! shapes), and checks, sample by sample in time order:
//!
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
//!    bounded with the robots' radii of action);
//! 6. START: the first sample holds the object at the program's start pose;
//!    GOAL: the last one at the first transform of the result record (the
//!    object relation's).
//!
//! The first violation is reported with its time, robot and joint or pair.

mod cell;
mod checks;
mod grasp_path;
mod read;
mod replay;
mod report;

use std::path::Path;

use coplan_world::CellSearchPath;

pub use cell::{find_cell, iso};
pub use checks::verify_samples;
pub use read::{PositionSample, program_samples, rail_matches_csv, read_csv, read_program_json};
pub use replay::{Replay, ReplayScratch};
pub use report::{VerifyError, VerifyReport, Violation};

/// Position tolerance of the closed chain and START/GOAL (m).
pub const CHAIN_POSITION_TOLERANCE_M: f64 = 1e-4;
/// Angle tolerance of the closed chain and START/GOAL (rad): 0.01°.
pub const CHAIN_ANGLE_TOLERANCE_RAD: f64 = 0.01 * std::f64::consts::PI / 180.0;
/// Collision-check resolution: no point moves more than this between checks (m).
pub const COLLISION_RESOLUTION_M: f64 = 1e-3;

/// What `coplanc verify` is given: a JSON program (its samples), or a CSV
/// with the JSON next to it (same stem).
#[derive(Clone, Debug, PartialEq)]
pub struct VerifyInput {
    /// The JSON file's text.
    pub json: String,
    /// The CSV's text, when a CSV was given.
    pub csv: Option<String>,
}

/// Verifies one input: the JSON's samples or the CSV's.
pub fn verify_input(
    input: &VerifyInput,
    search: &CellSearchPath,
    degrees: bool,
) -> Result<VerifyReport, VerifyError> {
    let program = read_program_json(&input.json)?;
    let replay = Replay::new(&program, search)?;
    match &input.csv {
        Some(csv) => {
            let samples = read_csv(csv, &program, degrees)?;
            let eps = if degrees {
                5e-10f64.to_radians()
            } else {
                5e-10
            };
            Ok(verify_samples(&program, &samples, &replay, eps, 5e-10))
        }
        None => Ok(verify_samples(
            &program,
            &program_samples(&program),
            &replay,
            1e-12,
            1e-15,
        )),
    }
}

/// The JSON file that belongs to a CSV (`x.csv` → `x.json`).
pub fn json_next_to(csv: &Path) -> std::path::PathBuf {
    csv.with_extension("json")
}

#[cfg(test)]
mod tests;
