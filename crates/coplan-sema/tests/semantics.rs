//! Focused tests of the semantic rules (units, SI values, fixed cycles, IR shape).

mod common;

use coplan_sema::ir::{At, Dof, ExprKind, FrameRole, Plannability};

fn task(relations: &str, graph_extra: &str) -> String {
    format!(
        "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  EFFECTOR Puma_1, Puma_2\n  OBJECT   Glasplatte\n  FRAME    Welt{graph_extra}\n  Greifpunkt_1 : Puma_1 -> Glasplatte\n  Greifpunkt_2 : Puma_2 -> Glasplatte\n  Transport    : Glasplatte -> Welt\nRELATIONS:\n  Greifpunkt_1 : FIXED : (-200, 0, 100, 0, 0, 0)\n  Greifpunkt_2 : FIXED : (200, 0, 100, 0, 0, 0)\n{relations}"
    )
}

fn codes(d: &[coplan_diagnostics::Diagnostic]) -> Vec<&'static str> {
    d.iter()
        .filter(|d| d.severity != coplan_diagnostics::Severity::Info)
        .map(|d| d.code.code)
        .collect()
}

#[test]
fn poses_are_si_with_paul_rpy() {
    let text = task(
        "  Transport : START : (100, -450, 100, 0, 0, 90) AND GOAL : (400, 800, 100, 0, 0, 0)\n",
        "",
    );
    let (ir, syn, sema) = common::check(&text);
    assert!(syn.is_empty() && codes(&sema).is_empty(), "{sema:?}");
    let t = ir.relations[2].constraints.start.as_ref().unwrap();
    let iso = t.target_from_source.unwrap();
    assert!((iso.translation.vector.x - 0.1).abs() < 1e-12);
    // Rot(z, 90°): the relation's X axis is the reference's Y axis.
    let x = iso.rotation * nalgebra::Vector3::x();
    assert!((x.y - 1.0).abs() < 1e-12);
    let Plannability::Plannable(spec) = &ir.plannability else {
        panic!()
    };
    assert!((spec.world_from_object_start.translation.vector.y + 0.45).abs() < 1e-12);
    assert!(spec.world_from_object_goal.is_some());
}

#[test]
fn a_unit_after_the_right_side_applies_to_the_whole_side() {
    let text = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  EFFECTOR Puma_1\n  OBJECT Werkstück\n  A : Puma_1 -> Werkstück\nRELATIONS:\n  A : SQRT(TX(t) * TX(t) + TY(t) * TY(t)) < 20 * (1 - t) cm AND RX(t) = 180 AND TZ(t) = 5 cm\n";
    let (ir, _, sema) = common::check(text);
    assert!(codes(&sema).is_empty(), "{sema:?}");
    let c = &ir.relations[0].constraints;
    let bound = c.ranges[0].upper.as_ref().unwrap();
    assert!((bound.value.eval(Some(0.0)).unwrap() - 0.2).abs() < 1e-12);
    assert!((bound.value.eval(Some(0.5)).unwrap() - 0.1).abs() < 1e-12);
    let rx = c.values.iter().find(|v| v.dof == Dof::Rx).unwrap();
    assert!((rx.value_si - std::f64::consts::PI).abs() < 1e-12);
    let tz = c.values.iter().find(|v| v.dof == Dof::Tz).unwrap();
    assert!((tz.value_si - 0.05).abs() < 1e-12 && tz.at == At::Always);
}

#[test]
fn functions_of_t_and_variables() {
    let text = std::fs::read_to_string(common::tasks_dir().join("lackieren.coplan")).unwrap();
    let (ir, _, _) = common::check(&text);
    let c = &ir.relations[0].constraints;
    assert_eq!(c.functions.len(), 3);
    assert!(c.functions.iter().filter(|f| f.depends_on_t).count() == 2);
    assert!(ir.relations[0].is_fully_determined());
    let names: Vec<&str> = ir.real_variables.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["breite", "hoehe", "anzahl_schwingungen", "abstand"]);
}

#[test]
fn speeds_forces_and_real_time_are_sorted_into_the_ir() {
    let text = std::fs::read_to_string(common::tasks_dir().join("bolzen_montage.coplan")).unwrap();
    let (ir, _, _) = common::check(&text);
    let e = ir.relation_id("Einsetzen").unwrap();
    let c = &ir.relations[e].constraints;
    assert_eq!(c.set_points.len(), 4);
    assert_eq!(c.real_time.len(), 2);
    assert!(c.start.is_some());
    assert_eq!(ir.single_terminations[0].name, "STEHT_AN");
    assert_eq!(ir.overall_terminations[0].result, "BOLZEN_EINGESETZT");
    let v = &ir.real_variables[0];
    assert_eq!(v.name, "v");
    assert_eq!(
        coplan_sema::types::describe_dim(v.dimension.unwrap()),
        "speed"
    );
}

#[test]
fn implicit_ok_termination() {
    let text = task("  Transport : START : (0, 0, 0, 0, 0, 0)\n", "");
    let (ir, _, _) = common::check(&text);
    assert_eq!(ir.overall_terminations.len(), 1);
    assert_eq!(ir.overall_terminations[0].result, "OK");
}

#[test]
fn a_closed_fixed_cycle_is_accepted() {
    // Werkzeug in Glasplatte (0, 0, 10); Glasplatte in Puma_1 is the inverse of
    // Greifpunkt_1 = (-200, 0, 100): Werkzeug in Puma_1 = (200, 0, -90).
    let text = task(
        "  Transport : START : (0, 0, 0, 0, 0, 0) AND GOAL : (0, 100, 0, 0, 0, 0)\n  Werkzeug_Platte : FIXED : (0, 0, 10, 0, 0, 0)\n  Werkzeug_Hand : FIXED : (200, 0, -90, 0, 0, 0)\n",
        "\n  FRAME Werkzeug\n  Werkzeug_Platte : Werkzeug -> Glasplatte\n  Werkzeug_Hand : Werkzeug -> Puma_1",
    );
    let (_, syn, sema) = common::check(&text);
    assert!(syn.is_empty(), "{syn:?}");
    assert!(codes(&sema).is_empty(), "{sema:?}");
}

#[test]
fn a_rotated_closed_fixed_cycle_is_accepted() {
    // Werkzeug in Glasplatte rotated 90° about Z; the second path composes the same.
    let text = task(
        "  Transport : START : (0, 0, 0, 0, 0, 0) AND GOAL : (0, 100, 0, 0, 0, 0)\n  Werkzeug_Platte : FIXED : (10, 20, 30, 0, 0, 90)\n  Werkzeug_Hand : FIXED : (210, 20, -70, 0, 0, 90)\n",
        "\n  FRAME Werkzeug\n  Werkzeug_Platte : Werkzeug -> Glasplatte\n  Werkzeug_Hand : Werkzeug -> Puma_1",
    );
    let (_, _, sema) = common::check(&text);
    assert!(codes(&sema).is_empty(), "{sema:?}");
}

#[test]
fn named_frames_are_resolved_from_the_catalogue() {
    let text = std::fs::read_to_string(common::tasks_dir().join("stab_tischkante.coplan")).unwrap();
    let (ir, _, _) = common::check(&text);
    let f = &ir.frames[ir.frame_id("Tischkante").unwrap()];
    assert!(
        matches!(&f.role, FrameRole::NamedFrame { object: Some(o), world_from_frame: Some(_), .. } if o == "Tisch")
    );
}

#[test]
fn without_environment_named_frames_are_accepted() {
    let text =
        std::fs::read_to_string(common::tasks_dir().join("kamera_ausrichten.coplan")).unwrap();
    let parse = coplan_syntax::parse(&text);
    let (ir, d) = coplan_sema::analyze(&parse.ast, None);
    assert!(codes(&d).is_empty(), "{d:?}");
    let f = &ir.frames[ir.frame_id("Blickpunkt").unwrap()];
    assert!(matches!(f.role, FrameRole::NamedFrame { object: None, .. }));
}

#[test]
fn trig_arguments_without_unit_are_radians() {
    let text = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  EFFECTOR Puma_1\n  OBJECT Werkstück\n  A : Puma_1 -> Werkstück\nRELATIONS:\n  A : TY(t) = 10 * SIN(PI / 2 * t) AND TX(t) = 10 * COS(RZ(t))\n";
    let (ir, _, sema) = common::check(text);
    assert!(codes(&sema).is_empty(), "{sema:?}");
    let f = &ir.relations[0].constraints.functions[0];
    assert!((f.value.eval(Some(1.0)).unwrap() - 0.01).abs() < 1e-12);
    assert!(matches!(f.value.kind, ExprKind::Binary { .. }));
}
