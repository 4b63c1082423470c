//! The clearance the program delivers: the smallest distance between any two
//! bodies the planner keeps apart, over the controller samples (the object
//! where the first arm holds it), against the guard layer the planner keeps.

use coplan_codegen as cg;
use coplan_diagnostics::{Diagnostic, Span};

use super::Arms;
use super::codes::GUARD_LAYER_NOT_KEPT;
use crate::bridge::PlanningTask;

/// Slack below the guard layer that is rounding, not a sample too close (m).
const GUARD_TOLERANCE_M: f64 = 1e-9;

/// The smallest clearance over `samples` (`formal[k]` the formal time of
/// sample `k`; none for a motion at rest, whose grasps are at time 0).
pub(crate) fn delivered_clearance(
    task: &PlanningTask,
    arms: &Arms<'_>,
    samples: &[cg::Sample],
    formal: &[f64],
) -> Option<cg::DeliveredClearance> {
    let mut scratch = task.scene.scratch();
    let mut best: Option<(coplan_world::Clearance, f64)> = None;
    for (k, sample) in samples.iter().enumerate() {
        let q = [0, 1].map(|arm| joint_vector(sample.positions_rad.get(arm)));
        let t = formal.get(k).copied().unwrap_or(0.0);
        let carrier = task.carrier().unwrap_or(0);
        let world_from_object =
            task.world_from_object_by_tool(&arms[carrier].world_from_tcp(&q[carrier]), t);
        let Some(c) = task.scene.clearance(&mut scratch, &q, &world_from_object) else {
            continue;
        };
        if best
            .as_ref()
            .is_none_or(|(b, _)| c.distance_m < b.distance_m)
        {
            best = Some((c, sample.time_s));
        }
    }
    best.map(|(c, time_s)| cg::DeliveredClearance {
        min_distance_m: c.distance_m,
        guard_layer_m: c.distance_m - c.margin_m,
        between: [c.a.to_string(), c.b.to_string()],
        time_s,
    })
}

/// A warning when the samples come closer than the guard layer.
pub(crate) fn guard_layer_warning(
    clearance: &cg::DeliveredClearance,
    anchor: Span,
) -> Option<Diagnostic> {
    if clearance.min_distance_m >= clearance.guard_layer_m - GUARD_TOLERANCE_M {
        return None;
    }
    Some(
        Diagnostic::warning(
            GUARD_LAYER_NOT_KEPT.code,
            anchor,
            format!(
                "the program brings `{}` and `{}` {:.2} mm apart at t = {:.3} s, inside the guard layer of {:.2} mm the planner keeps",
                clearance.between[0],
                clearance.between[1],
                clearance.min_distance_m * 1000.0,
                clearance.time_s,
                clearance.guard_layer_m * 1000.0
            ),
        )
        .with_note(
            "the samples between the planner's configurations (smoothing, time scaling) do not keep its full guard layer",
        ),
    )
}

/// A sample's joints of one arm as the world's joint vector.
fn joint_vector(q: Option<&Vec<f64>>) -> coplan_world::JointVector {
    let mut out = coplan_world::JointVector::default();
    if let Some(q) = q {
        for (o, v) in out.iter_mut().zip(q) {
            *o = *v;
        }
    }
    out
}
