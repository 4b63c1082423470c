//! Chain refinement: samples inserted where the joint motion between two
//! samples, or the time scaling's spline through them, would leave the
//! closed kinematic chain the two arms form around the object.

use coplan_time::PathSample;
use coplan_world::{ArmAnchor, KinematicState, Pose};

use super::Arms;
use super::path::{JointPath, PathPoint, distance, is_revolute, joints_midpoint, pose_between};
use crate::bridge::{self, PlanningTask};

/// Where joint-space interpolation between two neighbouring path samples
/// would leave the closed chain by more than this (m, and the same in rad
/// times 1 m), the interval is halved: the verifier allows 0.1 mm and
/// 0.01°, the spline through the samples stays well inside a tenth of it.
const CHAIN_REFINE_TOLERANCE: f64 = 1e-5;
/// At most this many halvings of one interval.
const CHAIN_REFINE_DEPTH: usize = 8;

/// Inserts path samples where the arms, moved linearly in joint space from
/// one sample to the next, would leave the closed chain (both arms' tool
/// poses at the midpoint against the grasps at the interpolated object pose
/// and formal time) by more than [`CHAIN_REFINE_TOLERANCE`]. A path that
/// turns the object fast about an axis far from the wrists (PLATTE) bends
/// sharply in joint space; the time scaling's spline through too few samples
/// cut those bends by 0.1 mm. The inserted samples lie on the planned steps,
/// which the guard layer keeps free (thesis 6.6.1).
pub(crate) fn refine_onto_chain(
    task: &PlanningTask,
    cells: &Arms<'_>,
    states: [KinematicState; 2],
    path: &mut JointPath,
) {
    let solve = |pose: &Pose, t: f64, near: &[Vec<f64>; 2]| {
        solve_on_chain(task, cells, states, pose, t, near)
    };
    let chain_error =
        |pose: &Pose, t: f64, q: &[Vec<f64>; 2]| chain_error_m(task, cells, pose, t, q);
    let mut refined = Vec::with_capacity(path.len());
    for k in 0..path.len() {
        if k == 0 {
            refined.push(path.points[0].clone());
            continue;
        }
        // Depth-first halving of the interval (k − 1, k).
        let mut stack = vec![(path.points[k - 1].clone(), path.points[k].clone(), 0usize)];
        while let Some((a, b, depth)) = stack.pop() {
            let pose = pose_between(&a.pose, &b.pose, 0.5);
            let formal = 0.5 * (a.formal + b.formal);
            let linear = joints_midpoint(&a.q, &b.q);
            let refine = depth < CHAIN_REFINE_DEPTH
                && chain_error(&pose, formal, &linear) > CHAIN_REFINE_TOLERANCE;
            match refine.then(|| solve(&pose, formal, &linear)).flatten() {
                Some(q) => {
                    let mid = PathPoint { q, pose, formal };
                    // Second half below the first: the first is done first.
                    stack.push((mid.clone(), b, depth + 1));
                    stack.push((a, mid, depth + 1));
                }
                // A leaf: its end is the next sample (the last leaf ends at sample k).
                None => refined.push(b),
            }
        }
    }
    path.points = refined;
}

/// Both arms' joint vectors that hold the object at `pose` with the grasps
/// at formal time `t`, each revolute joint at the turn nearest to `near`.
fn solve_on_chain(
    task: &PlanningTask,
    cells: &Arms<'_>,
    states: [KinematicState; 2],
    pose: &Pose,
    t: f64,
    near: &[Vec<f64>; 2],
) -> Option<[Vec<f64>; 2]> {
    let mut out = near.clone();
    for arm in 0..2 {
        let r = cells[arm];
        if let ArmAnchor::Rest(q) = &task.anchors[arm] {
            out[arm] = q[..r.robot.dof()].to_vec();
            continue;
        }
        let base_from_flange = r.base_from_flange(&task.world_from_tcp_at(arm, pose, t));
        let sol = r.robot.solve_in_state(&base_from_flange, states[arm])?;
        for (j, v) in out[arm].iter_mut().enumerate() {
            *v = if is_revolute(r, j) {
                bridge::walk::continuous_angle(*v, sol.q[j])
            } else {
                sol.q[j]
            };
        }
    }
    Some(out)
}

/// How far joint vectors `q` leave the closed chain at `pose` and formal
/// time `t`: the larger over both arms of the tool's position error (m) and
/// angle error (rad).
fn chain_error_m(
    task: &PlanningTask,
    cells: &Arms<'_>,
    pose: &Pose,
    t: f64,
    q: &[Vec<f64>; 2],
) -> f64 {
    (0..2)
        .map(|arm| {
            let reached = cells[arm].world_from_tcp(&q[arm]);
            let wanted = task.world_from_tcp_at(arm, pose, t);
            (reached.translation.vector - wanted.translation.vector)
                .norm()
                .max(reached.rotation.angle_to(&wanted.rotation))
        })
        .fold(0.0, f64::max)
}

/// How far the other arm's tool is from its anchor with the object held by
/// the carrying arm (the object pose from that arm's forward kinematics, the
/// anchors at formal time `t`): the closed chain itself, whatever object
/// pose both arms reached (m, or rad at 1 m), as `coplanc verify` measures
/// it; an idle arm's error is how far it left its rest.
fn relative_chain_error_m(task: &PlanningTask, cells: &Arms<'_>, t: f64, q: &[Vec<f64>; 2]) -> f64 {
    let tcp = |arm: usize| cells[arm].world_from_tcp(&q[arm]);
    let carrier = task.carrier().unwrap_or(0);
    let other = 1 - carrier;
    let object = task.world_from_object_by_tool(&tcp(carrier), t);
    let wanted = task.world_from_tcp_at(other, &object, t);
    let reached = tcp(other);
    (reached.translation.vector - wanted.translation.vector)
        .norm()
        .max(reached.rotation.angle_to(&wanted.rotation))
}

/// Rounds of [`refine_spline_onto_chain`] at most.
const SPLINE_REFINE_ROUNDS: usize = 8;

/// Inserts path samples where the time scaling's joint spline
/// ([`coplan_time::JointSplines`], the curve the timed samples lie on) would
/// leave the closed chain ([`relative_chain_error_m`]) by more than
/// [`CHAIN_REFINE_TOLERANCE`] or a joint limit, tested at the quarter points
/// of every interval: such an interval
/// gets its midpoint on the chain, and the splines are rebuilt. A spline
/// through a kink of the joint path (PLATTE's rim corners, where the tool
/// stops translating and starts turning) swings out on both sides of it;
/// the swing shrinks with the spacing there.
pub(crate) fn refine_spline_onto_chain(
    task: &PlanningTask,
    cells: &Arms<'_>,
    states: [KinematicState; 2],
    path: &mut JointPath,
) {
    for _ in 0..SPLINE_REFINE_ROUNDS {
        let (cumulative, total) = path.arc_lengths();
        if path.len() < 2 || total <= 0.0 {
            return;
        }
        let samples: Vec<PathSample> = path
            .points
            .iter()
            .zip(&cumulative)
            .map(|(p, c)| PathSample {
                s: c / total,
                q1_rad: p.q[0].clone(),
                q2_rad: p.q[1].clone(),
                frame: None,
            })
            .collect();
        let Some(splines) = coplan_time::JointSplines::new(&samples) else {
            return;
        };
        let beyond = |q: &[Vec<f64>; 2]| {
            (0..2).any(|arm| {
                q[arm]
                    .iter()
                    .zip(&cells[arm].limits)
                    .any(|(v, l)| *v < l.lower_rad - 1e-12 || *v > l.upper_rad + 1e-12)
            })
        };
        let bad: Vec<usize> = (0..path.len() - 1)
            .filter(|&k| {
                [0.25, 0.5, 0.75].iter().any(|f| {
                    let s = samples[k].s + f * (samples[k + 1].s - samples[k].s);
                    let q = splines.at(s);
                    let (_, t) = path.config_at(s * total, &cumulative);
                    beyond(&q)
                        || relative_chain_error_m(task, cells, t, &q) > CHAIN_REFINE_TOLERANCE
                })
            })
            .collect();
        if bad.is_empty() || !insert_midpoints(task, cells, states, path, &bad) {
            return;
        }
    }
}

/// Inserts the midpoint, solved onto the chain, of every interval `(k, k + 1)`
/// of `bad`; whether any was inserted.
fn insert_midpoints(
    task: &PlanningTask,
    cells: &Arms<'_>,
    states: [KinematicState; 2],
    path: &mut JointPath,
    bad: &[usize],
) -> bool {
    // From the last so indices hold.
    let mut inserted = false;
    for &k in bad.iter().rev() {
        let (a, b) = (&path.points[k], &path.points[k + 1]);
        let pose = pose_between(&a.pose, &b.pose, 0.5);
        let formal = 0.5 * (a.formal + b.formal);
        let near = joints_midpoint(&a.q, &b.q);
        let Some(q) = solve_on_chain(task, cells, states, &pose, formal, &near) else {
            continue;
        };
        if distance(&q, &a.q) < 1e-9 || distance(&q, &b.q) < 1e-9 {
            continue;
        }
        path.points.insert(k + 1, PathPoint { q, pose, formal });
        inserted = true;
    }
    inserted
}
