//! The program's compliant part from the IR: the phases of the motion (one
//! planned motion has none; a followed one is determined; a relation that
//! advances a DOF at `SPEED(dof) = v` makes a guarded move ended by its
//! monitors) and where each task frame sits on a robot's tool.
//!
//! Everything here takes plain inputs (the IR, the samples' times), so that
//! every way of making the samples (planning, following) fills the same model.

use coplan_codegen as cg;
use coplan_sema::ir::{FrameId, FrameRole, Relation, RelationId, TaskIr};
use coplan_world::Pose;

use super::program::cg_pose;

/// How the samples of the motion were made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Motion {
    /// The planner searched the path (one free motion: no phases).
    Planned,
    /// The samples follow the task's relations.
    Followed,
}

/// The phases of a motion over samples at `times` (s): none for a planned
/// motion without a guarded relation; else one phase over all samples,
/// guarded when a relation advances a DOF, determined otherwise.
pub(crate) fn phases(ir: &TaskIr, times: &[f64], motion: Motion) -> Vec<cg::Phase> {
    let (Some(first), Some(last)) = (times.first(), times.last()) else {
        return Vec::new();
    };
    let duration = last - first;
    let guarded = ir.relations.iter().enumerate().find_map(|(id, r)| {
        let advanced = advances(r, duration);
        (!advanced.is_empty()).then_some((id, advanced))
    });
    let (relation, kind) = match (guarded, motion) {
        (Some((id, advanced)), _) => (
            id,
            cg::PhaseKind::Guarded(cg::GuardedMove {
                advanced,
                until: monitors_of(ir, id),
            }),
        ),
        (None, Motion::Planned) => return Vec::new(),
        (None, Motion::Followed) => (driving_relation(ir), cg::PhaseKind::Determined),
    };
    let Some(r) = ir.relations.get(relation) else {
        return Vec::new();
    };
    vec![cg::Phase {
        name: r.name.clone(),
        relation: r.name.clone(),
        kind,
        first_sample: 0,
        last_sample: times.len() - 1,
    }]
}

/// The DOF a relation advances: `SPEED(dof) = v` with a constant `v ≠ 0`, in
/// a relation that has no FIXED pose, interpolation or GOAL and no function
/// of t on that DOF (those give the motion geometrically); the guard is how
/// far `v` goes in `duration`. A constant value on the DOF does not stop it:
/// as in De Schutter's task frame, the speed is the held part's motion along
/// the frame's axis while the frame slides with the contact (Stab_Tischkante's
/// `TY(t) = 0` with `SPEED(TY) = v`).
pub(crate) fn advances(r: &Relation, duration: f64) -> Vec<cg::Advance> {
    let c = &r.constraints;
    if c.fixed.is_some() || c.interpolation.is_some() || c.goal.is_some() {
        return Vec::new();
    }
    let mut moving = [false; 6];
    for f in c.functions.iter().filter(|f| f.depends_on_t) {
        moving[f.dof.index()] = true;
    }
    let mut out: Vec<cg::Advance> = c
        .real_time
        .iter()
        .filter(|rt| rt.kind == coplan_sema::ir::RealTimeKind::Speed && rt.op == cg::CompareOp::Eq)
        .filter_map(|rt| {
            let (dof, v) = (rt.dof?, rt.value_si?);
            (v != 0.0 && v.is_finite() && !moving[dof.index()]).then_some(cg::Advance {
                dof,
                speed: v,
                guard: v.abs() * duration.max(0.0),
            })
        })
        .collect();
    out.sort_by_key(|a| a.dof.index());
    out.dedup_by_key(|a| a.dof);
    out
}

/// The names of the monitors of relation `id`.
fn monitors_of(ir: &TaskIr, id: RelationId) -> Vec<String> {
    ir.relations[id]
        .terminations
        .iter()
        .filter_map(|&i| ir.single_terminations.get(i))
        .map(|s| s.name.clone())
        .collect()
}

/// The relation a followed motion is named after: the first that changes
/// with t, else the first with a START or a constraint at all.
fn driving_relation(ir: &TaskIr) -> RelationId {
    let rs = &ir.relations;
    rs.iter()
        .position(Relation::is_time_dependent)
        .or_else(|| rs.iter().position(|r| r.constraints.start.is_some()))
        .or_else(|| rs.iter().position(|r| r.constraints.condition.is_some()))
        .unwrap_or(0)
}

/// Where `frame` sits on a robot's tool: the nearest effector reached from
/// it through FIXED relations, if it is one of `robots`; the identity when
/// the frame is an effector itself.
pub(crate) fn task_frame_mount(
    ir: &TaskIr,
    frame: FrameId,
    robots: &[String],
) -> Option<cg::TaskFrameMount> {
    // The pose of every reached frame in the task frame, grown one layer
    // of fixed relations at a time (the nearest effector wins).
    let mut reached: Vec<(FrameId, Pose)> = vec![(frame, Pose::identity())];
    loop {
        if let Some((robot, frame_from_tcp)) = reached.iter().find_map(|(f, p)| {
            let FrameRole::Effector { manipulator } = &ir.frames.get(*f)?.role else {
                return None;
            };
            robots
                .contains(manipulator)
                .then(|| (manipulator.clone(), *p))
        }) {
            return Some(cg::TaskFrameMount {
                robot,
                tcp_from_task_frame: cg_pose(&frame_from_tcp.inverse()),
            });
        }
        let layer = super::fixed::next_layer(ir, |f| {
            reached.iter().find(|(g, _)| *g == f).map(|(_, p)| *p)
        });
        if layer.is_empty() {
            return None;
        }
        reached.extend(layer);
    }
}

#[cfg(test)]
mod tests;
