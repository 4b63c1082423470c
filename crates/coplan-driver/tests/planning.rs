//! The planner bridge on the five planning tasks of thesis 6.8: problems built
//! from the task IR, diagnostics of failures, determinism, and every returned
//! path re-validated by the independent walk (`bridge::walk`).
//!
//! The 40-seed runs with the thesis's figures are `coplanc bench` (release);
//! here a few seeds per task with a budget a debug build can afford.

use std::sync::atomic::AtomicBool;
use std::time::Duration;

use coplan_driver::bridge::{self, PlanningTask, walk};
use coplan_driver::planner::{Coordinate, Dof, PlanStatus, Termination};
use coplan_driver::world::CellSearchPath;

const TASKS: [&str; 5] = [
    "stange",
    "stange_tisch",
    "platte",
    "transport",
    "transport_aus_kiste",
];

fn text(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../tasks/{name}.coplan",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn task_of(text: &str) -> Result<PlanningTask, Vec<coplan_driver::diagnostics::Diagnostic>> {
    let a = coplan_driver::check_source(text);
    bridge::prepare(&a, None, &CellSearchPath::new())
}

#[test]
fn every_seed_task_becomes_a_planning_problem() {
    for name in TASKS {
        let task = task_of(&text(name)).unwrap_or_else(|d| panic!("{name}: {d:?}"));
        // PLATTE's tool frame turns 270° about the plate's normal: both
        // ends' turn windows of each arm's joint 6 (2 × 2) per composite
        // state, and rotation weighted less (half of the time axis for the
        // whole turn); the others turn no grasp.
        let turn = coplan_driver::bridge::total_turn_rad(&task.anchors[1].pose_curve());
        let (windows, turn_deg) = if name == "platte" {
            (4, 270.0)
        } else {
            (1, 0.0)
        };
        assert!(
            (turn.to_degrees() - turn_deg).abs() < 1e-6,
            "{name}: {}",
            turn.to_degrees()
        );
        assert_eq!(
            task.problem.states.len(),
            64 * windows,
            "{name}: 8 × 8 composite states × {windows}"
        );
        assert_eq!(task.planning_states.len(), task.problem.states.len());
        let expected_scale = if name == "platte" { 0.5 / turn } else { 0.3 };
        assert!(
            (task.problem.space.rotation_scale_m_per_rad - expected_scale).abs() < 1e-12,
            "{name}"
        );
        if name == "platte" {
            let deg = f64::to_radians;
            for p in &task.planning_states {
                for arm in 0..2 {
                    let (lo, hi) = p.windows[arm][5].expect("joint 6 has a window");
                    assert!((hi - lo - std::f64::consts::TAU).abs() < 1e-9);
                    assert!(
                        (lo - deg(-266.0)).abs() < 1e-9 || (hi - deg(266.0)).abs() < 1e-9,
                        "{lo} {hi}"
                    );
                    assert!(p.windows[arm][..5].iter().all(Option::is_none));
                }
            }
        }
        assert_eq!(task.problem.start.t, 0.0);
        assert_eq!(task.problem.goal.time(), Some(1.0), "{name}");
        let moving = !task.anchors[0].pose_curve().is_constant()
            || !task.anchors[1].pose_curve().is_constant();
        match name {
            "stange" | "stange_tisch" | "platte" => {
                // no GOAL: any configuration at t = 1; Bearbeitung moves with t
                assert_eq!(
                    task.problem.goal.dimension(&task.problem.space),
                    6,
                    "{name}"
                );
                assert!(moving, "{name}");
            }
            _ => {
                assert!(
                    task.problem.goal.is_configuration(&task.problem.space),
                    "{name}"
                );
                assert!(!moving, "{name}");
            }
        }
    }
    let t = task_of(&text("transport")).unwrap();
    // TZ = 1027, RX = 0, RY = 0 fix their DOF (thesis 6.6.6)
    assert_eq!(t.problem.space.fixed[Dof::Tz.index()], Some(1.027));
    assert_eq!(t.problem.space.fixed[Dof::Rx.index()], Some(0.0));
    assert_eq!(t.problem.space.fixed[Dof::Ry.index()], Some(0.0));
    assert_eq!(t.problem.space.fixed[Dof::Tx.index()], None);
    assert_eq!(
        t.problem.goal.values[Coordinate::Pose(Dof::Ty).index()],
        Some(0.9)
    );
}

#[test]
fn grasps_follow_the_interpolated_relation() {
    // Bearbeitung of STANGE runs from z = -1000 to 1000 along the rod.
    let t = task_of(&text("stange")).unwrap();
    let arm = (0..2)
        .find(|&i| {
            t.sources.effector_relations[i]
                .iter()
                .any(|(_, n)| n == "Bearbeitung")
        })
        .expect("one arm carries the tool");
    let z = |s: f64| t.anchors[arm].pose_curve().at(s).translation.z;
    assert!((z(0.0) + 1.0).abs() < 1e-12);
    assert!((z(0.5)).abs() < 1e-12);
    assert!((z(1.0) - 1.0).abs() < 1e-12);
}

/// The planning task of a text whose START or GOAL `check` refuses: the
/// problem built from the checked IR without `check`'s own verdict.
fn task_past_check(text: &str) -> (coplan_driver::Analysis, PlanningTask) {
    let a = coplan_driver::check_source(text);
    let ir = a.ir.as_ref().unwrap();
    let cell = bridge::load_cell(
        ir.environment.as_deref().unwrap(),
        None,
        &CellSearchPath::new(),
    )
    .unwrap();
    let task = PlanningTask::new(ir, cell).unwrap();
    (a, task)
}

#[test]
fn start_invalid_everywhere_names_every_state_and_the_grasps() {
    // The block in the table: every arm reaches it, no state is free.
    let src = text("transport").replace(
        "START : (94, -112, 1027, 0, 0, 0) AND\n    GOAL : (94, 900, 1027, 0, 0, 0) AND\n    TZ = 1027",
        "START : (0, 300, 800, 0, 0, 0) AND\n    GOAL : (94, 900, 800, 0, 0, 0) AND\n    TZ = 800",
    );
    let (checked, task) = task_past_check(&src);
    let r = task
        .plan(&task.default_options(), 0, &AtomicBool::new(false))
        .unwrap();
    let PlanStatus::StartInvalid { reasons } = &r.status else {
        panic!("{:?}", r.status);
    };
    assert_eq!(reasons.len(), 64);
    let d = task.failure_diagnostics(&r.status, None);
    assert_eq!(d[0].code.code, "CP5002");
    assert!(src[d[0].span.start..d[0].span.end].starts_with("(0, 300, 800"));
    let notes = d[0].notes.join("\n");
    assert!(notes.contains("collides"), "{notes}");
    // every state is named once
    assert_eq!(notes.matches(" × ").count(), 64, "{notes}");
    assert!(!d[0].labels.is_empty(), "the grasp relations are labelled");
    // `check` reports the same diagnostic
    let from_check: Vec<_> = checked
        .diagnostics
        .iter()
        .filter(|d| d.code.code == "CP5002")
        .collect();
    assert_eq!(from_check, [&d[0]]);
}

#[test]
fn start_out_of_reach_names_the_arms_and_the_distance() {
    let src = text("transport").replace(
        "START : (94, -112, 1027, 0, 0, 0) AND\n    GOAL : (94, 900, 1027, 0, 0, 0) AND\n    TZ = 1027",
        "START : (94, -112, 2700, 0, 0, 0) AND\n    GOAL : (94, 900, 2700, 0, 0, 0) AND\n    TZ = 2700",
    );
    let (checked, task) = task_past_check(&src);
    let r = task
        .plan(&task.default_options(), 0, &AtomicBool::new(false))
        .unwrap();
    let d = task.failure_diagnostics(&r.status, None);
    assert_eq!(d[0].code.code, "CP5002");
    assert!(
        d[0].message.contains("out of reach of `Puma_1` by")
            && d[0].message.contains("and of `Puma_2` by"),
        "{}",
        d[0].message
    );
    assert_eq!(d[0].labels.len(), 2, "both grasps are labelled");
    assert!(checked.diagnostics.contains(&d[0]));
}

#[test]
fn exhausted_budget_says_how_far_it_got() {
    let task = task_of(&text("transport")).unwrap();
    let mut o = task.default_options();
    o.termination = Termination::checks(200);
    let r = task.plan(&o, 0, &AtomicBool::new(false)).unwrap();
    assert!(
        matches!(r.status, PlanStatus::BudgetExhausted { .. }),
        "{:?}",
        r.status
    );
    let d = task.failure_diagnostics(&r.status, None);
    assert_eq!(d[0].code.code, "CP5004");
    assert!(
        d[0].message.contains("closest approach"),
        "{}",
        d[0].message
    );
}

#[test]
fn same_task_cell_and_seed_give_the_same_path() {
    for name in ["stange_tisch", "transport"] {
        let task = task_of(&text(name)).unwrap();
        let mut o = task.default_options();
        o.termination = Termination::checks(60_000);
        let a = task.plan(&o, 3, &AtomicBool::new(false)).unwrap();
        let b = task.plan(&o, 3, &AtomicBool::new(false)).unwrap();
        assert_eq!(a.status, b.status, "{name}");
        assert_eq!(a.path, b.path, "{name}");
        assert_eq!(a.stats.validity_checks, b.stats.validity_checks, "{name}");
    }
}

#[test]
fn every_returned_path_passes_the_independent_walk() {
    let mut walked = 0;
    for name in TASKS {
        let task = task_of(&text(name)).unwrap();
        let mut o = task.default_options();
        o.termination = Termination::time(Duration::from_secs(8));
        for seed in 0..2 {
            let r = task.plan(&o, seed, &AtomicBool::new(false)).unwrap();
            let Some(path) = &r.path else { continue };
            let report = walk::validate_path(&task, path, 4)
                .unwrap_or_else(|e| panic!("{name} seed {seed}: {e}"));
            assert!(report.max_displacement_m < task.d_schutz_m);
            walked += 1;
        }
    }
    assert!(walked > 0, "no task was solved within the test budget");
}

/// The target of the planner (issue: every seed task in 40 of 40 runs):
/// the 40 seeds of `coplanc bench` per task under a deterministic check
/// budget (the machine's speed and load do not matter), each path through
/// the independent walk. The largest run needs about 57 000 checks
/// (docs/benchmarks.md, Planner).
#[test]
fn all_five_seed_tasks_plan_and_walk_under_a_check_budget() {
    let mut failures = Vec::new();
    for name in TASKS {
        let task = task_of(&text(name)).unwrap();
        let mut o = task.default_options();
        o.termination = Termination::checks(1_000_000);
        for seed in 0..40 {
            let r = task.plan(&o, seed, &AtomicBool::new(false)).unwrap();
            match &r.path {
                Some(path) => {
                    let report = walk::validate_path(&task, path, 4)
                        .unwrap_or_else(|e| panic!("{name} seed {seed}: {e}"));
                    assert!(report.max_displacement_m < task.d_schutz_m);
                }
                None => failures.push(format!("{name} seed {seed}: {:?}", r.status)),
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The checks a solution costs (decision 0016): the median validity checks
/// of the whole run as `coplanc bench` counts them (search and
/// post-processing) over seeds 0–4 stay within about 10 % above what they
/// were when the bound was set (STANGE 2 171, PLATTE 5 525, TRANSPORT
/// 4 198, KISTE 7 379).
#[test]
fn median_checks_per_task_stay_within_their_budget() {
    use coplan_driver::plan::{PlanOptions, PlannerSwitches, plan_task};
    let bounds = [
        ("stange", 2_400),
        ("platte", 6_100),
        ("transport", 4_700),
        ("transport_aus_kiste", 8_200),
    ];
    for (name, bound) in bounds {
        let task = task_of(&text(name)).unwrap();
        let mut checks: Vec<u64> = (0..5)
            .map(|seed| {
                let options = PlanOptions {
                    time_budget: Duration::from_secs(3_600),
                    seed,
                    switches: PlannerSwitches {
                        max_checks: Some(1_000_000),
                        ..PlannerSwitches::default()
                    },
                    ..PlanOptions::default()
                };
                let run = plan_task(&task, &options, &AtomicBool::new(false)).unwrap();
                assert!(
                    run.result.path.is_some(),
                    "{name} seed {seed}: {:?}",
                    run.result.status
                );
                run.result.stats.validity_checks
            })
            .collect();
        checks.sort_unstable();
        assert!(
            checks[2] <= bound,
            "{name}: median {} checks over seeds 0-4 (bound {bound}): {checks:?}",
            checks[2]
        );
    }
}

/// The repulsive potential measures joints 3 and 5 against the limits of the
/// arm's kinematic state: at a valid configuration, every normalised joint
/// lies strictly inside (0, 1), and joint 5 of an arm in `noflip` is
/// `q5 / upper` (the state's interval is `0..upper`), in `flip`
/// `(q5 − lower) / −lower`.
#[test]
fn repulsion_uses_the_joint_limits_of_the_kinematic_state() {
    use coplan_driver::planner::JointLimits;
    use coplan_driver::world::Validity;
    let task = task_of(&text("transport")).unwrap();
    let mut world = task.world().unwrap();
    let start = task.problem.start;
    let mut checked = 0;
    for k in world.state_indices() {
        let Validity::Valid { q } = world.check(&start, k) else {
            continue;
        };
        let states = world.states(k).unwrap();
        let mut s = Vec::new();
        assert!(world.normalized_joints(&start, k, &mut s));
        assert_eq!(s.len(), 12);
        assert!(s.iter().all(|&v| v > 0.0 && v < 1.0), "{s:?}");
        for arm in 0..2 {
            let robot = task.cell.robot(&task.robots[arm]).unwrap();
            let (lo, hi) = (robot.lower_rad()[4], robot.upper_rad()[4]);
            let q5 = q[arm][4];
            let want = match states[arm].wrist() {
                coplan_driver::world::Wrist::NoFlip => q5 / hi,
                coplan_driver::world::Wrist::Flip => (q5 - lo) / -lo,
            };
            assert!(
                (s[arm * 6 + 4] - want).abs() < 1e-6,
                "{} {want}",
                s[arm * 6 + 4]
            );
        }
        checked += 1;
    }
    assert!(checked > 0);
}

/// Formal time is a planning coordinate only where a relation depends on it:
/// STANGE, STANGE_TISCH and PLATTE interpolate the tool relation over `t`;
/// TRANSPORT and KISTE have constant grasps and their paths are timed by
/// length.
#[test]
fn time_is_a_coordinate_only_for_time_dependent_tasks() {
    for (name, independent) in [
        ("stange", false),
        ("stange_tisch", false),
        ("platte", false),
        ("transport", true),
        ("transport_aus_kiste", true),
    ] {
        let task = task_of(&text(name)).unwrap();
        assert_eq!(task.problem.space.time_independent, independent, "{name}");
    }
}

/// Joint 6 of the PUMA (±266°, wider than a turn) is planned inside the 2π
/// window centred on its START angle: the world reports START's joints as
/// the scene does (the window is centred there).
#[test]
fn wide_joints_are_planned_in_a_turn_window_around_start() {
    use coplan_driver::world::Validity;
    let task = task_of(&text("transport_aus_kiste")).unwrap();
    let mut world = task.world().unwrap();
    let start = task.problem.start;
    let mut scratch = task.scene.scratch();
    let mut seen = 0;
    for k in world.state_indices() {
        let Validity::Valid { q } = world.check(&start, k) else {
            continue;
        };
        let states = world.states(k).unwrap();
        let grasps = task.anchor_poses(0.0);
        let Validity::Valid { q: plain } =
            task.scene
                .check_with_grasps(&mut scratch, states, &start.isometry(), &grasps)
        else {
            panic!("the scene disagrees on START");
        };
        for arm in 0..2 {
            for j in 0..6 {
                assert!(
                    (q[arm][j] - plain[arm][j]).abs() < 1e-12,
                    "the window is centred on the START angle: {q:?} vs {plain:?}"
                );
            }
        }
        seen += 1;
    }
    assert!(seen > 0);
}

/// The world's joint derivatives (Jacobians) agree with central differences
/// of the normalised joints (two inverse kinematics per coordinate), on
/// PLATTE (time-dependent grasp, turn windows) and TRANSPORT, at START and
/// at object poses around it in every state where they are valid.
#[test]
fn joint_derivatives_agree_with_differences_of_the_inverse_kinematics() {
    use coplan_driver::planner::{Config, JointLimits};
    let mut compared = 0;
    for name in ["platte", "transport"] {
        let task = task_of(&text(name)).unwrap();
        let mut world = task.world().unwrap();
        let coords: Vec<usize> = task.problem.space.free_coords();
        let start = task.problem.start;
        for k in world.state_indices() {
            for m in 0..6 {
                let mut q: Config = start;
                // Nearby poses: a few cm and degrees off START, t inside.
                for (i, p) in q.pose.iter_mut().enumerate() {
                    let f = (((m * 7 + i * 3) % 11) as f64 - 5.0) / 5.0;
                    *p += if i < 3 { 0.03 * f } else { 0.05 * f };
                }
                // Away from the ends and from the rim's support times (k/7),
                // where the grasp has kinks.
                q.t = 0.05 + 0.1 * m as f64;
                let (mut s, mut d) = (Vec::new(), Vec::new());
                if !world.normalized_joints_with_derivatives(&q, k, &coords, &mut s, &mut d) {
                    continue;
                }
                let n = s.len();
                assert_eq!(d.len(), n * coords.len());
                for (c, &coord) in coords.iter().enumerate() {
                    let h = 1e-6;
                    let (mut a, mut b) = (q, q);
                    a.set_coord(coord, q.coord(coord) + h);
                    b.set_coord(coord, q.coord(coord) - h);
                    let (mut sa, mut sb) = (Vec::new(), Vec::new());
                    if !(world.normalized_joints(&a, k, &mut sa)
                        && world.normalized_joints(&b, k, &mut sb))
                    {
                        continue;
                    }
                    for j in 0..n {
                        let numeric = (sa[j] - sb[j]) / (2.0 * h);
                        let analytic = d[c * n + j];
                        assert!(
                            (numeric - analytic).abs() <= 1e-4 * (1.0 + numeric.abs()),
                            "{name} state {} coord {coord} joint {j}: {numeric} vs {analytic}",
                            k.0
                        );
                    }
                    compared += 1;
                }
            }
        }
    }
    assert!(compared > 100, "{compared}");
}

/// A check of a configuration whose joint vectors the world solved just
/// before (served from its cache, `TwoArmScene::check_joints`) answers as
/// the scene's full check does, valid or not, over poses around START.
#[test]
fn a_check_from_cached_joints_answers_as_the_full_check() {
    use coplan_driver::planner::Config;
    let mut compared = [0usize; 2];
    for name in ["platte", "transport_aus_kiste"] {
        let task = task_of(&text(name)).unwrap();
        let mut world = task.world().unwrap();
        let mut scratch = task.scene.scratch();
        let start = task.problem.start;
        for k in world.state_indices() {
            for m in 0..40 {
                let mut q: Config = start;
                for (i, p) in q.pose.iter_mut().enumerate() {
                    let f = (((m * 7 + i * 5) % 13) as f64 - 6.0) / 6.0;
                    *p += if i < 3 { 0.15 * f } else { 0.3 * f };
                }
                q.t = (m as f64 / 40.0).min(1.0);
                if world.joints(&q, k).is_none() {
                    continue;
                }
                let cached = world.check(&q, k).is_valid();
                let states = world.states(k).unwrap();
                let grasps = task.anchor_poses(q.t);
                let full = task
                    .scene
                    .check_with_grasps(&mut scratch, states, &q.isometry(), &grasps)
                    .is_valid();
                assert_eq!(cached, full, "{name} state {} sample {m}", k.0);
                compared[usize::from(full)] += 1;
            }
        }
    }
    // Both answers occur.
    assert!(compared[0] > 10 && compared[1] > 10, "{compared:?}");
}

/// One arm carries, the cell's other manipulator is idle: it holds its rest
/// joints in one kinematic state, and every path step keeps it there.
#[test]
fn a_one_arm_carry_plans_with_the_other_arm_idle() {
    use coplan_driver::world::ArmAnchor;
    let task = task_of(&text("transport_abkuehlend")).unwrap_or_else(|d| panic!("{d:?}"));
    assert_eq!(task.robots, ["Puma_1".to_string(), "Puma_2".to_string()]);
    assert!(matches!(task.anchors[0], ArmAnchor::Carried(_)));
    let rest = task.cell.robot("Puma_2").unwrap().rest_rad;
    let ArmAnchor::Rest(q) = &task.anchors[1] else {
        panic!("Puma_2 is not idle: {:?}", task.anchors[1])
    };
    assert_eq!(*q, rest);
    let idle_states: std::collections::BTreeSet<String> = task
        .planning_states
        .iter()
        .map(|p| p.states[1].to_string())
        .collect();
    assert_eq!(idle_states.len(), 1, "{idle_states:?}");
    let mut options = task.default_options();
    options.termination = Termination::checks(200_000);
    let r = task.plan(&options, 0, &AtomicBool::new(false)).unwrap();
    assert!(matches!(r.status, PlanStatus::Solved), "{:?}", r.status);
    let path = r.path.as_ref().unwrap();
    walk::validate_path(&task, path, 2).unwrap();
    let mut world = task.world().unwrap();
    for c in &path.configs {
        assert_eq!(world.joints(c, path.state).unwrap()[1], rest);
    }
}

/// A grasp with a START whose other DOF only force and torque set-points
/// constrain is held at START in the planned path.
#[test]
fn a_sensor_guided_grasp_is_held_at_its_start() {
    use coplan_driver::world::{ArmAnchor, pose_from_language};
    let task = task_of(&text("glasplattentransport")).unwrap_or_else(|d| panic!("{d:?}"));
    let start = [
        pose_from_language(&[-200.0, 0.0, 100.0, 0.0, 0.0, 0.0]),
        pose_from_language(&[200.0, 0.0, 100.0, 0.0, 0.0, 0.0]),
    ];
    for (arm, anchor) in task.anchors.iter().enumerate() {
        let ArmAnchor::Carried(grasp) = anchor else {
            panic!("arm {arm} does not carry")
        };
        assert!(grasp.is_constant());
        let g = grasp.at(0.5);
        assert!((g.translation.vector - start[arm].translation.vector).norm() < 1e-12);
        assert!(g.rotation.angle_to(&start[arm].rotation) < 1e-12);
    }
}
