//! The seam between planner and world (OMPL's `StateValidityChecker` /
//! `MotionValidator`).
//!
//! The planner asks three questions and never looks behind the answers:
//!
//! * [`ValidityChecker::is_valid`]: is this configuration free in this
//!   composite kinematic state (both inverse kinematics exist, joints within
//!   their limits, no collision)? An invalid answer carries the world's own
//!   reason (which link hit the table, which joint is at its limit) as opaque
//!   data that the planner only passes back.
//! * [`MotionValidator::max_displacement_m`]: how far did any point of the
//!   object and of both arms move on the straight step between two
//!   configurations (thesis 6.6.1: S1 from the object's bounding-box corners,
//!   S2 from the joints' radii of action times the joint deltas)?
//! * [`JointLimits::normalized_joints`]: where are the joints of both arms
//!   inside their limits (for the repulsive potential of thesis 6.6.3)?
//!
//! Methods take `&mut self` so that a world can keep scratch buffers (IK
//! solutions, collision caches) without interior mutability; the planner is
//! single-threaded.

use std::fmt;

use crate::space::{Config, KinematicStateIndex};

/// The answer of a validity check.
#[derive(Debug, Clone, PartialEq)]
pub enum Validity<R> {
    /// The configuration is free.
    Valid,
    /// The configuration is not free; the reason is the world's data.
    Invalid(R),
}

impl<R> Validity<R> {
    /// Whether the answer is [`Validity::Valid`].
    pub fn is_valid(&self) -> bool {
        matches!(self, Validity::Valid)
    }
}

/// Decides whether a configuration is free (OMPL's `StateValidityChecker`).
pub trait ValidityChecker {
    /// Why a configuration is not free (colliding pair, joint at its limit,
    /// no IK solution …); the planner never inspects it.
    type Reason: Clone + fmt::Debug;

    /// Whether `q` is free in composite kinematic state `state`.
    fn is_valid(&mut self, q: &Config, state: KinematicStateIndex) -> Validity<Self::Reason>;
}

/// Measures steps for the guard layer (OMPL's `MotionValidator`, thesis 6.6.1).
pub trait MotionValidator {
    /// `d_max = max(d_obj, d_mp1, d_mp2)` for the straight step `from → to` in
    /// `state`, metres: the largest distance any point of the object (S1,
    /// bounding-box corners) or of either arm (S2, `Σ l_i |Δj_i|`) moves.
    /// Return `f64::INFINITY` when it cannot be evaluated (no IK at an end).
    fn max_displacement_m(&mut self, from: &Config, to: &Config, state: KinematicStateIndex)
    -> f64;
}

/// Joint positions for the repulsive potential (thesis 6.6.3).
pub trait JointLimits {
    /// Pushes, for every joint of both arms, the normalised position
    /// `s = (J − lower) / (upper − lower)` at `q` in `state` onto `out`
    /// (which the planner clears before the call) and returns `true`; returns
    /// `false` when no joint solution exists (the potential is then infinite).
    ///
    /// The default reports no joints (a world without joint limits).
    fn normalized_joints(
        &mut self,
        q: &Config,
        state: KinematicStateIndex,
        out: &mut Vec<f64>,
    ) -> bool {
        let _ = (q, state, out);
        true
    }

    /// [`JointLimits::normalized_joints`] and their derivatives: for the
    /// `k`-th coordinate of `coords` (indices as [`Config::coord`]),
    /// `derivs[k * n + j] = ∂s_j/∂coord` where `n` is the number of values
    /// pushed onto `out` (both cleared by the planner). Returns `false` when
    /// the derivatives are not available (no joint solution, a singular
    /// configuration, or a world without them: the default); the planner
    /// then differentiates [`JointLimits::normalized_joints`] numerically.
    fn normalized_joints_with_derivatives(
        &mut self,
        q: &Config,
        state: KinematicStateIndex,
        coords: &[usize],
        out: &mut Vec<f64>,
        derivs: &mut Vec<f64>,
    ) -> bool {
        let _ = (q, state, coords, out, derivs);
        false
    }
}

/// Everything the planner needs from a world; implemented for every type that
/// implements the three traits.
pub trait PlanningWorld: ValidityChecker + MotionValidator + JointLimits {}

impl<T: ValidityChecker + MotionValidator + JointLimits> PlanningWorld for T {}
