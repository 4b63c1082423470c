//! Smoothing of the planner's path before the joints are solved: the
//! planner's configurations rounded within the guard layer, then densified.

use coplan_world::Pose;

use super::path::pose_between;
use crate::bridge::PlanningTask;

/// Iterations of the path smoothing before time scaling.
pub const SMOOTHING_ITERATIONS: usize = 60;

/// Laplacian smoothing of the planner's path (positions, orientations as
/// sign-aligned quaternions, formal time) with fixed ends: each iteration
/// moves every inner configuration halfway to the mean of its neighbours and
/// keeps the move only where the configuration stays free in the path's
/// kinematic states (guard layer included). The planner's paths are chains
/// of short gradient steps with small kinks; a controller would have to
/// slow down at every kink, and a spline through the kinks leaves the closed
/// chain. Smoothing rounds them within the guard layer.
pub(crate) fn smooth_path(
    task: &PlanningTask,
    states: [coplan_world::KinematicState; 2],
    configs: &[coplan_plan::Config],
    iterations: usize,
) -> Vec<coplan_plan::Config> {
    let n = configs.len();
    if n < 3 {
        return configs.to_vec();
    }
    let mut scratch = task.scene.scratch();
    let mut poses: Vec<Pose> = configs.iter().map(|c| c.isometry()).collect();
    let mut times: Vec<f64> = configs.iter().map(|c| c.t).collect();
    for _ in 0..iterations {
        let old = poses.clone();
        let old_t = times.clone();
        for i in 1..n - 1 {
            let (a, b, c) = (&old[i - 1], &old[i], &old[i + 1]);
            let p =
                (a.translation.vector + c.translation.vector) * 0.25 + b.translation.vector * 0.5;
            let qb = b.rotation.into_inner();
            let align = |q: nalgebra::Quaternion<f64>| if q.dot(&qb) < 0.0 { -q } else { q };
            let q = align(a.rotation.into_inner()) * 0.25
                + qb * 0.5
                + align(c.rotation.into_inner()) * 0.25;
            let Some(rot) = nalgebra::UnitQuaternion::try_new(q, 1e-12) else {
                continue;
            };
            let t = (old_t[i - 1] + old_t[i + 1]) * 0.25 + old_t[i] * 0.5;
            let candidate = Pose::from_parts(nalgebra::Translation3::from(p), rot);
            let grasps = task.anchor_poses(t);
            if task
                .scene
                .check_with_grasps(&mut scratch, states, &candidate, &grasps)
                .is_valid()
            {
                poses[i] = candidate;
                times[i] = t;
            }
        }
    }
    poses
        .iter()
        .zip(&times)
        .enumerate()
        .map(|(i, (p, t))| {
            if i == 0 || i + 1 == n {
                configs[i]
            } else {
                coplan_plan::Config::from_isometry(p, *t)
            }
        })
        .collect()
}

/// Each interval of the smoothed path is split into this many (the joint
/// samples of the time scaling): a cubic spline through the joint vectors of
/// both arms then stays on the closed chain within a few µm even where the
/// path still bends sharply (the error falls with the square of the spacing).
pub const DENSIFY: usize = 1;

/// Every interval of `configs` split into `parts` steps of the planner's interpolation.
pub(crate) fn densify(configs: &[coplan_plan::Config], parts: usize) -> Vec<coplan_plan::Config> {
    let mut out = Vec::with_capacity(configs.len() * parts);
    for w in configs.windows(2) {
        out.push(w[0]);
        let (a, b) = (w[0].isometry(), w[1].isometry());
        for k in 1..parts {
            let l = k as f64 / parts as f64;
            let p = pose_between(&a, &b, l);
            out.push(coplan_plan::Config::from_isometry(
                &p,
                w[0].t + (w[1].t - w[0].t) * l,
            ));
        }
    }
    if let Some(last) = configs.last() {
        out.push(*last);
    }
    out
}
