//! The checks of a program's samples, in time order: joint positions, jumps,
//! velocities, accelerations, the closed chain, collisions between samples,
//! START and GOAL.

use coplan_codegen as cg;
use coplan_world::{Pose, PoseError};

use super::cell::iso;
use super::read::PositionSample;
use super::replay::{Replay, ReplayScratch};
use super::{
    CHAIN_ANGLE_TOLERANCE_RAD, CHAIN_POSITION_TOLERANCE_M, COLLISION_RESOLUTION_M, VerifyReport,
    Violation,
};

/// Relative tolerance of the velocity and acceleration limits.
const RATE_TOLERANCE: f64 = 1e-4;

/// Verifies `samples` (the program's own, or a CSV's) of `program`.
/// `position_eps` is the rounding of the positions (rad) and `time_eps` of
/// the times (s): 5e-10 for the CSV's nine decimals, ~0 for the JSON.
pub fn verify_samples(
    program: &cg::ControllerProgram,
    samples: &[PositionSample],
    replay: &Replay,
    position_eps: f64,
    time_eps: f64,
) -> VerifyReport {
    let mut report = VerifyReport::new(program, &replay.cell, samples.len());
    report.duration_s = samples.last().map_or(0.0, |s| s.time_s);
    let mut checker = Checker {
        program,
        replay,
        eps: position_eps,
        time_eps,
        scratch: replay.scratch(),
        chain_hint: None,
    };
    report.violation = checker.run(samples, &mut report).err();
    report
}

/// The state of one run of the checks over a program's samples.
struct Checker<'a> {
    program: &'a cg::ControllerProgram,
    replay: &'a Replay,
    /// Rounding of the positions (rad).
    eps: f64,
    /// Rounding of the times (s).
    time_eps: f64,
    scratch: ReplayScratch,
    /// The grasp-path segment nearest to the previous sample.
    chain_hint: Option<usize>,
}

/// A check's outcome: the violation it found stops the run.
type Checked = Result<(), Violation>;

impl Checker<'_> {
    /// Every check on every sample, in time order, up to the first violation.
    fn run(&mut self, samples: &[PositionSample], report: &mut VerifyReport) -> Checked {
        times(samples)?;
        for (k, s) in samples.iter().enumerate() {
            self.positions(s)?;
            if k >= 1 {
                self.steps(&samples[k - 1], s)?;
            }
            if k >= 2 {
                self.accelerations(&samples[k - 2], &samples[k - 1], s)?;
            }
            self.chain(s, report)?;
            self.clearance(s, report);
            self.collisions(k.checked_sub(1).map(|p| &samples[p]), s, report)?;
            if k == 0 {
                self.start(s)?;
            }
        }
        match samples.last() {
            Some(last) => self.goal(last),
            None => Ok(()),
        }
    }

    /// Each robot's name and its joints with the cell's limits.
    fn joints(&self) -> impl Iterator<Item = (&str, &[cg::JointSetup])> {
        let replay = self.replay;
        replay
            .robots
            .iter()
            .map(String::as_str)
            .zip(replay.limits.iter().map(Vec::as_slice))
    }

    /// The clearance at `s`, for the report (guard layer 0 is the collision
    /// check's; a sample inside the cell's guard layer is counted).
    fn clearance(&mut self, s: &PositionSample, report: &mut VerifyReport) {
        let Some(d) = self.replay.clearance_m(&mut self.scratch, &s.positions_rad) else {
            return;
        };
        let mm = d * 1000.0;
        if mm < report.min_clearance_mm {
            report.min_clearance_mm = mm;
            report.min_clearance_at_s = s.time_s;
        }
        if mm < report.guard_layer_mm {
            report.samples_inside_guard_layer += 1;
        }
    }

    /// Check 1: joint positions within their limits.
    fn positions(&self, s: &PositionSample) -> Checked {
        let tol = 1e-9 + self.eps;
        for ((robot, joints), q) in self.joints().zip(&s.positions_rad) {
            for (j, v) in joints.iter().zip(q) {
                if *v < j.lower_rad - tol || *v > j.upper_rad + tol {
                    return Err(Violation::PositionLimit {
                        time_s: s.time_s,
                        robot: robot.to_string(),
                        joint: j.name.clone(),
                        value: *v,
                        limit: if *v < j.lower_rad {
                            j.lower_rad
                        } else {
                            j.upper_rad
                        },
                    });
                }
            }
        }
        Ok(())
    }

    /// Checks 2 and 3: no jump, and velocities within their limits, from
    /// sample `k − 1` (`p`) to `k` (`s`).
    fn steps(&self, p: &PositionSample, s: &PositionSample) -> Checked {
        let (t, eps) = (s.time_s, self.eps);
        let h = t - p.time_s;
        for (ri, (robot, joints)) in self.joints().enumerate() {
            for (ji, j) in joints.iter().enumerate() {
                let d = s.positions_rad[ri][ji] - p.positions_rad[ri][ji];
                let allowed = j.velocity_rad_s * h;
                if d.abs() > 2.0 * allowed + 2.0 * eps + 1e-6 {
                    return Err(Violation::Jump {
                        time_s: t,
                        robot: robot.to_string(),
                        joint: j.name.clone(),
                        delta_rad: d.abs(),
                        dt_s: h,
                        allowed_rad: allowed,
                    });
                }
                let v = d.abs() / h;
                let tol =
                    j.velocity_rad_s * RATE_TOLERANCE + 2.0 * eps / h + v * 2.0 * self.time_eps / h;
                if v > j.velocity_rad_s + tol {
                    return Err(Violation::VelocityLimit {
                        time_s: t,
                        robot: robot.to_string(),
                        joint: j.name.clone(),
                        value: v,
                        limit: j.velocity_rad_s,
                    });
                }
            }
        }
        Ok(())
    }

    /// Check 3: accelerations (second differences over `a0`, `a1`, `s`) within
    /// their limits.
    fn accelerations(
        &self,
        a0: &PositionSample,
        a1: &PositionSample,
        s: &PositionSample,
    ) -> Checked {
        let (eps, time_eps) = (self.eps, self.time_eps);
        let (h1, h2) = (a1.time_s - a0.time_s, s.time_s - a1.time_s);
        for (ri, (robot, joints)) in self.joints().enumerate() {
            for (ji, j) in joints.iter().enumerate() {
                let v1 = (a1.positions_rad[ri][ji] - a0.positions_rad[ri][ji]) / h1;
                let v2 = (s.positions_rad[ri][ji] - a1.positions_rad[ri][ji]) / h2;
                let a = 2.0 * (v2 - v1) / (h1 + h2);
                let vmax = v1.abs().max(v2.abs());
                let tol = j.acceleration_rad_s2 * RATE_TOLERANCE
                    + 2.0 * (2.0 * eps / h1 + 2.0 * eps / h2) / (h1 + h2)
                    + 2.0 * (vmax * 2.0 * time_eps / h1.min(h2)) / (h1 + h2);
                if a.abs() > j.acceleration_rad_s2 + tol {
                    return Err(Violation::AccelerationLimit {
                        time_s: s.time_s,
                        robot: robot.to_string(),
                        joint: j.name.clone(),
                        value: a.abs(),
                        limit: j.acceleration_rad_s2,
                    });
                }
            }
        }
        Ok(())
    }

    /// Check 4: the closed chain within its tolerances.
    fn chain(&mut self, s: &PositionSample, report: &mut VerifyReport) -> Checked {
        let replay = self.replay;
        let (d, r) = replay.chain_error_near(&s.positions_rad, &mut self.chain_hint);
        report.max_chain_error_mm = report.max_chain_error_mm.max(d * 1000.0);
        if d > CHAIN_POSITION_TOLERANCE_M || r > CHAIN_ANGLE_TOLERANCE_RAD {
            return Err(Violation::ClosedChain {
                time_s: s.time_s,
                robot: replay.robots[1 - replay.carrier].clone(),
                object: replay.object.clone(),
                position_mm: d * 1000.0,
                angle_deg: r.to_degrees(),
            });
        }
        Ok(())
    }

    /// Check 5: no collision at `s` and between `prev` and `s`, at a resolution
    /// where no point moves more than [`COLLISION_RESOLUTION_M`].
    fn collisions(
        &mut self,
        prev: Option<&PositionSample>,
        s: &PositionSample,
        report: &mut VerifyReport,
    ) -> Checked {
        let Some(prev) = prev else {
            report.collision_checks += 1;
            return self.collision_at(&s.positions_rad, s.time_s);
        };
        let bound = self
            .replay
            .displacement_bound_m(&prev.positions_rad, &s.positions_rad);
        let steps = (bound / COLLISION_RESOLUTION_M).ceil().max(1.0) as usize;
        for m in 1..=steps {
            let l = m as f64 / steps as f64;
            let q: Vec<Vec<f64>> = prev
                .positions_rad
                .iter()
                .zip(&s.positions_rad)
                .map(|(a, b)| a.iter().zip(b).map(|(x, y)| x + (y - x) * l).collect())
                .collect();
            report.collision_checks += 1;
            self.collision_at(&q, prev.time_s + (s.time_s - prev.time_s) * l)?;
        }
        Ok(())
    }

    fn collision_at(&mut self, q: &[Vec<f64>], time_s: f64) -> Checked {
        match self.replay.collision(&mut self.scratch, q) {
            Some((a, b)) => Err(Violation::Collision { time_s, a, b }),
            None => Ok(()),
        }
    }

    /// Check 6: the first sample holds the object at the program's start pose.
    fn start(&self, s: &PositionSample) -> Checked {
        endpoint(
            "START",
            s.time_s,
            &self.replay.world_from_object(&s.positions_rad),
            &iso(&self.program.objects[0].world_from_object),
        )
    }

    /// Check 6: the last sample holds the object at the first transform of the
    /// result record (or its inverse, whichever way the relation is written).
    fn goal(&self, last: &PositionSample) -> Checked {
        let Some(goal) = self.program.result.relations.first() else {
            return Ok(());
        };
        let reached = self.replay.world_from_object(&last.positions_rad);
        let g = iso(&goal.pose);
        let direct = endpoint("GOAL", last.time_s, &reached, &g);
        let inverse = endpoint("GOAL", last.time_s, &reached, &g.inverse());
        match (direct, inverse) {
            (Err(v), Err(_)) => Err(v),
            _ => Ok(()),
        }
    }
}

/// Check 0, before all others: the times increase (a sample earlier than the
/// one before is named as such, not as the acceleration it would imply).
fn times(samples: &[PositionSample]) -> Checked {
    for (k, pair) in samples.windows(2).enumerate() {
        let (previous_s, time_s) = (pair[0].time_s, pair[1].time_s);
        if time_s == previous_s {
            return Err(Violation::TimeNotIncreasing {
                index: k + 1,
                time_s,
            });
        }
        if time_s < previous_s || time_s.is_nan() || previous_s.is_nan() {
            return Err(Violation::TimeBackwards {
                index: k + 1,
                previous_s,
                time_s,
            });
        }
    }
    Ok(())
}

fn endpoint(which: &'static str, time_s: f64, reached: &Pose, wanted: &Pose) -> Checked {
    let e = PoseError::between(reached, wanted);
    if e.within(CHAIN_POSITION_TOLERANCE_M, CHAIN_ANGLE_TOLERANCE_RAD) {
        Ok(())
    } else {
        Err(Violation::Endpoint {
            which,
            time_s,
            position_mm: e.position_m * 1000.0,
            angle_deg: e.angle_rad.to_degrees(),
        })
    }
}
