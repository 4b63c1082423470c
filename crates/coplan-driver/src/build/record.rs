//! The planning record of a program: what a replay shows beyond the
//! samples — the formal time of every sample and the intermediate goal
//! spaces the planner's path passes through (docs/output-formats.md).

use coplan_codegen as cg;
use coplan_plan::{PassedGoalSpace, StateSpace, TIME};

use super::program::cg_pose;
use crate::bridge::world_from_object;

/// The record of `goal_spaces` in `space` and the samples' formal times
/// `formal` (left empty unless there is one per sample, `samples` of them).
pub(crate) fn planning_record(
    space: &StateSpace,
    goal_spaces: &[PassedGoalSpace],
    formal: &[f64],
    samples: usize,
) -> cg::PlanningRecord {
    cg::PlanningRecord {
        formal_time: if formal.len() == samples {
            formal.to_vec()
        } else {
            Vec::new()
        },
        goal_spaces: goal_spaces
            .iter()
            .map(|g| goal_space_record(space, g))
            .collect(),
    }
}

/// One goal space: the object's world coordinates it fixes (with those the
/// task fixes for the whole motion, which the planner's goal spaces leave
/// out) and where the path arrives in it.
fn goal_space_record(space: &StateSpace, g: &PassedGoalSpace) -> cg::GoalSpaceRecord {
    let dofs = std::array::from_fn(|i| {
        g.goal.values[i].or_else(|| (!space.is_free(i)).then(|| g.reached.coord(i)))
    });
    cg::GoalSpaceRecord {
        dofs,
        t: g.goal.values[TIME],
        reached: cg_pose(&world_from_object(&g.reached)),
        reached_t: g.reached.t,
    }
}
