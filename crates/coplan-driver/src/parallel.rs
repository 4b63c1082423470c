//! The planner's search on several threads: the planner states split over a
//! rayon pool, deterministic for a given seed and thread count.
//!
//! The planner states whose START is free are dealt round-robin into one part
//! per thread; each part is the task's problem restricted to its states,
//! searched with the same seed on a world of its own. The answer is the part
//! that solved with the fewest validity checks (the lower part on a tie), so
//! it does not depend on which thread finishes first: a part stops as soon as
//! it has spent more checks than a part that already solved, since it can no
//! longer win. With one thread (or one state) the search is the sequential
//! planner's, call for call.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use coplan_plan::{
    Config, JointLimits, KinematicStateIndex, MotionValidator, PlanResult, PlanStatus,
    PlannerOptions, Problem, ProblemError, Validity, ValidityChecker,
};
use coplan_world::{Reason, TwoArmWorld};
use rayon::prelude::*;

use crate::bridge::PlanningTask;

impl std::fmt::Debug for Search<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Search")
            .field("status", &self.result.status)
            .field("parts", &self.parts)
            .field("all_checks", &self.all_checks)
            .finish_non_exhaustive()
    }
}

/// The number of threads `--threads` means by default: every core.
pub fn all_cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// What a parallel search returns: the winning part's result, on the
/// problem restricted to that part's states, and the checks of all parts.
pub struct Search<'a> {
    /// The world of the sequential search, which its simplification goes on
    /// with (its caches and counters); `None` after a parallel search.
    pub world: Option<TwoArmWorld<'a>>,
    /// The winner's result (its statistics are its own part's).
    pub result: PlanResult<Reason>,
    /// The problem the winner searched (simplify the path on it).
    pub problem: Problem,
    /// The validity checks of every part together (with the
    /// simplification's, once [`crate::plan::plan_on_threads`] simplified).
    pub all_checks: u64,
    /// The parts searched (1 for the sequential search).
    pub parts: usize,
}

/// Searches `task` on `threads` threads (see the module documentation).
pub fn search<'a>(
    task: &'a PlanningTask,
    planner: &PlannerOptions,
    seed: u64,
    threads: usize,
    cancel: &AtomicBool,
) -> Result<Search<'a>, ProblemError> {
    let parts = parts(task, threads);
    if parts.len() <= 1 {
        return sequential(task, planner, seed, cancel);
    }
    let best = AtomicU64::new(u64::MAX);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(parts.len())
        .build()
        .map_err(|_| ProblemError::NoKinematicStates)?;
    let runs: Vec<Option<(PlanResult<Reason>, Problem, u64)>> = pool.install(|| {
        parts
            .par_iter()
            .map(|states| run_part(task, states, planner, seed, cancel, &best))
            .collect()
    });
    let all_checks = runs.iter().flatten().map(|(_, _, n)| n).sum();
    let count = runs.len();
    let winner = runs
        .iter()
        .enumerate()
        .filter_map(|(i, r)| r.as_ref().map(|r| (i, r)))
        .filter(|(_, (r, _, _))| matches!(r.status, PlanStatus::Solved))
        .min_by_key(|(i, (_, _, n))| (*n, *i))
        .map(|(i, _)| i);
    let Some(i) = winner else {
        // No part solved: the sequential search says why for all states at
        // once (START or GOAL invalid, the budget) with its diagnostics.
        return sequential(task, planner, seed, cancel);
    };
    let (result, problem, _) = runs.into_iter().nth(i).flatten().expect("the winner ran");
    Ok(Search {
        world: None,
        result,
        problem,
        all_checks,
        parts: count,
    })
}

fn sequential<'a>(
    task: &'a PlanningTask,
    planner: &PlannerOptions,
    seed: u64,
    cancel: &AtomicBool,
) -> Result<Search<'a>, ProblemError> {
    let Ok(mut world) = task.world() else {
        return Err(ProblemError::NoKinematicStates);
    };
    let result = coplan_plan::plan(&task.problem, &mut world, planner, seed, cancel)?;
    let all_checks = result.stats.validity_checks;
    Ok(Search {
        world: Some(world),
        result,
        problem: task.problem.clone(),
        all_checks,
        parts: 1,
    })
}

/// The planner states of each part: those whose START is free, dealt
/// round-robin; one part when one thread is asked for.
fn parts(task: &PlanningTask, threads: usize) -> Vec<Vec<KinematicStateIndex>> {
    if threads <= 1 || task.problem.states.len() <= 1 {
        return vec![task.problem.states.clone()];
    }
    let Ok(mut world) = task.world() else {
        return vec![task.problem.states.clone()];
    };
    let free: Vec<KinematicStateIndex> = task
        .problem
        .states
        .iter()
        .copied()
        .filter(|&k| world.is_valid(&task.problem.start, k).is_valid())
        .collect();
    let n = threads.min(free.len()).max(1);
    let mut parts = vec![Vec::new(); n];
    for (i, k) in free.into_iter().enumerate() {
        parts[i % n].push(k);
    }
    parts.retain(|p| !p.is_empty());
    if parts.is_empty() {
        return vec![task.problem.states.clone()];
    }
    parts
}

/// One part's search; `None` when its world cannot be built.
fn run_part(
    task: &PlanningTask,
    states: &[KinematicStateIndex],
    planner: &PlannerOptions,
    seed: u64,
    cancel: &AtomicBool,
    best: &AtomicU64,
) -> Option<(PlanResult<Reason>, Problem, u64)> {
    let mut problem = task.problem.clone();
    problem.states = states.to_vec();
    let world = task.world().ok()?;
    let stop = AtomicBool::new(false);
    let mut capped = Capped {
        world,
        checks: 0,
        best,
        outer: cancel,
        stop: &stop,
    };
    let result = coplan_plan::plan(&problem, &mut capped, planner, seed, &stop).ok()?;
    let checks = capped.checks;
    if matches!(result.status, PlanStatus::Solved) {
        best.fetch_min(checks, Ordering::SeqCst);
    }
    Some((result, problem, checks))
}

/// A world that counts its validity checks and stops its part's search once
/// another part solved with fewer, or the caller cancelled.
struct Capped<'a, W> {
    world: W,
    checks: u64,
    best: &'a AtomicU64,
    outer: &'a AtomicBool,
    stop: &'a AtomicBool,
}

impl<W: ValidityChecker> ValidityChecker for Capped<'_, W> {
    type Reason = W::Reason;

    fn is_valid(&mut self, q: &Config, state: KinematicStateIndex) -> Validity<W::Reason> {
        self.checks += 1;
        if self.checks > self.best.load(Ordering::SeqCst) || self.outer.load(Ordering::Relaxed) {
            self.stop.store(true, Ordering::SeqCst);
        }
        self.world.is_valid(q, state)
    }
}

impl<W: MotionValidator> MotionValidator for Capped<'_, W> {
    fn max_displacement_m(
        &mut self,
        from: &Config,
        to: &Config,
        state: KinematicStateIndex,
    ) -> f64 {
        self.world.max_displacement_m(from, to, state)
    }
}

impl<W: JointLimits> JointLimits for Capped<'_, W> {
    fn normalized_joints(
        &mut self,
        q: &Config,
        state: KinematicStateIndex,
        out: &mut Vec<f64>,
    ) -> bool {
        self.world.normalized_joints(q, state, out)
    }

    fn normalized_joints_with_derivatives(
        &mut self,
        q: &Config,
        state: KinematicStateIndex,
        coords: &[usize],
        out: &mut Vec<f64>,
        derivs: &mut Vec<f64>,
    ) -> bool {
        self.world
            .normalized_joints_with_derivatives(q, state, coords, out, derivs)
    }
}
