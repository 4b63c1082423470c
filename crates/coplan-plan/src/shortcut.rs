//! Path post-processing (beyond the seed): random shortcuts.
//!
//! Two configurations `q_i`, `q_j` (`i < j`) of the path are joined by the
//! straight line between them, sampled so that every step keeps the guard
//! layer (step scaling with `k`, seed 6.6.2) and every sample is admissible.
//! Because `t(q_i) ≤ t(q_j)` and the line is straight, time stays monotone.
//! The shortcut replaces the stretch only when it is shorter in the metric
//! by at least [`crate::PlannerOptions::shortcut_min_gain`] of it.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::ctx::Ctx;
use crate::space::{Config, KinematicStateIndex};
use crate::world::PlanningWorld;

/// Interior points of a line probed before it is walked, in bisection order.
const PROBES: [f64; 7] = [0.5, 0.25, 0.75, 0.125, 0.375, 0.625, 0.875];

/// Samples the straight line `a → b` under the guard layer; `None` if a
/// sample is not admissible or the line needs more than `max_samples`.
fn straight<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    a: &Config,
    b: &Config,
    max_samples: usize,
) -> Option<Vec<Config>> {
    // Fail fast: most shortcuts that fail cross an obstacle somewhere inside;
    // a few admissibility probes in bisection order find it before the
    // guard-layer walk measures every step up to it.
    for k in PROBES.iter().take(max_samples / 2) {
        if !ctx.admissible(&a.lerp(b, *k), state) {
            return None;
        }
    }
    let mut out = vec![*a];
    let mut cur = *a;
    let mut lambda = 0.0f64;
    while lambda < 1.0 {
        if out.len() > max_samples || ctx.interrupted().is_some() {
            return None;
        }
        let next = ctx.scale_to_guard(&cur, b, state)?;
        // Progress along the whole line (b is the far end of every trial).
        let total = ctx.space.distance(a, b);
        let reached = ctx.space.distance(a, &next);
        lambda = if total > 0.0 { reached / total } else { 1.0 };
        if next == cur {
            return None;
        }
        if next != *b && !ctx.admissible(&next, state) {
            return None;
        }
        out.push(next);
        cur = next;
        if next == *b {
            break;
        }
    }
    if out.last() != Some(b) {
        return None;
    }
    Some(out)
}

/// Shortens `path` with seeded random shortcuts.
pub(crate) fn shortcut<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    mut path: Vec<Config>,
    rng: &mut ChaCha8Rng,
) -> Vec<Config> {
    let attempts = ctx.opts.shortcut_attempts;
    for _ in 0..attempts {
        if path.len() < 3 || ctx.interrupted().is_some() {
            break;
        }
        let n = path.len();
        let i = rng.random_range(0..n - 2);
        let j = rng.random_range(i + 2..n);
        let (a, b) = (path[i], path[j]);
        if b.t < a.t {
            continue;
        }
        let old: f64 = path[i..=j]
            .windows(2)
            .map(|w| ctx.space.distance(&w[0], &w[1]))
            .sum();
        let direct = ctx.space.distance(&a, &b);
        // Only a shortcut that gains its share: walking a line costs about
        // three checks per guard-layer step, whatever it gains.
        if direct >= old - 1e-12 || old - direct < ctx.opts.shortcut_min_gain * old {
            continue;
        }
        let Some(seg) = straight(ctx, state, &a, &b, 2 * (j - i)) else {
            continue;
        };
        let mut next = Vec::with_capacity(n);
        next.extend_from_slice(&path[..i]);
        next.extend(seg);
        next.extend_from_slice(&path[j + 1..]);
        path = next;
    }
    path
}
