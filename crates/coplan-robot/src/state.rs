//! Kinematic states (thesis 2.3.3) and the geometric state function.

use std::fmt;
use std::str::FromStr;

use nalgebra::{Unit, UnitQuaternion, Vector3};

use crate::{JointKind, JointVector, Robot};

/// Arm term of the kinematic state: on which side the arm reaches.
#[derive(Copy, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Debug, Default)]
pub enum Arm {
    /// Reaching like a human right arm (PUMA "righty").
    #[default]
    Right,
    /// Reaching like a human left arm (PUMA "lefty").
    Left,
}

/// Elbow term of the kinematic state.
#[derive(Copy, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Debug, Default)]
pub enum Elbow {
    /// Elbow above the shoulder–wrist line.
    #[default]
    Above,
    /// Elbow below the shoulder–wrist line.
    Below,
}

/// Wrist term of the kinematic state.
#[derive(Copy, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Debug, Default)]
pub enum Wrist {
    /// `sin(q5) >= 0`.
    #[default]
    NoFlip,
    /// `sin(q5) < 0`.
    Flip,
}

/// The kinematic state of a configuration: the thesis's triple
/// (arm, elbow, wrist), shown as `right/above/noflip`. Robots with fewer than
/// three (five) joints only use the default arm and elbow (wrist) terms.
#[derive(Copy, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Debug, Default)]
pub struct KinematicState {
    arm: Arm,
    elbow: Elbow,
    wrist: Wrist,
}

impl KinematicState {
    /// All eight states, in sorted order (the order of [`KinematicState::index`]).
    pub const ALL: [KinematicState; 8] = {
        let mut all = [KinematicState {
            arm: Arm::Right,
            elbow: Elbow::Above,
            wrist: Wrist::NoFlip,
        }; 8];
        let mut i = 0;
        while i < 8 {
            all[i] = KinematicState::from_index_const(i);
            i += 1;
        }
        all
    };

    /// The state with the given terms.
    pub const fn new(arm: Arm, elbow: Elbow, wrist: Wrist) -> Self {
        KinematicState { arm, elbow, wrist }
    }

    /// The arm term.
    pub const fn arm(&self) -> Arm {
        self.arm
    }

    /// The elbow term.
    pub const fn elbow(&self) -> Elbow {
        self.elbow
    }

    /// The wrist term.
    pub const fn wrist(&self) -> Wrist {
        self.wrist
    }

    /// A dense index in `0..8` (arm major, wrist minor), equal to the position
    /// in [`KinematicState::ALL`].
    pub const fn index(&self) -> usize {
        (self.arm as usize) * 4 + (self.elbow as usize) * 2 + (self.wrist as usize)
    }

    /// The state with [`KinematicState::index`] `i`, if `i < 8`.
    pub const fn from_index(i: usize) -> Option<Self> {
        if i < 8 {
            Some(Self::from_index_const(i))
        } else {
            None
        }
    }

    const fn from_index_const(i: usize) -> Self {
        KinematicState {
            arm: if i & 4 == 0 { Arm::Right } else { Arm::Left },
            elbow: if i & 2 == 0 {
                Elbow::Above
            } else {
                Elbow::Below
            },
            wrist: if i & 1 == 0 {
                Wrist::NoFlip
            } else {
                Wrist::Flip
            },
        }
    }
}

impl fmt::Display for Arm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Arm::Right => "right",
            Arm::Left => "left",
        })
    }
}

impl fmt::Display for Elbow {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Elbow::Above => "above",
            Elbow::Below => "below",
        })
    }
}

impl fmt::Display for Wrist {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Wrist::NoFlip => "noflip",
            Wrist::Flip => "flip",
        })
    }
}

impl fmt::Display for KinematicState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}/{}", self.arm, self.elbow, self.wrist)
    }
}

/// Error of parsing a [`KinematicState`] from text like `right/above/noflip`.
#[non_exhaustive]
#[derive(thiserror::Error, Debug, Clone, PartialEq, Eq)]
#[error("`{text}` is not a kinematic state (expected arm/elbow/wrist, e.g. `right/above/noflip`)")]
pub struct ParseKinematicStateError {
    /// The text given.
    pub text: String,
}

impl FromStr for KinematicState {
    type Err = ParseKinematicStateError;

    /// Parses `arm/elbow/wrist` with arm `right|left`, elbow `above|below`,
    /// wrist `noflip|flip` (case-insensitive).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let err = || ParseKinematicStateError { text: s.to_owned() };
        let lower = s.trim().to_ascii_lowercase();
        let mut parts = lower.split('/');
        let (Some(a), Some(e), Some(w), None) =
            (parts.next(), parts.next(), parts.next(), parts.next())
        else {
            return Err(err());
        };
        let arm = match a.trim() {
            "right" => Arm::Right,
            "left" => Arm::Left,
            _ => return Err(err()),
        };
        let elbow = match e.trim() {
            "above" => Elbow::Above,
            "below" => Elbow::Below,
            _ => return Err(err()),
        };
        let wrist = match w.trim() {
            "noflip" => Wrist::NoFlip,
            "flip" => Wrist::Flip,
            _ => return Err(err()),
        };
        Ok(KinematicState { arm, elbow, wrist })
    }
}

/// Builds a state from the geometric quantities of the state function.
///
/// `forward`: the wrist point's reach coordinate `x' >= 0`;
/// `offset_positive`: the shoulder offset lies along `+y'`;
/// `elbow_cross_nonneg`: `cross2(w − s, e − s) >= 0` in the arm plane;
/// `sin_q5_nonneg`: `sin(q5) >= 0`.
pub(crate) fn classify(
    forward: bool,
    offset_positive: bool,
    elbow_cross_nonneg: bool,
    sin_q5_nonneg: bool,
) -> KinematicState {
    KinematicState {
        arm: if forward != offset_positive {
            Arm::Right
        } else {
            Arm::Left
        },
        elbow: if elbow_cross_nonneg == forward {
            Elbow::Above
        } else {
            Elbow::Below
        },
        wrist: if sin_q5_nonneg {
            Wrist::NoFlip
        } else {
            Wrist::Flip
        },
    }
}

/// Constants of the geometric state function, from the zero configuration.
#[derive(Clone, Debug)]
pub(crate) struct StateGeometry {
    /// Joint 1 axis (unit) and a point on it, base frame.
    u1: Unit<Vector3<f64>>,
    p1: Vector3<f64>,
    /// Reach direction `x'` at q1 = 0.
    x0: Vector3<f64>,
    offset_positive: bool,
    has_arm: bool,
    has_wrist: bool,
}

impl Default for StateGeometry {
    fn default() -> Self {
        StateGeometry {
            u1: Vector3::z_axis(),
            p1: Vector3::zeros(),
            x0: Vector3::x(),
            offset_positive: false,
            has_arm: false,
            has_wrist: false,
        }
    }
}

/// Offsets smaller than this (m) count as no shoulder offset.
pub(crate) const OFFSET_EPS: f64 = 1e-9;

impl StateGeometry {
    pub(crate) fn new(robot: &Robot) -> Self {
        let dof = robot.dof();
        let revolute = |k: usize| {
            robot
                .segments
                .get(k)
                .is_some_and(|s| s.kind != JointKind::Prismatic)
        };
        let has_arm = dof >= 3 && revolute(0) && revolute(1) && revolute(2);
        let has_wrist = dof >= 5 && revolute(4);
        let q0 = [0.0; crate::MAX_DOF];
        let frames = robot.frames(&q0);
        let axes = robot.axes(&frames);
        let (p1, u1v) = axes[0];
        let u1 = Unit::new_normalize(u1v);
        let mut y0 = if dof >= 2 { axes[1].1 } else { Vector3::y() };
        y0 -= u1.into_inner() * y0.dot(&u1);
        if y0.norm() < 1e-9 {
            // joint 2 parallel to joint 1: any direction perpendicular to u1
            let t = if u1.x.abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            };
            y0 = u1.cross(&t);
        }
        let y0 = y0.normalize();
        let x0 = y0.cross(&u1);
        let w0 = wrist_point(robot, &frames, &axes);
        let b = (w0 - p1).dot(&y0);
        StateGeometry {
            u1,
            p1,
            x0,
            offset_positive: b > OFFSET_EPS,
            has_arm,
            has_wrist,
        }
    }

    /// The kinematic state of `q` from forward kinematics.
    pub(crate) fn state_of(&self, robot: &Robot, q: &JointVector) -> KinematicState {
        let frames = robot.frames(q);
        let axes = robot.axes(&frames);
        let (forward, cross_nonneg) = if self.has_arm {
            let w = wrist_point(robot, &frames, &axes);
            let x = UnitQuaternion::from_axis_angle(&self.u1, q[0]) * self.x0;
            let forward = (w - self.p1).dot(&x) >= 0.0;
            let (s, y) = axes[1];
            let e = axes[2].0;
            let cross2 = -(w - s).cross(&(e - s)).dot(&y);
            (forward, cross2 >= 0.0)
        } else {
            (true, true)
        };
        let sin5 = if self.has_wrist {
            q[4].sin() >= 0.0
        } else {
            true
        };
        if self.has_arm {
            classify(forward, self.offset_positive, cross_nonneg, sin5)
        } else {
            classify(true, false, true, sin5)
        }
    }

    /// The states this robot distinguishes.
    pub(crate) fn states(&self, _analytic: bool) -> Vec<KinematicState> {
        KinematicState::ALL
            .iter()
            .copied()
            .filter(|s| {
                (self.has_arm || (s.arm == Arm::Right && s.elbow == Elbow::Above))
                    && (self.has_wrist || s.wrist == Wrist::NoFlip)
            })
            .collect()
    }
}

/// The wrist point: the origin of joint 5 (on its axis) for chains with five
/// or more joints, else the flange origin.
fn wrist_point(
    robot: &Robot,
    frames: &[crate::Pose; crate::MAX_DOF + 1],
    axes: &[(Vector3<f64>, Vector3<f64>); crate::MAX_DOF],
) -> Vector3<f64> {
    if robot.dof() >= 5 {
        axes[4].0
    } else {
        (frames[robot.dof()] * robot.last_from_flange)
            .translation
            .vector
    }
}
