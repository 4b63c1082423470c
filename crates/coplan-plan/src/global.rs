//! The global strategy (seed 6.7).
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
use crate::result::{Path, PlanResult, PlanStats, PlanStatus, Problem, ProblemError};
use crate::shortcut::shortcut;
use crate::space::{COORDS, Config, Coordinate, Dof, KinematicStateIndex, StateSpace, TIME};
use crate::world::{PlanningWorld, Validity};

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

impl Graph {
    fn new(state: KinematicStateIndex, seed: u64, problem: &Problem) -> Self {
        let mut g = Graph {
            state,
            rng: ChaCha8Rng::seed_from_u64(
                seed ^ (state.0 as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15),
            ),
            spaces: vec![
                Space {
                    goal: GoalSpace::configuration(&problem.start),
                    kind: Kind::Start,
                    members: vec![],
                },
                Space {
                    goal: problem.goal,
                    kind: Kind::Goal,
                    members: vec![],
                },
            ],
            nodes: vec![],
            edges: vec![],
            adj: vec![],
            parent: vec![],
            jobs: VecDeque::new(),
            tried: BTreeSet::new(),
            run_best: vec![],
            intermediate: 0,
            dead_ends: vec![],
            meetings: vec![],
            turns: 0,
        };
        g.add_node(problem.start, START);
        if problem.goal.is_configuration(&problem.space) {
            let q = problem.goal.project(&problem.space, &problem.start);
            g.add_node(q, GOAL);
        }
        g.jobs.push_back(Job::Reach {
            from: START,
            to: GOAL,
        });
        g.jobs.push_back(Job::Reach {
            from: GOAL,
            to: START,
        });
        g
    }

    fn add_node(&mut self, q: Config, space: usize) -> usize {
        let id = self.nodes.len();
        self.nodes.push(Node { q, space });
        self.adj.push(vec![]);
        self.parent.push(id);
        self.run_best.push(f64::INFINITY);
        self.spaces[space].members.push(id);
        id
    }

    fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] != x {
            self.parent[x] = self.parent[self.parent[x]];
            x = self.parent[x];
        }
        x
    }

    fn add_edge(&mut self, a: usize, b: usize, configs: Vec<Config>, space: &StateSpace) {
        let length = configs
            .windows(2)
            .map(|w| space.distance(&w[0], &w[1]))
            .sum();
        let id = self.edges.len();
        self.edges.push(Edge {
            a,
            b,
            configs,
            length,
        });
        self.adj[a].push(id);
        self.adj[b].push(id);
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
            self.parent[hi] = lo;
        }
    }

    /// Per node: whether a time-monotone path of the graph leads from it to
    /// a member of goal space `to`, running forward (time never falls along
    /// it) or backward (time never rises).
    fn reaching(&self, to: usize, direction: TimeDirection) -> Vec<bool> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack = self.spaces[to].members.clone();
        for &m in &stack {
            seen[m] = true;
        }
        // Backwards from the members: `u` precedes `v` on such a path when
        // the step from `u` to `v` goes the run's way in time.
        while let Some(v) = stack.pop() {
            let tv = self.nodes[v].q.t;
            for &e in &self.adj[v] {
                let edge = &self.edges[e];
                let u = if edge.a == v { edge.b } else { edge.a };
                let tu = self.nodes[u].q.t;
                let along = match direction {
                    TimeDirection::Forward => tu <= tv,
                    TimeDirection::Backward => tu >= tv,
                };
                if along && !seen[u] {
                    seen[u] = true;
                    stack.push(u);
                }
            }
        }
        seen
    }

    /// Distance of goal space `to` from the nearest member of `from`.
    fn space_distance(&self, from: usize, to: usize, space: &StateSpace) -> Option<(f64, usize)> {
        let goal = &self.spaces[to].goal;
        self.spaces[from]
            .members
            .iter()
            .map(|&m| (goal.distance(space, &self.nodes[m].q), m))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
    }

    /// Dijkstra from the start along time-monotone edges to any goal member;
    /// the node sequence with the edge used to enter each node.
    fn solution(&self) -> Option<Vec<(usize, usize)>> {
        #[derive(PartialEq)]
        struct Item(f64, usize);
        impl Eq for Item {}
        impl PartialOrd for Item {
            fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
                Some(self.cmp(o))
            }
        }
        impl Ord for Item {
            fn cmp(&self, o: &Self) -> Ordering {
                o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
            }
        }
        let n = self.nodes.len();
        let mut dist = vec![f64::INFINITY; n];
        let mut via: Vec<Option<usize>> = vec![None; n];
        let start = self.spaces[START].members[0];
        dist[start] = 0.0;
        let mut heap = BinaryHeap::new();
        heap.push(Item(0.0, start));
        while let Some(Item(d, u)) = heap.pop() {
            if d > dist[u] {
                continue;
            }
            if self.nodes[u].space == GOAL {
                let mut seq = vec![];
                let mut x = u;
                while let Some(e) = via[x] {
                    seq.push((x, e));
                    let edge = &self.edges[e];
                    x = if edge.a == x { edge.b } else { edge.a };
                }
                seq.reverse();
                return Some(seq);
            }
            for &e in &self.adj[u] {
                let edge = &self.edges[e];
                let v = if edge.a == u { edge.b } else { edge.a };
                if self.nodes[v].q.t < self.nodes[u].q.t {
                    continue;
                }
                let nd = d + edge.length;
                if nd < dist[v] {
                    dist[v] = nd;
                    via[v] = Some(e);
                    heap.push(Item(nd, v));
                }
            }
        }
        None
    }

    /// Smallest goal distance among configurations reached from the start by
    /// time-monotone paths (nodes and the ends of runs from them).
    fn best_distance(&self, problem: &Problem) -> f64 {
        let start = self.spaces[START].members[0];
        let mut seen = vec![false; self.nodes.len()];
        let mut stack = vec![start];
        seen[start] = true;
        let mut best = f64::INFINITY;
        while let Some(u) = stack.pop() {
            let d = problem.goal.distance(&problem.space, &self.nodes[u].q);
            best = best.min(d).min(self.run_best[u]);
            for &e in &self.adj[u] {
                let edge = &self.edges[e];
                let v = if edge.a == u { edge.b } else { edge.a };
                if !seen[v] && self.nodes[v].q.t >= self.nodes[u].q.t {
                    seen[v] = true;
                    stack.push(v);
                }
            }
        }
        best
    }

    fn path_from(&self, seq: &[(usize, usize)]) -> Vec<Config> {
        let mut out = vec![self.nodes[self.spaces[START].members[0]].q];
        for &(to, e) in seq {
            let edge = &self.edges[e];
            let forward = edge.b == to;
            let mut cs: Vec<Config> = edge.configs.clone();
            if !forward {
                cs.reverse();
            }
            out.extend(cs.into_iter().skip(1));
        }
        out
    }
}

/// The composite kinematic states in which the start (and a goal
/// configuration) are valid, or the status explaining why there is none.
#[allow(clippy::type_complexity)]
fn admissible_states<W: PlanningWorld>(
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
const MIN_STATE_WEIGHT: f64 = 0.02;

/// The share of the local-planner runs of each state's graph
/// ([`PlannerOptions::state_share_exponent`]), summing to 1.
fn state_shares<W: PlanningWorld>(
    problem: &Problem,
    states: &[KinematicStateIndex],
    ctx: &mut Ctx<'_, W>,
) -> Vec<f64> {
    let x = ctx.opts.state_share_exponent;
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

/// Largest [`PlannerOptions::shortcut_split_depth`] (the halving recurses
/// that deep at most).
const MAX_SPLIT_DEPTH: usize = 32;

fn check_options(o: &PlannerOptions) -> Result<(), ProblemError> {
    let pos = |name, v: f64| {
        if v > 0.0 && v.is_finite() {
            Ok(())
        } else {
            Err(ProblemError::InvalidOption {
                name,
                value: v,
                expected: "> 0 and finite",
            })
        }
    };
    pos("d_schutz_m", o.d_schutz_m)?;
    pos("step_scale_k", o.step_scale_k)?;
    if o.step_scale_k >= 1.0 {
        return Err(ProblemError::InvalidOption {
            name: "step_scale_k",
            value: o.step_scale_k,
            expected: "< 1",
        });
    }
    if !(o.shortcut_min_gain >= 0.0 && o.shortcut_min_gain < 1.0) {
        return Err(ProblemError::InvalidOption {
            name: "shortcut_min_gain",
            value: o.shortcut_min_gain,
            expected: "in [0, 1)",
        });
    }
    if !(o.shortcut_joint_margin >= 0.0 && o.shortcut_joint_margin < 0.5) {
        return Err(ProblemError::InvalidOption {
            name: "shortcut_joint_margin",
            value: o.shortcut_joint_margin,
            expected: "in [0, 0.5)",
        });
    }
    if o.shortcut_split_depth > MAX_SPLIT_DEPTH {
        return Err(ProblemError::InvalidOption {
            name: "shortcut_split_depth",
            value: o.shortcut_split_depth as f64,
            expected: "at most 32",
        });
    }
    if o.bisection_iterations > crate::local::MAX_BISECTION_ITERATIONS {
        return Err(ProblemError::InvalidOption {
            name: "bisection_iterations",
            value: o.bisection_iterations as f64,
            expected: "at most 30",
        });
    }
    if !(o.state_share_exponent >= 0.0 && o.state_share_exponent.is_finite()) {
        return Err(ProblemError::InvalidOption {
            name: "state_share_exponent",
            value: o.state_share_exponent,
            expected: ">= 0 and finite",
        });
    }
    if !(0.0..=1.0).contains(&o.near_meeting_share) {
        return Err(ProblemError::InvalidOption {
            name: "near_meeting_share",
            value: o.near_meeting_share,
            expected: "in [0, 1]",
        });
    }
    if !(o.boundary_scale > 0.0 && o.boundary_scale < 1.0) {
        return Err(ProblemError::InvalidOption {
            name: "boundary_scale",
            value: o.boundary_scale,
            expected: "in (0, 1)",
        });
    }
    Ok(())
}

fn check_space(space: &StateSpace) -> Result<(), ProblemError> {
    let pos = |name, v: f64| {
        if v > 0.0 && v.is_finite() {
            Ok(())
        } else {
            Err(ProblemError::InvalidOption {
                name,
                value: v,
                expected: "> 0 and finite",
            })
        }
    };
    pos("rotation_scale_m_per_rad", space.rotation_scale_m_per_rad)?;
    pos("time_scale_m", space.time_scale_m)?;
    for (lo, hi) in space.bounds {
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(ProblemError::NonFinite {
                what: "bounds".into(),
            });
        }
    }
    Ok(())
}

/// Plans a synchronous, collision-free, time-monotone path for `problem` in
/// `world` (seed chapter 6).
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
    check_options(options)?;
    check_space(&problem.space)?;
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
        // (ties: the first); with equal shares the seed's round robin. (With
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
                let raw = g.path_from(&seq);
                let state = g.state;
                let path = Path {
                    state,
                    configs: raw,
                };
                return Ok(solved(ctx, path, &graphs, &states, seed, end_t));
            }
            Turn::Stopped(stop) => return Ok(stopped(ctx, problem, stop, &graphs, &states)),
            Turn::Worked => {}
        }
    }
}

/// Runs the local planner once outside a global search (for tests and for
/// callers that want only the local strategy of seed 6.6).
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
                let joined = if ctx.opts.skip_connected_reaches {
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
                let q = g.nodes[m].q;
                let dir = direction(&q, &goal, g.spaces[to].kind);
                let run = LocalPlanner::new(ctx, g.state, goal, dir).run(&q);
                let run = match run.outcome {
                    LocalOutcome::DeadEnd if ctx.opts.turning_reaches => {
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
                if rn == rr || attempt >= ctx.opts.nearest_n.max(1) {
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
                        .all(|&k| space.distance(&g.nodes[k].q, qm) > ctx.opts.d_schutz_m)
                    {
                        distinct.push(m);
                    }
                }
                let Some(&target) = distinct.get(attempt) else {
                    continue;
                };
                let tq = g.nodes[target].q;
                let goal = GoalSpace::configuration(&tq);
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
                        if ctx.opts.turning_connections {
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

/// The space a turning connection first runs into (beyond the seed): the
/// target's values in the coordinates its goal space leaves open (for an
/// intermediate goal space its rotations) and its time, every other
/// coordinate free. `None` when the goal space leaves no coordinate of the
/// space open or selects none (nothing to turn, or nothing to free).
fn turning_space(goal: &GoalSpace, target: &Config, space: &StateSpace) -> Option<GoalSpace> {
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
fn turn_and_connect<W: PlanningWorld>(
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
/// must make up for a turning reach ([`crate::PlannerOptions::turning_reaches`]).
const TURNING_REACH_SHARE: f64 = 0.6;

/// A turning reach after `run` towards `goal` ended in a dead end mostly a
/// rotation away from it: from the dead end into the goal space's values of
/// the rotational DOF (translation and time free), then into the goal
/// space. Returns the run extended to its arrival, or `run` unchanged.
fn turning_reach<W: PlanningWorld>(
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
    if rotation <= ctx.opts.d_schutz_m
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
            let same = g.spaces[to]
                .members
                .iter()
                .copied()
                .find(|&m| space.distance(&g.nodes[m].q, &q) <= ctx.opts.goal_tolerance_m);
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

/// Seed 6.7.2: a random free configuration, its rotational DOF freed (or, in
/// [`GoalMode::Configurations`], the configuration itself), connected to the
/// `N` nearest goal spaces in both directions.
fn new_intermediate<W: PlanningWorld>(
    g: &mut Graph,
    problem: &Problem,
    ctx: &mut Ctx<'_, W>,
) -> Option<Stop> {
    let space = &problem.space;
    let t_lo = problem.start.t;
    let t_hi = if space.time_independent {
        t_lo
    } else {
        problem.goal.time().unwrap_or(1.0)
    };
    let mut found = None;
    let mut near_meeting = false;
    for _ in 0..ctx.opts.sample_attempts.max(1) {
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
        let r = ctx.opts.near_dead_end_m;
        let share = ctx.opts.near_meeting_share;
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
    if ctx.opts.goal_mode == GoalMode::Spaces {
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
    near.truncate(ctx.opts.nearest_n.max(1));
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

fn solved<W: PlanningWorld>(
    mut ctx: Ctx<'_, W>,
    mut path: Path,
    graphs: &[Graph],
    states: &[KinematicStateIndex],
    seed: u64,
    end_t: f64,
) -> PlanResult<W::Reason> {
    let space = ctx.space;
    ctx.stats.raw_path_length_m = path.length_m(space);
    if ctx.opts.post_process {
        let started = ctx.elapsed_s();
        let before = ctx.stats.validity_checks + ctx.stats.motion_checks;
        let mut rng = ChaCha8Rng::seed_from_u64(seed.rotate_left(17) ^ 0x5EED);
        path.configs = shortcut(
            &mut ctx,
            path.state,
            std::mem::take(&mut path.configs),
            &mut rng,
        );
        ctx.stats.post_process_checks =
            ctx.stats.validity_checks + ctx.stats.motion_checks - before;
        ctx.stats.post_process_time_s = ctx.elapsed_s() - started;
    }
    ctx.stats.path_length_m = path.length_m(space);
    ctx.stats.path_configs = path.configs.len() as u64;
    if space.time_independent {
        retime(&mut path.configs, space, end_t);
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::{JointLimits, MotionValidator, ValidityChecker};

    /// A world without obstacles or joints.
    struct Open;

    impl ValidityChecker for Open {
        type Reason = ();
        fn is_valid(&mut self, _: &Config, _: KinematicStateIndex) -> Validity<()> {
            Validity::Valid
        }
    }

    impl MotionValidator for Open {
        fn max_displacement_m(&mut self, a: &Config, b: &Config, _: KinematicStateIndex) -> f64 {
            (0..3)
                .map(|i| (a.pose[i] - b.pose[i]).powi(2))
                .sum::<f64>()
                .sqrt()
        }
    }

    impl JointLimits for Open {}

    /// A bar of half-length 0.35 m that cannot turn through RZ 0.4…1.1 rad
    /// right of x = −0.5 m (like TRANSPORT's block in front of the cube).
    struct Band;

    impl ValidityChecker for Band {
        type Reason = ();
        fn is_valid(&mut self, q: &Config, _: KinematicStateIndex) -> Validity<()> {
            if q.pose[0] > -0.5 && q.pose[5] > 0.4 && q.pose[5] < 1.1 {
                Validity::Invalid(())
            } else {
                Validity::Valid
            }
        }
    }

    impl MotionValidator for Band {
        fn max_displacement_m(&mut self, a: &Config, b: &Config, k: KinematicStateIndex) -> f64 {
            Open.max_displacement_m(a, b, k) + 0.35 * (a.pose[5] - b.pose[5]).abs()
        }
    }

    impl JointLimits for Band {}

    /// `Band` with a slanted lower face: at x = 0 the bar cannot turn through
    /// RZ 0.4…1.1 rad, further left through less of it, left of x = −0.5 m
    /// through none (TRANSPORT's block can turn further the further aside
    /// it is).
    struct SlantedBand;

    impl ValidityChecker for SlantedBand {
        type Reason = ();
        fn is_valid(&mut self, q: &Config, _: KinematicStateIndex) -> Validity<()> {
            let (x, rz) = (q.pose[0], q.pose[5]);
            if x > -0.5 && rz < 1.1 && rz > 0.4 - 1.4 * x {
                Validity::Invalid(())
            } else {
                Validity::Valid
            }
        }
    }

    impl MotionValidator for SlantedBand {
        fn max_displacement_m(&mut self, a: &Config, b: &Config, k: KinematicStateIndex) -> f64 {
            Band.max_displacement_m(a, b, k)
        }
    }

    impl JointLimits for SlantedBand {}

    /// x, y and RZ free in a 2 m square, time-independent.
    fn problem() -> Problem {
        let pi = std::f64::consts::PI;
        let space = StateSpace::new([
            (-1.0, 1.0),
            (-1.0, 1.0),
            (0.0, 1.0),
            (-pi, pi),
            (-pi, pi),
            (-pi, pi),
        ])
        .fix(Dof::Tz, 0.5)
        .fix(Dof::Rx, 0.0)
        .fix(Dof::Ry, 0.0)
        .with_time_independent(true);
        Problem {
            space,
            start: Config::new([0.0, 0.0, 0.5, 0.0, 0.0, 0.0], 0.0),
            goal: GoalSpace::configuration(&Config::new([0.9, 0.0, 0.5, 0.0, 0.0, 0.0], 0.0)),
            states: vec![KinematicStateIndex(0)],
        }
    }

    /// Samples `n` intermediate goal spaces with a meeting point at
    /// (−0.8, 0.7); returns how many lie within `near_dead_end_m` of it
    /// and the near-meeting count of the statistics.
    fn sample_near_meeting(share: f64, n: usize) -> (usize, u64) {
        let problem = problem();
        let opts = PlannerOptions {
            near_meeting_share: share,
            ..PlannerOptions::default()
        };
        let r = opts.near_dead_end_m;
        let cancel = AtomicBool::new(false);
        let mut world = Open;
        let mut ctx = Ctx::new(&mut world, &problem.space, &opts, &cancel);
        let mut g = Graph::new(KinematicStateIndex(0), 7, &problem);
        g.meetings
            .push(Config::new([-0.8, 0.7, 0.5, 0.0, 0.0, 1.0], 0.0));
        let first = g.spaces.len();
        for _ in 0..n {
            assert!(new_intermediate(&mut g, &problem, &mut ctx).is_none());
            g.jobs.clear();
        }
        let near = g.spaces[first..]
            .iter()
            .filter(|s| {
                // The rotation stays free: a goal space, not a configuration.
                assert_eq!(s.goal.values[5], None);
                let (x, y) = (s.goal.values[0].unwrap(), s.goal.values[1].unwrap());
                (x + 0.8).abs() <= r && (y - 0.7).abs() <= r
            })
            .count();
        (near, ctx.stats.near_meeting_samples)
    }

    #[test]
    fn intermediate_goal_spaces_are_sampled_near_meeting_points() {
        let n = 400;
        let (near, counted) = sample_near_meeting(0.5, n);
        // About half of them near the meeting point (binomial, 400 draws:
        // 200 with a standard deviation of 10; the bounds are 5 of them, a
        // share of 0 or 1 falls outside) …
        assert!((150..=250).contains(&counted), "{counted} of {n} near");
        // … and each of those within the radius; the uniform rest falls
        // there with probability (0.5 · 0.55) / 4 < 7 %.
        assert!(
            near as u64 >= counted,
            "{near} within the radius, {counted} sampled near"
        );
        assert!(
            (near as u64) < counted + 40,
            "{near} within, {counted} near"
        );
        // Switched off, the samples are uniform (and near dead ends only).
        let (near_off, counted_off) = sample_near_meeting(0.0, n);
        assert_eq!(counted_off, 0);
        assert!(
            near_off < 40,
            "{near_off} of {n} near without meeting samples"
        );
    }

    /// A graph for `problem()` with one intermediate goal space at
    /// (0, 0.5), RZ free, reached by two components: turned by 0.2 rad
    /// (from the start, node `a`) and by 1.3 rad (node `b`), and a job that
    /// connects `a` with `b`'s component. `Band` keeps the turn between them
    /// from happening at (0, 0.5).
    fn meeting_in_front_of_the_band(problem: &Problem) -> (Graph, usize, usize) {
        let mut g = Graph::new(KinematicStateIndex(0), 3, problem);
        g.jobs.clear();
        let mut goal = GoalSpace::configuration(&Config::new([0.0, 0.5, 0.5, 0.0, 0.0, 0.0], 0.0));
        goal = goal.without(Coordinate::Pose(Dof::Rz));
        g.spaces.push(Space {
            goal,
            kind: Kind::Intermediate,
            members: vec![],
        });
        let a = g.add_node(Config::new([0.0, 0.5, 0.5, 0.0, 0.0, 0.2], 0.0), 2);
        let b = g.add_node(Config::new([0.0, 0.5, 0.5, 0.0, 0.0, 1.3], 0.0), 2);
        g.add_edge(START, a, vec![problem.start, g.nodes[a].q], &problem.space);
        assert_ne!(g.find(a), g.find(b));
        g.jobs.push_back(Job::Connect {
            node: a,
            root: b,
            attempt: 0,
        });
        (g, a, b)
    }

    #[test]
    fn a_failed_connection_inside_a_goal_space_is_a_meeting_point() {
        let problem = problem();
        let opts = PlannerOptions {
            turning_connections: false,
            ..PlannerOptions::default()
        };
        let cancel = AtomicBool::new(false);
        let mut world = Band;
        let mut ctx = Ctx::new(&mut world, &problem.space, &opts, &cancel);
        let (mut g, a, b) = meeting_in_front_of_the_band(&problem);
        assert!(matches!(work(&mut g, &problem, &mut ctx), Turn::Worked));
        // The turn through the band inside the space fails: a meeting point
        // at the member that tried, and the next attempt queued.
        assert_ne!(g.find(a), g.find(b));
        assert_eq!(g.meetings, vec![g.nodes[a].q]);
        assert_eq!(ctx.stats.meeting_points, 1);
        assert!(matches!(
            g.jobs.front(),
            Some(Job::Connect { attempt: 1, .. })
        ));
        // Members within the guard layer of a nearer one are not tried
        // again: the next attempt has no distinct target left.
        let c = g.add_node(Config::new([0.0, 0.5, 0.5, 0.0, 0.0, 1.3 + 1e-4], 0.0), 2);
        g.add_edge(b, c, vec![g.nodes[b].q, g.nodes[c].q], &problem.space);
        let _ = work(&mut g, &problem, &mut ctx);
        assert_eq!(ctx.stats.meeting_points, 1, "the same target tried twice");
    }

    #[test]
    fn a_turning_connection_moves_aside_to_turn() {
        let problem = problem();
        let opts = PlannerOptions::default();
        let cancel = AtomicBool::new(false);
        let mut world = SlantedBand;
        let mut ctx = Ctx::new(&mut world, &problem.space, &opts, &cancel);
        let (mut g, a, b) = meeting_in_front_of_the_band(&problem);
        assert!(matches!(work(&mut g, &problem, &mut ctx), Turn::Worked));
        // The direct run fails, the turning connection joins the two.
        assert_eq!(g.find(a), g.find(b));
        assert_eq!(ctx.stats.turning_connections, 1);
        assert_eq!(ctx.stats.turning_connections_joined, 1);
        assert!(g.meetings.is_empty());
        assert_eq!(ctx.stats.meeting_points, 0);
        let edge = g.edges.last().unwrap();
        assert_eq!((edge.a, edge.b), (a, b));
        assert_eq!(edge.configs.first(), Some(&g.nodes[a].q));
        assert_eq!(edge.configs.last(), Some(&g.nodes[b].q));
        // It moved aside to turn, and every configuration is free.
        assert!(
            edge.configs.iter().any(|c| c.pose[0] < -0.1),
            "the turn did not move aside"
        );
        for c in &edge.configs {
            assert!(
                SlantedBand.is_valid(c, KinematicStateIndex(0)).is_valid(),
                "{c:?}"
            );
        }
        for w in edge.configs.windows(2) {
            let d = SlantedBand.max_displacement_m(&w[0], &w[1], KinematicStateIndex(0));
            assert!(d < opts.d_schutz_m, "a step of {d} m");
        }
    }

    #[test]
    fn a_turning_reach_turns_a_dead_end_into_the_goal_space() {
        let problem = problem();
        let space = &problem.space;
        let opts = PlannerOptions::default();
        let cancel = AtomicBool::new(false);
        let mut world = SlantedBand;
        let mut ctx = Ctx::new(&mut world, space, &opts, &cancel);
        let state = KinematicStateIndex(0);
        // A dead end below the band, a rotation away from its goal above it.
        let goal = GoalSpace::configuration(&Config::new([0.0, 0.9, 0.5, 0.0, 0.0, 1.3], 0.0));
        let dead = |q: Config| LocalPath {
            outcome: LocalOutcome::DeadEnd,
            configs: vec![problem.start, q],
            best_distance_m: goal.distance(space, &q),
        };
        let end = Config::new([0.0, 0.9, 0.5, 0.0, 0.0, 0.2], 0.0);
        let dir = TimeDirection::Forward;
        let run = turning_reach(&mut ctx, state, dead(end), &goal, dir).unwrap();
        assert_eq!(run.outcome, LocalOutcome::Arrived);
        assert_eq!(
            (ctx.stats.turning_reaches, ctx.stats.turning_reaches_arrived),
            (1, 1)
        );
        // The run is continued from its dead end into the goal space.
        assert_eq!(&run.configs[..2], &[problem.start, end]);
        assert!(goal.distance(space, run.configs.last().unwrap()) <= opts.goal_tolerance_m);
        assert!(
            run.configs.iter().any(|c| c.pose[0] < -0.1),
            "it did not move aside"
        );
        for c in &run.configs {
            assert!(SlantedBand.is_valid(c, state).is_valid(), "{c:?}");
        }
        for w in run.configs[1..].windows(2) {
            let d = SlantedBand.max_displacement_m(&w[0], &w[1], state);
            assert!(d < opts.d_schutz_m, "a step of {d} m");
        }
        // A dead end mostly a translation away is left as it is.
        let far = Config::new([0.8, 0.0, 0.5, 0.0, 0.0, 1.2], 0.0);
        let run = turning_reach(&mut ctx, state, dead(far), &goal, dir).unwrap();
        assert_eq!(run.outcome, LocalOutcome::DeadEnd);
        assert_eq!(run.configs, vec![problem.start, far]);
        assert_eq!(ctx.stats.turning_reaches, 1);
    }

    #[test]
    fn a_turning_space_fixes_what_the_goal_space_leaves_open() {
        let space = problem().space;
        let target = Config::new([0.1, 0.2, 0.5, 0.0, 0.0, 1.3], 0.0);
        let mut goal = GoalSpace::configuration(&target);
        goal = goal.without(Coordinate::Pose(Dof::Rz));
        let turn = turning_space(&goal, &target, &space).unwrap();
        // RZ and time of the target; the translation free.
        assert_eq!(turn.values[5], Some(1.3));
        assert_eq!(turn.values[TIME], Some(0.0));
        assert_eq!((turn.values[0], turn.values[1]), (None, None));
        // Nothing left open (a configuration) or nothing selected: no turn.
        assert_eq!(
            turning_space(&GoalSpace::configuration(&target), &target, &space),
            None
        );
        assert_eq!(
            turning_space(&GoalSpace::at_time(0.0), &target, &space),
            None
        );
    }

    #[test]
    fn time_monotone_reachability_follows_the_edges_in_time() {
        let problem = problem();
        let mut g = Graph::new(KinematicStateIndex(0), 1, &problem);
        g.spaces.push(Space {
            goal: GoalSpace::at_time(0.3),
            kind: Kind::Intermediate,
            members: vec![],
        });
        let at = |t| Config::new([0.0, 0.0, 0.5, 0.0, 0.0, 0.0], t);
        // a (0.2) - b (0.5) - c (0.3, the space's member); d (0.1) alone.
        let a = g.add_node(at(0.2), 0);
        let b = g.add_node(at(0.5), 0);
        let c = g.add_node(at(0.3), 2);
        let d = g.add_node(at(0.1), 0);
        g.add_edge(a, b, vec![at(0.2), at(0.5)], &problem.space);
        g.add_edge(b, c, vec![at(0.5), at(0.3)], &problem.space);
        let forward = g.reaching(2, TimeDirection::Forward);
        let backward = g.reaching(2, TimeDirection::Backward);
        // Forward, time never falls: only c itself (a -> b -> c falls).
        assert_eq!(
            (forward[a], forward[b], forward[c], forward[d]),
            (false, false, true, false)
        );
        // Backward, time never rises: b -> c, but not a (a -> b rises).
        assert_eq!(
            (backward[a], backward[b], backward[c], backward[d]),
            (false, true, true, false)
        );
    }

    #[test]
    fn a_reach_starts_from_a_member_not_yet_joined_to_its_target() {
        let problem = problem();
        let run = |skip: bool| {
            let opts = PlannerOptions {
                skip_connected_reaches: skip,
                ..PlannerOptions::default()
            };
            let cancel = AtomicBool::new(false);
            let mut world = Open;
            let mut ctx = Ctx::new(&mut world, &problem.space, &opts, &cancel);
            let mut g = Graph::new(KinematicStateIndex(0), 5, &problem);
            g.jobs.clear();
            let at = |x| Config::new([x, 0.5, 0.5, 0.0, 0.0, 0.0], 0.0);
            for x in [0.0, 0.6] {
                g.spaces.push(Space {
                    goal: GoalSpace::configuration(&at(x)).without(Coordinate::Pose(Dof::Rz)),
                    kind: Kind::Intermediate,
                    members: vec![],
                });
            }
            // Space 2 has members `near` (joined to space 3's member) and
            // `far`; space 3 is nearer to `near`.
            let near = g.add_node(at(0.1), 2);
            let far = g.add_node(at(-0.2), 2);
            let member = g.add_node(at(0.6), 3);
            g.add_edge(near, member, vec![at(0.1), at(0.6)], &problem.space);
            g.jobs.push_back(Job::Reach { from: 2, to: 3 });
            let _ = work(&mut g, &problem, &mut ctx);
            (g.tried.contains(&(near, 3)), g.tried.contains(&(far, 3)))
        };
        assert_eq!(run(true), (false, true));
        assert_eq!(run(false), (true, false));
    }

    #[test]
    fn an_isolated_start_is_among_the_nearest_spaces() {
        let problem = problem();
        let opts = PlannerOptions {
            nearest_n: 1,
            ..PlannerOptions::default()
        };
        let cancel = AtomicBool::new(false);
        let mut world = Open;
        let mut ctx = Ctx::new(&mut world, &problem.space, &opts, &cancel);
        let mut g = Graph::new(KinematicStateIndex(0), 11, &problem);
        g.jobs.clear();
        // Intermediate goal spaces with one member each on a 0.25 m grid:
        // a new space's nearest one is rarely the start's.
        for i in 0..8 {
            for j in 0..8 {
                let q = Config::new(
                    [
                        -0.875 + 0.25 * f64::from(i),
                        -0.875 + 0.25 * f64::from(j),
                        0.5,
                        0.0,
                        0.0,
                        0.0,
                    ],
                    0.0,
                );
                g.spaces.push(Space {
                    goal: GoalSpace::configuration(&q),
                    kind: Kind::Intermediate,
                    members: vec![],
                });
                let id = g.spaces.len() - 1;
                g.add_node(q, id);
            }
        }
        let from_start = |g: &mut Graph, ctx: &mut Ctx<'_, Open>| {
            let mut n = 0;
            for _ in 0..40 {
                g.jobs.clear();
                assert!(new_intermediate(g, &problem, ctx).is_none());
                let id = g.spaces.len() - 1;
                let reach = |from, to| {
                    g.jobs.iter().any(
                        |j| matches!(*j, Job::Reach { from: f, to: t } if f == from && t == to),
                    )
                };
                if reach(START, id) && reach(id, START) {
                    n += 1;
                }
            }
            n
        };
        // Isolated: every new space is tried from and to the start.
        assert_eq!(from_start(&mut g, &mut ctx), 40);
        // Once a run from the start arrived, only as one of the nearest.
        let start = g.spaces[START].members[0];
        let other = g.spaces[2].members[0];
        let (a, b) = (g.nodes[start].q, g.nodes[other].q);
        g.add_edge(start, other, vec![a, b], &problem.space);
        let n = from_start(&mut g, &mut ctx);
        assert!(n < 10, "{n} of 40 spaces still joined to the start");
    }
}
