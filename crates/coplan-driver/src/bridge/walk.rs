//! An independent re-validation of a planned path.
//!
//! The walk does not use the planner's step measure. For every configuration
//! of the path it
//! - solves both inverse kinematics in the path's kinematic states and checks
//!   by forward kinematics that each arm's TCP is at `world_from_object ·
//!   object_from_tcp(t)` and that the solution lies in the chosen state;
//! - runs the full validity check (joint limits, every collision pair with
//!   the guard layer);
//! - bounds the motion of every point between neighbouring configurations by
//!   rigid-body geometry: per link `|Δorigin| + θ · r` (θ the rotation angle
//!   between the two link poses, `r` the radius of the link's collision
//!   shapes about its origin), the same for the flange with the tool's
//!   extent, and the object's bounding-box corners; the largest must stay
//!   below `d_schutz`;
//! - checks that the formal time never decreases;
//! - follows every revolute joint continuously from the start (the nearest
//!   turn of each new angle) and checks that one turn of the start angle
//!   keeps the whole motion inside the limits ([`turn_into_limits`]: a joint
//!   wider than a full turn can start at either of two angles);
//!
//! and between neighbouring configurations it checks `substeps − 1`
//! interpolated configurations in a scene without guard layer (the guard layer
//! argument of thesis 6.6.1 promises that they are free).

use coplan_plan::{Config, Path};
use coplan_world::{JointVector, Pose, Reason, TwoArmScene, Validity};

use super::PlanningTask;

/// What the walk measured.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkReport {
    /// Configurations checked (path configurations and interpolated ones).
    pub samples: usize,
    /// The largest point displacement between neighbouring path configurations, m.
    pub max_displacement_m: f64,
}

/// Why a path fails the walk.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WalkError {
    /// The path is empty or does not start at START.
    #[error("the path does not start at START")]
    BadStart,
    /// The path does not end in the goal space.
    #[error("the path ends {distance_m} m from the goal space")]
    BadEnd {
        /// Distance of the last configuration to the goal space, m.
        distance_m: f64,
    },
    /// The path's kinematic state is not one of the scene's.
    #[error("unknown kinematic state {0}")]
    UnknownState(usize),
    /// An arm cannot reach its grasp in the chosen state.
    #[error("configuration {index}: `{robot}` has no inverse kinematics in the chosen state")]
    NoIk {
        /// Index of the path configuration.
        index: usize,
        /// The arm.
        robot: String,
    },
    /// The IK solution does not put the TCP at the grasp.
    #[error("configuration {index}: `{robot}` TCP is {error_m} m off its grasp")]
    ClosedChainBroken {
        /// Index of the path configuration.
        index: usize,
        /// The arm.
        robot: String,
        /// Position error, m.
        error_m: f64,
    },
    /// A configuration (or an interpolated one) is not free.
    #[error("configuration {index} (+{fraction:.2}): {reason}")]
    Invalid {
        /// Index of the path configuration before the sample.
        index: usize,
        /// Fraction of the way to the next configuration.
        fraction: f64,
        /// Why.
        reason: String,
    },
    /// A point moved more than the guard layer between neighbours.
    #[error("configurations {index}→{}: a point moves {displacement_m} m > d_schutz {d_schutz_m} m", index + 1)]
    StepTooLong {
        /// Index of the first configuration.
        index: usize,
        /// The displacement, m.
        displacement_m: f64,
        /// The guard layer, m.
        d_schutz_m: f64,
    },
    /// Followed continuously from the start, a joint turns beyond its limit
    /// (the inverse kinematics returns angles modulo 2π inside the limits,
    /// so a path that turns a wide joint such as the PUMA's joint 6 by more
    /// than its range looks valid configuration by configuration).
    #[error(
        "configuration {index}: `{robot}` joint {joint}, followed from the start, turns to {value_deg:.1}° beyond its limits"
    )]
    JointTurnsBeyondLimit {
        /// Index of the path configuration.
        index: usize,
        /// The arm.
        robot: String,
        /// The joint, 1-based.
        joint: usize,
        /// The continuous angle, degrees.
        value_deg: f64,
    },
    /// Formal time decreased.
    #[error("configurations {index}→{}: formal time runs backwards", index + 1)]
    TimeBackwards {
        /// Index of the first configuration.
        index: usize,
    },
    /// The unguarded scene could not be built.
    #[error("scene: {0}")]
    Scene(String),
}

fn rotation_angle(a: &Pose, b: &Pose) -> f64 {
    a.rotation.angle_to(&b.rotation)
}

/// Re-validates `path` for `task`; `substeps ≥ 1` samples per path step.
pub fn validate_path(
    task: &PlanningTask,
    path: &Path,
    substeps: usize,
) -> Result<WalkReport, WalkError> {
    let unguarded = TwoArmScene::anchored(&task.cell, Some(&task.object), task.scene_arms(), 0.0)
        .map_err(|e| WalkError::Scene(e.to_string()))?;
    let states = task
        .kinematic_states(path.state)
        .ok_or(WalkError::UnknownState(path.state.0))?;
    check_ends(task, path)?;
    let arms = [0, 1].map(|i| task.cell.robot(&task.robots[i]));
    let [Some(first_arm), Some(second_arm)] = arms else {
        return Err(WalkError::UnknownState(path.state.0));
    };
    let arms = [first_arm, second_arm];
    let extents = Extents::new(task, &arms);
    let mut scratch = task.scene.scratch();
    let mut scratch0 = unguarded.scratch();
    let mut samples = 0;
    let mut max_disp: f64 = 0.0;
    let mut prev: Option<(Config, [Vec<Pose>; 2])> = None;
    let mut joints_so_far = ContinuousJoints::default();
    for (index, q) in path.configs.iter().enumerate() {
        let pose = q.isometry();
        let grasps = task.anchor_poses(q.t);
        let (joints, links) = solve_arms(task, &arms, states, index, &pose, &grasps)?;
        samples += 1;
        if let Validity::Invalid(reason) =
            task.scene
                .check_with_grasps(&mut scratch, states, &pose, &grasps)
        {
            return Err(invalid(index, 0.0, &reason));
        }
        for arm in 0..2 {
            joints_so_far.follow(arm, arms[arm], &joints[arm], prev.is_none(), || {
                (index, task.robots[arm].clone())
            })?;
        }
        if let Some((p, plinks)) = &prev {
            if q.t < p.t {
                return Err(WalkError::TimeBackwards { index: index - 1 });
            }
            let d = extents.displacement(&p.isometry(), &pose, plinks, &links);
            max_disp = max_disp.max(d);
            if d >= task.d_schutz_m {
                return Err(WalkError::StepTooLong {
                    index: index - 1,
                    displacement_m: d,
                    d_schutz_m: task.d_schutz_m,
                });
            }
            for s in 1..substeps {
                let f = s as f64 / substeps as f64;
                let m = p.lerp(q, f);
                let g = task.anchor_poses(m.t);
                samples += 1;
                if let Validity::Invalid(reason) =
                    unguarded.check_with_grasps(&mut scratch0, states, &m.isometry(), &g)
                {
                    return Err(invalid(index - 1, f, &reason));
                }
            }
        }
        prev = Some((*q, links));
    }
    Ok(WalkReport {
        samples,
        max_displacement_m: max_disp,
    })
}

/// The path starts at the problem's start and ends in its goal space.
fn check_ends(task: &PlanningTask, path: &Path) -> Result<(), WalkError> {
    let space = &task.problem.space;
    let first = path.configs.first().ok_or(WalkError::BadStart)?;
    if space.distance(first, &task.problem.start) > 1e-9 {
        return Err(WalkError::BadStart);
    }
    let last = path.configs.last().ok_or(WalkError::BadStart)?;
    let distance_m = task.problem.goal.distance(space, last);
    if distance_m > 1e-6 {
        return Err(WalkError::BadEnd { distance_m });
    }
    Ok(())
}

/// Both arms' joints at object pose `pose` (IK in the chosen states, the
/// closed chain checked by FK) and their link poses, the flange last.
fn solve_arms(
    task: &PlanningTask,
    arms: &[&coplan_world::CellRobot; 2],
    states: [coplan_world::KinematicState; 2],
    index: usize,
    pose: &Pose,
    grasps: &[Pose; 2],
) -> Result<([JointVector; 2], [Vec<Pose>; 2]), WalkError> {
    let mut joints = [[0.0; 6]; 2];
    let mut links: [Vec<Pose>; 2] = [Vec::new(), Vec::new()];
    for arm in 0..2 {
        let r = arms[arm];
        let Some(world_from_tcp) = task.scene.mounts()[arm].world_from_tcp(pose, &grasps[arm])
        else {
            // An idle arm holds its rest joints.
            if let coplan_world::Mount::Rest(q) = task.scene.mounts()[arm] {
                joints[arm] = q;
                r.robot.link_poses(&q, &mut links[arm]);
                links[arm].push(r.robot.forward(&q));
            }
            continue;
        };
        let sol = r
            .robot
            .solve_in_state(&r.base_from_flange(&world_from_tcp), states[arm])
            .ok_or_else(|| WalkError::NoIk {
                index,
                robot: task.robots[arm].clone(),
            })?;
        let reached = r.world_from_tcp(&sol.q);
        let error_m = (reached.translation.vector - world_from_tcp.translation.vector).norm()
            + rotation_angle(&reached, &world_from_tcp);
        if error_m > 1e-6 || r.robot.kinematic_state(&sol.q) != states[arm] {
            return Err(WalkError::ClosedChainBroken {
                index,
                robot: task.robots[arm].clone(),
                error_m,
            });
        }
        joints[arm] = sol.q;
        r.robot.link_poses(&sol.q, &mut links[arm]);
        links[arm].push(r.robot.forward(&sol.q));
    }
    Ok((joints, links))
}

/// How far the points of each moving body reach from their origins: what
/// bounds a step's displacement by rigid-body geometry.
struct Extents {
    /// Per arm and link: radius of its collision shapes about the link origin.
    link_radius: Vec<Vec<f64>>,
    /// Per arm: the tool's extent about the flange.
    tool_extent: Vec<f64>,
    /// The object's bounding-box corners.
    object_corners: Vec<nalgebra::Point3<f64>>,
}

impl Extents {
    fn new(task: &PlanningTask, arms: &[&coplan_world::CellRobot; 2]) -> Extents {
        let link_radius = task
            .scene
            .robots()
            .iter()
            .map(|r| {
                r.links()
                    .iter()
                    .map(|l| l.radius_about_origin_m(0.5))
                    .collect()
            })
            .collect();
        let tool_extent = arms
            .iter()
            .map(|r| {
                r.tool
                    .iter()
                    .map(|s| {
                        s.body_from_shape.translation.vector.norm() + s.geometry.bounding_radius_m()
                    })
                    .fold(r.flange_from_tcp.translation.vector.norm(), f64::max)
            })
            .collect();
        let object_corners = task
            .cell
            .object(&task.object)
            .map(|o| coplan_world::bounding_corners(&o.solids))
            .unwrap_or_default();
        Extents {
            link_radius,
            tool_extent,
            object_corners,
        }
    }

    /// The largest displacement of any point of the object, a link or a tool
    /// from one configuration (`before`, its link poses) to the next.
    fn displacement(
        &self,
        before: &Pose,
        after: &Pose,
        links_before: &[Vec<Pose>; 2],
        links_after: &[Vec<Pose>; 2],
    ) -> f64 {
        let mut d: f64 = self
            .object_corners
            .iter()
            .map(|c| (after * c - before * c).norm())
            .fold(0.0, f64::max);
        for arm in 0..2 {
            let n = links_after[arm].len();
            for (k, (a, b)) in links_before[arm].iter().zip(&links_after[arm]).enumerate() {
                let r = if k + 1 == n {
                    self.tool_extent[arm]
                } else {
                    self.link_radius[arm].get(k).copied().unwrap_or(0.0)
                };
                let dk =
                    (b.translation.vector - a.translation.vector).norm() + rotation_angle(a, b) * r;
                d = d.max(dk);
            }
        }
        d
    }
}

/// Every revolute joint followed continuously from the start (the nearest
/// turn of each new angle to the previous continuous one), with the range
/// it has covered and the turn of the start that keeps it inside the limits.
#[derive(Default)]
struct ContinuousJoints {
    unwrapped: [JointVector; 2],
    span: [[(f64, f64); 6]; 2],
    turns: [[i64; 6]; 2],
}

impl ContinuousJoints {
    /// Takes `arm`'s next joint angles `joints`; an error (at the place
    /// `at` names) when no turn of the start keeps the motion in the limits.
    fn follow(
        &mut self,
        arm: usize,
        r: &coplan_world::CellRobot,
        joints: &JointVector,
        first: bool,
        at: impl Fn() -> (usize, String),
    ) -> Result<(), WalkError> {
        let (lower, upper) = (r.lower_rad(), r.upper_rad());
        for (i, joint) in r.robot.joints().iter().enumerate().take(6) {
            if joint.kind == coplan_world::JointKind::Prismatic {
                continue;
            }
            let (v, lo, hi) = if first {
                (joints[i], joints[i], joints[i])
            } else {
                let v = continuous_angle(self.unwrapped[arm][i], joints[i]);
                (v, self.span[arm][i].0.min(v), self.span[arm][i].1.max(v))
            };
            let Some(turn) = turn_into_limits(lo, hi, lower[i], upper[i]) else {
                let shift = self.turns[arm][i] as f64 * std::f64::consts::TAU;
                let (index, robot) = at();
                return Err(WalkError::JointTurnsBeyondLimit {
                    index,
                    robot,
                    joint: i + 1,
                    value_deg: (v + shift).to_degrees(),
                });
            };
            self.turns[arm][i] = turn;
            self.span[arm][i] = (lo, hi);
            self.unwrapped[arm][i] = v;
        }
        Ok(())
    }
}

/// The number of full turns `m` (nearest to zero) that moves a joint motion
/// spanning `[min, max]` (continuous angles) inside `[lower, upper]`, or
/// `None` when no turn fits (the motion needs more range than the joint
/// has).
pub fn turn_into_limits(min: f64, max: f64, lower: f64, upper: f64) -> Option<i64> {
    use std::f64::consts::TAU;
    const EPS: f64 = 1e-9;
    let m_low = ((lower - EPS - min) / TAU).ceil();
    let m_high = ((upper + EPS - max) / TAU).floor();
    // Also `None` for NaN.
    if m_low.partial_cmp(&m_high).is_none_or(|o| o.is_gt()) {
        return None;
    }
    Some(0f64.clamp(m_low, m_high) as i64)
}

/// The turn of `angle` nearest to the continuous angle `previous`.
pub fn continuous_angle(previous: f64, angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    previous + (angle - previous + PI).rem_euclid(TAU) - PI
}

fn invalid(index: usize, fraction: f64, reason: &Reason) -> WalkError {
    WalkError::Invalid {
        index,
        fraction,
        reason: reason.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::{continuous_angle, turn_into_limits};

    /// The PUMA's joint 6 (±266°): a motion from −82° to 242° fits as it is;
    /// one from 100° to 300° fits one turn down (−260° … −60°); one through
    /// 540° fits no turn; a joint with a range below a turn fits only
    /// unshifted.
    #[test]
    fn a_motion_fits_the_limits_by_a_whole_turn_or_not_at_all() {
        let deg = f64::to_radians;
        let (lo, hi) = (deg(-266.0), deg(266.0));
        assert_eq!(turn_into_limits(deg(-82.0), deg(242.0), lo, hi), Some(0));
        assert_eq!(turn_into_limits(deg(100.0), deg(300.0), lo, hi), Some(-1));
        assert_eq!(turn_into_limits(deg(-300.0), deg(-100.0), lo, hi), Some(1));
        assert_eq!(turn_into_limits(deg(-270.0), deg(270.0), lo, hi), None);
        assert_eq!(turn_into_limits(deg(0.0), deg(540.0), lo, hi), None);
        let (lo, hi) = (deg(-160.0), deg(160.0));
        assert_eq!(turn_into_limits(deg(-10.0), deg(10.0), lo, hi), Some(0));
        assert_eq!(turn_into_limits(deg(170.0), deg(170.0), lo, hi), None);
        assert_eq!(turn_into_limits(deg(-190.0), deg(-170.0), lo, hi), None);
        assert_eq!(turn_into_limits(f64::NAN, 0.0, lo, hi), None);
        assert_eq!(
            turn_into_limits(deg(-500.0), deg(500.0), f64::NEG_INFINITY, f64::INFINITY),
            Some(0)
        );
    }

    #[test]
    fn joints_are_followed_through_the_turn() {
        let deg = f64::to_radians;
        // 250° → the solver reports −100° (inside ±266°): followed, 260°.
        let a = continuous_angle(deg(250.0), deg(-100.0));
        assert!((a - deg(260.0)).abs() < 1e-12, "{}", a.to_degrees());
        // A full sweep in 10° steps accumulates 360°.
        let mut u = 0.0;
        for k in 1..=36 {
            let reported = (deg(10.0 * k as f64) + std::f64::consts::PI)
                .rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            u = continuous_angle(u, reported);
        }
        assert!((u - deg(360.0)).abs() < 1e-9, "{}", u.to_degrees());
        // Small steps either way stay small.
        assert!((continuous_angle(deg(-179.0), deg(179.0)) - deg(-181.0)).abs() < 1e-12);
    }
}
