//! Errors of reading and configuring a robot model.

use std::path::PathBuf;

/// Why a robot model could not be built or changed. Every variant names the
/// URDF element (link or joint) or file at fault.
#[non_exhaustive]
#[derive(thiserror::Error, Debug)]
pub enum RobotError {
    /// The URDF file could not be read.
    #[error("cannot read `{}`: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// An error in a URDF file; the inner error names the element.
    #[error("{}: {source}", path.display())]
    InFile {
        /// The file.
        path: PathBuf,
        /// What is wrong in it.
        #[source]
        source: Box<RobotError>,
    },
    /// The text is not URDF that urdf-rs accepts (XML syntax, missing
    /// required attributes, malformed numbers).
    #[error("invalid URDF: {message}")]
    Parse {
        /// urdf-rs' message.
        message: String,
    },
    /// The robot has no links.
    #[error("URDF robot has no links")]
    NoLinks,
    /// Two links share a name.
    #[error("link `{link}` is defined twice")]
    DuplicateLink {
        /// The link name.
        link: String,
    },
    /// Two joints share a name.
    #[error("joint `{joint}` is defined twice")]
    DuplicateJoint {
        /// The joint name.
        joint: String,
    },
    /// A joint names a parent or child link that does not exist.
    #[error("joint `{joint}` names unknown {role} link `{link}`")]
    UnknownLink {
        /// The joint.
        joint: String,
        /// `"parent"` or `"child"`.
        role: &'static str,
        /// The missing link name.
        link: String,
    },
    /// A link is the child of more than one joint.
    #[error("link `{link}` is the child of several joints ({}): not a serial chain", joints.join(", "))]
    MultipleParents {
        /// The link.
        link: String,
        /// The joints naming it as child.
        joints: Vec<String>,
    },
    /// There is no single root link.
    #[error("expected exactly one root link (a link that is no joint's child), found: [{}]", roots.join(", "))]
    RootNotUnique {
        /// The root links found (empty when the joints form a cycle).
        roots: Vec<String>,
    },
    /// A link is not connected to the root (the joints form a cycle).
    #[error("link `{link}` is not connected to the root link `{root}`")]
    Disconnected {
        /// The link.
        link: String,
        /// The root link.
        root: String,
    },
    /// No tip link could be chosen: several leaves and none named `flange` or `tool0`.
    #[error("cannot choose the tip link among the leaves [{}]; name one `flange` or `tool0`", leaves.join(", "))]
    AmbiguousTip {
        /// The leaf links.
        leaves: Vec<String>,
    },
    /// A movable joint lies off the root-to-tip chain.
    #[error(
        "joint `{joint}` (to link `{link}`) is movable but off the chain from `{root}` to `{tip}`: not a serial chain"
    )]
    NonSerialChain {
        /// The movable joint off the chain.
        joint: String,
        /// Its child link.
        link: String,
        /// The root link.
        root: String,
        /// The tip link.
        tip: String,
    },
    /// A joint type this crate does not model.
    #[error("joint `{joint}` has unsupported type `{kind}`")]
    UnsupportedJointType {
        /// The joint.
        joint: String,
        /// The URDF joint type.
        kind: String,
    },
    /// A revolute or prismatic joint without `<limit>`.
    #[error("joint `{joint}` has no `<limit>` (lower, upper, velocity are required)")]
    MissingJointLimits {
        /// The joint.
        joint: String,
    },
    /// Joint limits that make no sense.
    #[error("joint `{joint}` has invalid limits: {reason}")]
    InvalidJointLimits {
        /// The joint.
        joint: String,
        /// What is wrong.
        reason: String,
    },
    /// A joint axis that is zero or not finite.
    #[error("joint `{joint}` has an invalid axis {axis:?}")]
    InvalidAxis {
        /// The joint.
        joint: String,
        /// The axis as written.
        axis: [f64; 3],
    },
    /// A joint origin with a value that is not finite.
    #[error("joint `{joint}` has a non-finite origin")]
    InvalidOrigin {
        /// The joint.
        joint: String,
    },
    /// Mimic joints are not modelled.
    #[error("joint `{joint}` mimics another joint, which is not supported")]
    MimicJoint {
        /// The joint.
        joint: String,
    },
    /// More movable joints than [`crate::MAX_DOF`].
    #[error("the chain has {count} movable joints ({}); at most {max} are supported", joints.join(", "))]
    TooManyJoints {
        /// How many.
        count: usize,
        /// The limit.
        max: usize,
        /// Their names.
        joints: Vec<String>,
    },
    /// The chain from root to tip has no movable joint.
    #[error("the chain from `{root}` to `{tip}` has no movable joint")]
    NoMovableJoints {
        /// The root link.
        root: String,
        /// The tip link.
        tip: String,
    },
    /// Collision geometry with a non-positive or non-finite size or pose.
    #[error("link `{link}` has invalid collision geometry: {reason}")]
    InvalidGeometry {
        /// The link.
        link: String,
        /// What is wrong.
        reason: String,
    },
    /// [`crate::Robot::set_acceleration_limits`] got the wrong number of values.
    #[error("expected {expected} acceleration limits, got {got}")]
    AccelerationLimitCount {
        /// The robot's number of joints.
        expected: usize,
        /// The number given.
        got: usize,
    },
    /// An acceleration limit that is not a positive finite number.
    #[error("acceleration limit {value} of joint `{joint}` is not positive and finite")]
    InvalidAccelerationLimit {
        /// The joint.
        joint: String,
        /// The value given.
        value: f64,
    },
    /// A limits side file (`limits.toml`) that is not valid TOML or has a
    /// value of the wrong type.
    #[error("invalid limits file: {message}")]
    LimitsFile {
        /// What is wrong, with the TOML parser's location when it has one.
        message: String,
    },
    /// A limits side file names a joint the robot does not have.
    #[error("limits file names unknown joint `{joint}`")]
    UnknownJoint {
        /// The joint name.
        joint: String,
    },
}
