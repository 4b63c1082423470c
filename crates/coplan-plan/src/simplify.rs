//! Path simplification, the step after [`crate::plan`] (as OMPL's
//! `PathSimplifier` after `solve()`): the shortcut post-processing applied to a solved result's path, their checks and time added to its
//! statistics.

use std::sync::atomic::AtomicBool;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::ctx::Ctx;
use crate::global::retime;
use crate::options::PlannerOptions;
use crate::result::{PlanResult, Problem};
use crate::shortcut::shortcut;
use crate::world::PlanningWorld;

/// Shortens the path of `result` (a result of [`crate::plan`] for the same
/// `problem`, `world`, `options` and `seed`) by shortcuts that keep the guard
/// layer, the joint margins and time monotonicity
/// ([`crate::SimplificationOptions`]); does nothing without a path or when
/// [`crate::SimplificationOptions::post_process`] is off.
///
/// The checks count against the same budget as the planning run's
/// ([`crate::Termination`]), and the statistics gain
/// [`crate::PlanStats::post_process_checks`],
/// [`crate::PlanStats::post_process_time_s`] and the simplified
/// [`crate::PlanStats::path_length_m`].
pub fn simplify<W: PlanningWorld>(
    problem: &Problem,
    world: &mut W,
    options: &PlannerOptions,
    seed: u64,
    cancel: &AtomicBool,
    result: &mut PlanResult<W::Reason>,
) {
    let Some(path) = result.path.as_mut() else {
        return;
    };
    if !options.simplification.post_process {
        return;
    }
    let space = &problem.space;
    // A time-independent path was searched at the start's time and timed
    // afterwards; it is shortened untimed and timed again.
    let start_t = path.configs.first().map_or(0.0, |q| q.t);
    if space.time_independent {
        path.configs.iter_mut().for_each(|q| q.t = start_t);
    }
    let stats = std::mem::take(&mut result.stats);
    let elapsed = stats.planning_time_s;
    let mut ctx = Ctx::resume(world, space, options, cancel, stats, elapsed);
    let before = ctx.stats.validity_checks + ctx.stats.motion_checks;
    let mut rng = ChaCha8Rng::seed_from_u64(seed.rotate_left(17) ^ 0x5EED);
    path.configs = shortcut(
        &mut ctx,
        path.state,
        std::mem::take(&mut path.configs),
        &mut rng,
    );
    space.complete_path(&mut path.configs);
    let mut stats = ctx.stats.clone();
    stats.post_process_checks = stats.validity_checks + stats.motion_checks - before;
    stats.planning_time_s = ctx.elapsed_s();
    stats.post_process_time_s = stats.planning_time_s - elapsed;
    stats.path_length_m = path.length_m(space);
    stats.path_configs = path.configs.len() as u64;
    if space.time_independent {
        retime(&mut path.configs, space, problem.goal.time().unwrap_or(1.0));
    }
    result.stats = stats;
}
