//! The admissible composite kinematic states (thesis 6.7.3) and the share of
//! the local-planner runs each state's graph gets.

use super::*;

/// The composite kinematic states in which the start (and a goal
/// configuration) are valid, or the status explaining why there is none.
#[allow(clippy::type_complexity)]
pub(super) fn admissible_states<W: PlanningWorld>(
    problem: &Problem,
    ctx: &mut Ctx<'_, W>,
) -> Result<Vec<KinematicStateIndex>, PlanStatus<W::Reason>> {
    let mut start_bad = Vec::new();
    let mut goal_bad = Vec::new();
    let mut ok = Vec::new();
    let goal_q = problem
        .goal
        .is_configuration(&problem.space)
        .then(|| problem.goal.project(&problem.space, &problem.start));
    let mut seen = BTreeSet::new();
    for &s in &problem.states {
        if !seen.insert(s) {
            continue;
        }
        if let Validity::Invalid(r) = ctx.validity(&problem.start, s) {
            start_bad.push((s, r));
            continue;
        }
        if let Some(g) = &goal_q {
            if let Validity::Invalid(r) = ctx.validity(g, s) {
                goal_bad.push((s, r));
                continue;
            }
        }
        ok.push(s);
    }
    if !ok.is_empty() {
        Ok(ok)
    } else if goal_bad.is_empty() {
        Err(PlanStatus::StartInvalid { reasons: start_bad })
    } else {
        Err(PlanStatus::GoalInvalid { reasons: goal_bad })
    }
}

/// The smallest weight of a state's graph against the best one's: no
/// admissible state is starved (at most 50 times fewer runs).
pub(super) const MIN_STATE_WEIGHT: f64 = 0.02;

/// The share of the local-planner runs of each state's graph
/// ([`crate::GlobalOptions::state_share_exponent`]), summing to 1.
pub(super) fn state_shares<W: PlanningWorld>(
    problem: &Problem,
    states: &[KinematicStateIndex],
    ctx: &mut Ctx<'_, W>,
) -> Vec<f64> {
    let x = ctx.opts.global.state_share_exponent;
    let mut w = vec![1.0; states.len()];
    if x > 0.0 && states.len() > 1 {
        let excess: Vec<f64> = states
            .iter()
            .map(|&s| ctx.repulsion(&problem.start, s))
            .collect();
        let best = excess.iter().copied().fold(f64::INFINITY, f64::min);
        if best.is_finite() {
            for (wi, e) in w.iter_mut().zip(&excess) {
                *wi = if e.is_finite() {
                    ((1.0 + best) / (1.0 + e)).powf(x).max(MIN_STATE_WEIGHT)
                } else {
                    MIN_STATE_WEIGHT
                };
            }
        }
    }
    let sum: f64 = w.iter().sum();
    w.iter().map(|v| v / sum).collect()
}
