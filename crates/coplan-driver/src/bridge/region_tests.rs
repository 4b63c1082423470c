//! The shipped region tasks' constraints compiled over their planned
//! relation: Anfahren (`Puma_1 -> Werkstück`, a cone closing at t = 1) and
//! Kamera_Ausrichten (`Kamera -> Blickpunkt`, distances, angles and bands).

use std::f64::consts::PI;
use std::sync::Arc;

use coplan_plan::{Config, Dof, StateSpace};
use coplan_world::CellSearchPath;

use super::super::{geometry::Frames, load_cell, ranges};
use super::*;

/// The task's IR, its cell's frames around `relation`, and its margins.
fn compiled(file: &str, relation: &str) -> (TaskIr, Arc<Frames>, Vec<MarginConstraint>) {
    let path = format!("{}/../../tasks/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).unwrap();
    let analysis = crate::check_source(&text);
    let ir = analysis.ir.expect("the task checks");
    let cell = load_cell("Zwei_Pumas", None, &CellSearchPath::new()).unwrap();
    let id = ir.relation_id(relation).unwrap();
    let frames = Arc::new(Frames::new(&ir, &cell, id).unwrap_or_else(|| {
        panic!(
            "not static: {:?}",
            ir.frames.iter().map(|f| &f.role).collect::<Vec<_>>()
        )
    }));
    let mut out = Vec::new();
    for r in &ir.relations[id].constraints.ranges {
        if ranges::range_constraint(&ir, r, id).is_err() {
            out.extend(margins(&ir, &frames, r).unwrap_or_else(|e| panic!("{e:?}")));
        }
    }
    (ir, frames, out)
}

fn all_hold(ms: &[MarginConstraint], q: &Config) -> bool {
    ms.iter().all(|m| m.holds(q))
}

#[test]
fn anfahren_is_a_cone_that_closes_at_the_end() {
    let (ir, frames, ms) = compiled("anfahren.coplan", "Anfahren");
    assert_eq!(ms.len(), 1);
    assert!(ms[0].time_dependent);
    let at = |x: f64, y: f64, t: f64| Config::new([x, y, 0.3, PI, 0.0, 0.0], t);
    assert!((ms[0].margin(&at(0.05, 0.0, 0.0)) - 0.15).abs() < 1e-12);
    assert!(!ms[0].holds(&at(0.0, 0.25, 0.0)));
    assert!(ms[0].holds(&at(0.0, 0.0, 1.0)), "reached at the limit");
    assert!(!ms[0].holds(&at(0.001, 0.0, 1.0)));
    // Start from Puma_1's pose at zero joints, goal at the apex.
    let cell = load_cell("Zwei_Pumas", None, &CellSearchPath::new()).unwrap();
    let rel = &ir.relations[ir.relation_id("Anfahren").unwrap()];
    let reference = cell_reference(&ir, &cell, &frames, rel).expect("the arm's TCP");
    let pi = PI;
    let mut space = StateSpace::new([
        (-2.0, 2.0),
        (-2.0, 2.0),
        (-2.0, 2.0),
        (-pi, pi),
        (-pi, pi),
        (-pi, pi),
    ])
    .fix(Dof::Rx, PI)
    .fix(Dof::Ry, 0.0)
    .fix(Dof::Rz, 0.0);
    for m in ms {
        space = space.with_margin(m);
    }
    let spans = vec![rel.span];
    let start = region_start(&space, &spans, Some(&reference), rel).unwrap();
    assert_eq!(start.t, 0.0);
    assert!(all_hold(&space.margins, &start));
    let goal = region_goal(&space, &spans, &start, rel).unwrap();
    let end = goal.project(&space, &start);
    assert_eq!(end.t, 1.0);
    assert!(end.pose[0].hypot(end.pose[1]) <= coplan_plan::MARGIN_TOLERANCE);
    assert_eq!(
        end.pose[2], start.pose[2],
        "TZ is left where the start has it"
    );
}

#[test]
fn kamera_ausrichten_holds_above_the_point_looking_down() {
    let (_, _, ms) = compiled("kamera_ausrichten.coplan", "Kameraposition");
    // Two distances, the axis band, the angle, the plane band (TZ > 0 stays a DOF range).
    assert_eq!(ms.len(), 5, "{ms:?}");
    let looking_down = Config::new([0.0, 0.0, 0.25, PI, 0.0, 0.0], 0.5);
    assert!(
        all_hold(&ms, &looking_down),
        "{:?}",
        ms.iter()
            .map(|m| m.margin(&looking_down))
            .collect::<Vec<_>>()
    );
    // Too close, off the axis, tilted by 20°, turned about the axis by 30°.
    for q in [
        Config::new([0.0, 0.0, 0.15, PI, 0.0, 0.0], 0.5),
        Config::new([0.01, 0.0, 0.25, PI, 0.0, 0.0], 0.5),
        Config::new([0.0, 0.0, 0.25, PI - 0.35, 0.0, 0.0], 0.5),
        Config::new([0.0, 0.0, 0.25, PI, 0.0, 0.52], 0.5),
    ] {
        assert!(!all_hold(&ms, &q), "{q:?} should lie outside");
    }
}
