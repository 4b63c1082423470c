//! What a program must be before its samples are checked at all: a
//! controller rate, at least two samples, every sample with every robot's
//! joints, finite numbers. A program that is not is degenerate: it has no
//! motion to verify, and "ok" would say nothing.

use coplan_codegen as cg;

use super::VerifyError;
use super::read::PositionSample;

/// An error unless `program` has a positive finite rate and at least two
/// samples of finite numbers with every robot's joints.
pub fn check_program_shape(program: &cg::ControllerProgram) -> Result<(), VerifyError> {
    let rate = program.trajectory.rate_hz;
    if !(rate.is_finite() && rate > 0.0) {
        return Err(VerifyError::Degenerate(format!(
            "the controller rate is {rate} Hz, not a positive number"
        )));
    }
    check_samples_shape(program, &super::program_samples(program), "the program")
}

/// An error unless `samples` (read from `what`) are at least two, each with
/// a finite time and finite positions of every robot's joints.
pub fn check_samples_shape(
    program: &cg::ControllerProgram,
    samples: &[PositionSample],
    what: &str,
) -> Result<(), VerifyError> {
    if samples.len() < 2 {
        return Err(VerifyError::Degenerate(format!(
            "{what} has {} sample(s): at least two are needed for a motion to verify",
            samples.len()
        )));
    }
    for (k, s) in samples.iter().enumerate() {
        if !s.time_s.is_finite() {
            return Err(VerifyError::Degenerate(format!(
                "{what}: sample {k} has the time {}",
                s.time_s
            )));
        }
        if s.positions_rad.len() != program.robots.len() {
            return Err(VerifyError::Degenerate(format!(
                "{what}: sample {k} has positions of {} robot(s), the program has {}",
                s.positions_rad.len(),
                program.robots.len()
            )));
        }
        for (r, q) in program.robots.iter().zip(&s.positions_rad) {
            if q.len() != r.joints.len() {
                return Err(VerifyError::Degenerate(format!(
                    "{what}: sample {k} has {} position(s) of `{}`, which has {} joints",
                    q.len(),
                    r.name,
                    r.joints.len()
                )));
            }
            if let Some(v) = q.iter().find(|v| !v.is_finite()) {
                return Err(VerifyError::Degenerate(format!(
                    "{what}: sample {k} has the position {v} for `{}`",
                    r.name
                )));
            }
        }
    }
    Ok(())
}
