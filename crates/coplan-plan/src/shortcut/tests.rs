//! Unit tests of the shortcut post-processing.

use std::sync::atomic::AtomicBool;

use rand::SeedableRng;

use super::*;
use crate::options::PlannerOptions;
use crate::options::{LocalOptions, SimplificationOptions};
use crate::space::{Dof, StateSpace};
use crate::world::{JointLimits, MotionValidator, Validity, ValidityChecker};

const D: f64 = 0.05;

/// A point in the plane, free outside a disc (if any); one "joint" at
/// 0.5 of its range except within 0.15 of (1, 0), where it rises to 0.97
/// (a limit grazed in the middle of the straight line from (0, 0) to
/// (2, 0)). With `dip` the joint's margin instead runs along x through
/// 0.02 at x = 0, 0.3 at 0.5, 0.05 at 1.0 and 0.3 from 1.5 on.
#[derive(Default)]
struct Plane {
    disc: Option<([f64; 2], f64)>,
    dip: bool,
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
        if self.dip {
            let knots = [(0.0, 0.02), (0.5, 0.3), (1.0, 0.05), (1.5, 0.3)];
            let x = q.pose[0];
            let mut m = 0.3;
            for w in knots.windows(2) {
                let ((x0, m0), (x1, m1)) = (w[0], w[1]);
                if (x0..=x1).contains(&x) {
                    m = m0 + (m1 - m0) * (x - x0) / (x1 - x0);
                }
            }
            out.push(1.0 - m);
            return true;
        }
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
    .fix(Dof::Tz, 0.0)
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
        local: LocalOptions {
            d_schutz_m: D,
            ..LocalOptions::default()
        },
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
    let mut world = Plane::default();
    let space = space();
    let o = PlannerOptions {
        simplification: SimplificationOptions {
            shortcut_joint_margin: 0.0,
            ..opts().simplification
        },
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
        assert!(d > 0.8 * o.local.step_scale_k * D, "{d}");
    }
}

#[test]
fn halving_straightens_a_zigzag_in_free_space() {
    let mut world = Plane::default();
    let path = zigzag();
    // The halving alone: its first line is the straight one.
    let o = PlannerOptions {
        simplification: SimplificationOptions {
            shortcut_attempts: 0,
            shortcut_joint_margin: 0.0,
            ..opts().simplification
        },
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
        simplification: SimplificationOptions {
            shortcut_split_depth: 0,
            shortcut_joint_margin: 0.0,
            ..opts().simplification
        },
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
        ..Plane::default()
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
        simplification: SimplificationOptions {
            shortcut_joint_margin: 0.0,
            ..opts().simplification
        },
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
    let mut world = Plane::default();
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
        simplification: SimplificationOptions {
            shortcut_joint_margin: 0.0,
            ..opts().simplification
        },
        ..opts()
    };
    let free = run(&mut world, &o, &path, 3);
    let direct = space().distance(&path[0], path.last().unwrap());
    assert!((len(&free) - direct).abs() < 1e-9);
    assert!(least(&mut world, &free) < 0.05);
    // With 0.05: every sample keeps it, and the path is still shortened.
    let o = PlannerOptions {
        simplification: SimplificationOptions {
            shortcut_joint_margin: 0.05,
            ..opts().simplification
        },
        ..opts()
    };
    let kept = run(&mut world, &o, &path, 3);
    assert_valid(&mut world, &path, &kept);
    assert!(least(&mut world, &kept) >= 0.05);
    assert!(len(&kept) < 0.9 * len(&path), "{}", len(&kept));
}

/// A line that comes too near a joint limit halfway is refused by its
/// probes, before the walk measures a step, and by the middle probe's joint
/// margin before its validity check.
#[test]
fn a_line_near_a_joint_limit_fails_on_its_probes() {
    let mut world = Plane::default();
    let space = space();
    let o = PlannerOptions {
        simplification: SimplificationOptions {
            shortcut_joint_margin: 0.05,
            ..opts().simplification
        },
        ..opts()
    };
    let cancel = AtomicBool::new(false);
    let mut ctx = Ctx::new(&mut world, &space, &o, &cancel);
    let (a, b) = (xy(0.0, 0.0, 0.0), xy(2.0, 0.0, 1.0));
    assert!(probe_line(&mut ctx, KinematicStateIndex(0), &a, &b).is_none());
    assert_eq!(ctx.stats.motion_checks, 0, "walked before refusing");
    assert_eq!(
        ctx.stats.validity_checks, 0,
        "the middle probe's margin refuses it"
    );
}

/// A line taken on its probes whose walk then fails (a disc between two
/// probes) gives back the stretch it replaced.
#[test]
fn a_line_that_fails_its_walk_gives_back_its_stretch() {
    let mut world = Plane::default();
    let space = space();
    let o = opts();
    let cancel = AtomicBool::new(false);
    let path = polyline(&[[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]]);
    let n = path.len();
    let mut work = Stretch::walked(path.clone());
    let mut lines = Lines::default();
    let probed = {
        let mut ctx = Ctx::new(&mut world, &space, &o, &cancel);
        probe_line(&mut ctx, KinematicStateIndex(0), &path[0], &path[n - 1]).expect("free")
    };
    let points = probed.points.clone();
    assert!(points.len() >= 9);
    lines.take(&mut work, 0, n - 1, probed);
    assert_eq!(work.configs, points);
    let mut bad = Vec::new();
    // Between the third and fourth probe point, off every probe.
    let (p, q) = (points[3].translation_m(), points[4].translation_m());
    let gap = (q - p).norm();
    world.disc = Some(([(p.x + q.x) / 2.0, (p.y + q.y) / 2.0], 0.2 * gap));
    let mut ctx = Ctx::new(&mut world, &space, &o, &cancel);
    let failed = walk_all(
        &mut ctx,
        KinematicStateIndex(0),
        &mut work,
        &lines,
        &mut bad,
    );
    assert_eq!(failed, 1);
    assert_eq!(bad.len(), 1, "the sample in the disc");
    assert!(ctx.stats.motion_checks > 0, "not walked");
    assert_eq!(work.configs, path);
    assert!(work.segs.iter().all(|s| *s == Seg::Walked));
}

/// A line that a later, longer one bypassed is never walked: walking the
/// path measures the steps of the last line only, from probe point to probe
/// point, and checks only the samples between its probe points.
#[test]
fn a_bypassed_line_is_never_walked() {
    let mut world = Plane::default();
    let space = space();
    let o = opts();
    let cancel = AtomicBool::new(false);
    let path = polyline(&[[0.0, 0.0], [0.5, 0.4], [1.0, 0.0], [2.0, 0.3]]);
    let n = path.len();
    let mid = path
        .iter()
        .position(|c| (c.pose[0] - 1.0).abs() < 1e-9)
        .expect("a corner at x = 1");
    let state = KinematicStateIndex(0);
    let mut ctx = Ctx::new(&mut world, &space, &o, &cancel);
    let mut work = Stretch::walked(path.clone());
    let mut lines = Lines::default();
    let first = probe_line(&mut ctx, state, &path[0], &path[mid]).expect("free");
    lines.take(&mut work, 0, mid, first);
    let last = work.configs.len() - 1;
    let whole = probe_line(&mut ctx, state, &path[0], &path[n - 1]).expect("free");
    let (points, floor) = (whole.points.clone(), whole.floor.clone());
    lines.take(&mut work, 0, last, whole);
    let (before, checked) = (ctx.stats.motion_checks, ctx.stats.validity_checks);
    assert_eq!(
        walk_all(&mut ctx, state, &mut work, &lines, &mut Vec::new()),
        0
    );
    let walked = ctx.stats.motion_checks - before;
    let checked = (ctx.stats.validity_checks - checked) as usize;
    let mut alone = Ctx::new(&mut world, &space, &o, &cancel);
    let mut line = vec![points[0]];
    for w in points.windows(2) {
        let part = straight_with(&mut alone, state, &w[0], &w[1], &floor, 1000).expect("free");
        line.extend_from_slice(&part[1..]);
    }
    assert_eq!(walked, alone.stats.motion_checks);
    assert_eq!(work.configs, line);
    assert_eq!(
        checked,
        line.len() - points.len(),
        "a probe point checked again"
    );
}

/// The probe point of `line` nearest `x`, as an index.
fn probe_at(line: &Probed, x: f64) -> usize {
    (0..line.points.len())
        .min_by(|&a, &b| {
            let d = |k: usize| (line.points[k].pose[0] - x).abs();
            d(a).total_cmp(&d(b))
        })
        .unwrap()
}

/// A later line that starts and ends inside an earlier one joins it
/// without a walk: the joined line runs through its corners (the old
/// line's ends and the new one's) and replaces the old line whole; its
/// one walk follows the legs, each with the joint margin of the line it
/// came from. The leg from x = 0.5 to 2 passes the dip at x = 1 (0.05)
/// below what its own ends and the option ask (0.1), but the line it is
/// part of was probed with the margin of its end at x = 0 (0.02).
#[test]
fn a_joined_line_is_walked_once_through_its_corners_with_their_margins() {
    let mut world = Plane {
        dip: true,
        ..Plane::default()
    };
    let space = space();
    let o = PlannerOptions {
        simplification: SimplificationOptions {
            shortcut_joint_margin: 0.1,
            ..opts().simplification
        },
        ..opts()
    };
    let cancel = AtomicBool::new(false);
    let state = KinematicStateIndex(0);
    let path = polyline(&[[0.0, 0.0], [1.0, 0.4], [2.0, 0.0]]);
    let n = path.len();
    let mut ctx = Ctx::new(&mut world, &space, &o, &cancel);
    let mut work = Stretch::walked(path.clone());
    let mut lines = Lines::default();
    let whole = probe_line(&mut ctx, state, &path[0], &path[n - 1]).expect("floor 0.02");
    assert!((whole.floor[0] - 0.02).abs() < 1e-12, "{:?}", whole.floor);
    let (i, j) = (probe_at(&whole, 0.25), probe_at(&whole, 0.5));
    let (a, b) = (whole.points[i], whole.points[j]);
    lines.take(&mut work, 0, n - 1, whole);
    // Its own ends alone ask 0.1: the part from x = 0.5 on fails so.
    assert!(straight(&mut ctx, state, &b, &path[n - 1], 1000).is_none());
    let inner = probe_line(&mut ctx, state, &a, &b).expect("free");
    let checks = ctx.stats.motion_checks;
    let at_b = i + inner.points.len() - 1;
    lines.take(&mut work, i, j, inner);
    assert_eq!(ctx.stats.motion_checks, checks, "joined without a walk");
    assert_eq!(lines.corners[1], vec![0, i, at_b, work.configs.len() - 1]);
    assert_eq!(work.configs[at_b], b);
    let steps_of_first = *lines.corners[0].last().unwrap();
    assert_eq!(lines.replaced[1].segs, vec![Seg::Line(0); steps_of_first]);
    assert_eq!(
        walk_all(&mut ctx, state, &mut work, &lines, &mut Vec::new()),
        0
    );
    assert!(work.segs.iter().all(|s| *s == Seg::Walked));
    assert_eq!(
        (work.configs[0], work.configs[work.configs.len() - 1]),
        (path[0], path[n - 1])
    );
    assert!(work.configs.contains(&a) && work.configs.contains(&b));
    assert!(work.configs.iter().all(|q| q.pose[1] == 0.0));
}

/// A walk that fails at a sample fails the lines with a leg through
/// that sample without walking them: the joined line fails on the leg
/// it took from the older line, and the older line, back in its place,
/// fails unwalked; the path is the one before both.
#[test]
fn a_failed_sample_fails_the_lines_through_it_unwalked() {
    let mut world = Plane::default();
    let space = space();
    let o = opts();
    let cancel = AtomicBool::new(false);
    let state = KinematicStateIndex(0);
    let path = polyline(&[[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]]);
    let n = path.len();
    let mut work = Stretch::walked(path.clone());
    let mut lines = Lines::default();
    let whole = {
        let mut ctx = Ctx::new(&mut world, &space, &o, &cancel);
        probe_line(&mut ctx, state, &path[0], &path[n - 1]).expect("free")
    };
    let (i, j) = (probe_at(&whole, 0.25), probe_at(&whole, 0.5));
    let (a, b) = (whole.points[i], whole.points[j]);
    // A small disc on the line at x = 1.6, between two probe points.
    let (p, q) = (
        whole.points[12].translation_m(),
        whole.points[13].translation_m(),
    );
    assert!(p.x < 1.6 && q.x > 1.6, "{p} {q}");
    lines.take(&mut work, 0, n - 1, whole);
    let inner = {
        let mut ctx = Ctx::new(&mut world, &space, &o, &cancel);
        probe_line(&mut ctx, state, &a, &b).expect("free")
    };
    lines.take(&mut work, i, j, inner);
    world.disc = Some(([1.6, 0.0], 0.2 * (q.x - p.x)));
    // A walk of the joined line alone (it spans the working path), to
    // the sample in the disc.
    let alone = {
        let mut ctx = Ctx::new(&mut world, &space, &o, &cancel);
        let mut w = work.clone();
        assert!(!walk_line(
            &mut ctx,
            state,
            &mut w,
            &lines,
            0,
            &mut Vec::new()
        ));
        assert_eq!(w.segs, vec![Seg::Line(0); w.segs.len()], "line 0 is back");
        ctx.stats.motion_checks
    };
    let mut ctx = Ctx::new(&mut world, &space, &o, &cancel);
    let mut bad = Vec::new();
    assert_eq!(walk_all(&mut ctx, state, &mut work, &lines, &mut bad), 2);
    assert_eq!(bad.len(), 1);
    assert_eq!(ctx.stats.motion_checks, alone, "the older line was walked");
    assert_eq!(work.configs, path);
    assert!(work.segs.iter().all(|s| *s == Seg::Walked));
}

/// A walk that fails gives the random shortcuts another round: the
/// halving's one line from end to end crosses a disc between its
/// probes, so its walk gives back the whole zigzag (no random shortcut
/// gains on one straight line), and only a second round shortens it.
#[test]
fn a_failed_walk_gets_another_round_of_shortcuts() {
    let path = zigzag();
    let n = path.len();
    let space = space();
    let o = opts();
    let cancel = AtomicBool::new(false);
    let mut world = Plane::default();
    let whole = {
        let mut ctx = Ctx::new(&mut world, &space, &o, &cancel);
        probe_line(&mut ctx, KinematicStateIndex(0), &path[0], &path[n - 1]).expect("free")
    };
    let (p, q) = (
        whole.points[3].translation_m(),
        whole.points[4].translation_m(),
    );
    let mut world = Plane {
        disc: Some(([(p.x + q.x) / 2.0, 0.0], 0.2 * (q.x - p.x))),
        ..Plane::default()
    };
    let out = run(&mut world, &o, &path, 0);
    assert_valid(&mut world, &path, &out);
    assert!(
        len(&out) < 0.8 * len(&path),
        "{} of {}",
        len(&out),
        len(&path)
    );
}

#[test]
fn cancelled_or_switched_off_keeps_the_path() {
    let mut world = Plane::default();
    let path = zigzag();
    let o = PlannerOptions {
        simplification: SimplificationOptions {
            shortcut_split_depth: 0,
            shortcut_attempts: 0,
            ..opts().simplification
        },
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
