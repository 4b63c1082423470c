//! Thesis 6.9 in a toy world: range constraints over several coordinates at
//! once by their margins, a goal region bounded by distance and angle, a
//! dependent DOF from a linear equation, and the region search.

mod common;

use std::sync::atomic::AtomicBool;

use common::*;
use coplan_plan::*;

fn options() -> PlannerOptions {
    let mut o = PlannerOptions {
        termination: Termination::checks(200_000),
        ..PlannerOptions::default()
    };
    o.local.d_schutz_m = 0.02;
    o
}

fn solve(problem: &Problem, world: &mut PointWorld, o: &PlannerOptions, seed: u64) -> Path {
    let cancel = AtomicBool::new(false);
    let r = plan_simplified(problem, world, o, seed, &cancel).expect("problem accepted");
    assert_eq!(r.status, PlanStatus::Solved, "seed {seed}: {:?}", r.status);
    r.path.expect("a solved plan has a path")
}

fn every_margin_holds(space: &StateSpace, path: &Path) {
    for q in &path.configs {
        for m in &space.margins {
            assert!(m.holds(q), "`{}` violated at {q:?}", m.name);
        }
    }
}

/// x, y and the rotation about z free; the point world ignores the rotation.
fn turning_plane() -> StateSpace {
    let mut s = plane_space(0.5);
    s.fixed[Dof::Rz.index()] = None;
    s.bounds[Dof::Rz.index()] = (-std::f64::consts::PI, std::f64::consts::PI);
    s
}

/// The goal region of `DIST(Obj.ORIGIN, Ziel.ORIGIN) < 0.3 + 2 (1 − t)` and
/// `ANGLE(Obj.X_AXIS, Ziel.X_AXIS) < 10° + 170° (1 − t)`, a target frame at
/// (2, 0) turned by 90°: reached behind a wall, inside the region all along.
#[test]
fn a_goal_region_of_distance_and_angle_between_two_frames_is_reached() {
    let target = ([2.0, 0.0], std::f64::consts::FRAC_PI_2);
    let dist = move |q: &Config| (q.pose[0] - target.0[0]).hypot(q.pose[1] - target.0[1]);
    let angle = move |q: &Config| {
        let a = [q.pose[5].cos(), q.pose[5].sin()];
        let b = [target.1.cos(), target.1.sin()];
        (a[0] * b[0] + a[1] * b[1]).clamp(-1.0, 1.0).acos()
    };
    let space = turning_plane()
        .with_margin(
            MarginConstraint::new("DIST < 0.3 + 2 (1 - t)", move |q| {
                0.3 + 2.0 * (1.0 - q.t) - dist(q)
            })
            .with_time_dependence(true),
        )
        .with_margin(
            MarginConstraint::new("ANGLE < 10 deg + 170 deg (1 - t)", move |q| {
                (10f64 + 170.0 * (1.0 - q.t)).to_radians() - angle(q)
            })
            .with_time_dependence(true),
        );
    let start = xy(0.0, 0.0, 0.0);
    let wall = Capsule::new([1.0, -0.4], [1.0, 0.4], 0.05);
    let goal = space.region_goal(&start, 1.0).expect("the region at t = 1");
    let problem = Problem {
        space: space.clone(),
        start,
        goal,
        states: vec![KinematicStateIndex(0)],
    };
    for seed in 0..3 {
        let mut world = PointWorld::new(vec![wall]);
        let path = solve(&problem, &mut world, &options(), seed);
        every_margin_holds(&space, &path);
        let end = path.configs.last().unwrap();
        assert_eq!(end.t, 1.0);
        assert!(dist(end) <= 0.3 + MARGIN_TOLERANCE);
        assert!(angle(end) <= 10f64.to_radians() + MARGIN_TOLERANCE);
        for q in &path.configs {
            assert!(world.is_valid(q, path.state).is_valid());
        }
    }
}

/// `TX(t) = TY(t) + 100 mm`: x is no planning coordinate, every returned
/// configuration carries it as the equation gives it.
#[test]
fn a_dependent_dof_from_a_linear_equation_holds_on_the_whole_path() {
    let space = plane_space(0.5).with_dependent(DependentDof::new(
        Dof::Tx,
        "TX(t) = TY(t) + 100 mm",
        |q| q.pose[1] + 0.1,
    ));
    assert!(!space.is_free(Dof::Tx.index()) && space.is_free(Dof::Ty.index()));
    let start = space.complete(&xy(0.0, -0.8, 0.0));
    let goal = GoalSpace::at_time(1.0).with(Coordinate::Pose(Dof::Ty), 0.9);
    // A disc on the diagonal x = y + 0.1 that the path must not cross.
    let disc = Capsule::new([0.3, 0.2], [0.3, 0.2], 0.05);
    let problem = Problem {
        space: space.clone(),
        start,
        goal,
        states: vec![KinematicStateIndex(0)],
    };
    let mut world = PointWorld::new(vec![disc]);
    let cancel = AtomicBool::new(false);
    let r = plan_simplified(&problem, &mut world, &options(), 0, &cancel).unwrap();
    // The disc blocks the only line the equation leaves: no path exists.
    assert_ne!(r.status, PlanStatus::Solved);
    let mut world = PointWorld::new(vec![Capsule::new([1.0, 0.0], [1.0, 0.0], 0.05)]);
    let path = solve(&problem, &mut world, &options(), 0);
    for q in &path.configs {
        assert_eq!(q.pose[0], q.pose[1] + 0.1, "dependent DOF off the equation");
        assert!(world.is_valid(q, path.state).is_valid());
    }
    assert_eq!(path.configs.last().unwrap().pose[1], 0.9);
}

/// `TX + TY < 1.8` and `TX − TY > −0.6`, each over two DOF, around a wall.
#[test]
fn two_range_constraints_over_several_dof_hold_on_the_whole_path() {
    let space = plane_space(0.5)
        .with_margin(MarginConstraint::new("TX + TY < 1800 mm", |q| {
            1.8 - (q.pose[0] + q.pose[1])
        }))
        .with_margin(MarginConstraint::new("TX - TY > -600 mm", |q| {
            q.pose[0] - q.pose[1] + 0.6
        }));
    let wall = Capsule::new([0.6, -0.3], [0.6, 0.5], 0.05);
    let problem = Problem {
        space: space.clone(),
        start: xy(0.0, 0.0, 0.0),
        goal: GoalSpace::configuration(&xy(1.2, 0.4, 1.0)),
        states: vec![KinematicStateIndex(0)],
    };
    for rp in [
        None,
        Some(RangePotential {
            weight: 1e-3,
            exponent: 1.0,
        }),
    ] {
        let mut o = options();
        o.local.range_potential = rp;
        for seed in 0..3 {
            let mut world = PointWorld::new(vec![wall]);
            let path = solve(&problem, &mut world, &o, seed);
            every_margin_holds(&space, &path);
            assert!(path.configs.iter().all(|q| space.in_ranges(q)));
        }
    }
}

/// A start outside a margin constraint is refused before any world query.
#[test]
fn a_start_outside_a_region_is_refused() {
    let space = plane_space(0.5).with_margin(MarginConstraint::new("TX < 0", |q| -q.pose[0]));
    let problem = Problem {
        space,
        start: xy(0.5, 0.0, 0.0),
        goal: GoalSpace::at_time(1.0),
        states: vec![KinematicStateIndex(0)],
    };
    assert_eq!(
        problem.validate(),
        Err(ProblemError::StartOutsideRegion {
            constraint: "TX < 0".into()
        })
    );
}

/// The region search: from outside into the region, deterministically; an
/// empty region gives nothing; a bound that closes at t = 1 pins its DOF.
#[test]
fn the_region_search_finds_a_configuration_inside_or_none() {
    let ring = plane_space(0.5)
        .with_margin(MarginConstraint::new("DIST > 0.2", |q| {
            q.pose[0].hypot(q.pose[1]) - 0.2
        }))
        .with_margin(MarginConstraint::new("DIST < 0.3", |q| {
            0.3 - q.pose[0].hypot(q.pose[1])
        }));
    let from = xy(1.0, 0.5, 0.0);
    let q = ring.settle(&from).expect("the ring is not empty");
    assert!(ring.in_ranges(&q));
    assert_eq!(ring.settle(&from), Some(q));
    // Nearer the reference than the ring's far side.
    assert!(q.pose[0] > 0.0 && q.pose[1] > 0.0);
    let empty = ring
        .clone()
        .with_margin(MarginConstraint::new("DIST < 0.1", |q| {
            0.1 - q.pose[0].hypot(q.pose[1])
        }));
    assert_eq!(empty.settle(&from), None);
    // `SQRT(TX² + TY²) < 0.2 (1 − t)` at t = 1: only TX = TY = 0.
    let cone = plane_space(0.5).with_margin(
        MarginConstraint::new("SQRT(TX*TX + TY*TY) < 200 * (1 - t) mm", |q| {
            0.2 * (1.0 - q.t) - q.pose[0].hypot(q.pose[1])
        })
        .with_time_dependence(true),
    );
    let end = cone.settle(&xy(0.05, -0.03, 1.0)).expect("the apex");
    assert!(end.pose[0].hypot(end.pose[1]) <= MARGIN_TOLERANCE);
    assert_eq!(cone.pinned_dofs(&end, 1e-3), vec![Dof::Tx, Dof::Ty]);
    let start = cone.settle(&xy(0.05, -0.03, 0.0)).unwrap();
    assert_eq!(start, xy(0.05, -0.03, 0.0), "a point inside stays");
    assert!(cone.pinned_dofs(&start, 1e-3).is_empty());
}
