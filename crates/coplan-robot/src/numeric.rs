//! Numeric inverse kinematics: damped least squares from a fixed set of
//! starts, for chains without a closed form. Deterministic: the starts are a
//! fixed low-discrepancy sequence over the joint ranges.

use nalgebra::{Matrix6, Vector6};

use crate::{IkSolution, IkSolutions, JointVector, KinematicState, MAX_DOF, Pose, Robot};

/// Number of starts tried (besides an optional reference).
const STARTS: usize = 48;
const MAX_ITERATIONS: usize = 150;
/// Converged when position (m) and orientation (rad) errors are below this.
const TOLERANCE: f64 = 1e-12;
/// Largest joint step per iteration, rad or m.
const MAX_STEP: f64 = 0.5;

/// Pose error `(target − current)`: position, then rotation vector, base frame.
fn pose_error(target: &Pose, current: &Pose) -> Vector6<f64> {
    let dp = target.translation.vector - current.translation.vector;
    let dr = (target.rotation * current.rotation.inverse()).scaled_axis();
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// Radical-inverse (van der Corput) in base `b`.
fn radical_inverse(mut i: usize, b: usize) -> f64 {
    let mut f = 1.0;
    let mut r = 0.0;
    while i > 0 {
        f /= b as f64;
        r += f * (i % b) as f64;
        i /= b;
    }
    r
}

fn start(robot: &Robot, i: usize) -> JointVector {
    const PRIMES: [usize; MAX_DOF] = [2, 3, 5, 7, 11, 13];
    let mut q = [0.0; MAX_DOF];
    for (j, joint) in robot.joints.iter().enumerate() {
        let (lo, hi) = if joint.limits.lower_rad.is_finite() && joint.limits.upper_rad.is_finite() {
            (joint.limits.lower_rad, joint.limits.upper_rad)
        } else {
            (-std::f64::consts::PI, std::f64::consts::PI)
        };
        let u = radical_inverse(i + 1, PRIMES[j]);
        q[j] = lo + (hi - lo) * u;
    }
    q
}

/// Runs damped least squares from `q`; returns the converged joint vector.
pub(crate) fn refine(robot: &Robot, target: &Pose, mut q: JointVector) -> Option<JointVector> {
    let dof = robot.dof();
    for _ in 0..MAX_ITERATIONS {
        let e = pose_error(target, &robot.forward(&q));
        let (ep, er) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
        if ep < TOLERANCE && er < TOLERANCE {
            return Some(q);
        }
        let j = robot.jacobian(&q);
        let err = ep + er;
        let lambda2 = if err > 1e-3 { 1e-4 } else { 1e-12 };
        let a: Matrix6<f64> = j * j.transpose() + Matrix6::identity() * lambda2;
        let y = a.lu().solve(&e)?;
        let dq = j.transpose() * y;
        let norm = dq.fixed_rows::<MAX_DOF>(0).amax();
        let scale = if norm > MAX_STEP {
            MAX_STEP / norm
        } else {
            1.0
        };
        for k in 0..dof {
            q[k] += scale * dq[k];
        }
    }
    let e = pose_error(target, &robot.forward(&q));
    (e.norm() < 1e-10).then_some(q)
}

/// Fills `out` with solutions found from the starts, at most one per state
/// (one within limits preferred); only `want` when given.
pub(crate) fn solve(
    robot: &Robot,
    target: &Pose,
    want: Option<KinematicState>,
    reference: Option<&JointVector>,
    out: &mut IkSolutions,
) {
    let wanted = |s: &KinematicState| want.is_none_or(|w| w == *s);
    let n_states = if want.is_some() {
        1
    } else {
        robot.states.len()
    };
    let reference = reference.copied();
    for i in 0..=STARTS {
        let seed = if i == 0 {
            match reference {
                Some(r) => r,
                None => continue,
            }
        } else {
            start(robot, i)
        };
        let Some(mut q) = refine(robot, target, seed) else {
            continue;
        };
        let violated = robot.fit(&mut q);
        let state = robot.labels.state_of(robot, &q);
        if !wanted(&state) {
            continue;
        }
        let solution = IkSolution {
            state,
            q,
            within_limits: violated.is_none(),
            violated_joint: violated,
        };
        let existing = out.items[..out.len].iter().position(|s| s.state == state);
        match existing {
            Some(k) if !out.items[k].within_limits && solution.within_limits => {
                out.items[k] = solution
            }
            Some(_) => {}
            None => out.push(solution),
        }
        let done = out.as_slice().iter().filter(|s| s.within_limits).count() >= n_states;
        if done {
            break;
        }
    }
}
