use coplan_world::CellSearchPath;

use super::*;

/// The IR of a shipped task with its real variables written in.
fn ir(file: &str, values: &[(&str, &str)]) -> TaskIr {
    let path = format!("{}/../../tasks/{file}", env!("CARGO_MANIFEST_DIR"));
    let mut text = std::fs::read_to_string(&path).unwrap();
    for (from, to) in values {
        text = text.replace(from, to);
    }
    crate::check_source_with(
        &text,
        Some(std::path::Path::new(&path)),
        &CellSearchPath::new(),
        crate::CheckOptions::default(),
    )
    .ir
    .unwrap()
}

fn times(n: usize, duration: f64) -> Vec<f64> {
    (0..n)
        .map(|k| duration * k as f64 / (n - 1) as f64)
        .collect()
}

/// Bolzen_Einsetzen's `SPEED(TZ) = 3 mm/s` until `STEHT_AN` is one guarded
/// phase over all samples, its guard how far 3 mm/s go in the motion's time;
/// the bolt's frame sits 40 mm along Puma_1's tool axis.
#[test]
fn bolzen_einsetzen_is_a_guarded_move_until_its_monitor() {
    let ir = ir(
        "bolzen_einsetzen.coplan",
        &[("= v mm/s", "= 3 mm/s"), ("> F N", "> 10 N")],
    );
    let phases = phases(&ir, &times(11, 5.0), Motion::Followed);
    assert_eq!(phases.len(), 1);
    let p = &phases[0];
    assert_eq!(
        (p.name.as_str(), p.relation.as_str()),
        ("Einsetzen", "Einsetzen")
    );
    assert_eq!((p.first_sample, p.last_sample), (0, 10));
    let g = p.guarded().unwrap();
    assert_eq!(g.until, ["STEHT_AN"]);
    assert_eq!(g.advanced.len(), 1);
    let a = g.advanced[0];
    assert_eq!(a.dof, cg::Dof::Tz);
    assert!(
        (a.speed - 0.003).abs() < 1e-15 && (a.guard - 0.015).abs() < 1e-15,
        "{a:?}"
    );
    // Planned or followed, a guarded relation makes the phase.
    assert_eq!(super::phases(&ir, &times(11, 5.0), Motion::Planned), phases);

    let bolzen = ir.frames.iter().position(|f| f.name == "Bolzen").unwrap();
    let robots = ["Puma_1".to_string(), "Puma_2".to_string()];
    let m = task_frame_mount(&ir, bolzen, &robots).unwrap();
    assert_eq!(m.robot, "Puma_1");
    let t = m.tcp_from_task_frame;
    assert!((t.translation_m[2] - 0.04).abs() < 1e-12, "{t:?}");
    assert!(t.translation_m[..2].iter().all(|x| x.abs() < 1e-12));
    assert!(task_frame_mount(&ir, bolzen, &robots[1..]).is_none());
}

/// `SPEED(dof) = 0` holds a DOF and a DOF given by a value is no advance:
/// Stab_Tischkante advances TY only, with no monitor; Entgraten (FORCE and
/// TRACK, no speed) is followed, named after its time-dependent path, and its
/// task frame is Puma_1's tool itself.
#[test]
fn held_dofs_are_no_advance_and_followed_tasks_are_determined() {
    let ir_stab = ir("stab_tischkante.coplan", &[("= v cm/s", "= 1 cm/s")]);
    let p = phases(&ir_stab, &times(3, 2.0), Motion::Followed);
    let g = p[0].guarded().unwrap();
    assert_eq!(p[0].relation, "Entlangziehen");
    assert!(g.until.is_empty());
    assert_eq!(
        g.advanced.iter().map(|a| a.dof).collect::<Vec<_>>(),
        [cg::Dof::Ty]
    );
    assert!((g.advanced[0].guard - 0.02).abs() < 1e-15);

    let ir = ir("entgraten.coplan", &[]);
    let p = phases(&ir, &times(3, 2.0), Motion::Followed);
    assert_eq!(p.len(), 1);
    assert_eq!(p[0].kind, cg::PhaseKind::Determined);
    assert_eq!(p[0].relation, "Entgratbahn");
    assert!(phases(&ir, &times(3, 2.0), Motion::Planned).is_empty());
    assert!(phases(&ir, &[], Motion::Followed).is_empty());
    let task_frame = ir
        .frames
        .iter()
        .position(|f| f.name == "Taskframe")
        .unwrap();
    let m = task_frame_mount(&ir, task_frame, &["Puma_1".to_string()]).unwrap();
    assert_eq!(m.tcp_from_task_frame, cg::Pose::default());
}

/// Passung_Suchen's task frame sits at the bolt's tip, 100 mm beyond the
/// grip: two fixed relations away from Puma_1's tool.
#[test]
fn a_task_frame_two_fixed_relations_from_the_tool() {
    let ir = ir("passung_suchen.coplan", &[]);
    let task_frame = ir
        .frames
        .iter()
        .position(|f| f.name == "Taskframe")
        .unwrap();
    let robots = ["Puma_1".to_string(), "Puma_2".to_string()];
    let m = task_frame_mount(&ir, task_frame, &robots).unwrap();
    assert_eq!(m.robot, "Puma_1");
    assert!(
        (m.tcp_from_task_frame.translation_m[2] + 0.2).abs() < 1e-12,
        "{m:?}"
    );
}
