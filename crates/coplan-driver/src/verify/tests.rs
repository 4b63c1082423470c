use std::sync::OnceLock;
use std::sync::atomic::AtomicBool;

use coplan_codegen as cg;

use coplan_world::{CellSearchPath, Pose};
use nalgebra::Translation3;

use super::grasp_path::nearest_on_path;
use super::*;
use crate::build::{BuildOptions, build_source};

/// STANGE_TISCH built at a low rate (once for all tests): the program and its JSON.
fn stange_tisch() -> &'static (cg::ControllerProgram, String) {
    static BUILT: OnceLock<(cg::ControllerProgram, String)> = OnceLock::new();
    BUILT.get_or_init(|| {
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
        let json = built
            .files
            .iter()
            .find(|f| f.name.ends_with(".json"))
            .unwrap()
            .contents
            .clone();
        (built.program, json)
    })
}

/// STANGE_TISCH built at a low rate, verified, then corrupted sample by sample.
#[test]
fn built_program_verifies_and_corruptions_are_named() {
    let (program, json) = stange_tisch();
    // The JSON reads back to the program (numbers to the last digit or so).
    let back = read_program_json(json).unwrap();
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

/// STANGE_TISCH's samples as the nominal part of a sensor-guided program: a
/// followed phase, then a guarded one until a monitor, a pressing force in a
/// task frame on Puma_1's tool.
fn guarded_stange_tisch() -> cg::ControllerProgram {
    let mut p = stange_tisch().0.clone();
    let n = p.trajectory.samples.len();
    p.compliance = vec![cg::Compliance {
        relation: "Greifpunkt_1".into(),
        task_frame: "Puma_1".into(),
        set_points: vec![cg::SetPoint {
            dof: cg::Dof::Tx,
            op: cg::CompareOp::Eq,
            value: -50.0,
        }],
        track: vec![cg::Dof::Rz],
        mount: Some(cg::TaskFrameMount {
            robot: "Puma_1".into(),
            tcp_from_task_frame: cg::Pose::default(),
        }),
    }];
    p.monitors = vec![cg::Monitor {
        name: "Aufgesetzt".into(),
        relation: "Transport".into(),
        condition: "FORCE(TZ) > 5 N".into(),
    }];
    p.conditions = vec![cg::OverallCondition {
        name: "FERTIG".into(),
        expression: "Aufgesetzt".into(),
    }];
    p.phases = vec![
        cg::Phase {
            name: "Tragen".into(),
            relation: "Transport".into(),
            kind: cg::PhaseKind::Determined,
            first_sample: 0,
            last_sample: n / 2,
        },
        cg::Phase {
            name: "Absetzen".into(),
            relation: "Transport".into(),
            kind: cg::PhaseKind::Guarded(cg::GuardedMove {
                advanced: vec![cg::Advance {
                    dof: cg::Dof::Tz,
                    speed: -0.01,
                    guard: 0.05,
                }],
                until: vec!["Aufgesetzt".into()],
            }),
            first_sample: n / 2 + 1,
            last_sample: n - 1,
        },
    ];
    p
}

/// A sensor-guided program verifies from each of its files: the nominal
/// samples are checked as always, and the report lists what only the
/// controller decides (set-point, tracked DOF, monitor, guarded end); a CSV
/// whose phase column or a RAIL program whose phase is not the JSON's is
/// refused.
#[test]
fn run_time_conditions_are_listed_not_checked() {
    let p = guarded_stange_tisch();
    let json = cg::emit_json(&p).unwrap();
    let csv = cg::emit_csv(&p, &cg::CsvOptions::default()).unwrap();
    let rail = cg::emit_rail(&p).unwrap();
    let search = CellSearchPath::new();
    let verify = |source: SampleSource| {
        let input = VerifyInput {
            json: json.clone(),
            source,
            task: None,
        };
        verify_input(&input, &search, false)
    };
    for source in [
        SampleSource::Json,
        SampleSource::Csv(csv.clone()),
        SampleSource::Rail(rail.clone()),
    ] {
        let report = verify(source.clone()).unwrap_or_else(|e| panic!("{source:?}: {e}"));
        assert_eq!(report.violation, None);
        let kinds: Vec<RunTimeKind> = report.run_time.iter().map(|c| c.kind).collect();
        assert_eq!(
            kinds,
            [
                RunTimeKind::SetPoint,
                RunTimeKind::Track,
                RunTimeKind::Monitor,
                RunTimeKind::GuardedEnd
            ]
        );
        let lines: Vec<String> = report.run_time.iter().map(ToString::to_string).collect();
        assert_eq!(
            lines,
            [
                "set-point on `Greifpunkt_1`: FORCE(TX) = -50 N in frame `Puma_1`",
                "tracked on `Greifpunkt_1`: TRACK(RZ) in frame `Puma_1`",
                "monitor on `Transport`: `Aufgesetzt`: FORCE(TZ) > 5 N",
                "guarded end on `Transport`: phase `Absetzen` advances TZ at -0.01 m/s for at most 0.05 m; it ends when Aufgesetzt holds, at the latest at the guard",
            ]
        );
    }
    // A program without them lists none.
    let plain = VerifyInput {
        json: stange_tisch().1.clone(),
        source: SampleSource::Json,
        task: None,
    };
    assert!(
        verify_input(&plain, &search, false)
            .unwrap()
            .run_time
            .is_empty()
    );

    let n = p.trajectory.samples.len();
    let row = n / 2 + 2; // the first row of the guarded phase is line n / 2 + 3
    let mut lines: Vec<String> = csv.lines().map(str::to_string).collect();
    assert!(lines[row].ends_with(",1,1"), "{}", lines[row]);
    let cut = lines[row].len() - 4;
    lines[row].replace_range(cut.., ",0,0");
    let broken = lines.join("\n") + "\n";
    let e = verify(SampleSource::Csv(broken)).unwrap_err();
    assert!(
        matches!(e, VerifyError::Csv { line, .. } if line == row + 1),
        "{e}"
    );
    let header_only = csv.replacen(",phase,guard", "", 1);
    assert!(verify(SampleSource::Csv(header_only)).is_err());

    let broken = rail.replacen("UNTIL Aufgesetzt\n", "", 1);
    let e = verify(SampleSource::Rail(broken)).unwrap_err();
    assert!(e.to_string().contains("PHASE `Absetzen`"), "{e}");
    let broken = rail.replacen(
        "FORCE(TX) = -50.000000000 N",
        "FORCE(TX) = -5.000000000 N",
        1,
    );
    let e = verify(SampleSource::Rail(broken)).unwrap_err();
    assert!(e.to_string().contains("COMPLIANCE"), "{e}");
}
