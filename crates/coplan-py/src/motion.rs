//! The planner's motion check, for callers outside the planner: a straight
//! motion is walked in the steps the planner takes under the guard layer.
//!
//! Each step is scaled by the planner's own step rule
//! (`coplan_plan::StepRule`, thesis 6.6.2) from the last valid configuration
//! towards the end, until the world's step measure `d_max` (every point of
//! the object and both arms) is below the guard layer `d_schutz`; the step's
//! end must then be valid. A motion whose
//! ends are valid and whose steps all stay under the guard layer is free:
//! no point moves more than the layer the collision check inflates by.

use coplan_driver::planner::{
    Config, KinematicStateIndex, MotionValidator, StateSpace, StepRule, ValidityChecker,
};
use coplan_driver::world::TwoArmWorld;

/// Checks spent, as the planner counts them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Validity checks (world queries of a configuration).
    pub validity: u64,
    /// Guard-layer checks (step measures `d_max`).
    pub motion: u64,
}

/// Steps of one motion before it counts as blocked (a step that shrinks to
/// nothing near a singularity would otherwise never end).
const MAX_STEPS: usize = 100_000;

/// The planner's admissibility: range constraints first (no world query),
/// then the validity check.
pub fn admissible(
    world: &mut TwoArmWorld<'_>,
    space: &StateSpace,
    q: &Config,
    k: KinematicStateIndex,
    counts: &mut Counts,
) -> bool {
    if !space.in_ranges(q) {
        return false;
    }
    counts.validity += 1;
    world.is_valid(q, k).is_valid()
}

/// The next step from `from` towards `to` under the planner's step rule,
/// and whether it reaches `to`; `None` when scaling degenerates.
fn guarded_step(
    world: &mut TwoArmWorld<'_>,
    rule: StepRule,
    from: &Config,
    to: &Config,
    k: KinematicStateIndex,
    counts: &mut Counts,
) -> Option<(Config, bool)> {
    rule.scale(from, to, |q| {
        counts.motion += 1;
        world.max_displacement_m(from, q, k)
    })
}

/// Whether the straight motion `from → to` (with `from` valid, as OMPL's
/// motion validators assume) is free under the guard layer in state `k`.
/// The formal time may not run backwards on a time-dependent problem.
pub fn motion_valid(
    world: &mut TwoArmWorld<'_>,
    space: &StateSpace,
    rule: StepRule,
    (from, to): (&Config, &Config),
    k: KinematicStateIndex,
    counts: &mut Counts,
) -> bool {
    if !space.time_independent && to.t < from.t {
        return false;
    }
    let mut at = *from;
    for _ in 0..MAX_STEPS {
        let Some((q, arrived)) = guarded_step(world, rule, &at, to, k, counts) else {
            return false;
        };
        if !admissible(world, space, &q, k, counts) {
            return false;
        }
        if arrived {
            return true;
        }
        at = q;
    }
    false
}
