//! Frames placed through FIXED relations: one layer at a time, from the
//! frames whose poses are known.

use coplan_sema::ir::{FrameId, TaskIr};
use coplan_world::Pose;

/// The frames one FIXED relation away from the known ones (`pose_of`) that
/// are not known yet, with their poses in the known frames' common frame;
/// the first relation in the task's order places a frame.
pub(crate) fn next_layer(
    ir: &TaskIr,
    pose_of: impl Fn(FrameId) -> Option<Pose>,
) -> Vec<(FrameId, Pose)> {
    let mut layer: Vec<(FrameId, Pose)> = Vec::new();
    for r in &ir.relations {
        let Some(target_from_source) = r
            .constraints
            .fixed
            .as_ref()
            .and_then(|f| f.target_from_source)
        else {
            continue;
        };
        let new = match (pose_of(r.source), pose_of(r.target)) {
            (Some(s), None) => (r.target, s * target_from_source.inverse()),
            (None, Some(t)) => (r.source, t * target_from_source),
            _ => continue,
        };
        if !layer.iter().any(|(f, _)| *f == new.0) {
            layer.push(new);
        }
    }
    layer
}
