//! The object of the program: its shapes, frames and grasps along the path.

use coplan_codegen as cg;
use coplan_world::{ArmAnchor, Pose};

use super::path::pose_between;
use super::program::{cg_pose, shape};
use crate::bridge::PlanningTask;

/// The object with its shapes, frames and grasps. A grasp that changes with
/// the formal time (an interpolated effector relation) is written as one
/// entry per distinct pose along the path, in path order.
pub(crate) fn object_geometry(
    task: &PlanningTask,
    world_from_object: &Pose,
    formal: &[f64],
) -> cg::ObjectGeometry {
    let object = task.cell.object(&task.object);
    let mut grasps = Vec::new();
    for (i, robot) in task.robots.iter().enumerate() {
        let ArmAnchor::Carried(grasp) = &task.anchors[i] else {
            // An idle arm holds no grasp.
            continue;
        };
        let times: Vec<f64> = if formal.is_empty() {
            vec![0.0]
        } else {
            formal.to_vec()
        };
        let poses: Vec<Pose> = times.iter().map(|t| grasp.at(*t).inverse()).collect();
        for k in simplify(&poses) {
            grasps.push(cg::Grasp {
                robot: robot.clone(),
                tool_from_object: cg_pose(&poses[k]),
            });
        }
    }
    cg::ObjectGeometry {
        name: task.object.clone(),
        world_from_object: cg_pose(world_from_object),
        shapes: object.map_or_else(Vec::new, |o| o.solids.iter().map(shape).collect()),
        frames: object.map_or_else(Vec::new, |o| {
            o.frames
                .iter()
                .map(|(n, p)| cg::NamedFrame {
                    name: n.clone(),
                    object_from_frame: cg_pose(p),
                })
                .collect()
        }),
        grasps,
    }
}

/// The entries of a pose sequence that a polyline (translation lerp,
/// rotation slerp) needs to pass every entry within 1 µm and 1 µrad: a
/// fixed grasp keeps one entry, a polyline its ends and corners, a curved
/// path as many entries as the tolerance needs.
pub(crate) fn simplify(poses: &[Pose]) -> Vec<usize> {
    let same = |a: &Pose, b: &Pose| {
        (a.translation.vector - b.translation.vector).norm() < 1e-6
            && a.rotation.angle_to(&b.rotation) < 1e-6
    };
    if poses.is_empty() {
        return Vec::new();
    }
    if poses.iter().all(|p| same(p, &poses[0])) {
        return vec![0];
    }
    let near_segment = |a: &Pose, b: &Pose, p: &Pose| {
        // The best parameter from the translation, else from the rotation.
        let d = b.translation.vector - a.translation.vector;
        let l = if d.norm_squared() > 1e-18 {
            (p.translation.vector - a.translation.vector).dot(&d) / d.norm_squared()
        } else {
            let total = a.rotation.angle_to(&b.rotation);
            if total > 1e-12 {
                a.rotation.angle_to(&p.rotation) / total
            } else {
                0.0
            }
        };
        let l = l.clamp(0.0, 1.0);
        let q = pose_between(a, b, l);
        same(&q, p)
    };
    let mut keep = vec![0];
    let mut anchor = 0;
    let mut j = 1;
    while j < poses.len() {
        // Extend the segment from the anchor as far as every entry stays on it.
        let ok = (anchor + 1..j).all(|m| near_segment(&poses[anchor], &poses[j], &poses[m]));
        if ok {
            j += 1;
        } else {
            keep.push(j - 1);
            anchor = j - 1;
        }
    }
    if *keep.last().unwrap_or(&0) != poses.len() - 1 {
        keep.push(poses.len() - 1);
    }
    keep
}
