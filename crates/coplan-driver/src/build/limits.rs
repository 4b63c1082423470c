//! Joint limits: the whole motion moved by whole turns into the joint
//! limits, the rate limits the time scaling needs, and the task's
//! real-time constraints (`SPEED`, `ACCELERATION`, `DURATION`).

use coplan_diagnostics::{Diagnostic, Span};
use coplan_sema::ir::{CompareOp, RealTimeKind, TaskIr};
use coplan_time::{ArmLimits, DurationConstraint, JointRateLimit, TaskConstraints};

use super::Arms;
use super::codes::{MISSING_LIMIT, SCALING_FAILED, UNSUPPORTED_REAL_TIME};
use super::path::JointPath;
use crate::bridge::{self, PlanningTask};

/// A joint wider than a full turn may start at either of two angles: the
/// turn that keeps its whole motion inside the limits (the planner's turn
/// window guarantees one, the walk checked it).
pub(crate) fn turn_into_limits(
    arms: &Arms<'_>,
    path: &mut JointPath,
    anchor: Span,
) -> Result<(), Vec<Diagnostic>> {
    for (arm, robot) in arms.iter().enumerate() {
        for (j, l) in robot.limits.iter().enumerate().take(robot.robot.dof()) {
            let (min, max) = path
                .points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
                    (a.min(s.q[arm][j]), b.max(s.q[arm][j]))
                });
            let Some(turn) = bridge::walk::turn_into_limits(min, max, l.lower_rad, l.upper_rad)
            else {
                return Err(vec![Diagnostic::error(
                    SCALING_FAILED.code,
                    anchor,
                    format!(
                        "joint {} of `{}` turns through {:.1}° along the planned path, more than its limits allow",
                        j + 1,
                        robot.name,
                        (max - min).to_degrees()
                    ),
                )]);
            };
            let shift = turn as f64 * std::f64::consts::TAU;
            if shift != 0.0 {
                path.points.iter_mut().for_each(|s| s.q[arm][j] += shift);
            }
        }
    }
    Ok(())
}

/// The velocity and acceleration limits of both arms' joints.
pub(crate) fn rate_limits(
    task: &PlanningTask,
    arms: &Arms<'_>,
    anchor: Span,
) -> Result<[ArmLimits; 2], Vec<Diagnostic>> {
    let mut limits: [ArmLimits; 2] = Default::default();
    for arm in 0..2 {
        let dof = arms[arm].robot.dof();
        for (j, l) in arms[arm].limits.iter().take(dof).enumerate() {
            let Some(a) = l.acceleration_rad_s2 else {
                return Err(vec![
                    Diagnostic::error(
                        MISSING_LIMIT.code,
                        anchor,
                        format!(
                            "joint {} of `{}` has no acceleration limit",
                            j + 1,
                            arms[arm].name
                        ),
                    )
                    .with_help(format!(
                        "add `limits = {{ acceleration_deg_s2 = [...] }}` to `{}` in the cell `{}`",
                        arms[arm].name, task.cell.name
                    )),
                ]);
            };
            limits[arm].joints.push(JointRateLimit {
                velocity_rad_s: l.velocity_rad_s,
                acceleration_rad_s2: a,
            });
        }
    }
    Ok(limits)
}

/// The task's real-time constraints for the time scaling, with the place of
/// its `DURATION` (for the diagnostics of a duration that cannot be met).
pub(crate) fn real_time_constraints(
    ir: &TaskIr,
    anchor: Span,
) -> Result<(TaskConstraints, Option<Span>), Vec<Diagnostic>> {
    let object_relation = match &ir.plannability {
        coplan_sema::ir::Plannability::Plannable(spec) => Some(spec.object_relation),
        _ => None,
    };
    let mut c = TaskConstraints::default();
    let mut d = DurationConstraint::default();
    let mut duration_span = None;
    let mut errors = Vec::new();
    let min = |a: Option<f64>, b: f64| Some(a.map_or(b, |a| a.min(b)));
    let max = |a: Option<f64>, b: f64| Some(a.map_or(b, |a| a.max(b)));
    for (rid, r) in ir.relations.iter().enumerate() {
        for rt in &r.constraints.real_time {
            let Some(v) = rt.value_si else {
                errors.push(Diagnostic::error(
                    UNSUPPORTED_REAL_TIME.code,
                    rt.span,
                    "the bound of this real-time constraint is not a constant",
                ));
                continue;
            };
            let upper = matches!(rt.op, CompareOp::Le | CompareOp::Lt);
            let lower = matches!(rt.op, CompareOp::Ge | CompareOp::Gt);
            let exact = matches!(rt.op, CompareOp::Eq);
            let unsupported = |what: &str| {
                Diagnostic::error(UNSUPPORTED_REAL_TIME.code, rt.span, what.to_string())
                    .with_label(anchor, "the object–world relation")
            };
            match rt.kind {
                RealTimeKind::Duration => {
                    duration_span = Some(rt.span);
                    if upper {
                        d.max_s = min(d.max_s, v);
                    } else if lower {
                        d.min_s = max(d.min_s, v);
                    } else if exact {
                        d.exact_s = Some(v);
                    } else {
                        errors.push(unsupported("`DURATION <>` has no time-optimal meaning"));
                    }
                }
                RealTimeKind::Speed | RealTimeKind::Acceleration => {
                    if Some(rid) != object_relation {
                        if let Some(s) = guarded_duration_s(r).filter(|_| speed_set(rt)) {
                            // A guarded move: its nominal path lasts guard / |v|.
                            d.exact_s = Some(d.exact_s.map_or(s, |e: f64| e.min(s)));
                            duration_span = Some(rt.span);
                            continue;
                        }
                        errors.push(unsupported(
                            "`SPEED` and `ACCELERATION` are taken only on the object–world relation",
                        ));
                        continue;
                    }
                    let speed = rt.kind == RealTimeKind::Speed;
                    match rt.dof {
                        None => {
                            if speed && (upper || exact) {
                                c.max_speed_m_s = min(c.max_speed_m_s, v);
                            }
                            if speed && (lower || exact) {
                                c.min_speed_m_s = max(c.min_speed_m_s, v);
                            }
                            if !speed && upper {
                                c.max_acceleration_m_s2 = min(c.max_acceleration_m_s2, v);
                            }
                            if (!upper && !lower && !exact) || (!speed && !upper) {
                                errors.push(unsupported(
                                    "only upper bounds of `ACCELERATION` and `<=`, `>=`, `=` of `SPEED` are taken",
                                ));
                            }
                        }
                        Some(dof) => {
                            if !upper {
                                errors.push(unsupported(
                                    "a per-DOF `SPEED`/`ACCELERATION` takes only an upper bound",
                                ));
                                continue;
                            }
                            let limit = coplan_time::DofLimit { dof, max: v };
                            if speed {
                                c.dof_speed.push(limit);
                            } else {
                                c.dof_acceleration.push(limit);
                            }
                        }
                    }
                }
            }
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    c.duration = d;
    Ok((c, duration_span))
}

/// `SPEED(dof) = v`: a set speed of one DOF.
fn speed_set(rt: &coplan_sema::ir::RealTimeConstraint) -> bool {
    rt.kind == RealTimeKind::Speed && rt.dof.is_some() && rt.op == CompareOp::Eq
}

/// The duration of a sensor-guided relation's guarded move (its advanced
/// DOF over the guard length), `None` for a relation that is determined or
/// advances nothing.
fn guarded_duration_s(r: &coplan_sema::ir::Relation) -> Option<f64> {
    if r.is_fully_determined() {
        return None;
    }
    let start = coplan_world::Pose::identity();
    crate::bridge::nominal::nominal_curve(r, Some(&start))
        .ok()
        .and_then(|(_, motion)| motion.duration_s)
}
