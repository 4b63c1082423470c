//! The local planner on the thesis's small examples (6.6.2–6.6.4, Abb. 32–37).

mod common;

use std::sync::atomic::AtomicBool;

use common::*;
use coplan_plan::*;

const K0: KinematicStateIndex = KinematicStateIndex(0);

fn opts(d_schutz_m: f64) -> PlannerOptions {
    PlannerOptions {
        local: LocalOptions {
            d_schutz_m,
            ..LocalOptions::default()
        },
        ..PlannerOptions::default()
    }
}

fn run<W: PlanningWorld>(
    world: &mut W,
    space: &StateSpace,
    o: &PlannerOptions,
    from: Config,
    goal: GoalSpace,
) -> LocalPath {
    run_with_stats(world, space, o, from, goal).0
}

/// One forward local-planner run and its statistics.
fn run_with_stats<W: PlanningWorld>(
    world: &mut W,
    space: &StateSpace,
    o: &PlannerOptions,
    from: Config,
    goal: GoalSpace,
) -> (LocalPath, PlanStats) {
    local_plan(
        space,
        world,
        o,
        K0,
        &from,
        &goal,
        TimeDirection::Forward,
        &AtomicBool::new(false),
    )
}

/// Abb. 33/34: between start and goal the joint-limit repulsion of the two line
/// robots forms a saddle. Fixed weighting ends in the local minimum before
/// it; adaptive weighting passes it (Abb. 35–37).
#[test]
fn abb33_line_robots_saddle_fixed_fails_adaptive_passes() {
    let space = plane_space(0.01);
    let start = xy(0.0, 1.0, 0.0);
    let goal = GoalSpace::configuration(&xy(0.0, -1.0, 1.0));
    let mut world = LineRobots::abb33();

    // The saddle: the potential at (0, 0) is higher than at start and goal.
    let mut s = Vec::new();
    world.normalized_joints(&xy(0.0, 0.0, 0.0), K0, &mut s);
    let rep = |s: &[f64]| s.iter().map(|v| 1.0 / (v * (1.0 - v)) - 4.0).sum::<f64>();
    let saddle = rep(&s);
    s.clear();
    world.normalized_joints(&start, K0, &mut s);
    assert!(saddle > 5.0 * rep(&s), "no saddle between start and goal");

    let fixed = PlannerOptions {
        local: LocalOptions {
            weighting: Weighting::Fixed(1.0),
            ..opts(0.02).local
        },
        ..opts(0.02)
    };
    let p = run(&mut world, &space, &fixed, start, goal);
    assert_eq!(
        p.outcome,
        LocalOutcome::DeadEnd,
        "fixed weighting must stop before the saddle"
    );
    let end = p.configs.last().unwrap();
    assert!(
        end.pose[1] > 0.5,
        "fixed weighting crossed the saddle: {end:?}"
    );

    let adaptive = opts(0.02);
    let p = run(&mut world, &space, &adaptive, start, goal);
    assert_eq!(
        p.outcome,
        LocalOutcome::Arrived,
        "adaptive weighting must pass the saddle"
    );
    assert_eq!(*p.configs.last().unwrap(), xy(0.0, -1.0, 1.0));
    for w in p.configs.windows(2) {
        assert!(world.max_displacement_m(&w[0], &w[1], K0) < 0.02);
        assert!(w[1].t >= w[0].t);
    }
}

/// 6.6.2: a wall oblique to the straight step; sliding gets along it, without
/// sliding the local planner stops at the wall.
#[test]
fn sliding_gets_around_an_oblique_wall() {
    let space = plane_space(0.01);
    let wall = Capsule::new([0.8, -0.6], [1.4, 0.3], 0.05);
    let mut world = PointWorld::new(vec![wall]);
    let start = xy(0.0, 0.0, 0.0);
    let goal = GoalSpace::configuration(&xy(2.0, 0.0, 1.0));

    let no_slide = PlannerOptions {
        local: LocalOptions {
            sliding: false,
            ..opts(0.01).local
        },
        ..opts(0.01)
    };
    let p = run(&mut world, &space, &no_slide, start, goal);
    assert_eq!(p.outcome, LocalOutcome::DeadEnd);

    let (p, stats) = run_with_stats(&mut world, &space, &opts(0.01), start, goal);
    assert_eq!(p.outcome, LocalOutcome::Arrived);
    assert!(stats.sliding_steps > 0, "no sliding step taken");
    // Continued slides run into the wall here until the thesis's sliding has
    // no side step; the run backs out of them and arrives as the thesis's.
    assert!(
        stats.slide_backtracks > 0,
        "no chain of continued slides undone"
    );
    assert_configs_ok(&mut world, &p.configs, K0, &start, &goal, &space, 0.01);
}

/// Beyond the thesis: along a long wall oblique to the way to the goal space
/// `y = 2` a colliding step is answered by the last sliding step again.
/// Both ways arrive on a valid path; the continued slides spend fewer
/// validity checks, and switched off none is taken.
#[test]
fn continued_slides_follow_a_wall_with_fewer_checks() {
    let space = plane_space(0.01);
    let wall = Capsule::new([-0.3, 0.8], [1.2, 1.3], 0.05);
    let mut world = PointWorld::new(vec![wall]);
    let start = xy(0.1, 0.0, 0.0);
    let goal = GoalSpace::at_time(1.0).with(Coordinate::Pose(Dof::Ty), 2.0);
    let seed_only = PlannerOptions {
        local: LocalOptions {
            slide_continuation: false,
            ..opts(0.01).local
        },
        ..opts(0.01)
    };
    let mut checks = Vec::new();
    for o in [seed_only, opts(0.01)] {
        let (p, stats) = run_with_stats(&mut world, &space, &o, start, goal);
        assert_eq!(p.outcome, LocalOutcome::Arrived);
        assert_configs_ok(&mut world, &p.configs, K0, &start, &goal, &space, 0.01);
        assert_eq!(p.configs.last().unwrap().pose[1], 2.0);
        assert!(
            stats.sliding_steps > 100,
            "{} sliding steps",
            stats.sliding_steps
        );
        assert!(stats.continued_slides <= stats.sliding_steps);
        if o.local.slide_continuation {
            assert!(
                stats.continued_slides > stats.sliding_steps / 2,
                "{} of {} slides continued",
                stats.continued_slides,
                stats.sliding_steps
            );
        } else {
            assert_eq!(stats.continued_slides, 0);
        }
        checks.push(stats.validity_checks);
    }
    assert!(
        2 * checks[1] < checks[0],
        "continued slides {} checks, the thesis's sliding {}",
        checks[1],
        checks[0]
    );
}

/// Abb. 32: a wall across the way. Towards a goal *configuration* sliding
/// gets stuck (every side step increases the distance); towards the goal
/// *space* with x free the same local planner slides along the wall and
/// arrives.
#[test]
fn abb32_goal_space_reached_by_sliding_where_goal_configuration_is_not() {
    let space = plane_space(0.01);
    let wall = Capsule::new([-0.5, 1.0], [0.5, 1.0], 0.05);
    let mut world = PointWorld::new(vec![wall]);
    let start = xy(0.1, 0.0, 0.0);
    let o = opts(0.01);

    let goal_config = GoalSpace::configuration(&xy(0.1, 2.0, 1.0));
    let p = run(&mut world, &space, &o, start, goal_config);
    assert_eq!(
        p.outcome,
        LocalOutcome::DeadEnd,
        "a goal configuration must not be reached"
    );

    let goal_space = GoalSpace::at_time(1.0).with(Coordinate::Pose(Dof::Ty), 2.0);
    let p = run(&mut world, &space, &o, start, goal_space);
    assert_eq!(
        p.outcome,
        LocalOutcome::Arrived,
        "the goal space must be reached by sliding"
    );
    let end = p.configs.last().unwrap();
    assert_eq!(end.pose[1], 2.0);
    assert_eq!(end.t, 1.0);
    assert!(
        end.pose[0].abs() > 0.5,
        "did not go around the wall: {end:?}"
    );
}

/// Beyond the thesis: a slot 1 mm wide between walls thicker than the guard
/// layer, narrower than a step. The step
/// towards the goal up and to the right runs into the slot's side, and both
/// side steps orthogonal to it leave the slot; without the component slides
/// the run stops at the bottom. The colliding step's y (and time) component
/// alone is free: the run climbs out of the slot and arrives.
#[test]
fn component_slides_climb_out_of_a_slot_narrower_than_a_step() {
    let space = plane_space(0.01);
    let slot = vec![
        Capsule::new([-0.0205, -0.1], [-0.0205, 0.3], 0.02),
        Capsule::new([0.0205, -0.1], [0.0205, 0.3], 0.02),
    ];
    let mut world = PointWorld::new(slot);
    let start = xy(0.0, 0.0, 0.0);
    let goal = GoalSpace::configuration(&xy(1.0, 0.8, 1.0));

    let seed_only = PlannerOptions {
        local: LocalOptions {
            component_slides: false,
            ..opts(0.01).local
        },
        ..opts(0.01)
    };
    let p = run(&mut world, &space, &seed_only, start, goal);
    assert_eq!(p.outcome, LocalOutcome::DeadEnd);
    assert!(
        p.configs.last().unwrap().pose[1] < 0.3,
        "left the slot without component slides"
    );

    let (p, stats) = run_with_stats(&mut world, &space, &opts(0.01), start, goal);
    assert_eq!(p.outcome, LocalOutcome::Arrived);
    assert_eq!(*p.configs.last().unwrap(), xy(1.0, 0.8, 1.0));
    assert!(stats.component_slides > 0, "no component slide taken");
    assert!(stats.component_slides <= stats.sliding_steps);
    assert_configs_ok(&mut world, &p.configs, K0, &start, &goal, &space, 0.01);
}

/// A component slide keeps at least a quarter of the step's pose part: at a
/// wall across the way, towards a goal configuration just beside the
/// straight line, the step's x part is a tenth of it, so the run ends at the
/// wall as with the thesis's sliding alone instead of creeping along it.
#[test]
fn component_slides_do_not_creep_along_a_wall_across_the_way() {
    let space = plane_space(0.01);
    let wall = Capsule::new([-0.5, 1.0], [0.5, 1.0], 0.05);
    let mut world = PointWorld::new(vec![wall]);
    let start = xy(0.0, 0.0, 0.0);
    let goal = GoalSpace::configuration(&xy(0.2, 2.0, 1.0));
    let seed_only = PlannerOptions {
        local: LocalOptions {
            component_slides: false,
            ..opts(0.01).local
        },
        ..opts(0.01)
    };
    let (a, _) = run_with_stats(&mut world, &space, &seed_only, start, goal);
    let (b, stats) = run_with_stats(&mut world, &space, &opts(0.01), start, goal);
    assert_eq!(a.outcome, LocalOutcome::DeadEnd);
    assert_eq!(b.outcome, LocalOutcome::DeadEnd);
    assert_eq!(stats.component_slides, 0);
    assert_eq!(a.configs, b.configs);
}

/// Value constraints are never changed, range constraints are never left.
#[test]
fn value_and_range_constraints_hold_along_local_paths() {
    let space = plane_space(0.01).with_range(RangeConstraint {
        coordinate: Coordinate::Pose(Dof::Ty),
        lower: Some(-0.2),
        upper: Some(0.35),
    });
    let wall = Capsule::new([0.8, -0.6], [1.4, 0.3], 0.05);
    let mut world = PointWorld::new(vec![wall]);
    let start = xy(0.0, 0.0, 0.0);
    let goal = GoalSpace::configuration(&xy(2.0, 0.0, 1.0));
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
                ..opts(0.01).local
            },
            ..opts(0.01)
        };
        let p = run(&mut world, &space, &o, start, goal);
        for q in &p.configs {
            assert!(space.in_ranges(q));
            assert_eq!(
                (q.pose[2], q.pose[3], q.pose[4], q.pose[5]),
                (0.0, 0.0, 0.0, 0.0)
            );
        }
    }
}

/// Appendix D: the bounds on the rotational side angle.
#[test]
fn appendix_d_angle_bounds() {
    use coplan_plan::local::{gamma_bound, gamma_goal};
    use nalgebra::{Rotation3, Vector3};
    // Without approach rotation the side angle may be the full step angle.
    assert!((gamma_bound(0.3, 0.0) - 0.3).abs() < 1e-12);
    // Condition 1: the composed rotation R(y, γ)·R(x, β) has angle σ'.
    for (sigma, beta) in [(0.3, 0.1), (0.5, 0.2), (0.2, 0.05)] {
        let g = gamma_bound(sigma, beta);
        let r = Rotation3::from_axis_angle(&Vector3::y_axis(), g)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), beta);
        assert!(
            (r.angle() - sigma).abs() < 1e-9,
            "σ'' = {} ≠ σ' = {sigma}",
            r.angle()
        );
    }
    // Condition 2: no approach, no side rotation; full approach, γ = δ.
    assert!(gamma_goal(0.4, 0.0).abs() < 1e-6);
    assert!((gamma_goal(0.4, 0.4) - 0.4).abs() < 1e-9);
}

/// The bisection for `q_m`: on a step free up to one contact, every hint
/// gives the plain bisection's cell; a hint next to the contact saves probes,
/// and no hint costs at most one probe more than the plain bisection.
#[test]
fn hinted_bisection_finds_the_plain_bisections_contact() {
    use coplan_plan::local::last_free_index;
    let cells = 64u64;
    let plain_probes = 6;
    for contact in 0..cells {
        // Cells 0..=contact are free, the rest collide.
        let mut probes = 0;
        let plain = last_free_index(cells, None, |i| {
            probes += 1;
            i <= contact
        });
        assert_eq!(plain, contact);
        assert_eq!(probes, plain_probes);
        for hint in 0..=cells + 1 {
            let mut probes = 0;
            let lo = last_free_index(cells, Some(hint), |i| {
                probes += 1;
                assert!(i > 0 && i < cells, "probed an end: {i}");
                i <= contact
            });
            assert_eq!(lo, contact, "hint {hint}");
            assert!(probes <= plain_probes + 1, "hint {hint}: {probes} probes");
            if hint == contact + 1 && (1..=8).contains(&hint) {
                // The contact in the first eighth, hinted: 1 + log2(hint).
                assert!(probes <= 4, "hint {hint}: {probes} probes");
            }
        }
    }
    // A step colliding in the middle but free again before its end (not a
    // single contact): the answer is still a free cell followed by a
    // colliding one.
    let free = |i: u64| !(20..40).contains(&i);
    for hint in [None, Some(10), Some(30), Some(50)] {
        let lo = last_free_index(cells, hint, free);
        assert!(
            free(lo) && (lo + 1 == cells || !free(lo + 1)),
            "{hint:?}: {lo}"
        );
    }
}
