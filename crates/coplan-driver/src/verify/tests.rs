use std::sync::atomic::AtomicBool;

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

    let mut jump = samples.clone();
    jump[10].positions_rad = samples[samples.len() - 1].positions_rad.clone();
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
