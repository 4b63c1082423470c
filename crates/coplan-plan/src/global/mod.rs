//! The global strategy (thesis 6.7).
//!
//! Per admissible composite kinematic state one graph (6.7.3). Its nodes are
//! configurations, each belonging to one goal space: the start (a space of
//! dimension 0), the task's goal space, and random intermediate goal spaces
//! (6.7.2: a random free configuration with its rotational DOF freed). Its
//! edges are local-planner paths. The jobs of a graph, in the order of the
//! seed's example run (Abb. 40):
//!
//! * start → goal, goal → start (the latter once the goal space holds a
//!   configuration);
//! * when the queue is empty, a new intermediate goal space, which the
//!   nearest configuration of each of the `N` nearest goal spaces tries to
//!   reach, and, in the opposite direction, from the new space to them;
//! * after every arrival, connecting the arrival configuration with the
//!   connected components already present in the same goal space, trying
//!   the nearest configurations of each component in turn (Abb. 39).
//!
//! The search ends when a *time-monotone* sequence of edges joins the start to
//! a configuration of the goal space (edges are directed by the formal time
//! of their ends; edges at constant time are traversable both ways). After
//! every local-planner run the next state's graph is worked on (quasi-
//! parallel, round robin).

use std::cmp::Ordering;
use std::collections::{BTreeSet, BinaryHeap, VecDeque};
use std::sync::atomic::AtomicBool;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::ctx::{Ctx, Stop};
use crate::goal::GoalSpace;
use crate::local::{LocalOutcome, LocalPath, LocalPlanner, TimeDirection};
use crate::options::{GoalMode, PlannerOptions};
use crate::result::{
    PassedGoalSpace, Path, Phase, PlanResult, PlanStats, PlanStatus, Problem, ProblemError,
};
use crate::space::{COORDS, Config, Coordinate, Dof, KinematicStateIndex, StateSpace, TIME};
use crate::world::{PlanningWorld, Validity};

mod graph;
mod intermediate;
mod states;
#[cfg(test)]
mod tests;
mod turning;

use intermediate::new_intermediate;
use states::{admissible_states, state_shares};
use turning::{turn_and_connect, turning_reach, turning_space};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Start,
    Goal,
    Intermediate,
}

#[derive(Debug)]
struct Space {
    goal: GoalSpace,
    kind: Kind,
    members: Vec<usize>,
}

#[derive(Debug)]
struct Node {
    q: Config,
    space: usize,
}

#[derive(Debug)]
struct Edge {
    a: usize,
    b: usize,
    /// From node `a` to node `b`.
    configs: Vec<Config>,
    length: f64,
}

#[derive(Debug, Clone, Copy)]
enum Job {
    /// From the nearest (untried) configuration of `from` to the goal space `to`.
    Reach { from: usize, to: usize },
    /// Connect `node` with the component of `root` inside its goal space,
    /// attempt number `attempt`.
    Connect {
        node: usize,
        root: usize,
        attempt: usize,
    },
}

struct Graph {
    state: KinematicStateIndex,
    rng: ChaCha8Rng,
    spaces: Vec<Space>,
    nodes: Vec<Node>,
    edges: Vec<Edge>,
    adj: Vec<Vec<usize>>,
    parent: Vec<usize>,
    jobs: VecDeque<Job>,
    tried: BTreeSet<(usize, usize)>,
    /// Per node: the smallest goal distance of runs from it towards the goal.
    run_best: Vec<f64>,
    intermediate: u64,
    /// Where local-planner runs ended in a dead end (last configuration).
    dead_ends: Vec<Config>,
    /// Configurations of goal-space members whose connection with another
    /// component of their goal space failed (a run of a `Connect` job).
    meetings: Vec<Config>,
    /// Turns this graph was worked.
    turns: u64,
}

const START: usize = 0;
const GOAL: usize = 1;

/// Plans a synchronous, collision-free, time-monotone path for `problem` in
/// `world` (thesis chapter 6).
///
/// Deterministic: the same problem, world answers, options and `seed` give
/// the same path, unless the wall-clock budget of
/// [`crate::Termination::max_time`] cuts a run short. `cancel` is polled at
/// every local step; when it is set, the result is [`PlanStatus::Cancelled`].
pub fn plan<W: PlanningWorld>(
    problem: &Problem,
    world: &mut W,
    options: &PlannerOptions,
    seed: u64,
    cancel: &AtomicBool,
) -> Result<PlanResult<W::Reason>, ProblemError> {
    problem.validate()?;
    options.validate()?;
    // A time-independent problem is searched at the start's time; the goal's
    // time is restored by `retime` on the found path.
    let end_t = problem.goal.time().unwrap_or(1.0);
    let timeless;
    let problem = if problem.space.time_independent {
        timeless = Problem {
            goal: problem.goal.without(Coordinate::Time),
            ..problem.clone()
        };
        &timeless
    } else {
        problem
    };
    let mut ctx = Ctx::new(world, &problem.space, options, cancel);
    let states = match admissible_states(problem, &mut ctx) {
        Ok(s) => s,
        Err(status) => return Ok(finish(ctx, status, None, &[])),
    };
    let mut graphs: Vec<Graph> = states
        .iter()
        .map(|&s| Graph::new(s, seed, problem))
        .collect();
    let shares = state_shares(problem, &states, &mut ctx);
    ctx.stats.state_shares.clone_from(&shares);
    loop {
        if let Some(stop) = ctx.interrupted() {
            return Ok(stopped(ctx, problem, stop, &graphs, &states));
        }
        // The graph whose next turn is due first, `(turns + 1) / share`
        // (ties: the first); with equal shares the thesis's round robin. (With
        // `turns / share` every graph had its first turn before the best
        // one its second: TRANSPORT_AUS_KISTE's four states each ran
        // start→goal first, 2 844 checks in every seed.)
        let mut gi = 0;
        let mut behind = f64::INFINITY;
        for (i, g) in graphs.iter().enumerate() {
            let v = (g.turns + 1) as f64 / shares[i];
            if v < behind {
                behind = v;
                gi = i;
            }
        }
        let g = &mut graphs[gi];
        g.turns += 1;
        match work(g, problem, &mut ctx) {
            Turn::Solved(seq) => {
                let (raw, passed) = g.path_from(&seq);
                let state = g.state;
                let path = Path {
                    state,
                    configs: raw,
                    goal_spaces: Vec::new(),
                };
                return Ok(solved(ctx, path, &passed, &graphs, &states, end_t));
            }
            Turn::Stopped(stop) => return Ok(stopped(ctx, problem, stop, &graphs, &states)),
            Turn::Worked => {}
        }
    }
}

/// Runs the local planner once outside a global search (for tests and for
/// callers that want only the local strategy of thesis 6.6).
#[allow(clippy::too_many_arguments)]
pub fn local_plan<W: PlanningWorld>(
    space: &StateSpace,
    world: &mut W,
    options: &PlannerOptions,
    state: KinematicStateIndex,
    from: &Config,
    target: &GoalSpace,
    direction: TimeDirection,
    cancel: &AtomicBool,
) -> (LocalPath, PlanStats) {
    let mut ctx = Ctx::new(world, space, options, cancel);
    let path = LocalPlanner::new(&mut ctx, state, *target, direction).run(from);
    let mut stats = ctx.stats.clone();
    stats.planning_time_s = ctx.elapsed_s();
    (path, stats)
}

enum Turn {
    Worked,
    Solved(Vec<(usize, usize)>),
    Stopped(Stop),
}

fn direction(from: &Config, to: &GoalSpace, kind: Kind) -> TimeDirection {
    match to.time() {
        Some(t) if t < from.t => TimeDirection::Backward,
        Some(_) => TimeDirection::Forward,
        None if kind == Kind::Start => TimeDirection::Backward,
        None => TimeDirection::Forward,
    }
}

/// Works on one graph until one local-planner run has been made.
fn work<W: PlanningWorld>(g: &mut Graph, problem: &Problem, ctx: &mut Ctx<'_, W>) -> Turn {
    let space = &problem.space;
    for _ in 0..10_000 {
        let Some(job) = g.jobs.pop_front() else {
            if let Some(stop) = new_intermediate(g, problem, ctx) {
                return Turn::Stopped(stop);
            }
            continue;
        };
        match job {
            Job::Reach { from, to } => {
                let goal = g.spaces[to].goal;
                let kind = g.spaces[to].kind;
                let joined = if ctx.opts.global.skip_connected_reaches {
                    [TimeDirection::Forward, TimeDirection::Backward].map(|d| g.reaching(to, d))
                } else {
                    Default::default()
                };
                let cand = g.spaces[from]
                    .members
                    .iter()
                    .filter(|&&m| !g.tried.contains(&(m, to)))
                    .filter(|&&m| {
                        let d = direction(&g.nodes[m].q, &goal, kind) as usize;
                        !joined[d].get(m).copied().unwrap_or(false)
                    })
                    .map(|&m| (goal.distance(space, &g.nodes[m].q), m))
                    .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                let Some((_, m)) = cand else { continue };
                g.tried.insert((m, to));
                ctx.phase = Phase::Reaches;
                let q = g.nodes[m].q;
                let dir = direction(&q, &goal, g.spaces[to].kind);
                let run = LocalPlanner::new(ctx, g.state, goal, dir).run(&q);
                let run = match run.outcome {
                    LocalOutcome::DeadEnd if ctx.opts.global.turning_reaches => {
                        match turning_reach(ctx, g.state, run, &goal, dir) {
                            Ok(run) => run,
                            Err(stop) => return Turn::Stopped(stop),
                        }
                    }
                    _ => run,
                };
                return after_run(g, problem, ctx, m, to, run);
            }
            Job::Connect {
                node,
                root,
                attempt,
            } => {
                let s = g.nodes[node].space;
                let rn = g.find(node);
                let rr = g.find(root);
                if rn == rr || attempt >= ctx.opts.global.nearest_n.max(1) {
                    continue;
                }
                let q = g.nodes[node].q;
                let mut members: Vec<(f64, usize)> = Vec::new();
                for m in g.spaces[s].members.clone() {
                    if g.find(m) == rr {
                        members.push((space.distance(&q, &g.nodes[m].q), m));
                    }
                }
                members.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                // Members within the guard layer of a nearer one are the same
                // target again (arrivals from several sides converge on one
                // configuration): each attempt goes to a distinct one.
                let mut distinct: Vec<usize> = Vec::new();
                for &(_, m) in &members {
                    if distinct.len() > attempt {
                        break;
                    }
                    let qm = &g.nodes[m].q;
                    if distinct
                        .iter()
                        .all(|&k| space.distance(&g.nodes[k].q, qm) > ctx.opts.local.d_schutz_m)
                    {
                        distinct.push(m);
                    }
                }
                let Some(&target) = distinct.get(attempt) else {
                    continue;
                };
                let tq = g.nodes[target].q;
                let goal = GoalSpace::configuration(&tq);
                ctx.phase = Phase::Connections;
                let dir = if tq.t < q.t {
                    TimeDirection::Backward
                } else {
                    TimeDirection::Forward
                };
                let run = LocalPlanner::new(ctx, g.state, goal, dir).run(&q);
                match run.outcome {
                    LocalOutcome::Arrived => {
                        let mut cs = run.configs;
                        if let Some(last) = cs.last_mut() {
                            *last = tq;
                        }
                        g.add_edge(node, target, cs, space);
                        if let Some(seq) = g.solution() {
                            return Turn::Solved(seq);
                        }
                    }
                    LocalOutcome::DeadEnd => {
                        if ctx.opts.global.turning_connections {
                            if let Some(turn) = turning_space(&g.spaces[s].goal, &tq, space) {
                                ctx.stats.turning_connections += 1;
                                match turn_and_connect(ctx, g.state, &q, &tq, &turn, dir) {
                                    Ok(Some(cs)) => {
                                        ctx.stats.turning_connections_joined += 1;
                                        g.add_edge(node, target, cs, space);
                                        if let Some(seq) = g.solution() {
                                            return Turn::Solved(seq);
                                        }
                                        return Turn::Worked;
                                    }
                                    Ok(None) => {}
                                    Err(stop) => return Turn::Stopped(stop),
                                }
                            }
                        }
                        g.meetings.push(q);
                        ctx.stats.meeting_points += 1;
                        g.jobs.push_front(Job::Connect {
                            node,
                            root,
                            attempt: attempt + 1,
                        });
                    }
                    LocalOutcome::BudgetExhausted => return Turn::Stopped(Stop::Budget),
                    LocalOutcome::Cancelled => return Turn::Stopped(Stop::Cancelled),
                }
                return Turn::Worked;
            }
        }
    }
    Turn::Worked
}

fn after_run<W: PlanningWorld>(
    g: &mut Graph,
    problem: &Problem,
    ctx: &mut Ctx<'_, W>,
    from_node: usize,
    to: usize,
    run: LocalPath,
) -> Turn {
    let space = &problem.space;
    if to == GOAL {
        let d = run.best_distance_m;
        let b = &mut g.run_best[from_node];
        *b = b.min(d);
    }
    match run.outcome {
        LocalOutcome::Arrived => {
            let q = *run.configs.last().unwrap_or(&g.nodes[from_node].q);
            // Roots of the components already present in the space.
            let mut roots: Vec<(f64, usize)> = Vec::new();
            let members = g.spaces[to].members.clone();
            for m in members {
                let r = g.find(m);
                let d = space.distance(&q, &g.nodes[m].q);
                match roots.iter_mut().find(|(_, rr)| *rr == r) {
                    Some(e) => e.0 = e.0.min(d),
                    None => roots.push((d, r)),
                }
            }
            let first_arrival = g.spaces[to].members.is_empty();
            // An arrival at an existing configuration (a goal space of
            // dimension 0, such as the start) joins that node.
            let same =
                g.spaces[to].members.iter().copied().find(|&m| {
                    space.distance(&g.nodes[m].q, &q) <= ctx.opts.local.goal_tolerance_m
                });
            let n = match same {
                Some(m) => m,
                None => g.add_node(q, to),
            };
            if n == from_node {
                return Turn::Worked;
            }
            let mut configs = run.configs;
            if let Some(last) = configs.last_mut() {
                *last = g.nodes[n].q;
            }
            g.add_edge(from_node, n, configs, space);
            if let Some(seq) = g.solution() {
                return Turn::Solved(seq);
            }
            let rn = g.find(n);
            roots.retain(|&(_, r)| r != rn);
            roots.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            for &(_, root) in roots.iter().rev() {
                g.jobs.push_front(Job::Connect {
                    node: n,
                    root,
                    attempt: 0,
                });
            }
            if first_arrival && to == GOAL {
                g.jobs.push_front(Job::Reach {
                    from: GOAL,
                    to: START,
                });
            }
            Turn::Worked
        }
        LocalOutcome::DeadEnd => {
            if run.configs.len() > 1 {
                if let Some(&q) = run.configs.last() {
                    g.dead_ends.push(q);
                }
            }
            Turn::Worked
        }
        LocalOutcome::BudgetExhausted => Turn::Stopped(Stop::Budget),
        LocalOutcome::Cancelled => Turn::Stopped(Stop::Cancelled),
    }
}

fn totals(stats: &mut PlanStats, graphs: &[Graph]) {
    stats.state_turns = graphs.iter().map(|g| g.turns).collect();
    stats.nodes = graphs.iter().map(|g| g.nodes.len() as u64).sum();
    stats.edges = graphs.iter().map(|g| g.edges.len() as u64).sum();
}

fn finish<W: PlanningWorld>(
    ctx: Ctx<'_, W>,
    status: PlanStatus<W::Reason>,
    path: Option<Path>,
    states: &[KinematicStateIndex],
) -> PlanResult<W::Reason> {
    let mut stats = ctx.stats.clone();
    stats.planning_time_s = ctx.elapsed_s();
    stats.admissible_states = states.to_vec();
    PlanResult {
        status,
        path,
        stats,
    }
}

fn stopped<W: PlanningWorld>(
    ctx: Ctx<'_, W>,
    problem: &Problem,
    stop: Stop,
    graphs: &[Graph],
    states: &[KinematicStateIndex],
) -> PlanResult<W::Reason> {
    let status = match stop {
        Stop::Cancelled => PlanStatus::Cancelled,
        Stop::Budget => PlanStatus::BudgetExhausted {
            best_distance_to_goal_m: graphs
                .iter()
                .map(|g| g.best_distance(problem))
                .fold(f64::INFINITY, f64::min),
            intermediate_goal_spaces: ctx.stats.intermediate_goal_spaces,
            validity_checks: ctx.stats.validity_checks,
            motion_checks: ctx.stats.motion_checks,
        },
    };
    let mut r = finish(ctx, status, None, states);
    totals(&mut r.stats, graphs);
    r
}

/// The result of a found path, not yet simplified ([`crate::simplify`]);
/// `passed` are the intermediate goal spaces it passes through with the
/// index of its configuration in each.
fn solved<W: PlanningWorld>(
    mut ctx: Ctx<'_, W>,
    mut path: Path,
    passed: &[(GoalSpace, usize)],
    graphs: &[Graph],
    states: &[KinematicStateIndex],
    end_t: f64,
) -> PlanResult<W::Reason> {
    let space = ctx.space;
    space.complete_path(&mut path.configs);
    ctx.stats.raw_path_length_m = path.length_m(space);
    ctx.stats.path_length_m = ctx.stats.raw_path_length_m;
    ctx.stats.path_configs = path.configs.len() as u64;
    if space.time_independent {
        retime(&mut path.configs, space, end_t);
    }
    path.goal_spaces = passed
        .iter()
        .map(|&(goal, i)| PassedGoalSpace {
            // A time-independent search fixes only the start's time.
            goal: if space.time_independent {
                goal.without(Coordinate::Time)
            } else {
                goal
            },
            reached: path.configs[i],
        })
        .collect();
    let mut r = finish(ctx, PlanStatus::Solved, Some(path), states);
    totals(&mut r.stats, graphs);
    r
}

/// Times a path of a time-independent problem by its metric arc length: the
/// first configuration keeps its time, the last gets `end_t`, the others
/// the share of the length up to them (a path of zero length is spread
/// evenly by index).
pub(crate) fn retime(configs: &mut [Config], space: &StateSpace, end_t: f64) {
    let Some(first) = configs.first() else {
        return;
    };
    let t0 = first.t;
    let n = configs.len();
    let mut cumulative = Vec::with_capacity(n);
    let mut s = 0.0;
    cumulative.push(0.0);
    for w in configs.windows(2) {
        s += space.distance(&w[0], &w[1]);
        cumulative.push(s);
    }
    for (i, (c, si)) in configs.iter_mut().zip(&cumulative).enumerate() {
        let share = if s > 0.0 {
            si / s
        } else if n > 1 {
            i as f64 / (n - 1) as f64
        } else {
            0.0
        };
        c.t = t0 + (end_t - t0) * share;
    }
}
