//! Path post-processing (beyond the seed): shortcuts by halving, then
//! random shortcuts.
//!
//! A *shortcut* joins two configurations `q_i`, `q_j` (`i < j`) of the path
//! by the straight line between them, sampled so that every step keeps the
//! guard layer (step scaling with `k`, seed 6.6.2) and every sample is
//! admissible. Because `t(q_i) ≤ t(q_j)` and the line is straight, time
//! stays monotone. A shortcut is walked only when it is shorter than the
//! stretch it replaces by at least
//! [`crate::PlannerOptions::shortcut_min_gain`] of it, and its inserted
//! samples keep [`crate::PlannerOptions::shortcut_joint_margin`] of every
//! joint's range from the limits (or as much as the nearer end of the line
//! has): the controller's joint path between two samples may bulge past a
//! sample's joint values, and a line that grazes a limit left PLATTE's
//! wrist (joint 5) 0.3° beyond it between samples.
//!
//! 1. **Halving** (deterministic): the whole path is tried as one line;
//!    where that fails, it is split at half its arc length and both halves
//!    are tried the same way, down to
//!    [`crate::PlannerOptions::shortcut_split_depth`] levels. A path that
//!    has a free straight line from end to end gets it at the cost of one
//!    walk; a winding one gets the longest free lines between the split
//!    points.
//! 2. **Random shortcuts**: [`crate::PlannerOptions::shortcut_attempts`]
//!    lines between two points drawn uniformly by arc length (long, sparse
//!    steps weigh as much as they are long) and rounded outwards to the
//!    path's configurations. A draw that cannot gain its share (both ends
//!    on one straight stretch, which after the halving is most of them) is
//!    drawn again without being counted, up to 16 draws per attempt.
//!
//! Both passes stop when the run is cancelled or out of budget
//! ([`Ctx::interrupted`]); the random draws come from the run's seeded
//! generator, so a seed gives one path.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::ctx::Ctx;
use crate::space::{Config, KinematicStateIndex};
use crate::world::PlanningWorld;

/// Interior points of a line probed before it is walked, in bisection order.
const PROBES: [f64; 7] = [0.5, 0.25, 0.75, 0.125, 0.375, 0.625, 0.875];

/// Draws per counted random attempt at most (the draws that cannot gain
/// their share are not counted).
const DRAWS_PER_ATTEMPT: usize = 16;

/// Samples the straight line `a → b` under the guard layer; `None` if a
/// sample is not admissible, comes nearer a joint limit than the margin
/// allows, or the line needs more than `max_samples`.
fn straight<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    a: &Config,
    b: &Config,
    max_samples: usize,
) -> Option<Vec<Config>> {
    // Each joint's least margin on the line: the option's, or less where an
    // end of the line is nearer its limit.
    let margin = ctx.opts.shortcut_joint_margin;
    let mut floor = Vec::new();
    let mut here = Vec::new();
    if margin > 0.0 {
        if !ctx.joint_margins(a, state, &mut floor) || !ctx.joint_margins(b, state, &mut here) {
            return None;
        }
        for (f, m) in floor.iter_mut().zip(&here) {
            *f = f.min(*m).min(margin);
        }
    }
    // Fail fast: most shortcuts that fail cross an obstacle or come near a
    // joint limit somewhere inside; a few probes in bisection order find it
    // before the guard-layer walk measures every step up to it.
    for k in PROBES.iter().take(max_samples / 2) {
        let p = a.lerp(b, *k);
        if !ctx.admissible(&p, state) || !keeps_margin(ctx, state, &p, &floor, &mut here) {
            return None;
        }
    }
    let mut out = vec![*a];
    let mut cur = *a;
    let mut lambda = 0.0f64;
    // The metric length the next step is expected to keep the guard layer
    // with: the last step's, scaled by `k · d_schutz / d_max` of it (along a
    // line `d_max` changes slowly), so that the first trial of a step
    // usually holds and the far end is not measured for every sample.
    let mut expected: Option<f64> = None;
    let total = ctx.space.distance(a, b);
    while lambda < 1.0 {
        if out.len() > max_samples || ctx.interrupted().is_some() {
            return None;
        }
        let remaining = ctx.space.distance(&cur, b);
        let target = match expected {
            Some(l) if l > 0.0 && l < remaining => cur.lerp(b, l / remaining),
            _ => *b,
        };
        let next = ctx.scale_to_guard(&cur, &target, state)?;
        let d = ctx.last_displacement();
        let step = ctx.space.distance(&cur, &next);
        expected = (d > 0.0 && d.is_finite())
            .then(|| step * ctx.opts.step_scale_k * ctx.opts.d_schutz_m / d);
        // Progress along the whole line (every step stays on it).
        let reached = ctx.space.distance(a, &next);
        lambda = if total > 0.0 { reached / total } else { 1.0 };
        if next == cur {
            return None;
        }
        if next != *b
            && (!ctx.admissible(&next, state)
                || !keeps_margin(ctx, state, &next, &floor, &mut here))
        {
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

/// Whether every joint at `q` keeps its least margin `floor` (none when
/// `floor` is empty: no margin asked); `here` is scratch.
fn keeps_margin<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    q: &Config,
    floor: &[f64],
    here: &mut Vec<f64>,
) -> bool {
    floor.is_empty()
        || (ctx.joint_margins(q, state, here) && here.iter().zip(floor).all(|(m, f)| m >= f))
}

/// Metric length of `configs`.
fn length<W: PlanningWorld>(ctx: &Ctx<'_, W>, configs: &[Config]) -> f64 {
    configs
        .windows(2)
        .map(|w| ctx.space.distance(&w[0], &w[1]))
        .sum()
}

/// Whether the line `path[0] → path[last]` would gain its share of the
/// stretch `path` (and runs forward in time).
fn gains<W: PlanningWorld>(ctx: &Ctx<'_, W>, path: &[Config]) -> bool {
    let (Some(a), Some(b)) = (path.first(), path.last()) else {
        return false;
    };
    if path.len() < 3 || b.t < a.t {
        return false;
    }
    let old = length(ctx, path);
    let direct = ctx.space.distance(a, b);
    // Only a shortcut that gains its share: walking a line costs about
    // three checks per guard-layer step, whatever it gains.
    direct < old - 1e-12 && old - direct >= ctx.opts.shortcut_min_gain * old
}

/// The line replacing the stretch `path` (its ends included), if it gains
/// its share and is free.
fn shortcut_of<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    path: &[Config],
) -> Option<Vec<Config>> {
    if !gains(ctx, path) {
        return None;
    }
    let (a, b) = (path[0], path[path.len() - 1]);
    // As many samples as twice the stretch's steps: the line is shorter and
    // its steps are as long as the guard layer allows (on the seed tasks it
    // never needed more).
    straight(ctx, state, &a, &b, 2 * (path.len() - 1))
}

/// Pass 1: `path` as one line, else its two halves by arc length, down to
/// `depth` more levels; appends the result without its first
/// configuration to `out`.
fn halve<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    path: &[Config],
    depth: usize,
    out: &mut Vec<Config>,
) {
    let n = path.len();
    if n < 3 || ctx.interrupted().is_some() {
        out.extend_from_slice(&path[1..]);
        return;
    }
    if let Some(line) = shortcut_of(ctx, state, path) {
        out.extend_from_slice(&line[1..]);
        return;
    }
    if depth == 0 {
        out.extend_from_slice(&path[1..]);
        return;
    }
    let half = length(ctx, path) / 2.0;
    let mut s = 0.0;
    let mut mid = n / 2;
    for k in 1..n {
        s += ctx.space.distance(&path[k - 1], &path[k]);
        if s >= half {
            mid = k;
            break;
        }
    }
    let mid = mid.clamp(1, n - 2);
    halve(ctx, state, &path[..=mid], depth - 1, out);
    halve(ctx, state, &path[mid..], depth - 1, out);
}

/// Two configuration indices `i + 2 ≤ j` of a path with cumulative arc
/// lengths `cumulative` (total `> 0`): two points drawn uniformly by arc
/// length, `i` the configuration at or before the first, `j` the one at or
/// after the second; `None` when they fall on one or two neighbouring steps.
fn draw(cumulative: &[f64], rng: &mut ChaCha8Rng) -> Option<(usize, usize)> {
    let n = cumulative.len();
    let total = cumulative[n - 1];
    let u: f64 = rng.random_range(0.0..total);
    let v: f64 = rng.random_range(0.0..total);
    let (u, v) = if u <= v { (u, v) } else { (v, u) };
    let i = cumulative.partition_point(|&c| c <= u).saturating_sub(1);
    let j = cumulative.partition_point(|&c| c < v).min(n - 1);
    (j >= i + 2).then_some((i, j))
}

/// Shortens `path`: shortcuts by halving, then seeded random shortcuts (see
/// the module documentation).
pub(crate) fn shortcut<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    mut path: Vec<Config>,
    rng: &mut ChaCha8Rng,
) -> Vec<Config> {
    if path.len() >= 3 && ctx.opts.shortcut_split_depth > 0 {
        let mut out = Vec::with_capacity(path.len());
        out.push(path[0]);
        halve(
            ctx,
            state,
            &path,
            ctx.opts.shortcut_split_depth - 1,
            &mut out,
        );
        path = out;
    }
    let attempts = ctx.opts.shortcut_attempts;
    let mut counted = 0;
    let mut draws = 0;
    // The path's cumulative arc lengths, measured again when a shortcut
    // changed it.
    let mut cumulative = Vec::new();
    let mut changed = true;
    while counted < attempts && draws < DRAWS_PER_ATTEMPT * attempts {
        if path.len() < 3 || ctx.interrupted().is_some() {
            break;
        }
        draws += 1;
        if changed {
            cumulative.clear();
            cumulative.push(0.0);
            let mut s = 0.0;
            for w in path.windows(2) {
                s += ctx.space.distance(&w[0], &w[1]);
                cumulative.push(s);
            }
            changed = false;
        }
        let total = cumulative[cumulative.len() - 1];
        if !(total > 0.0 && total.is_finite()) {
            break;
        }
        let Some((i, j)) = draw(&cumulative, rng) else {
            continue;
        };
        if !gains(ctx, &path[i..=j]) {
            continue;
        }
        counted += 1;
        let Some(line) = shortcut_of(ctx, state, &path[i..=j]) else {
            continue;
        };
        let mut next = Vec::with_capacity(path.len());
        next.extend_from_slice(&path[..i]);
        next.extend(line);
        next.extend_from_slice(&path[j + 1..]);
        path = next;
        changed = true;
    }
    path
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::AtomicBool;

    use rand::SeedableRng;

    use super::*;
    use crate::options::PlannerOptions;
    use crate::space::{Dof, StateSpace};
    use crate::world::{JointLimits, MotionValidator, Validity, ValidityChecker};

    const D: f64 = 0.05;

    /// A point in the plane, free outside a disc (if any); one "joint" at
    /// 0.5 of its range except within 0.15 of (1, 0), where it rises to 0.97
    /// (a limit grazed in the middle of the straight line from (0, 0) to
    /// (2, 0)).
    struct Plane {
        disc: Option<([f64; 2], f64)>,
    }

    impl ValidityChecker for Plane {
        type Reason = ();
        fn is_valid(&mut self, q: &Config, _: KinematicStateIndex) -> Validity<()> {
            match self.disc {
                Some((c, r)) if (q.pose[0] - c[0]).hypot(q.pose[1] - c[1]) <= r => {
                    Validity::Invalid(())
                }
                _ => Validity::Valid,
            }
        }
    }

    impl MotionValidator for Plane {
        fn max_displacement_m(&mut self, a: &Config, b: &Config, _: KinematicStateIndex) -> f64 {
            (a.translation_m() - b.translation_m()).norm()
        }
    }

    impl JointLimits for Plane {
        fn normalized_joints(
            &mut self,
            q: &Config,
            _: KinematicStateIndex,
            out: &mut Vec<f64>,
        ) -> bool {
            let r2 = (q.pose[0] - 1.0).powi(2) + q.pose[1].powi(2);
            out.push(0.5 + 0.47 * (1.0 - r2 / 0.0225).max(0.0));
            true
        }
    }

    fn space() -> StateSpace {
        StateSpace::new([
            (-1.0, 3.0),
            (-2.0, 2.0),
            (0.0, 0.0),
            (0.0, 0.0),
            (0.0, 0.0),
            (0.0, 0.0),
        ])
        .fix(Dof::Z, 0.0)
        .fix(Dof::Rx, 0.0)
        .fix(Dof::Ry, 0.0)
        .fix(Dof::Rz, 0.0)
    }

    fn xy(x: f64, y: f64, t: f64) -> Config {
        Config::new([x, y, 0.0, 0.0, 0.0, 0.0], t)
    }

    /// The polyline through `points` in steps shorter than the guard layer,
    /// timed from 0 to 1 by arc length.
    fn polyline(points: &[[f64; 2]]) -> Vec<Config> {
        let mut xs = vec![points[0]];
        for w in points.windows(2) {
            let (a, b) = (w[0], w[1]);
            let l = (b[0] - a[0]).hypot(b[1] - a[1]);
            let n = (l / (0.8 * D)).ceil() as usize;
            for k in 1..=n {
                let f = k as f64 / n as f64;
                xs.push([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]);
            }
        }
        let mut s = vec![0.0];
        for w in xs.windows(2) {
            s.push(s.last().unwrap() + (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]));
        }
        let total = *s.last().unwrap();
        xs.iter()
            .zip(&s)
            .map(|(p, si)| xy(p[0], p[1], si / total))
            .collect()
    }

    fn opts() -> PlannerOptions {
        PlannerOptions {
            d_schutz_m: D,
            ..PlannerOptions::default()
        }
    }

    fn run(world: &mut Plane, o: &PlannerOptions, path: &[Config], seed: u64) -> Vec<Config> {
        let space = space();
        let cancel = AtomicBool::new(false);
        let mut ctx = Ctx::new(world, &space, o, &cancel);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        shortcut(&mut ctx, KinematicStateIndex(0), path.to_vec(), &mut rng)
    }

    fn len(path: &[Config]) -> f64 {
        let space = space();
        path.windows(2).map(|w| space.distance(&w[0], &w[1])).sum()
    }

    /// Same ends, every sample free, every step under the guard layer, time
    /// never decreasing.
    fn assert_valid(world: &mut Plane, before: &[Config], after: &[Config]) {
        assert_eq!(after.first(), before.first());
        assert_eq!(after.last(), before.last());
        for q in after {
            assert!(
                world.is_valid(q, KinematicStateIndex(0)).is_valid(),
                "{q:?}"
            );
        }
        for w in after.windows(2) {
            assert!(
                w[1].t >= w[0].t,
                "time runs backwards: {} -> {}",
                w[0].t,
                w[1].t
            );
            let d = world.max_displacement_m(&w[0], &w[1], KinematicStateIndex(0));
            assert!(d < D, "guard layer violated: {d}");
        }
    }

    fn zigzag() -> Vec<Config> {
        polyline(&[[0.0, 0.0], [0.5, 0.5], [1.0, -0.5], [1.5, 0.5], [2.0, 0.0]])
    }

    /// A free line is walked with one measured step per sample (the step
    /// expected from the last one holds), in steps close to the guard
    /// layer: a walk that tried the far end first measured two per sample.
    #[test]
    fn a_line_is_walked_with_one_measure_per_sample() {
        let mut world = Plane { disc: None };
        let space = space();
        let o = PlannerOptions {
            shortcut_joint_margin: 0.0,
            ..opts()
        };
        let cancel = AtomicBool::new(false);
        let mut ctx = Ctx::new(&mut world, &space, &o, &cancel);
        let (a, b) = (xy(0.0, 0.1, 0.0), xy(2.0, 0.1, 1.0));
        let line = straight(&mut ctx, KinematicStateIndex(0), &a, &b, 1000).expect("free");
        let measures = ctx.stats.motion_checks;
        let steps = line.len() as u64 - 1;
        assert!(
            measures <= steps + 2,
            "{measures} measures for {steps} steps"
        );
        for w in line.windows(2) {
            let d = (w[1].translation_m() - w[0].translation_m()).norm();
            assert!(d < D, "{d}");
        }
        // All but the last step near `k · d_schutz`.
        for w in line[..line.len() - 1].windows(2) {
            let d = (w[1].translation_m() - w[0].translation_m()).norm();
            assert!(d > 0.8 * o.step_scale_k * D, "{d}");
        }
    }

    #[test]
    fn halving_straightens_a_zigzag_in_free_space() {
        let mut world = Plane { disc: None };
        let path = zigzag();
        // The halving alone: its first line is the straight one.
        let o = PlannerOptions {
            shortcut_attempts: 0,
            shortcut_joint_margin: 0.0,
            ..opts()
        };
        let out = run(&mut world, &o, &path, 1);
        assert_valid(&mut world, &path, &out);
        let direct = space().distance(&path[0], path.last().unwrap());
        assert!(
            (len(&out) - direct).abs() < 1e-9,
            "{} vs {direct}",
            len(&out)
        );
        // The random shortcuts alone shorten it too, but not as far.
        let o = PlannerOptions {
            shortcut_split_depth: 0,
            shortcut_joint_margin: 0.0,
            ..opts()
        };
        let random = run(&mut world, &o, &path, 1);
        assert_valid(&mut world, &path, &random);
        assert!(len(&random) < 0.9 * len(&path));
        assert!(len(&random) >= len(&out) - 1e-9);
    }

    #[test]
    fn a_path_around_an_obstacle_is_shortened_and_stays_valid() {
        // A disc across the straight line; the path zig-zags around it.
        let mut world = Plane {
            disc: Some(([1.0, 0.0], 0.3)),
        };
        let path = polyline(&[
            [0.0, 0.0],
            [0.3, 0.5],
            [0.6, 0.2],
            [1.0, 0.8],
            [1.4, 0.3],
            [1.7, 0.6],
            [2.0, 0.0],
        ]);
        assert_valid(&mut world, &path, &path);
        let o = PlannerOptions {
            shortcut_joint_margin: 0.0,
            ..opts()
        };
        let out = run(&mut world, &o, &path, 7);
        assert_valid(&mut world, &path, &out);
        let direct = space().distance(&path[0], path.last().unwrap());
        assert!(
            len(&out) < 0.85 * len(&path),
            "{} of {}",
            len(&out),
            len(&path)
        );
        assert!(len(&out) > direct + 0.05, "through the disc? {}", len(&out));
        // The same seed gives the same path.
        assert_eq!(run(&mut world, &o, &path, 7), out);
    }

    #[test]
    fn shortcuts_keep_their_joint_margin() {
        let mut world = Plane { disc: None };
        let path = zigzag();
        let joint = |world: &mut Plane, q: &Config| {
            let mut s = Vec::new();
            assert!(world.normalized_joints(q, KinematicStateIndex(0), &mut s));
            s[0].min(1.0 - s[0])
        };
        let least = |world: &mut Plane, p: &[Config]| {
            p.iter()
                .map(|q| joint(world, q))
                .fold(f64::INFINITY, f64::min)
        };
        // The zig-zag keeps away from the grazing spot.
        assert_eq!(least(&mut world, &path), 0.5);
        // Without a margin: the straight line, 0.03 from the limit at (1, 0).
        let o = PlannerOptions {
            shortcut_joint_margin: 0.0,
            ..opts()
        };
        let free = run(&mut world, &o, &path, 3);
        let direct = space().distance(&path[0], path.last().unwrap());
        assert!((len(&free) - direct).abs() < 1e-9);
        assert!(least(&mut world, &free) < 0.05);
        // With 0.05: every sample keeps it, and the path is still shortened.
        let o = PlannerOptions {
            shortcut_joint_margin: 0.05,
            ..opts()
        };
        let kept = run(&mut world, &o, &path, 3);
        assert_valid(&mut world, &path, &kept);
        assert!(least(&mut world, &kept) >= 0.05);
        assert!(len(&kept) < 0.9 * len(&path), "{}", len(&kept));
    }

    /// A line that comes too near a joint limit halfway is refused by its
    /// probes, before the walk measures a step.
    #[test]
    fn a_line_near_a_joint_limit_fails_on_its_probes() {
        let mut world = Plane { disc: None };
        let space = space();
        let o = PlannerOptions {
            shortcut_joint_margin: 0.05,
            ..opts()
        };
        let cancel = AtomicBool::new(false);
        let mut ctx = Ctx::new(&mut world, &space, &o, &cancel);
        let (a, b) = (xy(0.0, 0.0, 0.0), xy(2.0, 0.0, 1.0));
        assert!(straight(&mut ctx, KinematicStateIndex(0), &a, &b, 1000).is_none());
        assert_eq!(ctx.stats.motion_checks, 0, "walked before refusing");
        assert_eq!(ctx.stats.validity_checks, 1, "the middle probe refuses it");
    }

    #[test]
    fn cancelled_or_switched_off_keeps_the_path() {
        let mut world = Plane { disc: None };
        let path = zigzag();
        let o = PlannerOptions {
            shortcut_split_depth: 0,
            shortcut_attempts: 0,
            ..opts()
        };
        assert_eq!(run(&mut world, &o, &path, 0), path);
        let space = space();
        let cancel = AtomicBool::new(true);
        let o = opts();
        let mut ctx = Ctx::new(&mut world, &space, &o, &cancel);
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let out = shortcut(&mut ctx, KinematicStateIndex(0), path.clone(), &mut rng);
        assert_eq!(out, path);
        assert_eq!(ctx.stats.validity_checks, 0);
    }
}
