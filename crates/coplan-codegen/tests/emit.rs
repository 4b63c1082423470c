//! Emitter tests: RAIL round trip, determinism, golden snapshots of the three
//! formats for two programs, SVG structure, CSV units, validation errors.

mod common;

use coplan_codegen::rail::parse;
use coplan_codegen::*;

fn programs() -> Vec<ControllerProgram> {
    vec![
        common::transport(),
        common::bolzen_einsetzen(),
        common::bolzen_guarded(),
    ]
}

#[test]
fn rail_parses_back_to_the_same_samples() {
    for p in programs() {
        let text = emit_rail(&p).unwrap();
        let parsed = parse(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(parsed.task, p.task);
        assert_eq!(parsed.rate_hz, p.trajectory.rate_hz);
        assert_eq!(parsed.robots.len(), p.robots.len());
        assert_eq!(parsed.moves.paths, vec!["p1".to_string(), "p2".to_string()]);
        assert_eq!(
            parsed.moves.until.last().unwrap(),
            &("T = 1".to_string(), "OK".to_string())
        );
        for (i, (robot, path)) in p.robots.iter().zip(&parsed.paths).enumerate() {
            assert_eq!(path.group, i + 1);
            assert_eq!(parsed.robots[i].name, robot.name);
            assert_eq!(parsed.robots[i].kinematic_state, robot.kinematic_state);
            assert_eq!(
                parsed.robots[i].joints,
                robot
                    .joints
                    .iter()
                    .map(|j| j.name.clone())
                    .collect::<Vec<_>>()
            );
            assert_eq!(path.points.len(), p.trajectory.samples.len());
            for (point, sample) in path.points.iter().zip(&p.trajectory.samples) {
                assert!((point.time_s - sample.time_s).abs() <= 5e-10);
                for (a, b) in point.positions_rad.iter().zip(&sample.positions_rad[i]) {
                    assert!((a - b).abs() <= 5e-10, "{a} vs {b}");
                }
            }
        }
        assert_eq!(parsed.result.condition, p.result.condition);
        assert_eq!(parsed.result.transforms.len(), p.result.relations.len());
        assert_eq!(parsed.conditions.len(), p.conditions.len());
        assert_eq!(parsed.monitors.len(), p.monitors.len());
        assert_eq!(parsed.compliance.len(), p.compliance.len());
        for (c, pc) in parsed.compliance.iter().zip(&p.compliance) {
            assert_eq!(c.track, pc.track);
            assert_eq!(c.set_points.len(), pc.set_points.len());
            assert_eq!(c.mount, pc.mount);
        }
        // The phases read back as they were written (the test program's
        // numbers are exact in 9 decimals).
        let phases: Vec<Phase> = parsed
            .moves
            .phases
            .iter()
            .map(|r| r.phase.clone())
            .collect();
        assert_eq!(phases, p.phases);
        for r in &parsed.moves.phases {
            let from = r.phase.first_sample.saturating_sub(1);
            assert_eq!(r.from_s, p.trajectory.samples[from].time_s);
            assert_eq!(r.to_s, p.trajectory.samples[r.phase.last_sample].time_s);
        }
    }
}

#[test]
fn rail_and_csv_agree() {
    for p in programs() {
        let parsed = parse(&emit_rail(&p).unwrap()).unwrap();
        let csv = emit_csv(&p, &CsvOptions::default()).unwrap();
        let phase_columns = if p.phases.is_empty() { 0 } else { 2 };
        let rows: Vec<Vec<f64>> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), parsed.paths[0].points.len());
        for (k, row) in rows.iter().enumerate() {
            let mut expect = vec![parsed.paths[0].points[k].time_s];
            for path in &parsed.paths {
                expect.extend(&path.points[k].positions_rad);
            }
            assert_eq!(row[..row.len() - phase_columns], expect[..]);
        }
    }
}

#[test]
fn same_input_same_bytes() {
    for p in programs() {
        let q = p.clone();
        assert_eq!(emit_rail(&p).unwrap(), emit_rail(&q).unwrap());
        assert_eq!(
            emit_csv(&p, &CsvOptions::default()).unwrap(),
            emit_csv(&q, &CsvOptions::default()).unwrap()
        );
        assert_eq!(emit_json(&p).unwrap(), emit_json(&q).unwrap());
        assert_eq!(emit_svg(&p, 1).unwrap(), emit_svg(&q, 1).unwrap());
    }
}

/// Every line of every format ends with a line end, the last one included.
#[test]
fn every_format_ends_with_a_line_end() {
    for p in programs() {
        let rail = emit_rail(&p).unwrap();
        assert!(
            rail.ends_with("END RES\n"),
            "{:?}",
            &rail[rail.len() - 20..]
        );
        assert!(!rail.ends_with("\n\n"));
        assert!(
            emit_csv(&p, &CsvOptions::default())
                .unwrap()
                .ends_with('\n')
        );
    }
}

#[test]
fn snapshots() {
    for p in programs() {
        let name = p.task.to_lowercase();
        insta::assert_snapshot!(format!("{name}.rail"), emit_rail(&p).unwrap());
        insta::assert_snapshot!(
            format!("{name}.csv"),
            emit_csv(&p, &CsvOptions::default()).unwrap()
        );
        insta::assert_snapshot!(format!("{name}.json"), emit_json(&p).unwrap());
    }
}

#[test]
fn json_replays_the_program() {
    for p in programs() {
        let v: serde_json::Value = serde_json::from_str(&emit_json(&p).unwrap()).unwrap();
        assert_eq!(v["format"], JSON_FORMAT);
        assert_eq!(v["version"], JSON_VERSION);
        let back: ControllerProgram = serde_json::from_value(v["program"].clone()).unwrap();
        assert_eq!(back, p);
    }
}

#[test]
fn csv_in_degrees() {
    let p = common::transport();
    let csv = emit_csv(
        &p,
        &CsvOptions {
            angle_unit: AngleUnit::Degrees,
        },
    )
    .unwrap();
    let header = csv.lines().next().unwrap();
    assert_eq!(
        header,
        "time_s,Puma_1.joint_1,Puma_1.joint_2,Puma_1.joint_3,Puma_2.joint_1,Puma_2.joint_2,Puma_2.joint_3"
    );
    let first: Vec<f64> = csv
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!((first[1] - 0.1f64.to_degrees()).abs() < 1e-9);
    assert_eq!(csv.lines().count(), 1 + p.trajectory.samples.len());
}

#[test]
fn svg_has_polylines_and_limit_lines() {
    let p = common::transport();
    for robot in 0..2 {
        let svg = emit_svg(&p, robot).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let polylines: Vec<_> = doc
            .descendants()
            .filter(|n| n.has_tag_name("polyline"))
            .collect();
        let joints = p.robots[robot].joints.len();
        assert_eq!(polylines.len(), 3 * joints);
        for kind in ["position", "velocity", "acceleration"] {
            let of_kind: Vec<_> = polylines
                .iter()
                .filter(|n| n.attribute("class") == Some(kind))
                .collect();
            assert_eq!(of_kind.len(), joints);
            for n in of_kind {
                let points = n.attribute("points").unwrap().split(' ').count();
                assert_eq!(points, p.trajectory.samples.len());
            }
        }
        let limits: Vec<_> = doc
            .descendants()
            .filter(|n| n.has_tag_name("line") && n.attribute("class") == Some("limit"))
            .collect();
        // Lower and upper position limit, ± velocity and ± acceleration
        // limit per joint.
        assert_eq!(limits.len(), 6 * joints);
        let j1 = &p.robots[robot].joints[0];
        for limit in [j1.velocity_rad_s, -j1.acceleration_rad_s2] {
            assert!(
                limits
                    .iter()
                    .any(|l| l.attribute("data-value") == Some(&format!("{limit:.3}")))
            );
        }
        let titles: Vec<_> = doc
            .descendants()
            .filter(|n| n.is_text())
            .filter_map(|n| n.text())
            .filter(|t| t.starts_with("joint "))
            .collect();
        assert_eq!(
            titles,
            [
                "joint positions (rad)",
                "joint velocities (rad/s)",
                "joint accelerations (rad/s²)"
            ]
        );
    }
    assert!(matches!(
        emit_svg(&p, 2),
        Err(CodegenError::NoSuchRobot { index: 2, count: 2 })
    ));
}

#[test]
fn invalid_programs_are_errors() {
    let mut p = common::transport();
    p.task = "two words".into();
    assert!(matches!(
        emit_rail(&p),
        Err(CodegenError::InvalidName {
            what: "task name",
            ..
        })
    ));
    let mut p = common::transport();
    p.trajectory.samples[2].positions_rad[1].pop();
    assert!(matches!(
        emit_csv(&p, &CsvOptions::default()),
        Err(CodegenError::JointCountMismatch { sample: 2, .. })
    ));
    let mut p = common::transport();
    p.trajectory.samples[1].time_s = 0.0;
    assert!(matches!(
        emit_json(&p),
        Err(CodegenError::TimeNotIncreasing { sample: 1, .. })
    ));
    let mut p = common::transport();
    p.trajectory.samples[3].velocities_rad_s[0][0] = f64::NAN;
    assert!(matches!(
        emit_rail(&p),
        Err(CodegenError::NonFinite {
            sample: Some(3),
            ..
        })
    ));
    let mut p = common::bolzen_einsetzen();
    p.monitors[0].condition = "a\nb".into();
    assert!(matches!(
        emit_rail(&p),
        Err(CodegenError::InvalidText { .. })
    ));
    let mut p = common::transport();
    p.trajectory.samples.clear();
    assert!(matches!(emit_rail(&p), Err(CodegenError::NoSamples)));
    let mut p = common::transport();
    p.robots[0].joints[0].upper_rad = f64::INFINITY;
    assert!(
        emit_svg(&p, 0).is_ok(),
        "continuous joints have no drawn upper limit"
    );
}

#[test]
fn parser_reports_broken_programs() {
    let text = emit_rail(&common::bolzen_einsetzen()).unwrap();
    let cases = [
        (
            "ALONG p2, SIMULTANEOUS",
            "ALONG p3, SIMULTANEOUS",
            "names no path",
        ),
        (
            "AT 0.008000000 S (0.166666667, 0.000000000)",
            "AT 0.008000000 S (0.166666667)",
            "positions for robot",
        ),
        (
            "AT 0.008000000 S (0.166666667, 0.000000000)",
            "AT 0.001000000 S (0.166666667, 0.000000000)",
            "times must increase",
        ),
        ("END RES", "", "unexpected end"),
        (
            "UNTIL Verklemmt REPORT Verklemmt",
            "UNTIL Klemmt REPORT Klemmt",
            "names no condition",
        ),
        (
            "FORCE(TZ) = -10.000000000 N",
            "FORCE(RZ) = -10.000000000 N",
            "does not fit",
        ),
        ("PROGRAM Bolzen_einsetzen", "PROGRAM 1x", "expected a name"),
    ];
    for (from, to, message) in cases {
        let broken = text.replacen(from, to, 1);
        let e = parse(&broken).unwrap_err();
        assert!(e.message.contains(message), "{from} → {to}: {e}");
    }
    assert!(parse("").is_err());
    assert!(parse("PROGRAM x\nRATE NaN HZ").is_err());
}

/// Without phases the CSV has no phase columns and the RAIL no run-time
/// comments; with them, every sample names its phase and whether it is
/// guarded.
#[test]
fn phase_columns_only_with_phases() {
    let plain = emit_csv(&common::bolzen_einsetzen(), &CsvOptions::default()).unwrap();
    assert!(plain.lines().next().unwrap().ends_with("Puma_2.joint_2"));
    let rail = emit_rail(&common::bolzen_einsetzen()).unwrap();
    assert!(!rail.contains("PHASE") && !rail.contains("run time"));

    let p = common::bolzen_guarded();
    let csv = emit_csv(&p, &CsvOptions::default()).unwrap();
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().ends_with(",phase,guard"));
    let tails: Vec<&str> = lines.map(|l| &l[l.len() - 4..]).collect();
    assert_eq!(tails, [",0,0", ",0,0", ",0,0", ",1,1", ",1,1"]);
}

#[test]
fn invalid_phases_are_errors() {
    let mut p = common::bolzen_guarded();
    p.phases[1].first_sample = 4;
    assert!(matches!(
        emit_rail(&p),
        Err(CodegenError::InvalidPhase { ref phase, .. }) if phase == "Einsetzen"
    ));
    let mut p = common::bolzen_guarded();
    p.phases[1].last_sample = 3;
    assert!(matches!(
        emit_csv(&p, &CsvOptions::default()),
        Err(CodegenError::InvalidPhase { .. })
    ));
    let mut p = common::bolzen_guarded();
    if let PhaseKind::Guarded(g) = &mut p.phases[1].kind {
        g.until = vec!["Anschlag".into()];
    }
    assert!(matches!(
        emit_json(&p),
        Err(CodegenError::UnknownName { ref name, .. }) if name == "Anschlag"
    ));
    let mut p = common::bolzen_guarded();
    p.compliance[0].mount.as_mut().unwrap().robot = "Puma_3".into();
    assert!(matches!(
        emit_rail(&p),
        Err(CodegenError::UnknownName { .. })
    ));
}

#[test]
fn parser_reports_broken_phases() {
    let text = emit_rail(&common::bolzen_guarded()).unwrap();
    let cases = [
        ("UNTIL STEHT_AN\n", "UNTIL Anschlag\n", "names no monitor"),
        ("TO 4.008000000 S", "TO 4.000000000 S", "no path point"),
        (
            "FROM 0.008000000 S TO 4.008000000 S",
            "FROM 0.004000000 S TO 4.008000000 S",
            "does not start at the point after",
        ),
        (
            "GUARD 0.012000000 M",
            "GUARD 0.012000000 RAD",
            "does not fit",
        ),
        ("GUARDED FROM", "CAREFUL FROM", "unknown phase kind"),
        ("TCP Puma_1 (", "TCP Puma_1 (1, ", "a pose has 6 numbers"),
    ];
    for (from, to, message) in cases {
        assert!(text.contains(from), "{from}");
        let broken = text.replacen(from, to, 1);
        let e = parse(&broken).unwrap_err();
        assert!(e.message.contains(message), "{from} → {to}: {e}");
    }
}
