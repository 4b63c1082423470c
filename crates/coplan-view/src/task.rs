//! The page of a task without a build: the cell with both arms holding the
//! object at START (the first planner state in which START is free), the
//! START and GOAL poses and the clearance at START. A task the planner
//! cannot take (no two-arm plannable form) shows its cell alone.

use std::path::Path;

use coplan_driver::bridge::{self, PlanningTask};
use coplan_driver::world::{CellSearchPath, JointVector, Pose, Validity};

use crate::ViewError;
use crate::bodies::{cell_parts, push_body_poses, robot_view};
use crate::data::{ClearanceTrack, Motion, ViewData, pose7};

/// The page data of a task text (`task_path` finds its `coplan.toml` and cells).
pub fn task_view(
    text: &str,
    task_path: Option<&Path>,
    search: &CellSearchPath,
) -> Result<ViewData, ViewError> {
    let analysis = coplan_driver::check_source_at(text, task_path, search);
    if analysis.has_errors() {
        return Err(ViewError::Diagnostics(analysis.diagnostics));
    }
    let name = analysis
        .ir
        .as_ref()
        .and_then(|ir| ir.name.clone())
        .unwrap_or_default();
    match bridge::prepare(&analysis, task_path, search) {
        Ok(task) => Ok(planning_view(name, &task)),
        Err(_) => {
            let env = analysis
                .ir
                .as_ref()
                .and_then(|ir| ir.environment.clone())
                .ok_or(ViewError::NoCell)?;
            let cell = bridge::load_cell(&env, task_path, search)
                .map_err(|e| ViewError::Cell(e.to_string()))?;
            let (robots, obstacles, _) = cell_parts(&cell, None);
            let mut motion = single_frame();
            let mut links = Vec::new();
            for (c, bodies) in cell.robots.iter().zip(&robots) {
                push_body_poses(c, bodies, &[0.0; 6], &mut links, &mut motion.bodies);
            }
            Ok(ViewData {
                version: 1,
                kind: "task",
                task: name,
                robots: cell
                    .robots
                    .iter()
                    .zip(&robots)
                    .map(|(c, b)| robot_view(c, b, None))
                    .collect(),
                cell: cell.name,
                obstacles,
                object: None,
                start: None,
                goal: None,
                goal_spaces: Vec::new(),
                motion,
            })
        }
    }
}

fn single_frame() -> Motion {
    Motion {
        times: vec![0.0],
        formal: vec![0.0],
        samples: 0,
        ..Motion::default()
    }
}

/// The GOAL of a task when it fixes every pose DOF (selected in the goal
/// space or fixed by a value constraint).
fn complete_goal(task: &PlanningTask) -> Option<Pose> {
    let p = &task.problem;
    let complete = (0..6).all(|i| p.goal.values[i].is_some() || !p.space.is_free(i));
    complete.then(|| p.goal.project(&p.space, &p.start).isometry())
}

/// Both arms' joint vectors at `world_from_object` in the first planner
/// state that holds it collision-free, with the states' names.
fn start_configuration(
    task: &PlanningTask,
    start: &Pose,
) -> Option<([JointVector; 2], [String; 2])> {
    let mut scratch = task.scene.scratch();
    task.planning_states.iter().find_map(|s| {
        match task.scene.check(&mut scratch, s.states, start) {
            Validity::Valid { q } => Some((q, [s.states[0].to_string(), s.states[1].to_string()])),
            Validity::Invalid(_) => None,
        }
    })
}

fn planning_view(name: String, task: &PlanningTask) -> ViewData {
    let start = task.problem.start.isometry();
    let found = start_configuration(task, &start);
    let (robots, obstacles, object) = cell_parts(&task.cell, Some(&task.object));
    let mut motion = single_frame();
    let mut links = Vec::new();
    let mut states = Vec::new();
    for (c, bodies) in task.cell.robots.iter().zip(&robots) {
        let arm = task.robots.iter().position(|r| *r == c.name);
        let q = match (&found, arm) {
            (Some((q, _)), Some(i)) => q[i],
            _ => [0.0; 6],
        };
        states.push(match (&found, arm) {
            (Some((_, s)), Some(i)) => Some(s[i].clone()),
            _ => None,
        });
        push_body_poses(c, bodies, &q, &mut links, &mut motion.bodies);
    }
    motion.object.extend(pose7(&start));
    if let Some((q, _)) = &found {
        motion.clearance = start_clearance(task, q, &start);
    }
    ViewData {
        version: 1,
        kind: "task",
        task: name,
        cell: task.cell.name.clone(),
        robots: task
            .cell
            .robots
            .iter()
            .zip(&robots)
            .zip(states)
            .map(|((c, b), s)| robot_view(c, b, s))
            .collect(),
        obstacles,
        object,
        start: Some(pose7(&start)),
        goal: complete_goal(task).as_ref().map(pose7),
        goal_spaces: Vec::new(),
        motion,
    }
}

fn start_clearance(
    task: &PlanningTask,
    q: &[JointVector; 2],
    start: &Pose,
) -> Option<ClearanceTrack> {
    let mut scratch = task.scene.scratch();
    let c = task.scene.clearance(&mut scratch, q, start)?;
    let mut track = ClearanceTrack::default();
    track.push(c.distance_m, &c.a, &c.b);
    Some(track)
}
