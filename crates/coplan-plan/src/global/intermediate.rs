//! Random intermediate goal spaces (thesis 6.7.2), also near dead ends and
//! meeting points, and the jobs that join them to the graph.

use super::*;

/// Thesis 6.7.2: a random free configuration, its rotational DOF freed (or, in
/// [`GoalMode::Configurations`], the configuration itself), connected to the
/// `N` nearest goal spaces in both directions.
pub(super) fn new_intermediate<W: PlanningWorld>(
    g: &mut Graph,
    problem: &Problem,
    ctx: &mut Ctx<'_, W>,
) -> Option<Stop> {
    ctx.phase = Phase::Sampling;
    let space = &problem.space;
    let t_lo = problem.start.t;
    let t_hi = if space.time_independent {
        t_lo
    } else {
        problem.goal.time().unwrap_or(1.0)
    };
    let mut found = None;
    let mut near_meeting = false;
    for _ in 0..ctx.opts.global.sample_attempts.max(1) {
        if let Some(stop) = ctx.interrupted() {
            return Some(stop);
        }
        let mut q = problem.start;
        for (i, dof) in Dof::ALL.iter().enumerate() {
            if space.is_free(i) {
                let (lo, hi) = space.bounds[dof.index()];
                q.pose[i] = if hi > lo {
                    g.rng.random_range(lo..hi)
                } else {
                    lo
                };
            }
        }
        q.t = if t_hi > t_lo {
            g.rng.random_range(t_lo..t_hi)
        } else {
            t_lo
        };
        // Every other sample lies near a dead end of an earlier run (its
        // translation within `near_dead_end_m`, time within ±0.25 of it,
        // rotation uniform as above): the free space around the blocked
        // region, where an intermediate goal space helps (6.7.1, 6.7.2).
        // Once components met without connecting, `near_meeting_share` of
        // the samples lie near such a meeting point instead.
        let r = ctx.opts.global.near_dead_end_m;
        let share = ctx.opts.global.near_meeting_share;
        near_meeting = r > 0.0 && share > 0.0 && !g.meetings.is_empty() && g.rng.random_bool(share);
        let centre = if near_meeting {
            let k = g.rng.random_range(0..g.meetings.len());
            Some(g.meetings[k])
        } else if r > 0.0 && !g.dead_ends.is_empty() && g.rng.random_bool(0.5) {
            let k = g.rng.random_range(0..g.dead_ends.len());
            Some(g.dead_ends[k])
        } else {
            None
        };
        if let Some(c) = centre {
            for i in 0..3 {
                if space.is_free(i) {
                    let (lo, hi) = space.bounds[i];
                    q.pose[i] = (c.pose[i] + g.rng.random_range(-r..r)).clamp(lo, hi);
                }
            }
            if t_hi > t_lo {
                q.t = (c.t + g.rng.random_range(-0.25..0.25)).clamp(t_lo, t_hi);
            }
        }
        if ctx.admissible(&q, g.state) {
            found = Some(q);
            break;
        }
    }
    let q = found?;
    let mut goal = GoalSpace::configuration(&q);
    if ctx.opts.global.goal_mode == GoalMode::Spaces {
        for dof in [Dof::Rx, Dof::Ry, Dof::Rz] {
            goal = goal.without(Coordinate::Pose(dof));
        }
    }
    for i in 0..COORDS {
        if i != TIME && !space.is_free(i) {
            goal.values[i] = None;
        }
    }
    let id = g.spaces.len();
    g.spaces.push(Space {
        goal,
        kind: Kind::Intermediate,
        members: vec![],
    });
    g.intermediate += 1;
    ctx.stats.intermediate_goal_spaces += 1;
    if near_meeting {
        ctx.stats.near_meeting_samples += 1;
    }
    // The N nearest goal spaces: by their nearest configuration, or, for a
    // space without configurations yet, by the distance of the sample to it.
    let mut near: Vec<(f64, usize)> = (0..id)
        .map(|s| match g.space_distance(s, id, space) {
            Some((d, _)) => (d, s),
            None => (g.spaces[s].goal.distance(space, &q), s),
        })
        .collect();
    near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    near.truncate(ctx.opts.global.nearest_n.max(1));
    // The task's goal space is always among them.
    if !near.iter().any(|&(_, s)| s == GOAL) {
        near.push((f64::INFINITY, GOAL));
    }
    // So is the start while no run from it or to it has arrived (KISTE:
    // the block in its box, which the other spaces' nearest members rarely
    // count among theirs once the goal's component has spread).
    let start = g.spaces[START].members[0];
    if g.adj[start].is_empty() && !near.iter().any(|&(_, s)| s == START) {
        near.push((f64::INFINITY, START));
    }
    for &(_, s) in &near {
        g.jobs.push_back(Job::Reach { from: s, to: id });
    }
    for &(_, s) in &near {
        g.jobs.push_back(Job::Reach { from: id, to: s });
    }
    None
}
