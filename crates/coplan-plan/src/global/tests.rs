//! Unit tests of the global strategy's private parts.

use super::*;
use crate::options::GlobalOptions;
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
        global: GlobalOptions {
            near_meeting_share: share,
            ..GlobalOptions::default()
        },
        ..PlannerOptions::default()
    };
    let r = opts.global.near_dead_end_m;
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
        global: GlobalOptions {
            turning_connections: false,
            ..GlobalOptions::default()
        },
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
        assert!(d < opts.local.d_schutz_m, "a step of {d} m");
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
    assert!(goal.distance(space, run.configs.last().unwrap()) <= opts.local.goal_tolerance_m);
    assert!(
        run.configs.iter().any(|c| c.pose[0] < -0.1),
        "it did not move aside"
    );
    for c in &run.configs {
        assert!(SlantedBand.is_valid(c, state).is_valid(), "{c:?}");
    }
    for w in run.configs[1..].windows(2) {
        let d = SlantedBand.max_displacement_m(&w[0], &w[1], state);
        assert!(d < opts.local.d_schutz_m, "a step of {d} m");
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
            global: GlobalOptions {
                skip_connected_reaches: skip,
                ..GlobalOptions::default()
            },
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
        global: GlobalOptions {
            nearest_n: 1,
            ..GlobalOptions::default()
        },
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
                g.jobs
                    .iter()
                    .any(|j| matches!(*j, Job::Reach { from: f, to: t } if f == from && t == to))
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
