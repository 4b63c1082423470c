//! Forward kinematics, the geometric Jacobian and the radii of action of a [`Robot`].

use nalgebra::{Matrix6, Translation3, UnitQuaternion, Vector3};

use crate::{BoundingSphere, JointKind, JointVector, MAX_DOF, Pose, Robot};

impl Robot {
    /// Chain frames: `frames[0]` = base, `frames[k]` = after movable joint k.
    pub(crate) fn frames(&self, q: &JointVector) -> [Pose; MAX_DOF + 1] {
        let mut frames = [Pose::identity(); MAX_DOF + 1];
        for (k, seg) in self.segments.iter().enumerate() {
            let joint = frames[k] * seg.origin;
            frames[k + 1] = match seg.kind {
                // A pure turn leaves the joint frame's origin in place.
                JointKind::Revolute | JointKind::Continuous => Pose::from_parts(
                    joint.translation,
                    joint.rotation * UnitQuaternion::from_axis_angle(&seg.axis, q[k]),
                ),
                JointKind::Prismatic => {
                    joint
                        * Pose::from_parts(
                            Translation3::from(seg.axis.into_inner() * q[k]),
                            UnitQuaternion::identity(),
                        )
                }
            };
        }
        frames
    }

    /// Forward kinematics: `base_from_flange`.
    pub fn forward(&self, q: &JointVector) -> Pose {
        let frames = self.frames(q);
        frames[self.segments.len()] * self.last_from_flange
    }

    /// `base_from_link` for every link, in the order of [`Robot::links`].
    /// Clears `out` first; does not allocate when `out` has the capacity.
    pub fn link_poses(&self, q: &JointVector, out: &mut Vec<Pose>) {
        let frames = self.frames(q);
        out.clear();
        out.extend(
            self.link_frames
                .iter()
                .map(|(frame, offset)| frames[*frame] * offset),
        );
    }

    /// Joint axes at `q` in the base frame: (point on the axis, unit direction).
    pub(crate) fn axes(
        &self,
        frames: &[Pose; MAX_DOF + 1],
    ) -> [(Vector3<f64>, Vector3<f64>); MAX_DOF] {
        let mut axes = [(Vector3::zeros(), Vector3::z()); MAX_DOF];
        for (k, seg) in self.segments.iter().enumerate() {
            // The joint frame equals frames[k+1] up to the joint motion, which
            // leaves both the axis direction and (for revolute joints) the
            // origin unchanged.
            let joint_frame = frames[k] * seg.origin;
            axes[k] = (
                joint_frame.translation.vector,
                joint_frame.rotation * seg.axis.into_inner(),
            );
        }
        axes
    }

    /// Geometric Jacobian in the base frame at the flange origin: rows 0–2
    /// linear velocity, rows 3–5 angular velocity; columns past
    /// [`Robot::dof`] are zero.
    pub fn jacobian(&self, q: &JointVector) -> Matrix6<f64> {
        let frames = self.frames(q);
        let flange = (frames[self.segments.len()] * self.last_from_flange)
            .translation
            .vector;
        let axes = self.axes(&frames);
        let mut jac = Matrix6::zeros();
        for (k, seg) in self.segments.iter().enumerate() {
            let (p, z) = axes[k];
            let (lin, ang) = match seg.kind {
                JointKind::Revolute | JointKind::Continuous => (z.cross(&(flange - p)), z),
                JointKind::Prismatic => (z, Vector3::zeros()),
            };
            jac.fixed_view_mut::<3, 1>(0, k).copy_from(&lin);
            jac.fixed_view_mut::<3, 1>(3, k).copy_from(&ang);
        }
        jac
    }

    /// Radii of action at `q` (thesis 6.6.1): entry `i` bounds how far any point
    /// of the links moved by joint `i` — their collision shapes, their origins,
    /// and a ball of radius `tool_extent_m` about the flange (tool, grasped
    /// object) — moves per radian of joint `i` while the other joints stand
    /// still: the largest distance of such a point from joint `i`'s axis
    /// (1 m/m for prismatic joints). Moving joint `i` alone by `Δ` moves no
    /// such point farther than `l_i·|Δ|`; for simultaneous small steps the
    /// seed's `Σ l_i |Δq_i|` holds to first order. For a bound valid for steps
    /// of any size use [`Robot::max_radii_of_action`].
    pub fn radii_of_action(&self, q: &JointVector, tool_extent_m: f64) -> JointVector {
        const MAX_SPHERES: usize = 32;
        let tool = tool_extent_m.max(0.0);
        let frames = self.frames(q);
        let axes = self.axes(&frames);
        let dof = self.segments.len();
        let flange = (frames[dof] * self.last_from_flange).translation.vector;
        // Sphere centres in the base frame, once for all joints.
        let mut centres = [(0usize, Vector3::zeros(), 0.0); MAX_SPHERES];
        let mut n = 0;
        for s in &self.spheres {
            if n == MAX_SPHERES {
                break;
            }
            let c = frames[s.frame] * nalgebra::Point3::from(s.center);
            centres[n] = (s.frame, c.coords, self.sphere_radius(s));
            n += 1;
        }
        let mut radii = [0.0; MAX_DOF];
        for (i, seg) in self.segments.iter().enumerate() {
            if seg.kind == JointKind::Prismatic {
                radii[i] = 1.0;
                continue;
            }
            let (p, u) = axes[i];
            let dist = |x: &Vector3<f64>| (x - p).cross(&u).norm();
            let mut r = dist(&flange) + tool;
            for (frame, c, radius) in &centres[..n] {
                if *frame > i {
                    r = r.max(dist(c) + radius);
                }
            }
            // More spheres than the fixed buffer holds (not for any shipped
            // robot): the rest the slow way.
            for s in self.spheres.iter().skip(n).filter(|s| s.frame > i) {
                let c = frames[s.frame] * nalgebra::Point3::from(s.center);
                r = r.max(dist(&c.coords) + self.sphere_radius(s));
            }
            radii[i] = r;
        }
        radii
    }

    /// Configuration-independent radii of action: entry `i` bounds the
    /// distance from joint `i`'s axis of every point moved by joint `i`, for
    /// every configuration (chain of link lengths from joint `i` outwards), so
    /// `Σ l_i |Δq_i|` bounds the motion of any point for steps of any size.
    pub fn max_radii_of_action(&self, tool_extent_m: f64) -> JointVector {
        let tool = tool_extent_m.max(0.0);
        let dof = self.segments.len();
        // reach[k]: bound on |x - P_k| for points x fixed in frames >= k,
        // P_k the origin of chain frame k.
        let mut reach = [0.0; MAX_DOF + 1];
        reach[dof] = self.last_from_flange.translation.vector.norm() + tool;
        for s in self.spheres.iter().filter(|s| s.frame == dof) {
            reach[dof] = f64::max(reach[dof], s.center.norm() + self.sphere_radius(s));
        }
        for k in (1..dof).rev() {
            let next = &self.segments[k];
            let mut step = next.origin.translation.vector.norm();
            if next.kind == JointKind::Prismatic {
                let lim = &self.joints[k].limits;
                step += lim.lower_rad.abs().max(lim.upper_rad.abs());
            }
            let mut r = step + reach[k + 1];
            for s in self.spheres.iter().filter(|s| s.frame == k) {
                r = r.max(s.center.norm() + self.sphere_radius(s));
            }
            reach[k] = r;
        }
        let mut radii = [0.0; MAX_DOF];
        for (i, seg) in self.segments.iter().enumerate() {
            radii[i] = if seg.kind == JointKind::Prismatic {
                1.0
            } else {
                reach[i + 1]
            };
        }
        radii
    }

    fn sphere_radius(&self, s: &BoundingSphere) -> f64 {
        if s.radius.is_nan() {
            self.mesh_bounding_radius_m
        } else {
            s.radius
        }
    }
}
