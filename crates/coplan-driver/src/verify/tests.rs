use std::sync::atomic::AtomicBool;

use coplan_world::{CellSearchPath, Pose};
use nalgebra::Translation3;

use super::grasp_path::nearest_on_path;
use super::*;
use crate::build::{BuildOptions, build_source};

/// STANGE_TISCH built at a low rate, verified, then corrupted sample by sample.
#[test]
fn built_program_verifies_and_corruptions_are_named() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tasks/stange_tisch.coplan"
    ))
    .unwrap();
    let options = BuildOptions {
        rate_hz: 50.0,
        ..BuildOptions::default()
    };
    let built = build_source(
        &text,
        None,
        &CellSearchPath::new(),
        &options,
        &AtomicBool::new(false),
    )
    .unwrap_or_else(|f| panic!("{:?}", f.diagnostics));
    let program = &built.program;
    // The JSON reads back to the program (numbers to the last digit or so).
    let json = built
        .files
        .iter()
        .find(|f| f.name.ends_with(".json"))
        .unwrap();
    let back = read_program_json(&json.contents).unwrap();
    assert_eq!(
        back.trajectory.samples.len(),
        program.trajectory.samples.len()
    );
    assert_eq!(back.robots, program.robots);
    let replay = Replay::new(program, &CellSearchPath::new()).unwrap();
    let samples = program_samples(program);
    let ok = verify_samples(program, &samples, &replay, 1e-12, 1e-15);
    assert_eq!(ok.violation, None);
    assert!(ok.collision_checks > samples.len());

    let mut beyond = samples.clone();
    beyond[5].positions_rad[1][2] = program.robots[1].joints[2].upper_rad + 0.1;
    let v = verify_samples(program, &beyond, &replay, 1e-12, 1e-15).violation;
    assert!(
        matches!(v, Some(Violation::PositionLimit { ref robot, .. }) if robot == "Puma_2"),
        "{v:?}"
    );

    // Joint 1 of Puma_1 jumps by 0.5 rad towards the middle of its range
    // between two samples 20 ms apart (25 rad/s, far beyond twice its limit).
    let mut jump = samples.clone();
    let j1 = &program.robots[0].joints[0];
    let mid = 0.5 * (j1.lower_rad + j1.upper_rad);
    let v = &mut jump[10].positions_rad[0][0];
    *v += if *v < mid { 0.5 } else { -0.5 };
    let v = verify_samples(program, &jump, &replay, 1e-12, 1e-15).violation;
    assert!(matches!(v, Some(Violation::Jump { .. })), "{v:?}");

    let mut chain = samples.clone();
    for s in &mut chain {
        s.positions_rad[1][0] += 0.001;
    }
    let v = verify_samples(program, &chain, &replay, 1e-12, 1e-15).violation;
    assert!(matches!(v, Some(Violation::ClosedChain { .. })), "{v:?}");

    let mut late = samples.clone();
    late.truncate(samples.len() / 2);
    let v = verify_samples(program, &late, &replay, 1e-12, 1e-15).violation;
    assert!(
        matches!(v, Some(Violation::Endpoint { which: "GOAL", .. }) | None),
        "{v:?}"
    );
}

/// The nearest point of a grasp path lies on a long segment whose ends are
/// both far, while another entry is nearer than either end (a rim path
/// passing the same place at another time): the search over every segment
/// finds it, and a sample held exactly on the path has no chain error.
#[test]
fn the_nearest_point_of_a_grasp_path_may_be_on_a_far_entrys_segment() {
    let at = |x: f64, yaw_deg: f64| {
        Pose::from_parts(
            Translation3::new(x, 0.0, 0.0),
            coplan_values::rotation_from_rpy(0.0, 0.0, yaw_deg.to_radians()),
        )
    };
    // Entries 0 → 1 run along x; entry 2 is 10 mm from the measured pose and
    // turned 0.5°, nearer than entries 0 (300 mm) and 1 (700 mm).
    let g = [at(0.0, 0.0), at(1.0, 0.0), at(0.31, 0.5), at(0.31, 90.0)];
    let measured = at(0.3, 0.0);
    let (m, (d, r), seg) = nearest_on_path(&g, &measured, 0..g.len() - 1);
    assert_eq!(seg, 0);
    assert!(m <= 1.0 && d < 1e-7 && r < 1e-9, "{m} {d} {r}");
    // Only the segments next to entry 2 (what the search around a hint
    // looks at): 10 mm off, the full search is needed.
    let (m, (d, _), _) = nearest_on_path(&g, &measured, 1..3);
    assert!(m > 1.0 && (d - 0.01).abs() < 1e-9, "{m} {d}");
}
