//! The `PHASE` lines of the group move and the `TCP` line of a compliance
//! block: the program's phases read back as the model's [`Phase`]s, their
//! samples found by the times of the path points.

use super::{Lines, RailParseError, RailPoint, err, ident, number, pose6};
use crate::{Advance, Dof, GuardedMove, Phase, PhaseKind, Pose, TaskFrameMount};

/// A `PHASE` of the group move, with the times it is given by: it runs from
/// `from_s` (the last sample of the phase before) to `to_s` (its last sample).
#[derive(Clone, Debug, PartialEq)]
pub struct RailPhase {
    /// The phase; its samples are the indices of the path points at its times.
    pub phase: Phase,
    /// `FROM` (s).
    pub from_s: f64,
    /// `TO` (s).
    pub to_s: f64,
}

/// `TCP robot (pose)`: the task frame in the robot's tool frame.
pub(super) fn mount(n: usize, s: &str) -> Result<TaskFrameMount, RailParseError> {
    let (robot, p) = s
        .split_once(' ')
        .ok_or_else(|| err(n, "expected `TCP <robot> (pose)`"))?;
    Ok(TaskFrameMount {
        robot: ident(n, robot)?,
        tcp_from_task_frame: Pose::from_array(pose6(n, p)?),
    })
}

/// One `PHASE name ON relation KIND FROM t S TO t S` line, with the
/// `ADVANCE`/`UNTIL` lines and `END PHASE` of a guarded one; `points` are a
/// path's points (all paths have the same times), `monitors` the declared
/// monitor names. The phase's samples are the points after `FROM` up to
/// `TO`, the `first` phase's from `FROM` on.
pub(super) fn phase(
    l: &mut Lines<'_>,
    n: usize,
    head: &str,
    first: bool,
    points: &[RailPoint],
    monitors: &[String],
) -> Result<RailPhase, RailParseError> {
    let parts: Vec<&str> = head.split_whitespace().collect();
    let [
        "PHASE",
        name,
        "ON",
        relation,
        kind,
        "FROM",
        from,
        "S",
        "TO",
        to,
        "S",
    ] = parts[..]
    else {
        return Err(err(
            n,
            "expected `PHASE <name> ON <relation> FREE|DETERMINED|GUARDED FROM <time> S TO <time> S`",
        ));
    };
    let (from_s, to_s) = (number(n, from)?, number(n, to)?);
    let kind = match kind {
        "FREE" => PhaseKind::Free,
        "DETERMINED" => PhaseKind::Determined,
        "GUARDED" => PhaseKind::Guarded(guarded_block(l, monitors)?),
        other => return Err(err(n, format!("unknown phase kind `{other}`"))),
    };
    let index = |t: f64| {
        points
            .iter()
            .position(|p| p.time_s == t)
            .ok_or_else(|| err(n, format!("no path point is at {t} s")))
    };
    Ok(RailPhase {
        phase: Phase {
            name: ident(n, name)?,
            relation: ident(n, relation)?,
            kind,
            first_sample: index(from_s)? + usize::from(!first),
            last_sample: index(to_s)?,
        },
        from_s,
        to_s,
    })
}

/// The `ADVANCE` and `UNTIL` lines of a guarded phase and its `END PHASE`.
fn guarded_block(l: &mut Lines<'_>, monitors: &[String]) -> Result<GuardedMove, RailParseError> {
    let mut g = GuardedMove {
        advanced: Vec::new(),
        until: Vec::new(),
    };
    loop {
        let (n, s) = l.next("`END PHASE`")?;
        if s == "END PHASE" {
            break;
        }
        let parts: Vec<&str> = s.split_whitespace().collect();
        match parts[..] {
            [
                "ADVANCE",
                dof,
                "AT",
                speed,
                speed_unit,
                "GUARD",
                guard,
                guard_unit,
            ] => {
                let dof = Dof::parse(dof).ok_or_else(|| err(n, format!("unknown DOF `{dof}`")))?;
                let want = if dof.is_rotational() {
                    ("RAD/S", "RAD")
                } else {
                    ("M/S", "M")
                };
                if (speed_unit, guard_unit) != want {
                    return Err(err(
                        n,
                        format!("`{dof}` does not fit units `{speed_unit}`, `{guard_unit}`"),
                    ));
                }
                g.advanced.push(Advance {
                    dof,
                    speed: number(n, speed)?,
                    guard: number(n, guard)?,
                });
            }
            ["UNTIL", monitor] => {
                let monitor = ident(n, monitor)?;
                if !monitors.contains(&monitor) {
                    return Err(err(n, format!("`UNTIL {monitor}` names no monitor")));
                }
                g.until.push(monitor);
            }
            _ => {
                return Err(err(
                    n,
                    format!(
                        "expected `ADVANCE <dof> AT <speed> M/S|RAD/S GUARD <length> M|RAD`, `UNTIL <monitor>` or `END PHASE`, found `{s}`"
                    ),
                ));
            }
        }
    }
    if g.advanced.is_empty() {
        return Err(err(l.last_line(), "a guarded phase advances no DOF"));
    }
    Ok(g)
}

/// The phases cover the points in order, one after the other.
pub(super) fn check_cover(
    phases: &[RailPhase],
    points: usize,
    line: usize,
) -> Result<(), RailParseError> {
    let mut next = 0;
    for p in phases {
        if p.phase.first_sample != next || p.phase.last_sample < p.phase.first_sample {
            return Err(err(
                line,
                format!(
                    "phase `{}` does not start at the point after the phase before",
                    p.phase.name
                ),
            ));
        }
        next = p.phase.last_sample + 1;
    }
    if !phases.is_empty() && next != points {
        return Err(err(line, "the phases do not reach the last path point"));
    }
    Ok(())
}
