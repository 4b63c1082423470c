//! Turning runs: a connection or reach that first turns into the target's
//! open coordinates (or its rotation) with the rest free, after a plain run
//! failed; beyond the thesis.

use super::*;

/// The space a turning connection first runs into (beyond the thesis): the
/// target's values in the coordinates its goal space leaves open (for an
/// intermediate goal space its rotations) and its time, every other
/// coordinate free. `None` when the goal space leaves no coordinate of the
/// space open or selects none (nothing to turn, or nothing to free).
pub(super) fn turning_space(
    goal: &GoalSpace,
    target: &Config,
    space: &StateSpace,
) -> Option<GoalSpace> {
    let open = |i: usize| i != TIME && space.is_free(i) && goal.values[i].is_none();
    let selected = |i: usize| i != TIME && space.is_free(i) && goal.values[i].is_some();
    if !(0..COORDS).any(open) || !(0..COORDS).any(selected) {
        return None;
    }
    let mut turn = GoalSpace::anything();
    for i in 0..COORDS {
        if i == TIME || goal.values[i].is_none() {
            turn.values[i] = Some(target.coord(i));
        }
    }
    Some(turn)
}

/// A run from `from` into `turn` (where the other coordinates may move out
/// of the way), then from where that run arrived into `goal`: the joined
/// configurations, or `None` when either run does not arrive.
fn turn_then_reach<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    from: &Config,
    turn: &GoalSpace,
    goal: &GoalSpace,
    dir: TimeDirection,
) -> Result<Option<Vec<Config>>, Stop> {
    let mut configs = vec![*from];
    for target in [turn, goal] {
        let q = *configs.last().unwrap_or(from);
        let run = LocalPlanner::new(ctx, state, *target, dir).run(&q);
        match run.outcome {
            LocalOutcome::Arrived => configs.extend(run.configs.into_iter().skip(1)),
            LocalOutcome::DeadEnd => return Ok(None),
            LocalOutcome::BudgetExhausted => return Err(Stop::Budget),
            LocalOutcome::Cancelled => return Err(Stop::Cancelled),
        }
    }
    Ok(Some(configs))
}

/// A turning connection: [`turn_then_reach`] into `target` itself, the
/// configurations ending exactly at `target`.
pub(super) fn turn_and_connect<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    from: &Config,
    target: &Config,
    turn: &GoalSpace,
    dir: TimeDirection,
) -> Result<Option<Vec<Config>>, Stop> {
    let goal = GoalSpace::configuration(target);
    let mut configs = turn_then_reach(ctx, state, from, turn, &goal, dir)?;
    if let Some(last) = configs.as_mut().and_then(|c| c.last_mut()) {
        *last = *target;
    }
    Ok(configs)
}

/// Share of a dead end's distance from its goal space that its rotation
/// must make up for a turning reach ([`crate::GlobalOptions::turning_reaches`]).
pub(super) const TURNING_REACH_SHARE: f64 = 0.6;

/// A turning reach after `run` towards `goal` ended in a dead end mostly a
/// rotation away from it: from the dead end into the goal space's values of
/// the rotational DOF (translation and time free), then into the goal
/// space. Returns the run extended to its arrival, or `run` unchanged.
pub(super) fn turning_reach<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    run: LocalPath,
    goal: &GoalSpace,
    dir: TimeDirection,
) -> Result<LocalPath, Stop> {
    let space = ctx.space;
    let Some(&end) = run.configs.last() else {
        return Ok(run);
    };
    let mut turn = GoalSpace::anything();
    for dof in [Dof::Rx, Dof::Ry, Dof::Rz] {
        let c = Coordinate::Pose(dof);
        if let (Some(v), true) = (goal.values[c.index()], space.is_free(c.index())) {
            turn = turn.with(c, v);
        }
    }
    let rotation = turn.distance(space, &end);
    if rotation <= ctx.opts.local.d_schutz_m
        || rotation < TURNING_REACH_SHARE * goal.distance(space, &end)
    {
        return Ok(run);
    }
    ctx.stats.turning_reaches += 1;
    let Some(more) = turn_then_reach(ctx, state, &end, &turn, goal, dir)? else {
        return Ok(run);
    };
    ctx.stats.turning_reaches_arrived += 1;
    let mut configs = run.configs;
    configs.extend(more.into_iter().skip(1));
    Ok(LocalPath {
        outcome: LocalOutcome::Arrived,
        configs,
        best_distance_m: 0.0,
    })
}
