//! Following a prescribed object motion: TRANSPORT's cell and grasps with
//! `Transport : Block -> Welt` LINEAR_INTERPOLATED over three poses is not
//! searched but followed in one kinematic state, built, verified and
//! byte-stable; a motion that only a switch of kinematic state could follow
//! is `CP5010` at the support pose where it happens.

use std::sync::atomic::AtomicBool;
use std::time::Duration;

use coplan_driver::build::{BuildOptions, build_source};
use coplan_driver::plan::{PlanOptions, PlanOutcome, plan_source};
use coplan_driver::verify::{SampleSource, VerifyInput, verify_input};
use coplan_driver::world::CellSearchPath;

/// TRANSPORT with the block's motion prescribed through `supports`.
fn transport_along(cell: &str, supports: [&str; 3]) -> String {
    format!(
        "TASK: Transport_Folgen
ENVIRONMENT: {cell}
GRAPH:
  EFFECTOR Puma_1, Puma_2
  OBJECT   Block
  FRAME    Welt
  Greifpunkt_1 : Puma_1 -> Block
  Greifpunkt_2 : Puma_2 -> Block
  Transport    : Block -> Welt
RELATIONS:
  Greifpunkt_1 : FIXED : (320, -5, 58, 174, 1, 22)
  Greifpunkt_2 : FIXED : (-255, 35, 60, 174, 1, 22)
  Transport :
    LINEAR_INTERPOLATED :
      {},
      {},
      {}
    END_INTERPOLATED
",
        supports[0], supports[1], supports[2]
    )
}

const FOLLOWED: [&str; 3] = [
    "(94, -112, 1027, 0, 0, 0)",
    "(94, -160, 1080, 0, 0, 5)",
    "(94, -200, 1120, 0, 0, 0)",
];

/// The block turns by 90° about its normal: the state that starts the
/// motion loses one arm's reach, another state is free there.
const NEEDS_SWITCH: [&str; 3] = [
    "(94, -112, 1027, 0, 0, 0)",
    "(94, -160, 1080, 0, 0, 45)",
    "(94, -200, 1120, 0, 0, 90)",
];

fn options() -> BuildOptions {
    BuildOptions {
        time_budget: Duration::from_secs(120),
        ..BuildOptions::default()
    }
}

#[test]
fn a_prescribed_motion_is_followed_built_verified_and_byte_stable() {
    let text = transport_along("Zwei_Pumas_mit_Tisch", FOLLOWED);
    let search = CellSearchPath::new();
    let cancel = AtomicBool::new(false);
    let build = || build_source(&text, None, &search, &options(), &cancel);
    let first = build().unwrap_or_else(|f| panic!("{:?}", f.diagnostics));
    let second = build().unwrap_or_else(|f| panic!("{:?}", f.diagnostics));
    assert_eq!(first.files, second.files);
    assert!(first.path_configs > 2);
    let json = first
        .files
        .iter()
        .find(|f| f.name.ends_with(".json"))
        .expect("a JSON program");
    let input = VerifyInput {
        json: json.contents.clone(),
        source: SampleSource::Json,
        task: None,
    };
    let report = verify_input(&input, &search, false).unwrap_or_else(|e| panic!("{e:?}"));
    assert_eq!(report.samples, first.program.trajectory.samples.len());
}

#[test]
fn plan_reports_a_followed_motion_as_solved_without_search() {
    let text = transport_along("Zwei_Pumas_mit_Tisch", FOLLOWED);
    let out = plan_source(
        &text,
        None,
        &CellSearchPath::new(),
        &PlanOptions::default(),
        &AtomicBool::new(false),
    );
    let PlanOutcome::Planned(report) = &out else {
        panic!("{out:?}");
    };
    assert_eq!((report.nodes, report.intermediate_goal_spaces), (0, 0));
    assert!(report.validity_checks > 0 && report.path_configs > 2);
    assert_eq!(report.kinematic_states.len(), 1);
}

#[test]
fn a_motion_that_needs_a_switch_of_kinematic_state_is_cp5010_at_its_support_pose() {
    let text = transport_along("Zwei_Pumas", NEEDS_SWITCH);
    let failure = build_source(
        &text,
        None,
        &CellSearchPath::new(),
        &options(),
        &AtomicBool::new(false),
    )
    .map(|_| ())
    .unwrap_err();
    let d = &failure.diagnostics[0];
    assert_eq!(d.code.code, "CP5010", "{d:?}");
    assert_eq!(&text[d.span.start..d.span.end], NEEDS_SWITCH[1]);
    assert!(d.message.contains("t = 0."), "{}", d.message);
    assert!(
        d.notes
            .iter()
            .any(|n| n.contains("switch of kinematic state")),
        "{d:?}"
    );
    assert!(!d.help.is_empty());
}
