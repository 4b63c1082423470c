//! coplan-robot: the robot model of coplan.
//!
//! A [`Robot`] is a serial kinematic chain read from URDF: the path from the
//! root link to the tip link (the unique leaf, or a link named `flange` or
//! `tool0`). It offers
//!
//! - forward kinematics ([`Robot::forward`], [`Robot::link_poses`]),
//! - inverse kinematics that returns *every* solution labelled with its
//!   [`KinematicState`] (seed 2.3.3: the PUMA 560's triple arm/elbow/wrist),
//!   in closed form for PUMA-type geometry (two parallel shoulder/elbow axes
//!   perpendicular to the first axis, spherical wrist) and by damped least
//!   squares from several starts for every other chain,
//! - the geometric Jacobian in the base frame ([`Robot::jacobian`]),
//! - per-joint radii of action (seed 6.6.1, "maximaler Wirkungsradius"):
//!   [`Robot::radii_of_action`] at a configuration and
//!   [`Robot::max_radii_of_action`] for all configurations.
//!
//! Units are SI throughout (m, rad, s). Poses are named by their frames:
//! [`Robot::forward`] returns `base_from_flange`, where `base` is the root
//! link's frame.
//!
//! # Kinematic states
//!
//! The state function [`Robot::kinematic_state`] is purely geometric, so it
//! labels any joint vector, whichever solver produced it:
//!
//! - **arm** `right`/`left`: let `x'` be the wrist point's coordinate along the
//!   horizontal reach direction of the arm (perpendicular to joint 1's axis and
//!   to joint 2's axis). The arm is `right` when `x' >= 0` and the shoulder
//!   offset lies to the right of the reach direction (joint 1 axis = up), as on
//!   a human right arm; `left` otherwise. Without a shoulder offset,
//!   `right` means `x' >= 0`.
//! - **elbow** `above`/`below`: whether the elbow (joint 3's axis) lies above
//!   or below the line from the shoulder (joint 2's axis) to the wrist point,
//!   seen in the arm plane with joint 1's axis as up, for either reach sense.
//! - **wrist** `noflip`/`flip`: `sin(q5) >= 0` is `noflip`, `sin(q5) < 0` is
//!   `flip`.
//!
//! Ties (shoulder, elbow and wrist singularities) go to `right`, `above` and
//! `noflip`. The states are those of the VAL/Lee–Ziegler convention for the
//! PUMA 560; see `robots/puma560/README.md` for the derivation.

mod analytic;
mod error;
mod model;
mod numeric;
mod state;

use nalgebra::{Matrix6, Translation3, Unit, UnitQuaternion, Vector3};

pub use error::RobotError;
pub use state::{Arm, Elbow, KinematicState, ParseKinematicStateError, Wrist};

/// A rigid transform; name values by their frames (`base_from_flange`).
pub use coplan_values::Pose;

/// The largest number of movable joints a [`Robot`] may have.
pub const MAX_DOF: usize = 6;

/// Joint positions in rad (revolute) or m (prismatic); entries past
/// [`Robot::dof`] are unused and zero.
pub type JointVector = [f64; MAX_DOF];

/// Tolerance (rad or m) by which a joint value may lie outside its limits and
/// still count as inside; such values are clamped onto the limit.
pub const LIMIT_TOLERANCE: f64 = 1e-9;

/// What kind of motion a movable joint performs.
#[derive(Copy, Clone, PartialEq, Eq, Debug)]
pub enum JointKind {
    /// Rotation about the axis, with position limits.
    Revolute,
    /// Rotation about the axis without position limits.
    Continuous,
    /// Translation along the axis.
    Prismatic,
}

/// Limits of one movable joint, SI units.
#[derive(Copy, Clone, PartialEq, Debug)]
pub struct JointLimits {
    /// Lower position limit, rad (or m); `-inf` for continuous joints.
    pub lower_rad: f64,
    /// Upper position limit, rad (or m); `+inf` for continuous joints.
    pub upper_rad: f64,
    /// Velocity limit, rad/s (or m/s).
    pub velocity_rad_s: f64,
    /// Acceleration limit, rad/s² (or m/s²), when known (URDF before 1.2 has no
    /// place for it: see [`Robot::set_acceleration_limits`]).
    pub acceleration_rad_s2: Option<f64>,
    /// Effort limit, N·m (or N).
    pub effort: f64,
}

impl JointLimits {
    /// Whether `value` lies within the position limits (with
    /// [`LIMIT_TOLERANCE`]).
    pub fn contains(&self, value: f64) -> bool {
        value >= self.lower_rad - LIMIT_TOLERANCE && value <= self.upper_rad + LIMIT_TOLERANCE
    }
}

/// One movable joint of the chain, in chain order.
#[derive(Clone, PartialEq, Debug)]
pub struct Joint {
    /// The URDF joint name.
    pub name: String,
    /// Revolute, continuous or prismatic.
    pub kind: JointKind,
    /// Position, velocity, acceleration and effort limits.
    pub limits: JointLimits,
}

/// Collision geometry of a shape, in the shape's own frame.
#[derive(Clone, PartialEq, Debug)]
pub enum Geometry {
    /// A box centred on the shape frame.
    Box {
        /// Half the edge lengths along x, y, z, m.
        half_extents_m: Vector3<f64>,
    },
    /// A cylinder centred on the shape frame, its axis along local z (as in URDF).
    Cylinder {
        /// Radius, m.
        radius_m: f64,
        /// Full length along z, m.
        length_m: f64,
    },
    /// A sphere centred on the shape frame.
    Sphere {
        /// Radius, m.
        radius_m: f64,
    },
    /// A mesh file, as named in the URDF (not loaded by this crate).
    Mesh {
        /// The URDF `filename` attribute.
        path: String,
        /// Scale along x, y, z.
        scale: Vector3<f64>,
    },
}

impl Geometry {
    /// Radius of a sphere about the shape origin that contains the shape;
    /// `None` for meshes, whose vertices this crate does not read.
    pub fn bounding_radius_m(&self) -> Option<f64> {
        match self {
            Geometry::Box { half_extents_m } => Some(half_extents_m.norm()),
            Geometry::Cylinder { radius_m, length_m } => {
                Some((radius_m * radius_m + 0.25 * length_m * length_m).sqrt())
            }
            Geometry::Sphere { radius_m } => Some(*radius_m),
            Geometry::Mesh { .. } => None,
        }
    }
}

/// One collision primitive of a link. URDF capsules are stored as a cylinder
/// and two spheres (their exact union).
#[derive(Clone, PartialEq, Debug)]
pub struct CollisionShape {
    /// Pose of the shape in its link's frame.
    pub link_from_shape: Pose,
    /// The primitive.
    pub geometry: Geometry,
}

/// A link of the chain (or rigidly attached to it by fixed joints).
#[derive(Clone, PartialEq, Debug)]
pub struct Link {
    /// The URDF link name.
    pub name: String,
    /// Collision primitives, in URDF order.
    pub collision: Vec<CollisionShape>,
}

impl Link {
    /// The radius about the link's origin that holds its collision
    /// primitives (their offsets plus their bounding radii; a mesh counts
    /// with `mesh_radius_m`); 0 for a link without any.
    pub fn radius_about_origin_m(&self, mesh_radius_m: f64) -> f64 {
        self.collision
            .iter()
            .map(|c| {
                c.link_from_shape.translation.vector.norm()
                    + c.geometry.bounding_radius_m().unwrap_or(mesh_radius_m)
            })
            .fold(0.0, f64::max)
    }
}

/// One solution of [`Robot::inverse`].
#[derive(Copy, Clone, PartialEq, Debug)]
pub struct IkSolution {
    /// The kinematic state of `q` (equal to [`Robot::kinematic_state`]`(q)`
    /// away from singular configurations).
    pub state: KinematicState,
    /// The joint vector; each angle is the representative inside the joint's
    /// limits when there is one, else the one in `(-π, π]`.
    pub q: JointVector,
    /// Whether every joint lies within its position limits.
    pub within_limits: bool,
    /// The first joint (index into [`Robot::joints`]) outside its limits.
    pub violated_joint: Option<usize>,
}

/// Every solution of an inverse kinematics query, at most one per kinematic
/// state (so at most 8); stored inline, without heap allocation.
#[derive(Copy, Clone, Debug)]
pub struct IkSolutions {
    items: [IkSolution; 8],
    len: usize,
}

impl Default for IkSolutions {
    fn default() -> Self {
        let empty = IkSolution {
            state: KinematicState::default(),
            q: [0.0; MAX_DOF],
            within_limits: false,
            violated_joint: None,
        };
        IkSolutions {
            items: [empty; 8],
            len: 0,
        }
    }
}

impl IkSolutions {
    /// Number of solutions.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there is no solution (the pose is out of reach).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The solutions as a slice, in the order of [`KinematicState::ALL`].
    pub fn as_slice(&self) -> &[IkSolution] {
        &self.items[..self.len]
    }

    /// The solution in `state`, if the pose has one there.
    pub fn get(&self, state: KinematicState) -> Option<&IkSolution> {
        self.as_slice().iter().find(|s| s.state == state)
    }

    /// Iterates over `(state, q, within_limits)`.
    pub fn iter(&self) -> IkIter<'_> {
        IkIter {
            inner: self.as_slice().iter(),
        }
    }

    /// Keeps at most one solution per state (first wins) and sorts by state.
    fn push(&mut self, solution: IkSolution) {
        if self.len < self.items.len() && self.get(solution.state).is_none() {
            self.items[self.len] = solution;
            self.len += 1;
        }
    }

    /// Appends a solution whose state is known not to be present yet.
    fn push_unique(&mut self, solution: IkSolution) {
        if self.len < self.items.len() {
            self.items[self.len] = solution;
            self.len += 1;
        }
    }

    fn sort(&mut self) {
        self.items[..self.len].sort_by_key(|s| s.state);
    }
}

/// Iterator over `(state, q, within_limits)` of an [`IkSolutions`].
#[derive(Clone, Debug)]
pub struct IkIter<'a> {
    inner: std::slice::Iter<'a, IkSolution>,
}

impl Iterator for IkIter<'_> {
    type Item = (KinematicState, JointVector, bool);

    fn next(&mut self) -> Option<Self::Item> {
        self.inner.next().map(|s| (s.state, s.q, s.within_limits))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        self.inner.size_hint()
    }
}

impl ExactSizeIterator for IkIter<'_> {}

impl<'a> IntoIterator for &'a IkSolutions {
    type Item = (KinematicState, JointVector, bool);
    type IntoIter = IkIter<'a>;

    fn into_iter(self) -> IkIter<'a> {
        self.iter()
    }
}

/// Which inverse kinematics a robot uses.
#[derive(Copy, Clone, PartialEq, Eq, Debug)]
pub enum IkMethod {
    /// Closed form for PUMA-type geometry (detected from the URDF).
    Analytic,
    /// Damped least squares from a fixed set of starts.
    Numeric,
}

/// A movable joint's place in the chain.
#[derive(Clone, Debug)]
pub(crate) struct Segment {
    /// Joint frame in the previous movable frame (fixed joints folded in).
    pub origin: Pose,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    pub kind: JointKind,
}

/// A sphere containing one collision shape (or a link origin), fixed in one
/// chain frame; used for the radii of action.
#[derive(Copy, Clone, Debug)]
pub(crate) struct BoundingSphere {
    /// Chain frame: 0 = base, k = after movable joint k.
    pub frame: usize,
    pub center: Vector3<f64>,
    pub radius: f64,
}

/// A robot: a serial chain of up to [`MAX_DOF`] movable joints from a URDF.
#[derive(Clone, Debug)]
pub struct Robot {
    pub(crate) name: String,
    pub(crate) joints: Vec<Joint>,
    pub(crate) links: Vec<Link>,
    /// Per link: (chain frame, frame_from_link).
    pub(crate) link_frames: Vec<(usize, Pose)>,
    pub(crate) segments: Vec<Segment>,
    /// Flange in the last movable frame.
    pub(crate) last_from_flange: Pose,
    pub(crate) spheres: Vec<BoundingSphere>,
    pub(crate) mesh_bounding_radius_m: f64,
    pub(crate) analytic: Option<analytic::PumaSolver>,
    pub(crate) labels: state::StateGeometry,
    pub(crate) states: Vec<KinematicState>,
}

impl Robot {
    /// Reads a robot from URDF text. The chain runs from the root link to the
    /// tip link: a link named `flange` (or else `tool0`) when present, else the
    /// unique leaf. Links hanging off the chain are allowed when only fixed
    /// joints connect them.
    pub fn from_urdf_str(urdf: &str) -> Result<Robot, RobotError> {
        let parsed = urdf_rs::read_from_string(urdf).map_err(|e| RobotError::Parse {
            message: e.to_string(),
        })?;
        model::build(parsed)
    }

    /// Reads a robot from a URDF file; errors carry the file's path.
    pub fn from_urdf_file(path: &std::path::Path) -> Result<Robot, RobotError> {
        let text = std::fs::read_to_string(path).map_err(|source| RobotError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Robot::from_urdf_str(&text).map_err(|e| RobotError::InFile {
            path: path.to_path_buf(),
            source: Box::new(e),
        })
    }

    /// The URDF robot name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of movable joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The movable joints in chain order.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The links: the chain from root to tip, then links attached to it by
    /// fixed joints off the chain.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// Index of the link called `name` in [`Robot::links`].
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Index of the movable joint called `name` in [`Robot::joints`].
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Whether inverse kinematics is in closed form or numeric.
    pub fn ik_method(&self) -> IkMethod {
        if self.analytic.is_some() {
            IkMethod::Analytic
        } else {
            IkMethod::Numeric
        }
    }

    /// Drops the closed-form solver, so that [`Robot::inverse`] and friends use
    /// the numeric one (for comparisons and tests).
    pub fn force_numeric_ik(&mut self) {
        self.analytic = None;
    }

    /// For each link, the movable joints that move it: link `i` moves with
    /// joints `0..link_joint_count()[i]`.
    pub fn link_joint_count(&self, link: usize) -> usize {
        self.link_frames.get(link).map_or(0, |(frame, _)| *frame)
    }

    /// Sets the acceleration limits, one per joint, rad/s² (or m/s²).
    pub fn set_acceleration_limits(&mut self, rad_s2: &[f64]) -> Result<(), RobotError> {
        if rad_s2.len() != self.joints.len() {
            return Err(RobotError::AccelerationLimitCount {
                expected: self.joints.len(),
                got: rad_s2.len(),
            });
        }
        if let Some((i, v)) = rad_s2
            .iter()
            .enumerate()
            .find(|(_, v)| !(v.is_finite() && **v > 0.0))
        {
            return Err(RobotError::InvalidAccelerationLimit {
                joint: self.joints[i].name.clone(),
                value: *v,
            });
        }
        for (joint, a) in self.joints.iter_mut().zip(rad_s2) {
            joint.limits.acceleration_rad_s2 = Some(*a);
        }
        Ok(())
    }

    /// Applies a limits side file (like `robots/puma560/limits.toml`): tables
    /// `[joints.<joint name>]` with an optional `acceleration_rad_s2` (other
    /// keys, such as `jerk_rad_s3`, are accepted and ignored here). Nothing is
    /// changed when the file has an error.
    pub fn apply_limits_toml(&mut self, text: &str) -> Result<(), RobotError> {
        let bad = |message: String| RobotError::LimitsFile { message };
        let table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| bad(e.to_string()))?;
        let mut updates = Vec::new();
        if let Some(joints) = table.get("joints") {
            let joints = joints
                .as_table()
                .ok_or_else(|| bad("`joints` must be a table".into()))?;
            for (name, entry) in joints {
                let index = self
                    .joint_index(name)
                    .ok_or_else(|| RobotError::UnknownJoint {
                        joint: name.clone(),
                    })?;
                let entry = entry
                    .as_table()
                    .ok_or_else(|| bad(format!("`joints.{name}` must be a table")))?;
                if let Some(v) = entry.get("acceleration_rad_s2") {
                    let value = v
                        .as_float()
                        .or_else(|| v.as_integer().map(|i| i as f64))
                        .ok_or_else(|| {
                            bad(format!(
                                "`joints.{name}.acceleration_rad_s2` must be a number"
                            ))
                        })?;
                    if !(value.is_finite() && value > 0.0) {
                        return Err(RobotError::InvalidAccelerationLimit {
                            joint: name.clone(),
                            value,
                        });
                    }
                    updates.push((index, value));
                }
            }
        }
        for (index, value) in updates {
            self.joints[index].limits.acceleration_rad_s2 = Some(value);
        }
        Ok(())
    }

    /// Sets the radius of a sphere about each mesh shape's origin that
    /// contains the mesh, m (default 0). This crate does not read meshes; the
    /// radii of action use this value for them.
    pub fn set_mesh_bounding_radius(&mut self, radius_m: f64) {
        if radius_m.is_finite() && radius_m >= 0.0 {
            self.mesh_bounding_radius_m = radius_m;
        }
    }

    /// Whether every joint of `q` lies within its position limits.
    pub fn within_limits(&self, q: &JointVector) -> bool {
        self.first_violated_joint(q).is_none()
    }

    /// The first joint of `q` outside its position limits.
    pub fn first_violated_joint(&self, q: &JointVector) -> Option<usize> {
        self.joints
            .iter()
            .enumerate()
            .find(|(i, j)| !j.limits.contains(q[*i]))
            .map(|(i, _)| i)
    }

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

    /// Radii of action at `q` (seed 6.6.1): entry `i` bounds how far any point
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

    /// Every inverse kinematics solution of `base_from_flange`, at most one per
    /// kinematic state, each flagged whether it lies within the joint limits.
    /// Empty when the pose is out of reach.
    pub fn inverse(&self, base_from_flange: &Pose) -> IkSolutions {
        let mut out = IkSolutions::default();
        match &self.analytic {
            Some(solver) => solver.solve_all(self, base_from_flange, &mut out),
            None => numeric::solve(self, base_from_flange, None, None, &mut out),
        }
        out.sort();
        out
    }

    /// The solution in `state`, whether or not it lies within the limits.
    pub fn solve_in_state(
        &self,
        base_from_flange: &Pose,
        state: KinematicState,
    ) -> Option<IkSolution> {
        match &self.analytic {
            Some(solver) => solver.solve_one(self, base_from_flange, state),
            None => {
                let mut out = IkSolutions::default();
                numeric::solve(self, base_from_flange, Some(state), None, &mut out);
                out.get(state).copied()
            }
        }
    }

    /// The joint vector reaching `base_from_flange` in `state`, if there is one
    /// and it lies within the joint limits.
    pub fn inverse_in_state(
        &self,
        base_from_flange: &Pose,
        state: KinematicState,
    ) -> Option<JointVector> {
        self.solve_in_state(base_from_flange, state)
            .filter(|s| s.within_limits)
            .map(|s| s.q)
    }

    /// Like [`Robot::inverse_in_state`], but among the representatives of each
    /// angle modulo 2π within the limits picks the one nearest `reference`
    /// (for continuity along a path; matters for joints with more than 360°).
    pub fn inverse_in_state_near(
        &self,
        base_from_flange: &Pose,
        state: KinematicState,
        reference: &JointVector,
    ) -> Option<JointVector> {
        let solution = match &self.analytic {
            Some(solver) => solver.solve_one(self, base_from_flange, state),
            None => {
                let mut out = IkSolutions::default();
                numeric::solve(
                    self,
                    base_from_flange,
                    Some(state),
                    Some(reference),
                    &mut out,
                );
                out.get(state).copied()
            }
        }?;
        let mut q = solution.q;
        for (i, joint) in self.joints.iter().enumerate() {
            if joint.kind == JointKind::Prismatic {
                continue;
            }
            q[i] = nearest_representative(q[i], reference[i], &joint.limits)?;
        }
        Some(q)
    }

    /// The kinematic state of `q` (deterministic; agrees with the labels of
    /// [`Robot::inverse`] away from singular configurations).
    pub fn kinematic_state(&self, q: &JointVector) -> KinematicState {
        match &self.analytic {
            Some(solver) => solver.state_of(q),
            None => self.labels.state_of(self, q),
        }
    }

    /// The joint limits `lower..upper` narrowed to what `state` allows.
    ///
    /// A kinematic state is bounded by singular configurations, and for a
    /// solver-backed (PUMA-type) arm two of its terms depend on one joint
    /// each: the wrist term on joint 5 only (`sin q5`), the elbow term, given
    /// the arm term, on joint 3 only. Inside `state` those joints can therefore move only
    /// within the part of their limits where the term matches; this returns
    /// the largest such contiguous interval (exact to 1e-9 rad) for joints 3
    /// and 5 and the limits unchanged for the other joints (the arm term
    /// depends on joints 2 and 3 together and is not a joint interval). A
    /// path that stays in one state never crosses these bounds, so a planner
    /// can treat them as joint limits (its repulsive potential then keeps the
    /// arm away from the wrist and elbow singularities). Robots without an
    /// analytic solver get the limits unchanged. When the state's term does
    /// not occur inside the limits at all, the joint's interval is empty
    /// (`lower == upper`, at the upper limit).
    pub fn limits_in_state(
        &self,
        state: KinematicState,
        lower: &JointVector,
        upper: &JointVector,
    ) -> (JointVector, JointVector) {
        let (mut lo, mut hi) = (*lower, *upper);
        if self.analytic.is_none() || self.dof() < 6 {
            return (lo, hi);
        }
        let matches = |joint: usize, v: f64| {
            let mut q = [0.0; 6];
            q[joint] = v;
            let s = self.kinematic_state(&q);
            match joint {
                // The elbow term is named in the arm plane: reaching the other
                // way round (the other arm term) swaps above and below for the
                // same joint-3 angle.
                2 => (s.elbow() == state.elbow()) == (s.arm() == state.arm()),
                _ => s.wrist() == state.wrist(),
            }
        };
        for joint in [2, 4] {
            let (a, b) = (lower[joint], upper[joint]);
            if !(a.is_finite() && b.is_finite() && b > a) {
                continue;
            }
            let (l, h) = largest_matching_run(a, b, |v| matches(joint, v));
            lo[joint] = l;
            hi[joint] = h;
        }
        (lo, hi)
    }

    /// All kinematic states this robot distinguishes, sorted.
    pub fn kinematic_states(&self) -> &[KinematicState] {
        &self.states
    }

    /// Fits every angle of `q` into the limits modulo 2π (see `fit_angle`)
    /// and reports the first joint that does not fit.
    pub(crate) fn fit(&self, q: &mut JointVector) -> Option<usize> {
        let mut violated = None;
        for (i, (joint, value)) in self.joints.iter().zip(q.iter_mut()).enumerate() {
            let (v, ok) = fit_angle(*value, &joint.limits, joint.kind);
            *value = v;
            if !ok && violated.is_none() {
                violated = Some(i);
            }
        }
        violated
    }
}

/// Wraps an angle into `(-π, π]`.
pub(crate) fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if a > -PI && a <= PI {
        return a;
    }
    let mut w = a.rem_euclid(TAU);
    if w > PI {
        w -= TAU;
    }
    w
}

/// Maps an angle into the joint's limits modulo 2π: the representative in
/// `(-π, π]` when it is inside, else the inside one nearest the middle of the
/// range; `(wrapped, false)` when none is inside.
fn fit_angle(angle: f64, limits: &JointLimits, kind: JointKind) -> (f64, bool) {
    use std::f64::consts::TAU;
    if kind == JointKind::Prismatic {
        return (angle, limits.contains(angle));
    }
    if !angle.is_finite() {
        return (angle, false);
    }
    let clamp = |v: f64| v.clamp(limits.lower_rad, limits.upper_rad);
    let w = wrap_angle(angle);
    if limits.contains(w) {
        return (clamp(w), true);
    }
    let mid = if limits.lower_rad.is_finite() && limits.upper_rad.is_finite() {
        0.5 * (limits.lower_rad + limits.upper_rad)
    } else {
        0.0
    };
    let candidate = w + TAU * ((mid - w) / TAU).round();
    for c in [candidate, candidate - TAU, candidate + TAU] {
        if limits.contains(c) {
            return (clamp(c), true);
        }
    }
    (w, false)
}

fn nearest_representative(angle: f64, reference: f64, limits: &JointLimits) -> Option<f64> {
    use std::f64::consts::TAU;
    let reference = if reference.is_finite() {
        reference
    } else {
        0.0
    };
    let base = angle + TAU * ((reference - angle) / TAU).round();
    let mut best: Option<f64> = None;
    for c in [
        base,
        base - TAU,
        base + TAU,
        base - 2.0 * TAU,
        base + 2.0 * TAU,
    ] {
        if limits.contains(c) && best.is_none_or(|b| (c - reference).abs() < (b - reference).abs())
        {
            best = Some(c.clamp(limits.lower_rad, limits.upper_rad));
        }
    }
    best
}

/// The largest contiguous sub-interval of `[a, b]` on which `matches` holds,
/// assuming `matches` changes value only finitely often (found on a grid of
/// 256 cells, its ends refined by bisection to 1e-9); `(b, b)` when no grid
/// point matches.
fn largest_matching_run(a: f64, b: f64, matches: impl Fn(f64) -> bool) -> (f64, f64) {
    const CELLS: usize = 256;
    let at = |i: usize| a + (b - a) * i as f64 / CELLS as f64;
    let hits: Vec<bool> = (0..=CELLS).map(|i| matches(at(i))).collect();
    let mut best: Option<(usize, usize)> = None;
    let mut i = 0;
    while i <= CELLS {
        if hits[i] {
            let start = i;
            while i < CELLS && hits[i + 1] {
                i += 1;
            }
            if best.is_none_or(|(s, e)| i - start > e - s) {
                best = Some((start, i));
            }
        }
        i += 1;
    }
    let Some((s, e)) = best else {
        return (b, b);
    };
    // Refine a boundary between a matching grid point `inside` and a
    // non-matching one `outside`.
    let refine = |mut inside: f64, mut outside: f64| {
        while (outside - inside).abs() > 1e-9 {
            let mid = 0.5 * (inside + outside);
            if matches(mid) {
                inside = mid;
            } else {
                outside = mid;
            }
        }
        inside
    };
    let lo = if s == 0 { a } else { refine(at(s), at(s - 1)) };
    let hi = if e == CELLS {
        b
    } else {
        refine(at(e), at(e + 1))
    };
    (lo, hi)
}
