//! Comparing the other formats of a program with its JSON: a CSV must have a
//! row per sample, and a RAIL program must carry the JSON's robots, samples
//! and compliant part (compliance, monitors, conditions, phases; numbers to
//! its printed decimals). Each file's samples are then checked on their own.

use coplan_codegen as cg;

use super::read::PositionSample;
use super::{VerifyError, Violation};

/// What the 9 printed decimals of the CSV and RAIL round by (rad, s), with
/// room for the last bit.
pub const PRINTED_ROUNDING: f64 = 5e-10 + 1e-12;

/// A violation unless the CSV's `rows` are as many as the program's samples.
pub fn csv_row_count(
    program: &cg::ControllerProgram,
    rows: &[PositionSample],
) -> Option<Violation> {
    let n = program.trajectory.samples.len();
    (rows.len() != n).then(|| Violation::FormatMismatch {
        message: format!(
            "the CSV has {} of {} rows (one per sample of the JSON)",
            rows.len(),
            n
        ),
    })
}

/// The samples of a RAIL program written for `program`: its header (task,
/// robots, their groups and joints) must be the program's; the paths give
/// the samples, robot `i` in group `i + 1`.
pub fn rail_samples(
    rail: &str,
    program: &cg::ControllerProgram,
) -> Result<Vec<PositionSample>, VerifyError> {
    let parsed = cg::rail::parse(rail).map_err(|e| VerifyError::Rail(e.to_string()))?;
    if parsed.task != program.task {
        return Err(VerifyError::Rail(format!(
            "the RAIL program is `{}`, the JSON's task `{}`",
            parsed.task, program.task
        )));
    }
    same_compliant_part(&parsed, program).map_err(VerifyError::Rail)?;
    let mut paths = Vec::new();
    for (i, r) in program.robots.iter().enumerate() {
        let group = i + 1;
        let robot = parsed.robots.iter().find(|x| x.group == group);
        let joints: Vec<&str> = r.joints.iter().map(|j| j.name.as_str()).collect();
        if robot.is_none_or(|x| x.name != r.name || x.joints != joints) {
            return Err(VerifyError::Rail(format!(
                "group {group} is not the JSON's robot `{}` with its joints",
                r.name
            )));
        }
        let path = parsed
            .paths
            .iter()
            .find(|p| p.group == group)
            .ok_or_else(|| VerifyError::Rail(format!("no path in group {group}")))?;
        paths.push(path);
    }
    let n = paths.iter().map(|p| p.points.len()).max().unwrap_or(0);
    let mut samples = Vec::with_capacity(n);
    for k in 0..n {
        let mut positions = Vec::new();
        let mut time_s = None;
        for p in &paths {
            let Some(point) = p.points.get(k) else {
                return Err(VerifyError::Rail(format!(
                    "the path `{}` has {} points, another {n}",
                    p.name,
                    p.points.len()
                )));
            };
            if time_s.is_some_and(|t| t != point.time_s) {
                return Err(VerifyError::Rail(format!(
                    "point {k} of the path `{}` is at another time than the other paths'",
                    p.name
                )));
            }
            time_s = Some(point.time_s);
            positions.push(point.positions_rad.clone());
        }
        samples.push(PositionSample {
            time_s: time_s.unwrap_or_default(),
            positions_rad: positions,
        });
    }
    Ok(samples)
}

/// A violation unless `samples` (read from `what`) are the program's own,
/// sample by sample, to the printed decimals.
pub fn same_samples(
    program: &cg::ControllerProgram,
    samples: &[PositionSample],
    what: &str,
) -> Option<Violation> {
    let own = &program.trajectory.samples;
    if samples.len() != own.len() {
        return Some(Violation::FormatMismatch {
            message: format!("the {what} has {} of {} samples", samples.len(), own.len()),
        });
    }
    for (k, (s, o)) in samples.iter().zip(own).enumerate() {
        if (s.time_s - o.time_s).abs() > PRINTED_ROUNDING {
            return Some(Violation::FormatMismatch {
                message: format!(
                    "the {what}'s sample {k} is at {:.9} s, the JSON's at {:.9} s",
                    s.time_s, o.time_s
                ),
            });
        }
        for ((r, q), oq) in program
            .robots
            .iter()
            .zip(&s.positions_rad)
            .zip(&o.positions_rad)
        {
            for ((j, v), ov) in r.joints.iter().zip(q).zip(oq) {
                if (v - ov).abs() > PRINTED_ROUNDING {
                    return Some(Violation::FormatMismatch {
                        message: format!(
                            "t = {:.4} s: the {what}'s `{}` joint `{}` is at {v:.9} rad, the JSON's at {ov:.9} rad",
                            o.time_s, r.name, j.name
                        ),
                    });
                }
            }
        }
    }
    None
}

/// Two printed numbers are the same to the printed decimals.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= PRINTED_ROUNDING
}

/// The RAIL program's compliance blocks, monitors, conditions and phases
/// must be the JSON's; the error says the first that is not.
fn same_compliant_part(
    rail: &cg::rail::RailProgram,
    program: &cg::ControllerProgram,
) -> Result<(), String> {
    if rail.compliance.len() != program.compliance.len()
        || rail
            .compliance
            .iter()
            .zip(&program.compliance)
            .any(|(r, c)| !same_compliance(r, c))
    {
        return Err("its COMPLIANCE blocks are not the JSON's compliance".into());
    }
    let monitors: Vec<(String, String, String)> = program
        .monitors
        .iter()
        .map(|m| {
            (
                m.name.clone(),
                m.relation.clone(),
                m.condition.trim().to_string(),
            )
        })
        .collect();
    if rail.monitors != monitors {
        return Err("its MONITOR lines are not the JSON's monitors".into());
    }
    let conditions: Vec<(String, String)> = program
        .conditions
        .iter()
        .map(|c| (c.name.clone(), c.expression.trim().to_string()))
        .collect();
    if rail.conditions != conditions {
        return Err("its CONDITION lines are not the JSON's conditions".into());
    }
    let phases = &rail.moves.phases;
    if phases.len() != program.phases.len() {
        return Err(format!(
            "it has {} phases, the JSON {}",
            phases.len(),
            program.phases.len()
        ));
    }
    match phases
        .iter()
        .zip(&program.phases)
        .find(|(r, p)| !same_phase(&r.phase, p))
    {
        Some((_, p)) => Err(format!("its PHASE `{}` is not the JSON's", p.name)),
        None => Ok(()),
    }
}

fn same_compliance(r: &cg::rail::RailCompliance, c: &cg::Compliance) -> bool {
    let set_points = r.set_points.len() == c.set_points.len()
        && r.set_points
            .iter()
            .zip(&c.set_points)
            .all(|(a, b)| a.dof == b.dof && a.op == b.op && close(a.value, b.value));
    let mount = match (&r.mount, &c.mount) {
        (None, None) => true,
        (Some(a), Some(b)) => {
            a.robot == b.robot
                && a.tcp_from_task_frame
                    .to_array()
                    .iter()
                    .zip(b.tcp_from_task_frame.to_array())
                    .all(|(x, y)| close(*x, y))
        }
        _ => false,
    };
    r.relation == c.relation
        && r.task_frame == c.task_frame
        && r.track == c.track
        && set_points
        && mount
}

fn same_phase(r: &cg::Phase, p: &cg::Phase) -> bool {
    let kinds = match (&r.kind, &p.kind) {
        (cg::PhaseKind::Guarded(a), cg::PhaseKind::Guarded(b)) => {
            a.until == b.until
                && a.advanced.len() == b.advanced.len()
                && a.advanced.iter().zip(&b.advanced).all(|(x, y)| {
                    x.dof == y.dof && close(x.speed, y.speed) && close(x.guard, y.guard)
                })
        }
        (a, b) => a == b,
    };
    r.name == p.name
        && r.relation == p.relation
        && r.first_sample == p.first_sample
        && r.last_sample == p.last_sample
        && kinds
}
