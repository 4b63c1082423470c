//! coplan-robot: the robot model of coplan.
//!
//! A [`Robot`] is a serial kinematic chain read from URDF: the path from the
//! root link to the tip link (the unique leaf, or a link named `flange` or
//! `tool0`). It offers
//!
//! - forward kinematics ([`Robot::forward`], [`Robot::link_poses`]),
//! - inverse kinematics that returns *every* solution labelled with its
//!   [`KinematicState`] (thesis 2.3.3: the PUMA 560's triple arm/elbow/wrist),
//!   in closed form for PUMA-type geometry (two parallel shoulder/elbow axes
//!   perpendicular to the first axis, spherical wrist) and by damped least
//!   squares from several starts for every other chain,
//! - the geometric Jacobian in the base frame ([`Robot::jacobian`]),
//! - per-joint radii of action (thesis 6.6.1, "maximaler Wirkungsradius"):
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
mod ik;
mod kinematics;
mod model;
mod numeric;
mod state;

use nalgebra::{Unit, Vector3};

pub use error::RobotError;
pub use ik::{IkIter, IkSolution, IkSolutions};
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
}
