//! The normalised joint positions of both arms for the planner's repulsive
//! potential, relative to the joint limits narrowed to each arm's
//! kinematic state, with their derivatives along the coordinates. An idle
//! arm's joints do not move and do not count (its rest may lie on the edge
//! of its state, a singularity).

use super::*;

impl JointLimits for TwoArmWorld<'_> {
    fn normalized_joints(
        &mut self,
        q: &Config,
        state: KinematicStateIndex,
        out: &mut Vec<f64>,
    ) -> bool {
        let Some(j) = self.joints(q, state) else {
            return false;
        };
        let Some(states) = self.states(state) else {
            return false;
        };
        for ((arm, ji), s) in self.arms.iter().zip(&j).zip(states) {
            if arm.is_idle() {
                continue;
            }
            let (lower, upper) = &arm.state_limits[s.index()];
            for (i, v) in ji.iter().enumerate().take(arm.dof) {
                let (lo, hi) = (lower[i], upper[i]);
                if hi > lo && hi.is_finite() && lo.is_finite() {
                    out.push((v - lo) / (hi - lo));
                }
            }
        }
        true
    }

    /// The joint derivatives by the arms' Jacobians: a coordinate's change
    /// moves each flange by a twist — exactly for the object's translation
    /// and roll, pitch and yaw (a rigid motion of the object), by
    /// differencing the flange pose over `1e-7` of the formal time (the
    /// grasps) — and `J(q) Δj = twist` gives the joints' change. `false`
    /// near a singularity (a Jacobian that does not solve, or joint rates
    /// above 10⁶ per unit), where the planner differentiates numerically.
    fn normalized_joints_with_derivatives(
        &mut self,
        q: &Config,
        state: KinematicStateIndex,
        coords: &[usize],
        out: &mut Vec<f64>,
        derivs: &mut Vec<f64>,
    ) -> bool {
        const H: f64 = 1e-7;
        const MAX_RATE: f64 = 1e6;
        let Some(j) = self.joints(q, state) else {
            return false;
        };
        let Some(states) = self.states(state) else {
            return false;
        };
        if coords.len() > 7 {
            return false;
        }
        let o0 = q.isometry();
        let g0 = self.grasps_at(q.t);
        let f0 = [0, 1].map(|arm| {
            let a = &self.arms[arm];
            a.base_from_world * o0 * g0[arm] * a.tcp_from_flange
        });
        // Per coordinate: both flanges' twists (only the object pose or,
        // for the time, only the grasps change).
        let mut twists = [[nalgebra::Vector6::zeros(); 7]; 2];
        // The object's angular velocity per unit of roll, pitch and yaw
        // (`R = Rz(yaw) Ry(pitch) Rx(roll)`, world frame).
        let (yaw, pitch) = (q.pose[5], q.pose[4]);
        let rz = nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), yaw);
        let omega = [
            rz * nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::y_axis(), pitch)
                * nalgebra::Vector3::x(),
            rz * nalgebra::Vector3::y(),
            nalgebra::Vector3::z(),
        ];
        for (k, &c) in coords.iter().enumerate() {
            if c == coplan_plan::TIME {
                // Only the grasps change: differenced.
                let g1 = self.grasps_at(q.t + H);
                for arm in 0..2 {
                    let a = &self.arms[arm];
                    let f1 = a.base_from_world * o0 * g1[arm] * a.tcp_from_flange;
                    let v = (f1.translation.vector - f0[arm].translation.vector) / H;
                    let w = (f1.rotation * f0[arm].rotation.inverse()).scaled_axis() / H;
                    twists[arm][k] = nalgebra::Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
                }
                continue;
            }
            for arm in 0..2 {
                let a = &self.arms[arm];
                let (v, w) = if c < 3 {
                    // A translation of the object translates the flange.
                    let mut e = nalgebra::Vector3::zeros();
                    e[c] = 1.0;
                    (a.base_from_world.rotation * e, nalgebra::Vector3::zeros())
                } else {
                    // A rotation about the object's origin.
                    let w = a.base_from_world.rotation * omega[c - 3];
                    let lever = f0[arm].translation.vector
                        - a.base_from_world
                            .transform_point(&o0.translation.vector.into())
                            .coords;
                    (w.cross(&lever), w)
                };
                twists[arm][k] = nalgebra::Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
            }
        }
        // Per arm: the joint rates per coordinate.
        let mut rates = [[[0.0; 6]; 7]; 2];
        for arm in 0..2 {
            if self.arms[arm].is_idle() {
                continue;
            }
            let Some(inv) = self.arms[arm].robot.jacobian(&j[arm]).try_inverse() else {
                return false;
            };
            for k in 0..coords.len() {
                let dq = inv * twists[arm][k];
                if !dq.iter().all(|r| r.is_finite() && r.abs() < MAX_RATE) {
                    return false;
                }
                for (r, d) in rates[arm][k].iter_mut().zip(dq.iter()) {
                    *r = *d;
                }
            }
        }
        let start = out.len();
        // (arm, joint, span) of each limited joint, in the order of `out`:
        // at most six per arm (a `JointVector`).
        let mut columns = [(0usize, 0usize, 0.0f64); 2 * 6];
        let mut n = 0;
        for (arm_index, ((arm, ji), s)) in self.arms.iter().zip(&j).zip(states).enumerate() {
            if arm.is_idle() {
                continue;
            }
            let (lower, upper) = &arm.state_limits[s.index()];
            for (i, v) in ji.iter().enumerate().take(arm.dof) {
                let (lo, hi) = (lower[i], upper[i]);
                if hi > lo && hi.is_finite() && lo.is_finite() {
                    out.push((v - lo) / (hi - lo));
                    columns[n] = (arm_index, i, hi - lo);
                    n += 1;
                }
            }
        }
        debug_assert_eq!(n, out.len() - start);
        derivs.resize(coords.len() * n, 0.0);
        for k in 0..coords.len() {
            for (m, &(arm, i, span)) in columns[..n].iter().enumerate() {
                derivs[k * n + m] = rates[arm][k][i] / span;
            }
        }
        true
    }
}
