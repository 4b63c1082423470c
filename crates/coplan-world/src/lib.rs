//! coplan-world: the cells (the thesis's ENVIRONMENTs, 5.1) and the collision
//! world the planner stands on.
//!
//! - [`pose_from_language`] / [`pose_to_language`]: the language's
//!   `[x_mm, y_mm, z_mm, rx_deg, ry_deg, rz_deg]` (Paul RPY) ↔ SI [`Pose`].
//! - [`CellSearchPath`]: where ENVIRONMENT names resolve (user directories,
//!   `coplan.toml`, the shipped cells); [`Cell`] is a loaded cell
//!   (`docs/cells.md` describes the file format).
//! - [`SceneBuilder`] / [`CollisionScene`]: named bodies, guard layer
//!   `d_schutz`, allowed pairs, collision and clearance (parry, in one module).
//! - [`CellRobot::world_from_tcp`] and [`closed_chain_error`]: a placed
//!   robot's tool pose and the closed chain of two arms holding one object.
//! - [`TwoArmScene`]: the closed-chain validity check of a two-arm task
//!   (both IKs in given kinematic states, joint limits, every collision pair).
//! - [`TwoArmWorld`]: the planner's validity checker, motion validator and
//!   joint limits for a two-arm task, with grasps as [`PoseCurve`]s of the
//!   formal time.
//! - [`free_space_fraction`]: the thesis's free-space measurement (6.8).

mod anchor;
mod cell;
mod chain;
mod collide;
mod cspace;
mod curve;
pub mod files;
mod geometry;
mod planning;
mod pose;
mod project;
mod scene;
mod search;
mod two_arm;

pub use anchor::{ArmAnchor, Mount};
pub use cell::{
    Cell, CellEntryKind, CellEntrySpan, CellError, CellErrorKind, CellObject, CellRobot,
    DEFAULT_GUARD_LAYER_M, Obstacle, WorkspaceBox, cell_entry_spans,
};
pub use chain::{PoseError, closed_chain_error, joint_vector, second_tcp_from_object};
pub use cspace::{
    FreeSpaceFraction, FreeSpaceParams, OrientationSampling, free_space_fraction,
    interpolate_grasps, random_rotation, sample_pose,
};
pub use curve::{DofFunction, InterpolatedCurve, Interpolation, PoseCurve};
pub use geometry::{Geometry, Solid, obj_vertices};
pub use planning::{
    ArmWindows, PlanningState, RadiiOfAction, TurnWindows, TwoArmWorld, WorldCounters,
    bounding_corners,
};
pub use pose::{
    Pose, pose_from_dofs, pose_from_language, pose_to_language, rotation_from_language_deg,
};
pub use project::{ProjectValue, ProjectVariables, ValueText};
pub use scene::{
    BodyId, BodyPair, Clearance, CollisionScene, Mobility, Placement, SceneBuilder, SceneError,
};
pub use search::{CellIo, CellSearchPath, CellText, PROJECT_FILE, StdIo};
pub use two_arm::{Reason, SceneArms, TwoArmScene, TwoArmScratch, Validity};

pub use coplan_robot::{Arm, Elbow, JointKind, JointVector, KinematicState, Wrist};
