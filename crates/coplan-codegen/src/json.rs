//! JSON replay file: the whole program, serde-serialised.

use serde::Serialize;

use crate::{CodegenError, ControllerProgram};

/// The `format` field of every JSON program.
pub const JSON_FORMAT: &str = "coplan-program";
/// The `version` field; raised on incompatible changes.
pub const JSON_VERSION: u32 = 1;

#[derive(Serialize)]
struct Conventions {
    units: &'static str,
    poses: &'static str,
    sample_positions: &'static str,
}

#[derive(Serialize)]
struct Document<'a> {
    format: &'static str,
    version: u32,
    conventions: Conventions,
    program: &'a ControllerProgram,
}

/// Everything needed to replay the motion elsewhere: task name, robots (URDF
/// paths, base poses, tool transforms, kinematic states, joints and limits),
/// obstacles, objects with geometry, frames and grasps, the timed samples,
/// compliance, monitors, conditions, the result record and the planning
/// statistics; pretty-printed with two-space indentation and a final newline.
/// Numbers are serde_json's shortest round-trip form, so the file reproduces
/// the program exactly.
pub fn emit_json(program: &ControllerProgram) -> Result<String, CodegenError> {
    program.validate()?;
    let doc = Document {
        format: JSON_FORMAT,
        version: JSON_VERSION,
        conventions: Conventions {
            units: "m, rad, s, N, Nm",
            poses: "(TX, TY, TZ, RX, RY, RZ) = translation_m + rpy_rad; T = Trans(TX,TY,TZ) * Rot(z,RZ) * Rot(y,RY) * Rot(x,RX)",
            sample_positions: "positions_rad[robot][joint], robots in the order of program.robots",
        },
        program,
    };
    let mut s = serde_json::to_string_pretty(&doc).map_err(|e| CodegenError::Render {
        target: "JSON",
        message: e.to_string(),
    })?;
    s.push('\n');
    Ok(s)
}
