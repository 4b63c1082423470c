//! The global strategy (thesis 6.7) on synthetic worlds: intermediate goal
//! spaces, time monotonicity, guard layer, kinematic states, determinism,
//! cancellation, budgets and invalid starts or goals.

mod common;

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use common::*;
use coplan_plan::*;

const D: f64 = 0.02;

fn opts() -> PlannerOptions {
    PlannerOptions {
        local: LocalOptions {
            d_schutz_m: D,
            ..LocalOptions::default()
        },
        termination: Termination::checks(400_000),
        ..PlannerOptions::default()
    }
}

/// A wall across the way: sliding cannot pass it towards the goal
/// configuration, so intermediate goal spaces are needed.
fn wall_problem() -> (Problem, PointWorld) {
    let wall = Capsule::new([1.0, -0.8], [1.0, 0.8], 0.05);
    let problem = Problem {
        space: plane_space(0.1),
        start: xy(0.0, 0.0, 0.0),
        goal: GoalSpace::configuration(&xy(2.0, 0.0, 1.0)),
        states: vec![KinematicStateIndex(0)],
    };
    (problem, PointWorld::new(vec![wall]))
}

fn no_cancel() -> AtomicBool {
    AtomicBool::new(false)
}

/// [`assert_path_ok`] for a path planned for `problem` in `world`, with the
/// guard layer of [`opts`].
fn assert_path_solves(world: &mut PointWorld, problem: &Problem, path: &Path) {
    assert_path_ok(
        world,
        path,
        &problem.start,
        &problem.goal,
        &problem.space,
        D,
    );
}

#[test]
fn intermediate_goal_spaces_solve_the_wall_with_a_valid_path() {
    let (problem, mut world) = wall_problem();
    for seed in 0..8 {
        let r = plan_simplified(&problem, &mut world, &opts(), seed, &no_cancel()).unwrap();
        assert_eq!(r.status, PlanStatus::Solved, "seed {seed}: {:?}", r.status);
        assert!(
            r.stats.intermediate_goal_spaces >= 1,
            "seed {seed}: solved without subgoals?"
        );
        let path = r.path.unwrap();
        assert_path_solves(&mut world, &problem, &path);
        assert!(r.stats.path_length_m <= r.stats.raw_path_length_m + 1e-12);
        assert!(r.stats.validity_checks > 0 && r.stats.motion_checks > 0);
        assert_eq!(r.stats.path_configs as usize, path.configs.len());
    }
}

#[test]
fn goal_space_at_time_one_and_ablations() {
    let (mut problem, mut world) = wall_problem();
    problem.goal = GoalSpace::at_time(1.0).with(Coordinate::Pose(Dof::Tx), 2.0);
    let variants = [
        opts(),
        PlannerOptions {
            global: GlobalOptions {
                goal_mode: GoalMode::Configurations,
                ..opts().global
            },
            ..opts()
        },
        PlannerOptions {
            local: LocalOptions {
                weighting: Weighting::Fixed(1.0),
                ..opts().local
            },
            ..opts()
        },
        PlannerOptions {
            local: LocalOptions {
                sliding: false,
                ..opts().local
            },
            ..opts()
        },
        PlannerOptions {
            simplification: SimplificationOptions {
                post_process: false,
                ..opts().simplification
            },
            ..opts()
        },
    ];
    for (i, o) in variants.iter().enumerate() {
        let r = plan_simplified(&problem, &mut world, o, 3, &no_cancel()).unwrap();
        assert_eq!(r.status, PlanStatus::Solved, "variant {i}: {:?}", r.status);
        let path = r.path.unwrap();
        assert_path_solves(&mut world, &problem, &path);
        if !o.simplification.post_process {
            assert_eq!(r.stats.path_length_m, r.stats.raw_path_length_m);
        }
    }
}

/// Post-processing shortens the path and keeps it valid; a shortcut must gain
/// its share (`shortcut_min_gain`): with a demand nothing meets the path
/// stays as found and no line is probed. (Taking every gain no longer
/// spends more checks than the default: the small shortcuts it takes join
/// the lines around them instead of walking them, 1 539 against 1 615.)
#[test]
fn shortcuts_must_gain_their_share() {
    let (problem, mut world) = wall_problem();
    let run = |world: &mut _, gain: f64| {
        let o = PlannerOptions {
            simplification: SimplificationOptions {
                shortcut_min_gain: gain,
                ..opts().simplification
            },
            ..opts()
        };
        plan_simplified(&problem, world, &o, 5, &no_cancel()).unwrap()
    };
    let every = run(&mut world, 0.0);
    let default = run(
        &mut world,
        PlannerOptions::default().simplification.shortcut_min_gain,
    );
    let none = run(&mut world, 0.99);
    for r in [&every, &default, &none] {
        assert_eq!(r.status, PlanStatus::Solved);
        let path = r.path.as_ref().unwrap();
        assert_path_solves(&mut world, &problem, path);
        assert!(r.stats.path_length_m <= r.stats.raw_path_length_m + 1e-12);
    }
    assert!(every.stats.path_length_m < every.stats.raw_path_length_m);
    assert_eq!(none.stats.path_length_m, none.stats.raw_path_length_m);
    // A demand that no line meets probes none (it costs no check); taking
    // every gain probes the lines the default leaves alone as well.
    assert_eq!(none.stats.post_process_checks, 0);
    assert!(default.stats.post_process_checks > 0);
    assert!(every.stats.post_process_checks > 0);
}

/// Each pass of the post-processing alone (the halving, the random
/// shortcuts) shortens the wall path and keeps it valid; both together
/// shorten it at least as far as the halving alone, and switched off the
/// path stays as found.
#[test]
fn halving_and_random_shortcuts_each_shorten_the_path() {
    let (problem, mut world) = wall_problem();
    let run = |world: &mut _, depth: usize, attempts: usize| {
        let o = PlannerOptions {
            simplification: SimplificationOptions {
                shortcut_split_depth: depth,
                shortcut_attempts: attempts,
                ..opts().simplification
            },
            ..opts()
        };
        plan_simplified(&problem, world, &o, 5, &no_cancel()).unwrap()
    };
    let halving = run(&mut world, 6, 0);
    let random = run(&mut world, 0, 128);
    let both = run(&mut world, 6, 128);
    let neither = run(&mut world, 0, 0);
    for r in [&halving, &random, &both, &neither] {
        assert_eq!(r.status, PlanStatus::Solved);
        let path = r.path.as_ref().unwrap();
        assert_path_solves(&mut world, &problem, path);
    }
    let raw = halving.stats.raw_path_length_m;
    assert!(halving.stats.path_length_m < 0.9 * raw);
    assert!(random.stats.path_length_m < raw);
    assert!(both.stats.path_length_m <= halving.stats.path_length_m + 1e-12);
    assert_eq!(neither.stats.path_length_m, neither.stats.raw_path_length_m);
    assert_eq!(neither.stats.post_process_checks, 0);
}

#[test]
fn same_seed_same_path_different_seeds_differ() {
    let (problem, mut world) = wall_problem();
    let a = plan_simplified(&problem, &mut world, &opts(), 42, &no_cancel()).unwrap();
    let b = plan_simplified(&problem, &mut world, &opts(), 42, &no_cancel()).unwrap();
    assert_eq!(a.path, b.path);
    assert_eq!(a.stats.validity_checks, b.stats.validity_checks);
    assert_eq!(
        a.stats.intermediate_goal_spaces,
        b.stats.intermediate_goal_spaces
    );
    let paths: Vec<_> = (1..6)
        .map(|s| {
            plan_simplified(&problem, &mut world, &opts(), s, &no_cancel())
                .unwrap()
                .path
        })
        .collect();
    assert!(
        paths.windows(2).any(|w| w[0] != w[1]),
        "five seeds gave one path"
    );
}

#[test]
fn cancellation_before_and_during_planning() {
    let (problem, mut world) = wall_problem();
    let r = plan_simplified(&problem, &mut world, &opts(), 1, &AtomicBool::new(true)).unwrap();
    assert_eq!(r.status, PlanStatus::Cancelled);
    assert!(r.path.is_none());

    let flag = Arc::new(AtomicBool::new(false));
    world.cancel_after = Some((world.checks + 50, flag.clone()));
    let r = plan_simplified(&problem, &mut world, &opts(), 1, &flag).unwrap();
    assert_eq!(r.status, PlanStatus::Cancelled);
    // Polled often: few checks after the flag was set.
    assert!(
        r.stats.validity_checks < 50 + 200,
        "{} checks",
        r.stats.validity_checks
    );
}

#[test]
fn budget_exhaustion_reports_how_far_it_got() {
    // The goal is enclosed: no path exists.
    let walls = vec![
        Capsule::new([1.6, -0.4], [2.4, -0.4], 0.03),
        Capsule::new([1.6, 0.4], [2.4, 0.4], 0.03),
        Capsule::new([1.6, -0.4], [1.6, 0.4], 0.03),
        Capsule::new([2.4, -0.4], [2.4, 0.4], 0.03),
    ];
    let mut world = PointWorld::new(walls);
    let problem = Problem {
        space: plane_space(0.1),
        start: xy(0.0, 0.0, 0.0),
        goal: GoalSpace::configuration(&xy(2.0, 0.0, 1.0)),
        states: vec![KinematicStateIndex(0)],
    };
    let o = PlannerOptions {
        termination: Termination::checks(30_000),
        ..opts()
    };
    let r = plan_simplified(&problem, &mut world, &o, 5, &no_cancel()).unwrap();
    match r.status {
        PlanStatus::BudgetExhausted {
            best_distance_to_goal_m,
            intermediate_goal_spaces,
            validity_checks,
            motion_checks,
        } => {
            assert!(
                best_distance_to_goal_m > 0.3 && best_distance_to_goal_m < 2.1,
                "best distance {best_distance_to_goal_m}"
            );
            assert!(intermediate_goal_spaces > 0);
            assert!(validity_checks + motion_checks >= 30_000);
        }
        other => panic!("expected budget exhaustion, got {other:?}"),
    }
    // Same budget, same outcome (deterministic budget).
    let r2 = plan_simplified(&problem, &mut world, &o, 5, &no_cancel()).unwrap();
    assert_eq!(r.status, r2.status);

    let o = PlannerOptions {
        termination: Termination::time(std::time::Duration::from_millis(50)),
        ..opts()
    };
    let r = plan_simplified(&problem, &mut world, &o, 5, &no_cancel()).unwrap();
    assert!(matches!(r.status, PlanStatus::BudgetExhausted { .. }));
    assert!(r.stats.planning_time_s < 5.0);
}

#[test]
fn invalid_start_and_goal_carry_the_worlds_reasons() {
    let wall = Capsule::new([1.0, -0.8], [1.0, 0.8], 0.05);
    let mut world = PointWorld::per_state(vec![vec![wall], vec![wall]]);
    let states = vec![KinematicStateIndex(0), KinematicStateIndex(1)];
    let problem = Problem {
        space: plane_space(0.1),
        start: xy(1.0, 0.0, 0.0),
        goal: GoalSpace::configuration(&xy(2.0, 0.0, 1.0)),
        states: states.clone(),
    };
    let r = plan_simplified(&problem, &mut world, &opts(), 0, &no_cancel()).unwrap();
    assert_eq!(
        r.status,
        PlanStatus::StartInvalid {
            reasons: vec![
                (KinematicStateIndex(0), Why::Obstacle(0)),
                (KinematicStateIndex(1), Why::Obstacle(0))
            ]
        }
    );
    let problem = Problem {
        start: xy(0.0, 0.0, 0.0),
        goal: GoalSpace::configuration(&xy(1.0, 0.5, 1.0)),
        ..problem
    };
    let r = plan_simplified(&problem, &mut world, &opts(), 0, &no_cancel()).unwrap();
    assert!(matches!(r.status, PlanStatus::GoalInvalid { ref reasons } if reasons.len() == 2));
}

#[test]
fn problem_errors() {
    let (mut problem, mut world) = wall_problem();
    problem.states.clear();
    assert_eq!(
        plan_simplified(&problem, &mut world, &opts(), 0, &no_cancel()).unwrap_err(),
        ProblemError::NoKinematicStates
    );
    let (mut problem, _) = wall_problem();
    problem.start.pose[2] = 0.5;
    assert!(matches!(
        plan_simplified(&problem, &mut world, &opts(), 0, &no_cancel()),
        Err(ProblemError::StartContradictsValue { .. })
    ));
    let (mut problem, _) = wall_problem();
    problem.start.t = 0.5;
    problem.goal = GoalSpace::at_time(0.2);
    assert!(matches!(
        plan_simplified(&problem, &mut world, &opts(), 0, &no_cancel()),
        Err(ProblemError::GoalBeforeStart { .. })
    ));
    let (problem, _) = wall_problem();
    let o = PlannerOptions {
        local: LocalOptions {
            d_schutz_m: 0.0,
            ..opts().local
        },
        ..opts()
    };
    assert!(matches!(
        plan_simplified(&problem, &mut world, &o, 0, &no_cancel()),
        Err(ProblemError::InvalidOption {
            name: "d_schutz_m",
            ..
        })
    ));
    let invalid = |o: PlannerOptions, name: &str, world: &mut PointWorld| {
        assert!(
            matches!(
                plan_simplified(&problem, world, &o, 0, &no_cancel()),
                Err(ProblemError::InvalidOption { name: n, .. }) if n == name
            ),
            "{name}"
        );
    };
    for bad in [-0.1, 1.0, f64::NAN] {
        let o = PlannerOptions {
            simplification: SimplificationOptions {
                shortcut_min_gain: bad,
                ..opts().simplification
            },
            ..opts()
        };
        invalid(o, "shortcut_min_gain", &mut world);
    }
    for bad in [-0.01, 0.5, f64::NAN] {
        let o = PlannerOptions {
            simplification: SimplificationOptions {
                shortcut_joint_margin: bad,
                ..opts().simplification
            },
            ..opts()
        };
        invalid(o, "shortcut_joint_margin", &mut world);
    }
    let o = PlannerOptions {
        simplification: SimplificationOptions {
            shortcut_split_depth: 33,
            ..opts().simplification
        },
        ..opts()
    };
    invalid(o, "shortcut_split_depth", &mut world);
    let o = PlannerOptions {
        local: LocalOptions {
            bisection_iterations: 31,
            ..opts().local
        },
        ..opts()
    };
    invalid(o, "bisection_iterations", &mut world);
    for bad in [-0.1, 1.5, f64::NAN] {
        let o = PlannerOptions {
            global: GlobalOptions {
                near_meeting_share: bad,
                ..opts().global
            },
            ..opts()
        };
        invalid(o, "near_meeting_share", &mut world);
    }
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let o = PlannerOptions {
            global: GlobalOptions {
                state_share_exponent: bad,
                ..opts().global
            },
            ..opts()
        };
        invalid(o, "state_share_exponent", &mut world);
    }
}

/// 6.7.3: one graph per admissible state, worked quasi-parallel; the state
/// in which the goal is enclosed does not block the other.
/// A wall across the way in every state, and in the first also a box
/// around the goal (x = 2, y = 0 at t = 1): the obstacle lists of the first
/// two states and the problem over `states` of them.
fn enclosed_goal(states: usize) -> ([Vec<Capsule>; 2], Problem) {
    let wall = Capsule::new([1.0, -0.8], [1.0, 0.8], 0.05);
    let enclosed = vec![
        wall,
        Capsule::new([1.6, -0.4], [2.4, -0.4], 0.03),
        Capsule::new([1.6, 0.4], [2.4, 0.4], 0.03),
        Capsule::new([1.6, -0.4], [1.6, 0.4], 0.03),
        Capsule::new([2.4, -0.4], [2.4, 0.4], 0.03),
    ];
    let problem = Problem {
        space: plane_space(0.1),
        start: xy(0.0, 0.0, 0.0),
        goal: GoalSpace::at_time(1.0)
            .with(Coordinate::Pose(Dof::Tx), 2.0)
            .with(Coordinate::Pose(Dof::Ty), 0.0),
        states: (0..states).map(KinematicStateIndex).collect(),
    };
    ([enclosed, vec![wall]], problem)
}

#[test]
fn kinematic_states_worked_quasi_parallel() {
    let ([enclosed, open], problem) = enclosed_goal(3);
    // State 2: start invalid (not admissible).
    let blocked_start = vec![Capsule::new([-0.1, 0.0], [0.1, 0.0], 0.05)];
    let mut world = PointWorld::per_state(vec![enclosed, open, blocked_start]);
    let r = plan_simplified(&problem, &mut world, &opts(), 9, &no_cancel()).unwrap();
    assert_eq!(r.status, PlanStatus::Solved);
    assert_eq!(
        r.stats.admissible_states,
        vec![KinematicStateIndex(0), KinematicStateIndex(1)]
    );
    let path = r.path.unwrap();
    assert_eq!(path.state, KinematicStateIndex(1));
    assert_path_solves(&mut world, &problem, &path);
}

/// The point world with one joint per state, held at a fixed normalised
/// position (no gradient): only the share of each state's graph changes.
struct Jointed {
    inner: PointWorld,
    joint: Vec<f64>,
}

impl ValidityChecker for Jointed {
    type Reason = Why;
    fn is_valid(&mut self, q: &Config, k: KinematicStateIndex) -> Validity<Why> {
        self.inner.is_valid(q, k)
    }
}

impl MotionValidator for Jointed {
    fn max_displacement_m(&mut self, a: &Config, b: &Config, k: KinematicStateIndex) -> f64 {
        self.inner.max_displacement_m(a, b, k)
    }
}

impl JointLimits for Jointed {
    fn normalized_joints(
        &mut self,
        _: &Config,
        k: KinematicStateIndex,
        out: &mut Vec<f64>,
    ) -> bool {
        out.push(self.joint[k.0]);
        true
    }
}

/// Plans `problem` (thesis 4) among `obstacles` (per state) with the state
/// joints at `joint` and the given `state_share_exponent`; it must solve.
fn plan_jointed(
    problem: &Problem,
    obstacles: Vec<Vec<Capsule>>,
    joint: [f64; 2],
    exponent: f64,
) -> PlanResult<Why> {
    let mut world = Jointed {
        inner: PointWorld::per_state(obstacles),
        joint: joint.to_vec(),
    };
    let o = PlannerOptions {
        global: GlobalOptions {
            state_share_exponent: exponent,
            ..opts().global
        },
        ..opts()
    };
    let r = plan(problem, &mut world, &o, 4, &no_cancel()).unwrap();
    assert_eq!(r.status, PlanStatus::Solved);
    r
}

/// The first turn goes to the graph with the largest share: a turn goes
/// to the graph whose next turn is due first (turns + 1 over its share), so
/// a state with a small share does not get a run before the others had
/// theirs (TRANSPORT_AUS_KISTE's four states all ran start→goal first).
#[test]
fn the_first_turn_goes_to_the_largest_share() {
    // No obstacles: the start→goal run of either state arrives.
    let (_, problem) = enclosed_goal(2);
    let run = |joint: [f64; 2], exponent: f64| {
        let r = plan_jointed(&problem, vec![Vec::new()], joint, exponent);
        (r.path.unwrap().state, r.stats.state_turns)
    };
    assert_eq!(run([0.05, 0.5], 4.0), (KinematicStateIndex(1), vec![0, 1]));
    assert_eq!(run([0.5, 0.05], 4.0), (KinematicStateIndex(0), vec![1, 0]));
    // Equal shares: the thesis's round robin starts with the first state.
    assert_eq!(run([0.05, 0.5], 0.0), (KinematicStateIndex(0), vec![1, 0]));
}

/// States whose joints start nearer their limits get fewer local-planner
/// runs (`state_share_exponent`); with exponent 0 all get the same.
#[test]
fn states_are_worked_by_their_start_repulsion() {
    // Both states need intermediate goal spaces (the wall); in state 0 the
    // goal is enclosed as well.
    let (obstacles, problem) = enclosed_goal(2);
    let run = |joint: [f64; 2], exponent: f64| {
        let r = plan_jointed(&problem, obstacles.to_vec(), joint, exponent);
        assert_eq!(r.path.as_ref().unwrap().state, KinematicStateIndex(1));
        r.stats
    };
    // Joint of state 0 at 5 % of its range: excess 1/(0.05 · 0.95) − 4 =
    // 17.05 against 0 at the centre; weight (1/18.05)^4 is below the floor
    // of 1/50.
    let s = run([0.05, 0.5], 4.0);
    let floor = 0.02 / 1.02;
    assert!(
        (s.state_shares[0] - floor).abs() < 1e-12,
        "{:?}",
        s.state_shares
    );
    assert!((s.state_shares[1] - 1.0 / 1.02).abs() < 1e-12);
    assert!(
        s.state_turns[0] * 10 < s.state_turns[1],
        "turns {:?}",
        s.state_turns
    );
    // Mirrored joints: the solvable state gets the small share and more
    // turns go to the enclosed one.
    let m = run([0.5, 0.05], 4.0);
    assert!(m.state_shares[0] > m.state_shares[1]);
    assert!(
        m.state_turns[0] > m.state_turns[1],
        "turns {:?}",
        m.state_turns
    );
    // Exponent 0: the thesis's round robin, turns differ by at most one.
    let e = run([0.05, 0.5], 0.0);
    assert_eq!(e.state_shares, vec![0.5, 0.5]);
    assert!(
        e.state_turns[0].abs_diff(e.state_turns[1]) <= 1,
        "{:?}",
        e.state_turns
    );
}

/// A range constraint (thesis 6.6.6) that the straight way would leave.
#[test]
fn range_constraints_reject_and_repel() {
    let (mut problem, mut world) = wall_problem();
    problem.space = problem.space.with_range(RangeConstraint {
        coordinate: Coordinate::Pose(Dof::Ty),
        lower: None,
        upper: Some(1.2),
    });
    for rp in [
        None,
        Some(RangePotential {
            weight: 1e-3,
            exponent: 1.0,
        }),
    ] {
        let o = PlannerOptions {
            local: LocalOptions {
                range_potential: rp,
                ..opts().local
            },
            ..opts()
        };
        let r = plan_simplified(&problem, &mut world, &o, 11, &no_cancel()).unwrap();
        assert_eq!(r.status, PlanStatus::Solved);
        let path = r.path.unwrap();
        assert_path_solves(&mut world, &problem, &path);
    }
}

/// A time-independent problem is searched at the start's time and its path
/// timed by arc length afterwards: every seed solves the wall, the path keeps
/// the guard layer, starts at t = 0, ends in the goal at t = 1, and each
/// configuration's time is its share of the path length.
#[test]
fn time_independent_problems_are_timed_by_arc_length() {
    let (timed, mut world) = wall_problem();
    let timeless = Problem {
        space: timed.space.clone().with_time_independent(true),
        ..timed.clone()
    };
    for seed in 0..8 {
        let r = plan_simplified(&timeless, &mut world, &opts(), seed, &no_cancel()).unwrap();
        assert_eq!(r.status, PlanStatus::Solved, "seed {seed}: {:?}", r.status);
        let path = r.path.unwrap();
        assert_path_ok(
            &mut world,
            &path,
            &timeless.start,
            &timeless.goal,
            &timeless.space,
            D,
        );
        let c = &path.configs;
        assert_eq!(c[0].t, 0.0);
        assert_eq!(c.last().unwrap().t, 1.0);
        let step = |w: &[Config]| (w[1].translation_m() - w[0].translation_m()).norm();
        let total: f64 = c.windows(2).map(step).sum();
        let mut s = 0.0;
        for w in c.windows(2) {
            s += step(w);
            assert!(
                (w[1].t - s / total).abs() < 1e-9,
                "seed {seed}: t {} at share {}",
                w[1].t,
                s / total
            );
        }
    }
}
