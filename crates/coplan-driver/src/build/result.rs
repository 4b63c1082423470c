//! The result record of the program: the final transform of every relation
//! and the final sensor values.

use std::collections::BTreeMap;

use coplan_codegen as cg;
use coplan_sema::ir::{CompareOp, FrameRole, SetPointKind, TaskIr};
use coplan_world::Pose;

use super::program::cg_pose;
use crate::bridge::PlanningTask;

/// The final transform of every relation (the object relation first: its
/// GOAL as the task gives it, else the pose reached), and the final sensor
/// values (the `=` set-points).
pub(crate) fn result_record(
    ir: &TaskIr,
    task: &PlanningTask,
    world_from_object_end: &Pose,
    world_from_tcp_end: &[Pose; 2],
) -> cg::ResultRecord {
    let (object_relation, inverted, goal) = match &ir.plannability {
        coplan_sema::ir::Plannability::Plannable(spec) => (
            Some(spec.object_relation),
            spec.object_relation_inverted,
            spec.world_from_object_goal,
        ),
        _ => (None, false, None),
    };
    // Frame poses at the end.
    let mut world_from: BTreeMap<usize, Pose> = BTreeMap::new();
    for (id, f) in ir.frames.iter().enumerate() {
        match &f.role {
            FrameRole::World => {
                world_from.insert(id, Pose::identity());
            }
            FrameRole::Effector { manipulator } => {
                if let Some(i) = task.robots.iter().position(|r| r == manipulator) {
                    world_from.insert(id, world_from_tcp_end[i]);
                }
            }
            FrameRole::Object { cell_object } if *cell_object == task.object => {
                world_from.insert(id, *world_from_object_end);
            }
            FrameRole::NamedFrame {
                object,
                object_from_frame,
                world_from_frame,
            } => {
                if let Some(w) = world_from_frame {
                    world_from.insert(id, *w);
                } else if let (Some(o), Some(f)) = (object, object_from_frame) {
                    if *o == task.object {
                        world_from.insert(id, world_from_object_end * f);
                    }
                }
            }
            _ => {}
        }
    }
    // Auxiliary frames through constant relations, one layer at a time.
    loop {
        let layer = super::fixed::next_layer(ir, |f| world_from.get(&f).copied());
        if layer.is_empty() {
            break;
        }
        world_from.extend(layer);
    }
    let mut relations = Vec::new();
    for (id, r) in ir.relations.iter().enumerate() {
        let pose = if Some(id) == object_relation {
            let w = goal.unwrap_or(*world_from_object_end);
            if inverted { w.inverse() } else { w }
        } else {
            match (world_from.get(&r.source), world_from.get(&r.target)) {
                (Some(s), Some(t)) => t.inverse() * s,
                _ => match r
                    .constraints
                    .fixed
                    .as_ref()
                    .and_then(|f| f.target_from_source)
                {
                    Some(p) => p,
                    None => continue,
                },
            }
        };
        let entry = cg::RelationTransform {
            relation: r.name.clone(),
            pose: cg_pose(&pose),
        };
        if Some(id) == object_relation {
            relations.insert(0, entry);
        } else {
            relations.push(entry);
        }
    }
    let mut sensors = Vec::new();
    for r in &ir.relations {
        for p in &r.constraints.set_points {
            if p.op != CompareOp::Eq {
                continue;
            }
            let Some(v) = p.value_si else { continue };
            let (kind, unit) = match p.kind {
                SetPointKind::Force => ("FORCE", "N"),
                SetPointKind::Torque => ("TORQUE", "Nm"),
            };
            sensors.push(cg::SensorValue {
                name: format!("{}_{kind}_{}", r.name, p.dof.as_str()),
                value: v,
                unit: unit.into(),
            });
        }
    }
    cg::ResultRecord {
        condition: "OK".into(),
        relations,
        sensors,
    }
}
