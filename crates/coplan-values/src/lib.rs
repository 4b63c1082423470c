//! The values every coplan crate shares, defined once.
//!
//! - [`Dof`]: the six degrees of freedom of a pose, `TX TY TZ RX RY RZ`;
//! - [`CompareOp`]: the comparison operators of constraints and conditions;
//! - [`pose`]: the task language's pose convention (Paul roll-pitch-yaw,
//!   `T = Trans(x, y, z) · Rot(z, rz) · Rot(y, ry) · Rot(x, rx)`), in SI
//!   (metres, radians) and in the language's millimetres and degrees.
//!
//! This crate depends on no other coplan crate; every other crate may use it.

mod compare;
mod dof;
pub mod pose;

pub use compare::CompareOp;
pub use dof::Dof;
pub use pose::{
    Pose, dofs_from_pose, pose_from_dofs, pose_from_language, pose_to_language, rotation_from_rpy,
    rotation_matrix_from_rpy, rpy_from_matrix, rpy_from_rotation, wrap_angle,
};
