//! How each arm of a task is tied to it (the 6.9 class): carrying the moving
//! frame, placed against the static side, or idle at rest.
//!
//! The planner's configuration is the pose of the moving frame `M` in the
//! world (for the class of 6.8 the object) and the formal time. An arm's TCP
//! follows from it by its anchor: a grasp `M_from_tcp(t)` composes with the
//! configuration, a placed arm's `world_from_tcp(t)` does not depend on it,
//! and an idle arm holds fixed joints in one kinematic state (no inverse
//! kinematics), an obstacle that the plan must avoid.

use coplan_robot::{JointVector, KinematicState};

use crate::cell::CellRobot;
use crate::curve::PoseCurve;
use crate::pose::Pose;

/// The attachment of one arm.
#[derive(Debug, Clone)]
pub enum ArmAnchor {
    /// Holds the moving frame: `moving_from_tcp(t)`.
    Carried(PoseCurve),
    /// Tied to the static side: `world_from_tcp(t)`, solved by inverse
    /// kinematics in the arm's kinematic state.
    Placed(PoseCurve),
    /// Idle: holds these joints still.
    Rest(JointVector),
}

/// What the scene needs of an anchor to place the arm (the curves are
/// evaluated by the caller, see [`ArmAnchor::pose_curve`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mount {
    /// The arm's pose is `world_from_moving · pose`.
    Moving,
    /// The arm's pose is `pose` itself (world frame).
    Static,
    /// Fixed joints; the pose is not used.
    Rest(JointVector),
}

impl ArmAnchor {
    /// The scene's view of this anchor.
    pub fn mount(&self) -> Mount {
        match self {
            ArmAnchor::Carried(_) => Mount::Moving,
            ArmAnchor::Placed(_) => Mount::Static,
            ArmAnchor::Rest(q) => Mount::Rest(*q),
        }
    }

    /// The pose curve the scene's check takes for this arm: the grasp, the
    /// world pose of the placed TCP, or the identity for an idle arm.
    pub fn pose_curve(&self) -> PoseCurve {
        match self {
            ArmAnchor::Carried(c) | ArmAnchor::Placed(c) => c.clone(),
            ArmAnchor::Rest(_) => PoseCurve::Fixed(Pose::identity()),
        }
    }

    /// Whether the arm holds the moving frame.
    pub fn is_carried(&self) -> bool {
        matches!(self, ArmAnchor::Carried(_))
    }

    /// `world_from_tcp` of `robot` with this anchor, the moving frame at
    /// `world_from_moving`, at formal time `t`.
    pub fn world_from_tcp(&self, robot: &CellRobot, world_from_moving: &Pose, t: f64) -> Pose {
        match self {
            ArmAnchor::Carried(c) => world_from_moving * c.at(t),
            ArmAnchor::Placed(c) => c.at(t),
            ArmAnchor::Rest(q) => robot.world_from_tcp(q),
        }
    }
}

impl Mount {
    /// `world_from_tcp` from the evaluated pose of [`ArmAnchor::pose_curve`]
    /// (`None` for an idle arm: its joints are known).
    pub fn world_from_tcp(&self, world_from_moving: &Pose, pose: &Pose) -> Option<Pose> {
        match self {
            Mount::Moving => Some(world_from_moving * pose),
            Mount::Static => Some(*pose),
            Mount::Rest(_) => None,
        }
    }
}

/// The kinematic states an arm with `mount` may be planned in: every state
/// of the robot, or for an idle arm the state of its rest joints.
pub(crate) fn mount_states(robot: &CellRobot, mount: &Mount) -> Vec<KinematicState> {
    match mount {
        Mount::Rest(q) => vec![robot.robot.kinematic_state(q)],
        _ => robot.robot.kinematic_states().to_vec(),
    }
}
