//! Time scaling (`skal`, thesis 4.3): one monotone, continuous time law shared
//! by both arms of a cooperating pair, as fast as the joint limits of both
//! robots and the task's real-time constraints allow.
//!
//! The input is a geometric path in *formal time* `s ∈ [0, 1]`: samples with
//! the joint vectors of both arms (and, for `SPEED`/`ACCELERATION`
//! constraints, the pose of the moving frame in its reference frame). The
//! output is a time law `t(s)` and the motion sampled at a controller rate:
//! both arms move along their paths with the same `s(t)`, which is the
//! synchronous-trajectory execution interface of the thesis (3.2.1, \[DKHM87\]).
//!
//! # Method
//!
//! Time-optimal path parameterisation by reachability analysis (TOPP-RA,
//! Pham & Pham 2018):
//!
//! 1. every path coordinate (joints, the moving frame's origin, its angular
//!    rate per unit `s`) is interpolated by a not-a-knot cubic spline through
//!    the samples, which gives `q'(s)` and `q''(s)`;
//! 2. on a grid over `s` (every sample interval subdivided, at least
//!    [`ScalingOptions::min_grid_segments`] segments) each constraint is linear in
//!    the state `x = ṡ²` and the control `u = s̈`
//!    (`|q'| √x ≤ v`, `|q' u + q'' x| ≤ a`, with `x(i+1) = x(i) + 2 Δs u(i)`),
//!    enforced at both ends of every segment (TOPP-RA's interpolation scheme,
//!    toppra's default);
//! 3. backward pass: the controllable sets `K(i)` (intervals of `x` from which
//!    rest at `s = 1` can be reached), computed exactly by eliminating `u`
//!    (Fourier–Motzkin in two variables);
//! 4. forward pass: from rest, the greatest `u` that keeps `x(i+1)` in `K(i+1)`;
//! 5. certification: the constraints are evaluated on the continuous law (at
//!    every segment's ends and interior points and every output sample); if
//!    the collocation left any of them above its limit, the law is stretched
//!    uniformly by the smallest factor that brings it back (velocities scale
//!    with `1/k`, accelerations with `1/k²`);
//! 6. `DURATION`: a minimum or exact duration stretches the fastest law
//!    uniformly to it; a maximum below the fastest duration is an error.
//!
//! Within a grid segment `u` is constant, so `s(t)` is quadratic in `t` and
//! `ṡ` is continuous: positions and velocities are continuous, accelerations
//! piecewise continuous, and the motion starts and ends at rest.
//!
//! # Sampling
//!
//! The law is sampled every `1 / rate_hz` seconds from `t = 0` (default
//! [`DEFAULT_RATE_HZ`] = 250 Hz, a 4 ms position-interface cycle); the final
//! sample is at exactly the duration, so the last interval may be shorter.
//! Each sample carries `s`, so that a caller can re-project it onto its own
//! path model (for example re-solve the closed chain at `s`).

#![forbid(unsafe_code)]

mod spline;
pub mod synthetic;
mod topp;

use serde::{Deserialize, Serialize};

pub use topp::scale;

/// The joint path the time scaling follows: per arm and joint, the
/// not-a-knot cubic spline through the samples over `s` (method step 1). A
/// caller checks with it what the timed samples will be between its path
/// samples (for example whether a closed chain still holds there) before
/// scaling.
#[derive(Clone, Debug)]
pub struct JointSplines {
    arms: [Vec<spline::Spline>; 2],
}

impl JointSplines {
    /// The splines through `path` (at least two samples, `s` strictly
    /// increasing, as [`ScalingProblem`] requires); `None` otherwise.
    pub fn new(path: &[PathSample]) -> Option<JointSplines> {
        if path.len() < 2
            || path
                .windows(2)
                .any(|w| w[1].s.partial_cmp(&w[0].s) != Some(std::cmp::Ordering::Greater))
        {
            return None;
        }
        let knots: Vec<f64> = path.iter().map(|p| p.s).collect();
        let arm = |a: usize| -> Option<Vec<spline::Spline>> {
            fn q(p: &PathSample, a: usize) -> &Vec<f64> {
                if a == 0 { &p.q1_rad } else { &p.q2_rad }
            }
            let dof = q(&path[0], a).len();
            if path.iter().any(|p| q(p, a).len() != dof) {
                return None;
            }
            Some(
                (0..dof)
                    .map(|j| {
                        let v: Vec<f64> = path.iter().map(|p| q(p, a)[j]).collect();
                        spline::Spline::new(&knots, &v)
                    })
                    .collect(),
            )
        };
        Some(JointSplines {
            arms: [arm(0)?, arm(1)?],
        })
    }

    /// Both arms' joint positions at `s` (rad).
    pub fn at(&self, s: f64) -> [Vec<f64>; 2] {
        [0, 1].map(|a| self.arms[a].iter().map(|sp| sp.eval(s).0).collect())
    }
}

/// The default controller rate (Hz): a 4 ms cycle, the usual period of
/// position-streaming robot interfaces.
pub const DEFAULT_RATE_HZ: f64 = 250.0;

/// The default least number of grid segments of the reachability analysis.
pub const DEFAULT_MIN_GRID_SEGMENTS: usize = 1000;

/// Which arm (the two robots of a cooperating pair).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Arm {
    /// The first robot (group 1).
    First,
    /// The second robot (group 2).
    Second,
}

impl Arm {
    /// 0 for [`Arm::First`], 1 for [`Arm::Second`].
    pub fn index(self) -> usize {
        match self {
            Arm::First => 0,
            Arm::Second => 1,
        }
    }

    fn from_index(i: usize) -> Arm {
        if i == 0 { Arm::First } else { Arm::Second }
    }
}

impl std::fmt::Display for Arm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Arm::First => f.write_str("arm 1"),
            Arm::Second => f.write_str("arm 2"),
        }
    }
}

/// The pose of the moving frame in its reference frame at one path sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FramePose {
    /// Origin position (m).
    pub position_m: [f64; 3],
    /// Orientation as a unit quaternion `(w, x, y, z)` (normalised on input).
    pub orientation_wxyz: [f64; 4],
}

/// One sample of the two-arm path in formal time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PathSample {
    /// Formal time `s ∈ [0, 1]`; strictly increasing over the path, first 0, last 1.
    pub s: f64,
    /// Joint positions of the first arm (rad or m for prismatic joints).
    pub q1_rad: Vec<f64>,
    /// Joint positions of the second arm.
    pub q2_rad: Vec<f64>,
    /// The moving frame's pose; needed only for `SPEED`/`ACCELERATION` constraints.
    pub frame: Option<FramePose>,
}

/// Velocity and acceleration limit of one joint (absolute values, > 0).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointRateLimit {
    /// Maximum |velocity| (rad/s, or m/s for prismatic joints).
    pub velocity_rad_s: f64,
    /// Maximum |acceleration| (rad/s², or m/s²).
    pub acceleration_rad_s2: f64,
}

/// The per-joint limits of one arm, in joint order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ArmLimits {
    /// One entry per joint.
    pub joints: Vec<JointRateLimit>,
}

/// A degree of freedom of the moving frame, along/about the reference frame's axes.
pub use coplan_values::Dof;

/// An upper bound on the absolute rate of one DOF of the moving frame
/// (m/s, rad/s for speeds; m/s², rad/s² for accelerations).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DofLimit {
    /// The DOF.
    pub dof: Dof,
    /// The bound (> 0).
    pub max: f64,
}

/// `DURATION` constraints (s). All optional; `exact_s` must lie within the bounds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DurationConstraint {
    /// Lower bound (`DURATION >= d`).
    pub min_s: Option<f64>,
    /// Upper bound (`DURATION <= d`).
    pub max_s: Option<f64>,
    /// Exact duration (`DURATION = d`, the thesis's "after exactly 20 s").
    pub exact_s: Option<f64>,
}

/// The task's real-time constraints (thesis 5.4), in SI units.
///
/// Speeds and accelerations concern the moving frame (its origin for the
/// magnitudes, its DOF along/about the reference frame's axes for
/// [`DofLimit`]s) and need [`PathSample::frame`] on every sample.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TaskConstraints {
    /// `SPEED <= v`: the origin's speed (m/s).
    pub max_speed_m_s: Option<f64>,
    /// `SPEED >= v`: the origin's speed (m/s) between the instant it first
    /// reaches `v` after the start and the last instant it has `v` before
    /// the end (the motion starts and ends at rest, so it cannot hold at the
    /// ends). Checked on the fastest (pointwise greatest) law; an error when
    /// the path forces the speed below it in between.
    pub min_speed_m_s: Option<f64>,
    /// `ACCELERATION <= a`: the magnitude of the origin's acceleration (m/s²).
    /// Enforced through a 32-sided inscribed polygon (at most 0.5 % conservative).
    pub max_acceleration_m_s2: Option<f64>,
    /// `SPEED(dof) <= v`.
    pub dof_speed: Vec<DofLimit>,
    /// `ACCELERATION(dof) <= a`.
    pub dof_acceleration: Vec<DofLimit>,
    /// `DURATION`.
    pub duration: DurationConstraint,
}

impl TaskConstraints {
    /// True when some constraint needs the moving frame's pose.
    pub fn needs_frame(&self) -> bool {
        self.max_speed_m_s.is_some()
            || self.min_speed_m_s.is_some()
            || self.max_acceleration_m_s2.is_some()
            || !self.dof_speed.is_empty()
            || !self.dof_acceleration.is_empty()
    }
}

/// Options of the scaling.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScalingOptions {
    /// Controller rate (Hz, > 0); default [`DEFAULT_RATE_HZ`].
    pub rate_hz: f64,
    /// Least number of grid segments (≥ 1); default [`DEFAULT_MIN_GRID_SEGMENTS`].
    /// Every interval between path samples is split into the same number of
    /// equal segments, so the grid contains every sample.
    pub min_grid_segments: usize,
    /// Most samples the trajectory may have ([`sample_count`]); a longer
    /// motion is refused before it is sampled. `None`: no bound.
    #[serde(default)]
    pub max_samples: Option<usize>,
}

/// Samples of a trajectory of `duration_s` at `rate_hz` (the ends included).
pub fn sample_count(duration_s: f64, rate_hz: f64) -> f64 {
    (duration_s * rate_hz).floor() + 2.0
}

impl Default for ScalingOptions {
    fn default() -> Self {
        ScalingOptions {
            rate_hz: DEFAULT_RATE_HZ,
            min_grid_segments: DEFAULT_MIN_GRID_SEGMENTS,
            max_samples: None,
        }
    }
}

/// The time law `t(s)` on the reachability grid (after all stretching).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimeLaw {
    /// Grid points in formal time, 0 to 1.
    pub s: Vec<f64>,
    /// Real time at each grid point (s), 0 to the duration, strictly increasing.
    pub time_s: Vec<f64>,
    /// `ṡ` at each grid point (1/s); 0 at both ends.
    pub sdot_per_s: Vec<f64>,
}

/// One controller sample of the synchronous motion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimedSample {
    /// Real time (s).
    pub time_s: f64,
    /// Formal time at this instant.
    pub s: f64,
    /// `ṡ` at this instant (1/s).
    pub sdot_per_s: f64,
    /// Joint positions of both arms (rad).
    pub q_rad: [Vec<f64>; 2],
    /// Joint velocities of both arms (rad/s).
    pub qd_rad_s: [Vec<f64>; 2],
    /// Joint accelerations of both arms (rad/s²); piecewise continuous.
    pub qdd_rad_s2: [Vec<f64>; 2],
}

/// The result of the scaling.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimedTrajectory {
    /// Duration of the fastest law under all limits (s), before `DURATION` stretching.
    pub fastest_duration_s: f64,
    /// Final duration (s).
    pub duration_s: f64,
    /// Uniform stretch applied for `DURATION` (`duration_s / fastest_duration_s`, ≥ 1).
    pub duration_stretch: f64,
    /// Uniform stretch the certification applied to the collocated law (≥ 1, usually 1 + O(Δs)).
    pub certification_stretch: f64,
    /// The controller rate (Hz).
    pub rate_hz: f64,
    /// The law on the grid.
    pub law: TimeLaw,
    /// The samples, first at `t = 0`, then every `1 / rate_hz`, last at `duration_s`.
    pub samples: Vec<TimedSample>,
}

/// The constraint a [`TimeScalingError`] or a limit refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Quantity {
    /// A joint velocity limit.
    JointVelocity,
    /// A joint acceleration limit.
    JointAcceleration,
    /// `SPEED` of the origin.
    Speed,
    /// `SPEED >= v` of the origin.
    MinSpeed,
    /// `ACCELERATION` of the origin.
    Acceleration,
    /// `SPEED(dof)`.
    DofSpeed(Dof),
    /// `ACCELERATION(dof)`.
    DofAcceleration(Dof),
    /// A `DURATION` bound.
    Duration,
    /// The controller rate.
    Rate,
}

impl std::fmt::Display for Quantity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Quantity::JointVelocity => f.write_str("joint velocity limit"),
            Quantity::JointAcceleration => f.write_str("joint acceleration limit"),
            Quantity::Speed => f.write_str("SPEED"),
            Quantity::MinSpeed => f.write_str("minimum SPEED"),
            Quantity::Acceleration => f.write_str("ACCELERATION"),
            Quantity::DofSpeed(d) => write!(f, "SPEED({d})"),
            Quantity::DofAcceleration(d) => write!(f, "ACCELERATION({d})"),
            Quantity::Duration => f.write_str("DURATION"),
            Quantity::Rate => f.write_str("controller rate"),
        }
    }
}

/// Why a path could not be scaled.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TimeScalingError {
    /// The trajectory would have more samples than `ScalingOptions::max_samples`.
    #[error("{duration_s:.3} s at {rate_hz} Hz would be {samples:.0} samples, more than {max}")]
    TooManySamples {
        /// The motion's duration (s).
        duration_s: f64,
        /// The controller rate (Hz).
        rate_hz: f64,
        /// The samples it would have.
        samples: f64,
        /// The bound.
        max: usize,
    },
    /// Fewer than two samples.
    #[error("the path has {count} samples; at least 2 are needed")]
    TooFewSamples {
        /// How many there are.
        count: usize,
    },
    /// The formal time does not run from 0 to 1.
    #[error("the path's formal time runs from {first} to {last}; it must run from 0 to 1")]
    FormalTimeRange {
        /// `s` of the first sample.
        first: f64,
        /// `s` of the last sample.
        last: f64,
    },
    /// `s` does not increase strictly.
    #[error("formal time does not increase at sample {index}: {previous} then {s}")]
    NonMonotoneFormalTime {
        /// The sample.
        index: usize,
        /// `s` of the sample before.
        previous: f64,
        /// `s` of this sample.
        s: f64,
    },
    /// A sample's joint vector does not have as many entries as the arm has limits.
    #[error("sample {index} has {found} joints for {arm}, whose limits have {expected}")]
    JointCountMismatch {
        /// The arm.
        arm: Arm,
        /// The sample.
        index: usize,
        /// Joints in the limits.
        expected: usize,
        /// Joints in the sample.
        found: usize,
    },
    /// A sample holds NaN or an infinity.
    #[error("sample {index} has a non-finite {what}")]
    NonFiniteSample {
        /// The sample.
        index: usize,
        /// Which value.
        what: &'static str,
    },
    /// A limit of a joint is not a positive finite number.
    #[error("joint {joint} of {arm} has {quantity} {value}; it must be positive and finite")]
    InvalidJointLimit {
        /// The arm.
        arm: Arm,
        /// Joint index (0-based).
        joint: usize,
        /// Which limit.
        quantity: Quantity,
        /// Its value.
        value: f64,
    },
    /// A task constraint or option is not a positive finite number.
    #[error("{quantity} is {value}; it must be positive and finite")]
    InvalidConstraint {
        /// Which constraint.
        quantity: Quantity,
        /// Its value.
        value: f64,
    },
    /// A `SPEED`/`ACCELERATION` constraint needs the moving frame's pose, which a sample lacks.
    #[error("sample {index} has no moving-frame pose, which {quantity} needs")]
    MissingFramePose {
        /// The sample.
        index: usize,
        /// The constraint needing it.
        quantity: Quantity,
    },
    /// A frame orientation is not a usable quaternion.
    #[error("sample {index} has an orientation quaternion of norm {norm}")]
    InvalidOrientation {
        /// The sample.
        index: usize,
        /// Its norm.
        norm: f64,
    },
    /// `DURATION` bounds contradict each other.
    #[error(
        "the DURATION constraints contradict each other: min {min_s:?} s, max {max_s:?} s, exact {exact_s:?} s"
    )]
    DurationBoundsContradict {
        /// Lower bound.
        min_s: Option<f64>,
        /// Upper bound.
        max_s: Option<f64>,
        /// Exact value.
        exact_s: Option<f64>,
    },
    /// The motion cannot be as fast as a `DURATION` maximum or exact value requires.
    #[error(
        "DURATION {requested_s} s is shorter than the fastest motion the limits allow, {fastest_s} s (limited by {limiting})"
    )]
    DurationTooShort {
        /// The requested maximum or exact duration.
        requested_s: f64,
        /// The fastest duration.
        fastest_s: f64,
        /// The constraint that is active most of the time on the fastest law.
        limiting: Limiting,
    },
    /// The origin's speed falls below the minimum speed between the ramps.
    #[error(
        "the origin's speed is {speed_m_s} m/s at formal time {s}, below the minimum SPEED {min_m_s} m/s"
    )]
    MinSpeedViolated {
        /// Formal time.
        s: f64,
        /// The speed there (m/s).
        speed_m_s: f64,
        /// The minimum (m/s).
        min_m_s: f64,
    },
    /// The reachability analysis found no way through (should not happen with positive limits).
    #[error("no admissible velocity at formal time {s}")]
    Unreachable {
        /// Formal time.
        s: f64,
    },
}

/// The constraint that limits a law, for error messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Limiting {
    /// Which kind.
    pub quantity: Quantity,
    /// The arm, for joint limits.
    pub arm: Option<Arm>,
    /// The joint index, for joint limits.
    pub joint: Option<usize>,
}

impl std::fmt::Display for Limiting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.arm, self.joint) {
            (Some(a), Some(j)) => write!(f, "the {} of joint {j} of {a}", self.quantity),
            _ => write!(f, "{}", self.quantity),
        }
    }
}

/// A complete scaling problem, serialisable: the exchange format of the
/// toppra comparison (`tests/toppra_compare.py`, see `docs/output-formats.md`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScalingProblem {
    /// A name for reports (a task name or a synthetic path's name).
    pub name: String,
    /// The path in formal time.
    pub path: Vec<PathSample>,
    /// Joint limits of both arms.
    pub limits: [ArmLimits; 2],
    /// Real-time constraints.
    pub constraints: TaskConstraints,
    /// Options.
    pub options: ScalingOptions,
}

impl ScalingProblem {
    /// [`scale`] on this problem.
    pub fn solve(&self) -> Result<TimedTrajectory, TimeScalingError> {
        scale(&self.path, &self.limits, &self.constraints, &self.options)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(s: f64, a: f64, b: f64) -> PathSample {
        PathSample {
            s,
            q1_rad: vec![a, 2.0 * a],
            q2_rad: vec![b],
            frame: None,
        }
    }

    /// The splines pass through the samples, reproduce a cubic in `s`
    /// (not-a-knot), and refuse paths whose `s` does not increase or whose
    /// arms change their joint count.
    #[test]
    fn joint_splines_interpolate_the_samples() {
        let cubic = |s: f64| 0.3 + s - 2.0 * s * s + 0.7 * s * s * s;
        let path: Vec<PathSample> = (0..=6)
            .map(|k| {
                let s = k as f64 / 6.0;
                sample(s, cubic(s), -s)
            })
            .collect();
        let sp = JointSplines::new(&path).unwrap();
        for p in &path {
            let q = sp.at(p.s);
            assert!((q[0][0] - p.q1_rad[0]).abs() < 1e-12);
            assert!((q[1][0] - p.q2_rad[0]).abs() < 1e-12);
        }
        for k in 0..50 {
            let s = k as f64 / 49.0;
            let q = sp.at(s);
            assert!((q[0][0] - cubic(s)).abs() < 1e-9, "{s}");
            assert!((q[0][1] - 2.0 * cubic(s)).abs() < 1e-9);
            assert!((q[1][0] + s).abs() < 1e-9);
        }
        assert!(JointSplines::new(&path[..1]).is_none());
        let mut back = path.clone();
        back[3].s = back[2].s;
        assert!(JointSplines::new(&back).is_none());
        let mut ragged = path;
        ragged[4].q2_rad.push(0.0);
        assert!(JointSplines::new(&ragged).is_none());
    }
}
