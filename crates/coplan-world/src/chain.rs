//! The kinematic chain of a placed robot and the closed chain of two arms
//! holding one object: the formulas the build and `coplanc verify` share.
//!
//! A robot's tool pose is `world_from_base · forward(q) · flange_from_tcp`.
//! Two arms close a chain through the object they hold: the first arm's
//! tool pose and grasp place the object, and the second arm's tool must then
//! hold it as its own grasp says. [`closed_chain_error`] measures by how much
//! it does not, in the second arm's tool frame.

use coplan_robot::{JointVector, MAX_DOF};

use crate::{CellRobot, Pose};

impl CellRobot {
    /// The tool centre point in the world at joint positions `q` (its first
    /// six joints; missing joints count as 0).
    pub fn world_from_tcp(&self, q: &[f64]) -> Pose {
        self.world_from_base * self.robot.forward(&joint_vector(q)) * self.flange_from_tcp
    }

    /// The flange pose in the robot's base frame that puts the tool centre
    /// point at `world_from_tcp`: what inverse kinematics solves for.
    pub fn base_from_flange(&self, world_from_tcp: &Pose) -> Pose {
        self.world_from_base.inverse() * world_from_tcp * self.flange_from_tcp.inverse()
    }
}

/// `q` padded with zeros (or cut) to a [`JointVector`].
pub fn joint_vector(q: &[f64]) -> JointVector {
    let mut out = [0.0; MAX_DOF];
    for (o, v) in out.iter_mut().zip(q) {
        *o = *v;
    }
    out
}

/// How far one pose is from another: the distance of their origins and the
/// angle of the rotation between them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PoseError {
    /// Distance of the origins (m).
    pub position_m: f64,
    /// Angle of the relative rotation (rad).
    pub angle_rad: f64,
}

impl PoseError {
    /// The error of `reached` against `wanted`.
    pub fn between(reached: &Pose, wanted: &Pose) -> PoseError {
        PoseError {
            position_m: (reached.translation.vector - wanted.translation.vector).norm(),
            angle_rad: reached.rotation.angle_to(&wanted.rotation),
        }
    }

    /// True when both parts are within their tolerances (m, rad).
    pub fn within(&self, position_m: f64, angle_rad: f64) -> bool {
        self.position_m <= position_m && self.angle_rad <= angle_rad
    }
}

/// The object in the second arm's tool frame when the first arm places it:
/// `tcp₂_from_world · world_from_tcp₁ · tcp₁_from_object`.
pub fn second_tcp_from_object(world_from_tcp: [&Pose; 2], first_tcp_from_object: &Pose) -> Pose {
    world_from_tcp[1].inverse() * world_from_tcp[0] * first_tcp_from_object
}

/// The closed-chain error of two arms at tool poses `world_from_tcp` holding
/// one object with grasps `tcp_from_object`: the first arm places the object,
/// and the error is how far the second arm's grasp of it is from its own.
pub fn closed_chain_error(world_from_tcp: [&Pose; 2], tcp_from_object: [&Pose; 2]) -> PoseError {
    let held = second_tcp_from_object(world_from_tcp, tcp_from_object[0]);
    PoseError::between(tcp_from_object[1], &held)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Translation3;

    #[test]
    fn a_closed_chain_has_no_error_and_an_offset_is_measured_in_the_second_tool_frame() {
        let object = Pose::from_parts(
            Translation3::new(0.5, 0.1, 0.3),
            coplan_values::rotation_from_rpy(0.1, 0.2, 0.3),
        );
        let g1 = Pose::translation(0.0, 0.0, 0.1);
        let g2 = Pose::from_parts(
            Translation3::new(0.0, 0.2, 0.0),
            coplan_values::rotation_from_rpy(0.0, 0.0, 1.0),
        );
        let tcp1 = object * g1.inverse();
        let tcp2 = object * g2.inverse();
        let e = closed_chain_error([&tcp1, &tcp2], [&g1, &g2]);
        assert!(e.position_m < 1e-12 && e.angle_rad < 1e-12, "{e:?}");
        let moved = tcp2 * Pose::translation(0.001, 0.0, 0.0);
        let e = closed_chain_error([&tcp1, &moved], [&g1, &g2]);
        assert!((e.position_m - 0.001).abs() < 1e-12, "{e:?}");
        assert!(!e.within(1e-4, 1e-4) && e.within(2e-3, 1e-9));
    }
}
