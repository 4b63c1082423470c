//! Thesis 6.9 through the driver, in TRANSPORT's cell: a goal region of
//! `DIST`/`ANGLE` between the block and the world's frames, a dependent DOF
//! from a linear equation, and two range constraints over several DOF at
//! once. Each plan succeeds and every returned configuration satisfies the
//! constraints.

use std::sync::atomic::AtomicBool;
use std::time::Duration;

use coplan_driver::bridge::{self, PlanningTask};
use coplan_driver::plan::{PlanOptions, PlannerSwitches, plan_task};
use coplan_driver::planner::{Config, PlanStatus};
use coplan_driver::world::CellSearchPath;

/// TRANSPORT with its object relation's constraints replaced by `constraints`.
fn transport_with(constraints: &str) -> String {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tasks/transport.coplan"
    ))
    .unwrap();
    let original = "    START : (94, -112, 1027, 0, 0, 0) AND
    GOAL : (94, 900, 1027, 0, 0, 0) AND
    TZ = 1027 AND
    RX = 0 AND
    RY = 0";
    assert!(text.contains(original));
    text.replace(original, constraints)
}

fn prepare(text: &str) -> PlanningTask {
    let analysis = coplan_driver::check_source(text);
    bridge::prepare(&analysis, None, &CellSearchPath::new()).unwrap_or_else(|d| panic!("{d:#?}"))
}

/// Plans seed `seed` and returns the path's configurations.
fn plan(task: &PlanningTask, seed: u64) -> Vec<Config> {
    let options = PlanOptions {
        time_budget: Duration::from_secs(300),
        seed,
        switches: PlannerSwitches {
            max_checks: Some(60_000),
            ..PlannerSwitches::default()
        },
        ..PlanOptions::default()
    };
    let run = plan_task(task, &options, &AtomicBool::new(false)).unwrap();
    assert!(
        matches!(run.result.status, PlanStatus::Solved),
        "seed {seed}: {:?}",
        run.result.status
    );
    run.result.path.unwrap().configs
}

fn assert_inside(task: &PlanningTask, configs: &[Config]) {
    let space = &task.problem.space;
    for q in configs {
        assert!(space.in_ranges(q), "a constraint is violated at {q:?}");
        for m in &space.margins {
            assert!(m.holds(q), "`{}` is violated at {q:?}", m.name);
        }
    }
}

/// No GOAL: the goal is the region at t = 1 where the block is more than
/// 150 mm from the world's XZ plane and turned by more than 20° about z.
#[test]
fn a_goal_region_of_dist_and_angle_between_two_frames_is_planned() {
    let text = transport_with(
        "    START : (94, -112, 1027, 0, 0, 0) AND
    TZ = 1027 AND
    RX = 0 AND
    RY = 0 AND
    DIST(Block.ORIGIN, Welt.XZ_PLANE) > 50 mm + 100 mm * t AND
    ANGLE(Block.X_AXIS, Welt.X_AXIS) > 20 deg * t AND
    DIST(Block.ORIGIN, Welt.ORIGIN) < 1200 mm",
    );
    let task = prepare(&text);
    assert_eq!(task.problem.space.margins.len(), 3);
    assert!(!task.problem.space.time_independent);
    let configs = plan(&task, 0);
    assert_inside(&task, &configs);
    let end = configs.last().unwrap();
    assert_eq!(end.t, 1.0);
    assert!(end.pose[1].abs() >= 0.15 - 1e-6, "{end:?}");
    assert!(end.pose[5].abs() >= 20f64.to_radians() - 1e-6, "{end:?}");
}

/// `TX(t) = TY(t) + 206 mm`: TX follows TY on the whole path.
#[test]
fn a_dependent_dof_from_a_linear_equation_is_planned() {
    let text = transport_with(
        "    START : (94, -112, 1027, 0, 0, 0) AND
    GOAL : (6, -200, 1027, 0, 0, 0) AND
    TZ = 1027 AND
    RX = 0 AND
    RY = 0 AND
    TX(t) = TY(t) + 206",
    );
    let task = prepare(&text);
    assert_eq!(task.problem.space.dependent.len(), 1);
    let configs = plan(&task, 0);
    for q in &configs {
        assert!(
            (q.pose[0] - (q.pose[1] + 0.206)).abs() < 1e-12,
            "TX off the equation at {q:?}"
        );
    }
    let end = configs.last().unwrap();
    assert!((end.pose[1] + 0.2).abs() < 1e-9 && (end.pose[0] - 0.006).abs() < 1e-9);
}

/// `TX + TY < 100 mm` and `SQRT(TX * TX + TY * TY) < 300 mm`, each over two DOF.
#[test]
fn two_range_constraints_over_several_dof_are_planned() {
    let text = transport_with(
        "    START : (94, -112, 1027, 0, 0, 0) AND
    GOAL : (6, -200, 1027, 0, 0, 0) AND
    TZ = 1027 AND
    RX = 0 AND
    RY = 0 AND
    TX + TY < 100 mm AND
    SQRT(TX * TX + TY * TY) < 300 mm",
    );
    let task = prepare(&text);
    assert_eq!(task.problem.space.margins.len(), 2);
    for seed in 0..2 {
        let configs = plan(&task, seed);
        assert_inside(&task, &configs);
    }
}

/// Bounds in `t` that close the region at t = 1 are refused at the bound.
#[test]
fn a_region_empty_at_the_end_is_a_diagnostic_at_its_bound() {
    let text = transport_with(
        "    START : (94, -112, 1027, 0, 0, 0) AND
    DIST(Block.ORIGIN, Welt.ORIGIN) > 1000 mm + 600 mm * t AND
    DIST(Block.ORIGIN, Welt.ORIGIN) < 1200 mm",
    );
    let analysis = coplan_driver::check_source(&text);
    let Err(d) = bridge::prepare(&analysis, None, &CellSearchPath::new()) else {
        panic!("an empty region was planned");
    };
    let d: Vec<_> = d
        .into_iter()
        .filter(|d| d.code.code.starts_with("CP5"))
        .collect();
    assert_eq!(d.len(), 1, "{d:#?}");
    assert_eq!(d[0].code.code, "CP5021");
    assert!(d[0].message.contains("> 1000"), "{}", d[0].message);
    assert!(!d[0].help.is_empty());
}
