//! The configuration space 2b of thesis 6.3: object pose × formal time ×
//! composite kinematic state.
//!
//! A [`Config`] always carries the *full* object pose (`x, y, z` in metres,
//! `rx, ry, rz` in radians) and the formal time `t ∈ [0, 1]`; the
//! [`StateSpace`] says which of the pose DOF are free. DOF fixed by value
//! constraints (thesis 6.6.6, `TZ = 1027`, `RX = 0`) keep their value in every
//! configuration the planner produces, so a world can read the pose without
//! knowing which DOF were free.
//!
//! # Rotation parameterisation
//!
//! `rx, ry, rz` are fixed-axis roll–pitch–yaw angles: the object's rotation
//! is `R = Rz(rz) · Ry(ry) · Rx(rx)`, the Paul convention of the language's
//! pose literals, converted by [`coplan_values::pose`] alone. The planner treats the
//! three angles as coordinates (straight interpolation, component
//! distances as in thesis 6.6.3) and leaves them unwrapped; only the rotational
//! sliding step of appendix D composes rotations on SO(3) and converts back to
//! the angle triple nearest to the previous one.
//!
//! # Metric
//!
//! Distances between configurations (attractive potential, progress of a step,
//! nearest neighbours, path length) use a weighted Euclidean metric in metres:
//! translations count 1:1, rotations by [`StateSpace::rotation_scale_m_per_rad`]
//! (a characteristic object radius), formal time by
//! [`StateSpace::time_scale_m`]. The guard layer is *not* measured in this
//! metric but by the world ([`crate::MotionValidator`]).

use coplan_values::{dofs_from_pose, pose_from_dofs};
use nalgebra::{Isometry3, Rotation3, Vector3};
use serde::Serialize;

use crate::region::{DependentDof, MarginConstraint};
use crate::result::ProblemError;

/// Number of object-pose DOF.
pub const POSE_DOF: usize = 6;
/// Number of coordinates of a configuration (pose DOF plus formal time).
pub const COORDS: usize = 7;
/// Index of the formal time among the coordinates.
pub const TIME: usize = 6;

/// One DOF of the object pose (world_from_object), in the order of the
/// language's pose literal `(x, y, z, rx, ry, rz)`: translations in metres,
/// rotations in radians.
pub use coplan_values::Dof;

/// A coordinate of a configuration: a pose DOF or the formal time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub enum Coordinate {
    /// An object-pose DOF.
    Pose(Dof),
    /// The formal time `t ∈ [0, 1]`.
    Time,
}

impl Coordinate {
    /// Coordinate index (0..7, time is 6).
    pub fn index(self) -> usize {
        match self {
            Coordinate::Pose(d) => d.index(),
            Coordinate::Time => TIME,
        }
    }
}

/// Index of an admissible composite kinematic state `k1 × k2` (thesis 6.1.1);
/// the world defines what the index means.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct KinematicStateIndex(pub usize);

/// A configuration: the full object pose and the formal time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Config {
    /// `x, y, z` (m) and `rx, ry, rz` (rad, roll–pitch–yaw, see module docs).
    pub pose: [f64; POSE_DOF],
    /// Formal time, `0 ≤ t ≤ 1`.
    pub t: f64,
}

impl Config {
    /// A configuration from a pose array and a formal time.
    pub fn new(pose: [f64; POSE_DOF], t: f64) -> Self {
        Self { pose, t }
    }

    /// A configuration from a world_from_object isometry and a formal time.
    pub fn from_isometry(world_from_object: &Isometry3<f64>, t: f64) -> Self {
        Self::new(dofs_from_pose(world_from_object), t)
    }

    /// Coordinate `i` (0..7; 6 is time).
    pub fn coord(&self, i: usize) -> f64 {
        if i == TIME { self.t } else { self.pose[i] }
    }

    /// Sets coordinate `i` (0..7; 6 is time).
    pub fn set_coord(&mut self, i: usize, v: f64) {
        if i == TIME {
            self.t = v;
        } else {
            self.pose[i] = v;
        }
    }

    /// The value of one pose DOF.
    pub fn get(&self, dof: Dof) -> f64 {
        self.pose[dof.index()]
    }

    /// The object origin in world coordinates, metres.
    pub fn translation_m(&self) -> Vector3<f64> {
        Vector3::new(self.pose[0], self.pose[1], self.pose[2])
    }

    /// The object rotation `Rz(rz) · Ry(ry) · Rx(rx)`.
    pub fn rotation(&self) -> Rotation3<f64> {
        coplan_values::rotation_matrix_from_rpy(self.pose[3], self.pose[4], self.pose[5])
    }

    /// The object pose as world_from_object.
    pub fn isometry(&self) -> Isometry3<f64> {
        pose_from_dofs(&self.pose)
    }

    /// The point at fraction `lambda` of the straight line from `self` to `other`
    /// (coordinate-wise, angles included).
    pub fn lerp(&self, other: &Config, lambda: f64) -> Config {
        let mut out = *self;
        for i in 0..COORDS {
            out.set_coord(i, self.coord(i) + lambda * (other.coord(i) - self.coord(i)));
        }
        out
    }

    /// Whether every coordinate is finite.
    pub fn is_finite(&self) -> bool {
        self.pose.iter().all(|v| v.is_finite()) && self.t.is_finite()
    }
}

/// A range constraint on one coordinate (thesis 6.6.6: `DOF < c`, `DOF > c`).
///
/// Steps into configurations outside the range are rejected before the
/// validity check, as if they collided; with
/// [`crate::LocalOptions::range_potential`] the constraint also enters the
/// repulsive potential (thesis 6.9).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RangeConstraint {
    /// The constrained coordinate.
    pub coordinate: Coordinate,
    /// Lower bound (exclusive), if any, in the coordinate's unit.
    pub lower: Option<f64>,
    /// Upper bound (exclusive), if any, in the coordinate's unit.
    pub upper: Option<f64>,
}

impl RangeConstraint {
    /// Whether `q` satisfies the constraint.
    pub fn holds(&self, q: &Config) -> bool {
        let v = q.coord(self.coordinate.index());
        self.lower.is_none_or(|l| v > l) && self.upper.is_none_or(|u| v < u)
    }
}

/// The configuration space of one planning problem.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StateSpace {
    /// Value constraints: a DOF with `Some(v)` is fixed to `v` (thesis 6.6.6).
    pub fixed: [Option<f64>; POSE_DOF],
    /// Sampling box for the free DOF (random intermediate goal spaces), lower
    /// and upper bound per DOF (m or rad).
    pub bounds: [(f64, f64); POSE_DOF],
    /// Range constraints (thesis 6.6.6, 6.9).
    pub ranges: Vec<RangeConstraint>,
    /// Range constraints over the whole configuration, by their margins
    /// (thesis 6.9, [`crate::region`]).
    pub margins: Vec<MarginConstraint>,
    /// DOF given by solved equations of the others (seed 6.9), in the
    /// order they are computed; such a DOF is not free.
    pub dependent: Vec<DependentDof>,
    /// Metres per radian in the configuration metric (a characteristic object
    /// radius; default 0.3 m).
    pub rotation_scale_m_per_rad: f64,
    /// Metres per unit of formal time in the configuration metric (default 1 m).
    pub time_scale_m: f64,
    /// Nothing in the world depends on formal time (constant grasps, no range
    /// on `t`). Then `t` is no planning coordinate: the search runs at the
    /// start's time, with the goal's time requirement dropped, and the found
    /// path is timed afterwards by its metric arc length from the start's
    /// time to the goal's (so it is time-monotone by construction). Without
    /// this, every edge of the global graph would have to run forward in a
    /// time that means nothing, and intermediate goal spaces at random times
    /// could only be chained in time order.
    pub time_independent: bool,
}

impl StateSpace {
    /// A space with all six DOF free inside `bounds`, no range constraints,
    /// rotation scale 0.3 m/rad and time scale 1 m.
    pub fn new(bounds: [(f64, f64); POSE_DOF]) -> Self {
        Self {
            fixed: [None; POSE_DOF],
            bounds,
            ranges: Vec::new(),
            margins: Vec::new(),
            dependent: Vec::new(),
            rotation_scale_m_per_rad: 0.3,
            time_scale_m: 1.0,
            time_independent: false,
        }
    }

    /// Marks the space as time-independent (see
    /// [`StateSpace::time_independent`]).
    pub fn with_time_independent(mut self, yes: bool) -> Self {
        self.time_independent = yes;
        self
    }

    /// Fixes `dof` to `value` (a value constraint).
    pub fn fix(mut self, dof: Dof, value: f64) -> Self {
        self.fixed[dof.index()] = Some(value);
        self
    }

    /// Adds a range constraint.
    pub fn with_range(mut self, range: RangeConstraint) -> Self {
        self.ranges.push(range);
        self
    }

    /// Adds a range constraint over the whole configuration.
    pub fn with_margin(mut self, margin: MarginConstraint) -> Self {
        self.margins.push(margin);
        self
    }

    /// Adds a dependent DOF (computed after those added before).
    pub fn with_dependent(mut self, dependent: DependentDof) -> Self {
        self.dependent.push(dependent);
        self
    }

    /// `q` with its dependent DOF computed from the others.
    pub fn complete(&self, q: &Config) -> Config {
        let mut out = *q;
        for d in &self.dependent {
            out.pose[d.dof.index()] = d.value(&out);
        }
        out
    }

    /// Sets the metric's rotation scale.
    pub fn with_rotation_scale(mut self, m_per_rad: f64) -> Self {
        self.rotation_scale_m_per_rad = m_per_rad;
        self
    }

    /// Sets the metric's time scale.
    pub fn with_time_scale(mut self, m: f64) -> Self {
        self.time_scale_m = m;
        self
    }

    /// Whether coordinate `i` (0..7) is free; time is free unless the space
    /// is [time-independent](StateSpace::time_independent).
    pub fn is_free(&self, i: usize) -> bool {
        if i == TIME {
            !self.time_independent
        } else {
            self.fixed[i].is_none() && !self.dependent.iter().any(|d| d.dof.index() == i)
        }
    }

    /// Indices of the free coordinates (free pose DOF, then time).
    pub fn free_coords(&self) -> Vec<usize> {
        (0..COORDS).filter(|&i| self.is_free(i)).collect()
    }

    /// Metric weight of coordinate `i`.
    pub fn weight(&self, i: usize) -> f64 {
        match i {
            0..=2 => 1.0,
            3..=5 => self.rotation_scale_m_per_rad,
            _ => self.time_scale_m,
        }
    }

    /// Weighted distance between two configurations, metres.
    pub fn distance(&self, a: &Config, b: &Config) -> f64 {
        (0..COORDS)
            .map(|i| {
                let d = self.weight(i) * (a.coord(i) - b.coord(i));
                d * d
            })
            .sum::<f64>()
            .sqrt()
    }

    /// Whether `q` satisfies every range constraint, the margin
    /// constraints at `q` completed.
    pub fn in_ranges(&self, q: &Config) -> bool {
        self.ranges.iter().all(|r| r.holds(q)) && self.violated_margin(q).is_none()
    }

    /// Checks the metric scales (`> 0`, finite) and the sampling box (finite,
    /// lower ≤ upper).
    pub fn validate(&self) -> Result<(), ProblemError> {
        for (name, v) in [
            ("rotation_scale_m_per_rad", self.rotation_scale_m_per_rad),
            ("time_scale_m", self.time_scale_m),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(ProblemError::InvalidOption {
                    name,
                    value: v,
                    expected: "> 0 and finite",
                });
            }
        }
        for (lo, hi) in self.bounds {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(ProblemError::NonFinite {
                    what: "bounds".into(),
                });
            }
        }
        Ok(())
    }

    /// Copies the fixed values into `q`.
    pub fn apply_fixed(&self, q: &mut Config) {
        for (i, f) in self.fixed.iter().enumerate() {
            if let Some(v) = f {
                q.pose[i] = *v;
            }
        }
    }
}
