//! The consistency facts a task proves on its own: domains of magnitudes
//! (CP3015, CP3016), poses against the constraints at their time (CP3001,
//! CP3002, CP3014, CP3017, CP3018) and one transform defined twice (CP3019,
//! CP3020) — each where it must fire and where it must not.

mod common;

/// A task with the two grips FIXED and the given `Transport` description;
/// `graph_extra` adds edges, `tail` sections after RELATIONS.
fn task(transport: &str, graph_extra: &str, tail: &str) -> String {
    format!(
        "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  EFFECTOR Puma_1, Puma_2\n  OBJECT   Glasplatte\n  FRAME    Welt\n  Greifpunkt_1 : Puma_1 -> Glasplatte\n  Greifpunkt_2 : Puma_2 -> Glasplatte\n  Transport    : Glasplatte -> Welt\n{graph_extra}RELATIONS:\n  Greifpunkt_1 : FIXED : (-200, 0, 100, 0, 0, 0)\n  Greifpunkt_2 : FIXED : (200, 0, 100, 0, 0, 0)\n  Transport :\n{transport}{tail}"
    )
}

/// The codes of the errors and warnings.
fn codes(text: &str) -> Vec<&'static str> {
    let (_, syn, sema) = common::check(text);
    assert!(syn.is_empty(), "{syn:?}");
    sema.iter()
        .filter(|d| d.severity != coplan_diagnostics::Severity::Info)
        .map(|d| d.code.code)
        .collect()
}

const START: &str = "    START : (100, -450, 100, 0, 0, 0) AND\n";
const START_GOAL: &str =
    "    START : (100, -450, 100, 0, 0, 0) AND\n    GOAL : (400, 800, 100, 0, 0, 0) AND\n";

fn transport(constraint: &str) -> Vec<&'static str> {
    codes(&task(&format!("{START_GOAL}    {constraint}\n"), "", ""))
}

#[test]
fn magnitudes_outside_their_domain_are_reported_once() {
    for c in [
        "DURATION < 0 s",
        "DURATION <= 0 s",
        "DURATION = -3 s",
        "SPEED < 0 cm/s",
        "ACCELERATION < 0 mm/s^2",
        "DIST(Glasplatte.ORIGIN, Welt.ORIGIN) = -3",
        "ANGLE(Glasplatte.Z_AXIS, Welt.Z_AXIS) > 180",
        "ANGLE(Glasplatte.Z_AXIS, Welt.XY_PLANE) IN [91, 100]",
    ] {
        assert_eq!(transport(c), ["CP3015"], "{c}");
    }
}

#[test]
fn signed_components_and_domain_edges_are_not_reported() {
    for c in [
        "SPEED(TX) < 0 mm/s",
        "ACCELERATION(TZ) = -5 mm/s^2",
        "ACCELERATION = 0 mm/s^2",
        "DURATION > 0 s",
        "DIST(Glasplatte.ORIGIN, Welt.ORIGIN) <= 0",
        "ANGLE(Glasplatte.Z_AXIS, Welt.Z_AXIS) = 180",
        "ANGLE(Glasplatte.Z_AXIS, Welt.XY_PLANE) <= 90",
    ] {
        assert_eq!(transport(c), Vec::<&str>::new(), "{c}");
    }
}

#[test]
fn bounds_empty_by_themselves_stay_an_empty_range() {
    let c =
        "DIST(Glasplatte.ORIGIN, Welt.ORIGIN) > 30 AND DIST(Glasplatte.ORIGIN, Welt.ORIGIN) < 20";
    assert_eq!(transport(c), ["CP3004"]);
}

#[test]
fn speed_zero_needs_a_moving_origin() {
    assert_eq!(transport("SPEED = 0 mm/s"), ["CP3016"]);
    assert_eq!(transport("SPEED <= 0 mm/s"), ["CP3016"]);
    // A turn on the spot keeps the origin where it is.
    let turn = "    START : (100, -450, 100, 0, 0, 0) AND\n    GOAL : (100, -450, 100, 0, 0, 90) AND\n    SPEED = 0 mm/s\n";
    assert_eq!(codes(&task(turn, "", "")), Vec::<&str>::new());
    // A function of t moves the origin too; a constant one does not.
    let rising = |f: &str| {
        codes(&task(
            &format!("{START}    TZ = {f} AND\n    SPEED = 0 mm/s\n"),
            "",
            "",
        ))
    };
    assert_eq!(rising("100 + 100 * t"), ["CP3016"]);
    assert_eq!(rising("100 + 0 * t"), Vec::<&str>::new());
}

#[test]
fn a_function_of_t_is_evaluated_at_the_pose_time() {
    // At t = 0 the bound is 100 mm (START meets it), at t = 1 it is 200 mm.
    let ok = format!("{START}    TZ >= 100 + 100 * t\n");
    assert_eq!(codes(&task(&ok, "", "")), Vec::<&str>::new());
    let goal = format!("{START}    GOAL : (400, 800, 150, 0, 0, 0) AND\n    TZ >= 100 + 100 * t\n");
    assert_eq!(codes(&task(&goal, "", "")), ["CP3002"]);
}

#[test]
fn support_poses_are_checked_at_i_over_n_minus_1() {
    let path = |mid: &str| {
        format!(
            "    TZ = 200 * t AND\n    LINEAR_INTERPOLATED (0, 0, 0, 0, 0, 0), ({mid}), (0, 0, 200, 0, 0, 0) END_INTERPOLATED\n"
        )
    };
    assert_eq!(
        codes(&task(&path("0, 0, 100, 0, 0, 0"), "", "")),
        Vec::<&str>::new()
    );
    assert_eq!(
        codes(&task(&path("0, 0, 120, 0, 0, 0"), "", "")),
        ["CP3017"]
    );
}

#[test]
fn values_within_the_tolerance_agree() {
    // 0.001 mm off: inside the 0.01 mm tolerance.
    let c = format!("{START}    TZ >= 100.001\n");
    assert_eq!(codes(&task(&c, "", "")), Vec::<&str>::new());
    let tail = "GLOBAL_CONSTRAINT:\n  Transport.TZ(t) >= 100.001\n";
    let t = task("    START : (100, -450, 100, 0, 0, 0)\n", "", tail);
    assert_eq!(codes(&t), Vec::<&str>::new());
}

#[test]
fn or_and_not_are_not_reasoned_about() {
    for c in [
        "(TZ >= 200) OR (TX = 0)",
        "NOT (TZ < 200)",
        "(DURATION < 0 s) OR (DURATION > 10 s)",
    ] {
        assert_eq!(transport(c), Vec::<&str>::new(), "{c}");
    }
    let tail = "GLOBAL_CONSTRAINT:\n  (Transport.TZ(t) >= 200) OR (Transport.TX(t) = 0)\n";
    let t = task("    START : (100, -450, 100, 0, 0, 0)\n", "", tail);
    assert_eq!(codes(&t), Vec::<&str>::new());
}

#[test]
fn the_global_constraint_is_evaluated_at_every_pose_time() {
    let start = "    START : (100, -450, 100, 0, 0, 0) AND\n    GOAL : (400, 800, 300, 0, 0, 0)\n";
    let global = |c: &str| codes(&task(start, "", &format!("GLOBAL_CONSTRAINT:\n  {c}\n")));
    assert_eq!(global("Transport.TZ(t) >= 200"), ["CP3018"]);
    assert_eq!(
        global("Transport.TZ(t) >= 100 + 200 * t"),
        Vec::<&str>::new()
    );
    assert_eq!(global("Transport.TZ(t) <= 100 + 100 * t"), ["CP3018"]);
    // Puma_1 is placed in the world through START and the FIXED grip: TZ = 200 mm at t = 0.
    assert_eq!(global("Puma_1.TZ(t) = 200 + 200 * t"), Vec::<&str>::new());
    assert_eq!(global("Puma_1.TZ(t) >= 250"), ["CP3018"]);
    // Rotations of a composed pose are not compared.
    assert_eq!(global("Puma_1.RZ(t) = 45"), Vec::<&str>::new());
}

fn parallel(transport: &str, ablage: &str, edge: &str) -> Vec<&'static str> {
    let t = task(
        transport,
        &format!("  Ablage       : {edge}\n"),
        &format!("  Ablage :\n{ablage}"),
    );
    codes(&t)
}

#[test]
fn parallel_relations_that_agree_keep_only_the_warning() {
    let t = "    START : (100, -450, 100, 0, 0, 0)\n";
    let same = "    START : (100, -450, 100.001, 0, 0, 0)\n";
    assert_eq!(parallel(t, same, "Glasplatte -> Welt"), ["CP1102"]);
    let inverse = "    START : (-100, 450, -100, 0, 0, 0)\n";
    assert_eq!(parallel(t, inverse, "Welt -> Glasplatte"), ["CP1102"]);
    let off = "    START : (100, -450, 100.1, 0, 0, 0)\n";
    let mut c = parallel(t, off, "Glasplatte -> Welt");
    c.sort();
    assert_eq!(c, ["CP1102", "CP3019"]);
}

#[test]
fn constant_cycles_are_reported_once_and_fixed_ones_by_cp3010() {
    // Six constant values hold at t = 0 and t = 1: one report.
    let values = "    TX = 0 AND TY = 0 AND TZ = 0 AND RX = 0 AND RY = 0 AND RZ = 0\n";
    let mut c = parallel(
        "    FIXED : (100, -450, 100, 0, 0, 0)\n",
        values,
        "Glasplatte -> Welt",
    );
    c.sort();
    assert_eq!(c, ["CP1102", "CP3019"]);
    // Two FIXED transforms are CP3010's.
    let mut c = parallel(
        "    FIXED : (100, -450, 100, 0, 0, 0)\n",
        "    FIXED : (0, 0, 0, 0, 0, 0)\n",
        "Glasplatte -> Welt",
    );
    c.sort();
    assert_eq!(c, ["CP1102", "CP3010"]);
}

#[test]
fn a_cycle_through_a_frame_closes_at_start_and_goal() {
    let graph = "  FRAME    Ablagepunkt\n  Ablageort : Ablagepunkt -> Welt\n  Lage      : Glasplatte -> Ablagepunkt\n";
    let rest = |goal_z: &str| {
        format!(
            "  Ablageort : FIXED : (500, 0, 0, 0, 0, 90)\n  Lage :\n    START : (-450, 400, 100, 0, 0, -90) AND\n    GOAL : (800, 100, {goal_z}, 0, 0, -90)\n"
        )
    };
    let transport =
        "    START : (100, -450, 100, 0, 0, 0) AND\n    GOAL : (400, 800, 100, 0, 0, 0)\n";
    assert_eq!(
        codes(&task(transport, graph, &rest("100"))),
        Vec::<&str>::new()
    );
    assert_eq!(codes(&task(transport, graph, &rest("90"))), ["CP3019"]);
}

#[test]
fn an_interpolation_ends_at_its_goal() {
    let ok = "    GOAL : (400, 800, 100, 0, 0, 0) AND\n    LINEAR_INTERPOLATED (100, -450, 100, 0, 0, 0), (400, 800, 100, 0, 0, 0) END_INTERPOLATED\n";
    assert_eq!(codes(&task(ok, "", "")), Vec::<&str>::new());
    let off = ok.replace(
        "(400, 800, 100, 0, 0, 0) END",
        "(400, 800, 110, 0, 0, 0) END",
    );
    assert_eq!(codes(&task(&off, "", "")), ["CP3020"]);
}

#[test]
fn a_relation_placed_by_a_chain_meets_its_constraints() {
    let t = "    START : (100, -450, 100, 0, 0, 0)\n";
    let edge = "Glasplatte -> Welt";
    let mut c = parallel(t, "    TZ >= 500\n", edge);
    c.sort();
    assert_eq!(c, ["CP1102", "CP3021"]);
    assert_eq!(parallel(t, "    TZ >= 50 + 50 * t\n", edge), ["CP1102"]);
    // The rotations of a composed transform are not compared.
    assert_eq!(parallel(t, "    RZ = 45\n", edge), ["CP1102"]);
    // A constant chain is reported once, not again at t = 1.
    let fixed = "    FIXED : (100, -450, 100, 0, 0, 0)\n";
    let mut c = parallel(fixed, "    TZ >= 500\n", edge);
    c.sort();
    assert_eq!(c, ["CP1102", "CP3021"]);
}
