//! The joint path: the samples every stage after planning works on, and
//! the first stage that makes it (solving both arms' joints along the
//! smoothed path, each revolute joint continuing where it was).

use coplan_diagnostics::{Diagnostic, Span};
use coplan_world::{KinematicState, Pose, Validity};

use super::Arms;
use super::codes::SCALING_FAILED;
use crate::bridge::{self, PlanningTask};

/// One sample of the joint path.
#[derive(Clone, Debug)]
pub(crate) struct PathPoint {
    /// Both arms' joint vectors (rad, m for prismatic joints).
    pub q: [Vec<f64>; 2],
    /// The object's pose in the world.
    pub pose: Pose,
    /// The formal time of the task (the grasps depend on it).
    pub formal: f64,
}

/// The samples of the motion in path order, as joint vectors of both arms
/// with the object pose and formal time each was solved at.
#[derive(Clone, Debug, Default)]
pub(crate) struct JointPath {
    /// The samples.
    pub points: Vec<PathPoint>,
}

impl JointPath {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Cumulative joint-space arc length at every sample, and the total.
    pub fn arc_lengths(&self) -> (Vec<f64>, f64) {
        let mut cumulative = vec![0.0];
        for w in self.points.windows(2) {
            let last = *cumulative.last().unwrap_or(&0.0);
            cumulative.push(last + distance(&w[0].q, &w[1].q));
        }
        let total = *cumulative.last().unwrap_or(&0.0);
        (cumulative, total)
    }

    /// The formal time of every sample.
    pub fn formal_times(&self) -> Vec<f64> {
        self.points.iter().map(|p| p.formal).collect()
    }

    /// The object pose and formal time at arc length `at` of the joint path
    /// (`cumulative[k]` at sample `k`): poses interpolated linearly in position
    /// and by slerp in rotation, like the planner's steps.
    pub fn config_at(&self, at: f64, cumulative: &[f64]) -> (Pose, f64) {
        let n = self.points.len().min(cumulative.len());
        if n == 0 {
            return (Pose::identity(), 0.0);
        }
        let k = cumulative[..n]
            .partition_point(|c| *c <= at)
            .clamp(1, n.max(2) - 1);
        if n == 1 {
            return (self.points[0].pose, self.points[0].formal);
        }
        let (c0, c1) = (cumulative[k - 1], cumulative[k]);
        let f = if c1 > c0 {
            ((at - c0) / (c1 - c0)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (a, b) = (&self.points[k - 1], &self.points[k]);
        let pose = pose_between(&a.pose, &b.pose, f);
        (pose, a.formal + (b.formal - a.formal) * f)
    }
}

/// Solves both arms' joints at every configuration of `configs` in the
/// path's kinematic states, dropping configurations that do not move the
/// joints; the path parameter of the later stages is the joint-space arc length.
pub(crate) fn solve_joint_path(
    task: &PlanningTask,
    arms: &Arms<'_>,
    states: [KinematicState; 2],
    configs: &[coplan_plan::Config],
    anchor: Span,
) -> Result<JointPath, Vec<Diagnostic>> {
    let dof = [arms[0].robot.dof(), arms[1].robot.dof()];
    let mut scratch = task.scene.scratch();
    let mut path = JointPath::default();
    for (k, c) in configs.iter().enumerate() {
        let world_from_object = c.isometry();
        let grasps = task.anchor_poses(c.t);
        let q = match task.scene.check_with_grasps(
            &mut scratch,
            states,
            &world_from_object,
            &grasps,
        ) {
            Validity::Valid { q } => q,
            Validity::Invalid(reason) => {
                return Err(vec![Diagnostic::error(
                    SCALING_FAILED.code,
                    anchor,
                    format!(
                        "configuration {k} of the planned path is not valid in its kinematic state: {reason}"
                    ),
                )]);
            }
        };
        let mut q = [q[0][..dof[0]].to_vec(), q[1][..dof[1]].to_vec()];
        if let Some(last) = path.points.last() {
            continue_revolute_joints(arms, &last.q, &mut q);
            if distance(&last.q, &q) < 1e-12 {
                continue;
            }
        }
        path.points.push(PathPoint {
            q,
            pose: world_from_object,
            formal: c.t,
        });
    }
    Ok(path)
}

/// The inverse kinematics answers angles modulo 2π: every revolute joint
/// continues where it was (no 2π jumps); the whole motion is moved by whole
/// turns into the limits later ([`super::limits::turn_into_limits`]).
fn continue_revolute_joints(arms: &Arms<'_>, last: &[Vec<f64>; 2], q: &mut [Vec<f64>; 2]) {
    for arm in 0..2 {
        for (j, v) in q[arm].iter_mut().enumerate() {
            if is_revolute(arms[arm], j) {
                *v = bridge::walk::continuous_angle(last[arm][j], *v);
            }
        }
    }
}

/// Whether joint `j` of `robot` turns (rather than slides).
pub(crate) fn is_revolute(robot: &coplan_world::CellRobot, j: usize) -> bool {
    robot
        .robot
        .joints()
        .get(j)
        .is_some_and(|jt| jt.kind != coplan_world::JointKind::Prismatic)
}

/// The pose at fraction `f` of the way from `a` to `b`: the position
/// linearly, the rotation by slerp (as the planner steps).
pub(crate) fn pose_between(a: &Pose, b: &Pose, f: f64) -> Pose {
    Pose::from_parts(
        nalgebra::Translation3::from(a.translation.vector.lerp(&b.translation.vector, f)),
        a.rotation.slerp(&b.rotation, f),
    )
}

/// Both arms' joint vectors halfway between `a` and `b`, joint by joint.
pub(crate) fn joints_midpoint(a: &[Vec<f64>; 2], b: &[Vec<f64>; 2]) -> [Vec<f64>; 2] {
    [0, 1].map(|arm| {
        a[arm]
            .iter()
            .zip(&b[arm])
            .map(|(x, y)| 0.5 * (x + y))
            .collect()
    })
}

/// The Euclidean distance of two pairs of joint vectors.
pub(crate) fn distance(a: &[Vec<f64>; 2], b: &[Vec<f64>; 2]) -> f64 {
    let mut s = 0.0;
    for arm in 0..2 {
        for (x, y) in a[arm].iter().zip(&b[arm]) {
            s += (x - y) * (x - y);
        }
    }
    s.sqrt()
}
