//! Path post-processing (beyond the thesis): shortcuts by halving, then
//! random shortcuts.
//!
//! A *shortcut* joins two configurations `q_i`, `q_j` (`i < j`) of the path
//! by the straight line between them, sampled so that every step keeps the
//! guard layer (step scaling with `k`, thesis 6.6.2) and every sample is
//! admissible. Because `t(q_i) ≤ t(q_j)` and the line is straight, time
//! stays monotone. A shortcut is taken only when it is shorter than the
//! stretch it replaces by at least
//! [`crate::SimplificationOptions::shortcut_min_gain`] of it, and its inserted
//! samples keep [`crate::SimplificationOptions::shortcut_joint_margin`] of every
//! joint's range from the limits (or as much as the nearer end of the line
//! has): the controller's joint path between two samples may bulge past a
//! sample's joint values, and a line that grazes a limit left PLATTE's
//! wrist (joint 5) 0.3° beyond it between samples.
//!
//! 1. **Halving** (deterministic): the whole path is tried as one line;
//!    where that fails, it is split at half its arc length and both halves
//!    are tried the same way, down to
//!    [`crate::SimplificationOptions::shortcut_split_depth`] levels. A path that
//!    has a free straight line from end to end gets it at the cost of its
//!    probes and one walk; a winding one gets the longest free lines
//!    between the split points.
//! 2. **Random shortcuts**: [`crate::SimplificationOptions::shortcut_attempts`]
//!    lines between two points drawn uniformly by arc length (long, sparse
//!    steps weigh as much as they are long) and rounded outwards to the
//!    path's configurations. A draw that cannot gain its share (both ends
//!    on one straight stretch, which after the halving is most of them) is
//!    drawn again without being counted, up to 16 draws per attempt.
//!
//! A line is *taken on its probes* and walked later: a line that gains its
//! share and is admissible, within the joint margin, at dyadic points about
//! [`PROBE_SPACING`] guard layers apart (probed in bisection order) replaces
//! its stretch in the working path, with its probe points as the
//! configurations inside it, and the stretch it replaced is kept. A later
//! shortcut that starts or ends inside a line *joins* it: the new line
//! takes the part of the old one before its start (after its end) along,
//! runs straight between its *corners* (the old line's and its own ends)
//! and replaces the stretch from the old line's start to its end, the old
//! line whole inside it; each leg keeps the joint margin of the line it
//! was probed as (a part of a line measured by its own ends asked more
//! where the line passed a joint's dip below its ends' margins). Lines
//! are walked once both passes are done, leg by leg between their
//! corners and inside a leg from probe point to probe point (a probe
//! point is a sample of the walk and is not checked again; each stretch
//! between two is cut into as few equal guard-layer steps as its measure
//! allows); where a walk fails, the stretch the line replaced is back and
//! its own lines are walked in turn (those with a leg through the sample
//! it failed at fail without a walk), and the random shortcuts get
//! another round on what came back. A line that a
//! later, longer one bypasses is never walked: the random shortcuts
//! overlap, and walking each when it was taken walked STANGE's 1.2 m path
//! about fifteen times over; walking a line when a later one started or
//! ended inside it (through that point) still spent more than ten times the
//! final path's checks there, most on parts that the later line bypassed.
//!
//! Both passes stop when the run is cancelled or out of budget
//! ([`Ctx::interrupted`]; a walk cut short gives back its stretch, so the
//! path stays valid); the random draws come from the run's seeded
//! generator, so a seed gives one path.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::ctx::Ctx;
use crate::result::Phase;
use crate::space::{COORDS, Config, KinematicStateIndex};
use crate::world::PlanningWorld;

/// Spacing of a line's probes before it is taken ([`probe_line`]), in
/// guard layers of metric length.
const PROBE_SPACING: f64 = 3.0;

/// Draws per counted random attempt at most (the draws that cannot gain
/// their share are not counted).
const DRAWS_PER_ATTEMPT: usize = 16;

/// [`straight_with`] with the margin of the line's own ends
/// ([`margin_floor`]); `None` where that fails (tests).
#[cfg(test)]
fn straight<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    a: &Config,
    b: &Config,
    max_samples: usize,
) -> Option<Vec<Config>> {
    let floor = margin_floor(ctx, state, a, b)?;
    straight_with(ctx, state, a, b, &floor, max_samples).ok()
}

/// Samples the straight line `a → b` under the guard layer
/// ([`guard_steps`]), every sample inside the line keeping the joint margin
/// `floor` (the line's that `a → b` is a leg of); its ends are not checked
/// (they are configurations of the path or probe points). `Err(Some(q))`
/// when sample `q` is not admissible or comes nearer a joint limit than
/// `floor`, `Err(None)` when the line needs more than `max_samples` or the
/// walk stops otherwise (no progress, interrupted).
fn straight_with<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    a: &Config,
    b: &Config,
    floor: &[f64],
    max_samples: usize,
) -> Result<Vec<Config>, Option<Config>> {
    let inner = guard_steps(ctx, state, a, b, max_samples).ok_or(None)?;
    let mut here = Vec::new();
    for q in &inner {
        if ctx.interrupted().is_some() {
            return Err(None);
        }
        if !sample_ok(ctx, state, q, floor, &mut here) {
            return Err(Some(*q));
        }
    }
    let mut out = Vec::with_capacity(inner.len() + 2);
    out.push(*a);
    out.extend(inner);
    out.push(*b);
    Ok(out)
}

/// The configurations strictly inside the line `a → b` that cut it into
/// equal steps each keeping the guard layer (`d_max < d_schutz`), as few as
/// the measure of the whole line predicts (`d_max / (k · d_schutz)` steps)
/// and more where a step is measured too long; measured only, none checked
/// for validity. `None` when more than `max_samples` are needed or the
/// measure does not settle.
fn guard_steps<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    a: &Config,
    b: &Config,
    max_samples: usize,
) -> Option<Vec<Config>> {
    let (d_schutz, k) = (ctx.opts.local.d_schutz_m, ctx.opts.local.step_scale_k);
    let d = ctx.displacement(a, b, state);
    if d < d_schutz {
        return Some(Vec::new());
    }
    if !d.is_finite() {
        return None;
    }
    let mut n = ((d / (k * d_schutz)).ceil() as usize).max(2);
    for _ in 0..MAX_GUARD_ROUNDS {
        if n > max_samples + 1 || ctx.interrupted().is_some() {
            return None;
        }
        let points: Vec<Config> = (1..n).map(|m| a.lerp(b, m as f64 / n as f64)).collect();
        let mut longest = 0.0f64;
        let mut from = *a;
        for q in points.iter().chain(std::iter::once(b)) {
            let dq = ctx.displacement(&from, q, state);
            if dq >= d_schutz {
                longest = dq;
                break;
            }
            from = *q;
        }
        if longest == 0.0 {
            return Some(points);
        }
        let grow = if longest.is_finite() {
            (n as f64 * longest / (k * d_schutz)).ceil() as usize
        } else {
            2 * n
        };
        n = grow.max(n + 1);
    }
    None
}

/// Rounds of [`guard_steps`] at most (each with more, shorter steps).
const MAX_GUARD_ROUNDS: usize = 8;

/// Each joint's least margin on the line `a → b`: the option's, or less
/// where an end of the line is nearer its limit (empty when no margin is
/// asked); `None` when an end has no joint solution.
fn margin_floor<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    a: &Config,
    b: &Config,
) -> Option<Vec<f64>> {
    let margin = ctx.opts.simplification.shortcut_joint_margin;
    let mut floor = Vec::new();
    if margin > 0.0 {
        let mut here = Vec::new();
        if !ctx.joint_margins(a, state, &mut floor) || !ctx.joint_margins(b, state, &mut here) {
            return None;
        }
        for (f, m) in floor.iter_mut().zip(&here) {
            *f = f.min(*m).min(margin);
        }
    }
    Some(floor)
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

/// Whether a sample of a line keeps the joint margin `floor` and is
/// admissible: the margin first, since it needs the joint solution only and
/// spares the validity check (with its collision test) where it fails.
fn sample_ok<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    q: &Config,
    floor: &[f64],
    here: &mut Vec<f64>,
) -> bool {
    keeps_margin(ctx, state, q, floor, here) && ctx.admissible(q, state)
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
    // two checks per guard-layer step, whatever it gains.
    direct < old - 1e-12 && old - direct >= ctx.opts.simplification.shortcut_min_gain * old
}

/// A step of the working path: walked under the guard layer (or a step of
/// the planner's path), or part of a line taken on its probes and not yet
/// walked (its index in [`Lines`]; the line's probe points are the
/// working path's configurations between its parts).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Seg {
    Walked,
    Line(usize),
}

/// A stretch of the working path: configurations (both ends) and the steps
/// between them.
#[derive(Debug, Clone, Default)]
struct Stretch {
    configs: Vec<Config>,
    segs: Vec<Seg>,
}

impl Stretch {
    fn walked(configs: Vec<Config>) -> Self {
        let segs = vec![Seg::Walked; configs.len().saturating_sub(1)];
        Self { configs, segs }
    }

    fn sub(&self, i: usize, j: usize) -> Stretch {
        Stretch {
            configs: self.configs[i..=j].to_vec(),
            segs: self.segs[i..j].to_vec(),
        }
    }

    /// Replaces configurations `i..=j` (and the steps between) by `with`,
    /// whose ends are configurations `i` and `j`.
    fn splice(&mut self, i: usize, j: usize, with: Stretch) {
        self.configs.splice(i..=j, with.configs);
        self.segs.splice(i..j, with.segs);
    }

    /// The line not yet walked that configuration `k` lies inside (between
    /// two of its parts), if any.
    fn line_inside(&self, k: usize) -> Option<usize> {
        match self.segs.get(k) {
            Some(&Seg::Line(g)) if k > 0 && self.segs[k - 1] == Seg::Line(g) => Some(g),
            _ => None,
        }
    }

    /// The steps `s..e` of the line whose part is step `k`.
    fn line_run(&self, k: usize) -> (usize, usize) {
        let g = self.segs[k];
        let mut s = k;
        while s > 0 && self.segs[s - 1] == g {
            s -= 1;
        }
        let mut e = k + 1;
        while e < self.segs.len() && self.segs[e] == g {
            e += 1;
        }
        (s, e)
    }
}

/// A straight line taken on its probes: the probe points (both ends
/// included, in order) and the joint margin they keep ([`margin_floor`]
/// of its ends).
#[derive(Debug, Clone)]
struct Probed {
    points: Vec<Config>,
    floor: Vec<f64>,
}

/// The lines taken on their probes: the stretch each replaced, the
/// guard-layer steps that stretch stands for once walked, the corners
/// between which the line runs straight (indices into its configurations,
/// the first and the last included) and per leg between two corners the
/// joint margin of the probed line it is part of.
#[derive(Default)]
struct Lines {
    replaced: Vec<Stretch>,
    steps: Vec<usize>,
    corners: Vec<Vec<usize>>,
    floors: Vec<Vec<Vec<f64>>>,
}

impl Lines {
    fn steps_of(&self, st: &Stretch) -> usize {
        let mut n = 0;
        let mut k = 0;
        while k < st.segs.len() {
            match st.segs[k] {
                Seg::Walked => {
                    n += 1;
                    k += 1;
                }
                Seg::Line(g) => {
                    n += self.steps[g];
                    k = st.line_run(k).1;
                }
            }
        }
        n
    }

    /// The straight line `line` that replaces the stretch `replaced`.
    fn add(&mut self, replaced: Stretch, line: Probed) -> Stretch {
        let corners = vec![0, line.points.len() - 1];
        self.add_legs(replaced, line.points, corners, vec![line.floor])
    }

    fn add_legs(
        &mut self,
        replaced: Stretch,
        points: Vec<Config>,
        corners: Vec<usize>,
        floors: Vec<Vec<f64>>,
    ) -> Stretch {
        debug_assert_eq!(corners.first(), Some(&0));
        debug_assert_eq!(corners.last(), Some(&(points.len() - 1)));
        debug_assert_eq!(floors.len() + 1, corners.len());
        let g = self.replaced.len();
        self.steps.push(self.steps_of(&replaced));
        self.replaced.push(replaced);
        self.corners.push(corners);
        self.floors.push(floors);
        let segs = vec![Seg::Line(g); points.len() - 1];
        Stretch {
            configs: points,
            segs,
        }
    }

    /// The stretch `configs[i..=j]` of `path` replaced by the straight line
    /// `line` from configuration `i` to `j`, joining a line that `i` or `j`
    /// lies inside: the stretch replaced then reaches from that line's
    /// start (to its end), and the new line runs along the part of it
    /// before `i` (after `j`) through its corners, each leg keeping the
    /// joint margin it was probed with.
    fn take(&mut self, path: &mut Stretch, i: usize, j: usize, line: Probed) {
        let (mut s, mut e) = (i, j);
        let mut configs = Vec::with_capacity(line.points.len());
        let mut corners = Vec::new();
        let mut floors = Vec::new();
        if let Some(g) = path.line_inside(i) {
            s = path.line_run(i).0;
            let legs = self.corners[g].iter().take_while(|&&c| c < i - s).count();
            corners.extend_from_slice(&self.corners[g][..legs]);
            floors.extend_from_slice(&self.floors[g][..legs]);
            configs.extend_from_slice(&path.configs[s..i]);
        }
        corners.push(configs.len());
        configs.extend_from_slice(&line.points);
        corners.push(configs.len() - 1);
        floors.push(line.floor);
        if let Some(g) = path.line_inside(j) {
            let (ls, le) = path.line_run(j);
            let (off, base) = (j - ls, configs.len() - 1);
            // The first corner after `j` ends the leg `j` lies on.
            let m = self.corners[g].iter().take_while(|&&c| c <= off).count();
            configs.extend_from_slice(&path.configs[j + 1..=le]);
            corners.extend(self.corners[g][m..].iter().map(|&c| base + c - off));
            floors.extend_from_slice(&self.floors[g][m - 1..]);
            e = le;
        }
        let joined = self.add_legs(path.sub(s, e), configs, corners, floors);
        path.splice(s, e, joined);
    }
}

/// The line `a → b` through its probe points (ends included, in order)
/// when it is admissible and keeps the joint margin of [`straight`] at
/// points about [`PROBE_SPACING`] guard layers apart (at least 7, at most
/// 255), probed in bisection order: most lines that fail cross an obstacle
/// or come near a joint limit somewhere inside.
fn probe_line<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    a: &Config,
    b: &Config,
) -> Option<Probed> {
    let cells = ctx.space.distance(a, b) / (PROBE_SPACING * ctx.opts.local.d_schutz_m);
    let levels = if cells > 8.0 {
        (cells.log2().ceil() as u32).min(8)
    } else {
        3
    };
    let floor = margin_floor(ctx, state, a, b)?;
    let mut here = Vec::new();
    let n = 1usize << levels;
    let mut points = vec![*a; n + 1];
    points[n] = *b;
    for level in 1..=levels {
        let step = n >> level;
        for k in (step..n).step_by(2 * step) {
            if ctx.interrupted().is_some() {
                return None;
            }
            let p = a.lerp(b, k as f64 / n as f64);
            if !sample_ok(ctx, state, &p, &floor, &mut here) {
                return None;
            }
            points[k] = p;
        }
    }
    Some(Probed { points, floor })
}

/// Whether `q` lies on the segment `a → b` (coordinate-wise, as
/// [`Config::lerp`] puts it there).
fn on_segment(a: &Config, b: &Config, q: &Config) -> bool {
    let (mut dd, mut dq) = (0.0, 0.0);
    for i in 0..COORDS {
        let d = b.coord(i) - a.coord(i);
        dd += d * d;
        dq += d * (q.coord(i) - a.coord(i));
    }
    let lambda = if dd > 0.0 { dq / dd } else { 0.0 };
    (0.0..=1.0).contains(&lambda)
        && (0..COORDS).all(|i| {
            let on = a.coord(i) + lambda * (b.coord(i) - a.coord(i));
            (on - q.coord(i)).abs() <= 1e-9 * (1.0 + on.abs())
        })
}

/// Walks the line whose part is step `k` of `path` under the guard layer
/// ([`straight_with`]), leg by leg between its corners, each with its
/// joint margin, from probe point to probe point. Where a walk fails, the stretch the line replaced takes
/// its place and the answer is `false`; the sample it failed at joins
/// `bad`, and a line with a leg through a sample of `bad` fails without
/// being walked (the lines a joined line replaced share its legs: without
/// this, PLATTE walked one failing leg in up to ten nested lines).
fn walk_line<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    path: &mut Stretch,
    lines: &Lines,
    k: usize,
    bad: &mut Vec<Config>,
) -> bool {
    let Seg::Line(g) = path.segs[k] else {
        return true;
    };
    let (s, e) = path.line_run(k);
    debug_assert_eq!(lines.corners[g].last(), Some(&(e - s)));
    let corners = &lines.corners[g];
    let through_bad = corners.windows(2).any(|w| {
        let (a, b) = (&path.configs[s + w[0]], &path.configs[s + w[1]]);
        bad.iter().any(|q| on_segment(a, b, q))
    });
    if through_bad {
        path.splice(s, e, lines.replaced[g].clone());
        return false;
    }
    // As many samples per walk as twice the replaced stretch's steps: the
    // line is shorter and its steps are as long as the guard layer allows.
    let max = 2 * lines.steps[g].max(1);
    let mut samples = vec![path.configs[s]];
    // Leg by leg, from probe point to probe point: the probe points were
    // checked with the leg's margin already and are samples of the walk.
    for (w, floor) in corners.windows(2).zip(&lines.floors[g]) {
        for k in s + w[0]..s + w[1] {
            let (a, b) = (path.configs[k], path.configs[k + 1]);
            let left = (max + 1).saturating_sub(samples.len());
            match straight_with(ctx, state, &a, &b, floor, left) {
                Ok(part) => samples.extend_from_slice(&part[1..]),
                Err(at) => {
                    bad.extend(at);
                    path.splice(s, e, lines.replaced[g].clone());
                    return false;
                }
            }
        }
    }
    path.splice(s, e, Stretch::walked(samples));
    true
}

/// Pass 1: `path` as one line, else its two halves by arc length, down to
/// `depth` more levels; appends the result without its first
/// configuration to `out`.
fn halve<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    path: &Stretch,
    depth: usize,
    lines: &mut Lines,
    out: &mut Stretch,
) {
    let n = path.configs.len();
    let append = |out: &mut Stretch, from: &Stretch| {
        out.configs.extend_from_slice(&from.configs[1..]);
        out.segs.extend_from_slice(&from.segs);
    };
    if n < 3 || ctx.interrupted().is_some() {
        append(out, path);
        return;
    }
    if gains(ctx, &path.configs) {
        if let Some(points) = probe_line(ctx, state, &path.configs[0], &path.configs[n - 1]) {
            let line = lines.add(path.clone(), points);
            append(out, &line);
            return;
        }
    }
    if depth == 0 {
        append(out, path);
        return;
    }
    let half = length(ctx, &path.configs) / 2.0;
    let mut s = 0.0;
    let mut mid = n / 2;
    for k in 1..n {
        s += ctx.space.distance(&path.configs[k - 1], &path.configs[k]);
        if s >= half {
            mid = k;
            break;
        }
    }
    let mid = mid.clamp(1, n - 2);
    halve(ctx, state, &path.sub(0, mid), depth - 1, lines, out);
    halve(ctx, state, &path.sub(mid, n - 1), depth - 1, lines, out);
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

/// Shortens `path`: shortcuts by halving, then seeded random shortcuts,
/// each line taken on its probes and walked when a later shortcut starts
/// or ends inside it, or at the end (see the module documentation).
pub(crate) fn shortcut<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    path: Vec<Config>,
    rng: &mut ChaCha8Rng,
) -> Vec<Config> {
    if path.len() < 3 {
        return path;
    }
    let mut lines = Lines::default();
    let mut path = Stretch::walked(path);
    if ctx.opts.simplification.shortcut_split_depth > 0 {
        let mut out = Stretch {
            configs: vec![path.configs[0]],
            segs: Vec::new(),
        };
        let depth = ctx.opts.simplification.shortcut_split_depth - 1;
        ctx.phase = Phase::Halving;
        halve(ctx, state, &path, depth, &mut lines, &mut out);
        path = out;
    }
    // A walk that fails gives back a stretch that the random shortcuts had
    // bypassed, perhaps a long one (a joined line replaces all the lines it
    // joined): random shortcuts are tried again, up to `RANDOM_ROUNDS`
    // rounds in all, the later ones with a quarter of the attempts.
    let mut bad = Vec::new();
    let attempts = ctx.opts.simplification.shortcut_attempts;
    for round in 0..RANDOM_ROUNDS {
        let n = if round == 0 {
            attempts
        } else {
            attempts / LATER_ROUND_DIVISOR
        };
        ctx.phase = Phase::Shortcuts;
        random_shortcuts(ctx, state, &mut path, &mut lines, rng, n);
        ctx.phase = Phase::Walks;
        if walk_all(ctx, state, &mut path, &lines, &mut bad) == 0 || ctx.interrupted().is_some() {
            break;
        }
    }
    path.configs
}

/// Rounds of random shortcuts at most, each followed by walking every line
/// (another round only after a walk failed).
const RANDOM_ROUNDS: usize = 3;

/// The rounds after the first try `shortcut_attempts / LATER_ROUND_DIVISOR`
/// shortcuts. Over the bench's 40 seeds (mean path length, median checks):
/// one round only 1.344 m / 5 035 on PLATTE and 1.669 m / 6 124 on KISTE,
/// full rounds 1.310 / 6 179 and 1.584 / 6 314, a quarter 1.333 / 5 331 and
/// 1.607 / 6 215 (walking a line when a later one started inside it:
/// 1.333 / 5 636 and 1.626 / 6 874; all with the state-share exponent 4).
const LATER_ROUND_DIVISOR: usize = 4;

/// Pass 2: `attempts` random shortcuts (the first round
/// [`crate::SimplificationOptions::shortcut_attempts`]), each taken on its probes.
fn random_shortcuts<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    path: &mut Stretch,
    lines: &mut Lines,
    rng: &mut ChaCha8Rng,
    attempts: usize,
) {
    let mut counted = 0;
    let mut draws = 0;
    // The path's cumulative arc lengths, measured again when it changed.
    let mut cumulative = Vec::new();
    let mut changed = true;
    while counted < attempts && draws < DRAWS_PER_ATTEMPT * attempts {
        if path.configs.len() < 3 || ctx.interrupted().is_some() {
            break;
        }
        draws += 1;
        if changed {
            cumulative.clear();
            cumulative.push(0.0);
            let mut s = 0.0;
            for w in path.configs.windows(2) {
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
        if !gains(ctx, &path.configs[i..=j]) {
            continue;
        }
        counted += 1;
        let (a, b) = (path.configs[i], path.configs[j]);
        let Some(points) = probe_line(ctx, state, &a, &b) else {
            continue;
        };
        // A line the new one starts or ends inside is joined (see
        // `Lines::take`), not walked.
        lines.take(path, i, j, points);
        changed = true;
    }
}

/// Walks every line still in `path`; where one fails, the stretch it
/// replaced is back, and its own lines are walked in turn. Returns the
/// number of walks that failed.
fn walk_all<W: PlanningWorld>(
    ctx: &mut Ctx<'_, W>,
    state: KinematicStateIndex,
    path: &mut Stretch,
    lines: &Lines,
    bad: &mut Vec<Config>,
) -> usize {
    let mut failed = 0;
    let mut k = 0;
    while k < path.segs.len() {
        if let Seg::Line(_) = path.segs[k] {
            let s = path.line_run(k).0;
            if !walk_line(ctx, state, path, lines, k, bad) {
                failed += 1;
            }
            k = s;
        } else {
            k += 1;
        }
    }
    failed
}

#[cfg(test)]
mod tests;
