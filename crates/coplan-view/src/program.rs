//! The page of a built program: the motion's frames by forward kinematics of
//! the program's samples in the cell `coplanc verify` finds for it, the
//! carried object, and the clearance per frame (the verify scene, guard
//! layer 0, so the distance is the real one).

use coplan_driver::verify::{self, PositionSample, Replay};
use coplan_driver::world::{CellSearchPath, Pose};

use crate::ViewError;
use crate::bodies::{RobotBody, cell_parts, joint_vector, push_body_poses, robot_view};
use coplan_driver::planner::Dof;

use crate::data::{ClearanceTrack, GoalSpaceView, Motion, ViewData, pose7, round};

/// Frames per second of real time the page replays (at most).
pub const FRAMES_PER_SECOND: f64 = 30.0;
/// The most frames a page holds: keeps the largest program's page small.
pub const MAX_FRAMES: usize = 2000;

/// The sample indices displayed for samples at `times` (increasing, s): at
/// most `fps` per second and `cap` in all, evenly spread, first and last included.
pub fn frame_indices(times: &[f64], fps: f64, cap: usize) -> Vec<usize> {
    let n = times.len();
    if n <= 1 {
        return (0..n).collect();
    }
    let duration = times[n - 1] - times[0];
    let wanted = ((duration * fps).ceil() as usize + 1)
        .clamp(2, cap.max(2))
        .min(n);
    let mut out: Vec<usize> = (0..wanted)
        .map(|k| ((k as f64) * (n - 1) as f64 / (wanted - 1) as f64).round() as usize)
        .collect();
    out.dedup();
    out
}

/// The page data of a JSON program (`coplanc build`'s `.json`).
pub fn program_view(json: &str, search: &CellSearchPath) -> Result<ViewData, ViewError> {
    let program = verify::read_program_json(json)?;
    let replay = Replay::new(&program, search)?;
    let samples = verify::program_samples(&program);
    let (robots, obstacles, object) = cell_parts(&replay.cell, Some(&replay.object));
    let formal = program
        .planning
        .as_ref()
        .map_or(&[][..], |r| r.formal_time.as_slice());
    let motion = motion(&replay, &robots, &samples, formal);
    let states: Vec<Option<String>> = replay
        .cell
        .robots
        .iter()
        .map(|c| {
            program
                .robots
                .iter()
                .find(|r| r.name == c.name)
                .map(|r| r.kinematic_state.clone())
        })
        .collect();
    let start = program
        .objects
        .first()
        .map(|o| verify::iso(&o.world_from_object));
    let reached = samples
        .last()
        .map(|s| replay.world_from_object(&s.positions_rad));
    let goal = program
        .result
        .relations
        .first()
        .map(|r| verify::iso(&r.pose))
        .map(|g| oriented_like(g, reached));
    Ok(ViewData {
        version: 1,
        kind: "program",
        task: program.task.clone(),
        cell: replay.cell.name.clone(),
        robots: replay
            .cell
            .robots
            .iter()
            .zip(&robots)
            .zip(states)
            .map(|((c, b), s)| robot_view(c, b, s))
            .collect(),
        obstacles,
        object,
        start: start.as_ref().map(pose7),
        goal: goal.as_ref().map(pose7),
        goal_spaces: program
            .planning
            .iter()
            .flat_map(|r| &r.goal_spaces)
            .map(|g| goal_space_view(&g.dofs, g.t, &verify::iso(&g.reached), g.reached_t))
            .collect(),
        motion,
    })
}

/// The object relation's final transform read as `coplanc verify` reads it:
/// `world_from_object` or its inverse, whichever the motion ends nearer to.
fn oriented_like(g: Pose, reached: Option<Pose>) -> Pose {
    let Some(r) = reached else { return g };
    let far = |p: &Pose| (p.translation.vector - r.translation.vector).norm();
    let inverse = g.inverse();
    if far(&inverse) < far(&g) { inverse } else { g }
}

/// A goal space of the planning record as the page draws it: the world
/// DOF it fixes (`None`: free), the formal time it fixes, and where and
/// when the path arrives in it.
fn goal_space_view(
    dofs: &[Option<f64>; 6],
    t: Option<f64>,
    reached: &Pose,
    reached_t: f64,
) -> GoalSpaceView {
    let reached = pose7(reached);
    let position = [0, 1, 2].map(|i| dofs[i].map_or(reached[i], |v| round(v, 1e5)));
    GoalSpaceView {
        position,
        reached,
        free: Dof::ALL
            .iter()
            .zip(dofs)
            .filter(|(_, v)| v.is_none())
            .map(|(d, _)| d.as_str().to_string())
            .collect(),
        t: t.map(|t| round(t, 1e6)),
        reached_t: round(reached_t, 1e6),
    }
}

/// The displayed frames of `samples`: every robot body and the object by
/// forward kinematics, the formal time (from `formal`, one per sample, when
/// given) and the clearance.
fn motion(
    replay: &Replay,
    robots: &[Vec<RobotBody>],
    samples: &[PositionSample],
    formal: &[f64],
) -> Motion {
    let times: Vec<f64> = samples.iter().map(|s| s.time_s).collect();
    let indices = frame_indices(&times, FRAMES_PER_SECOND, MAX_FRAMES);
    let mut m = Motion {
        duration: times.last().copied().unwrap_or(0.0),
        samples: samples.len(),
        ..Motion::default()
    };
    let mut clearance = ClearanceTrack::default();
    let mut scratch = replay.scene.scratch();
    let mut links = Vec::new();
    for &k in &indices {
        let s = &samples[k];
        m.times.push(s.time_s);
        if formal.len() == samples.len() {
            m.formal.push(round(formal[k], 1e6));
        }
        for (c, bodies) in replay.cell.robots.iter().zip(robots) {
            let q = replay
                .robots
                .iter()
                .position(|r| *r == c.name)
                .and_then(|i| s.positions_rad.get(i))
                .map_or([0.0; 6], |q| joint_vector(q));
            push_body_poses(c, bodies, &q, &mut links, &mut m.bodies);
        }
        let object = replay.world_from_object(&s.positions_rad);
        m.object.extend(pose7(&object));
        let q = [
            joint_vector(&s.positions_rad[0]),
            joint_vector(&s.positions_rad[1]),
        ];
        if let Some(c) = replay.scene.clearance(&mut scratch, &q, &object) {
            clearance.push(c.distance_m, &c.a, &c.b);
        }
    }
    if clearance.pair.len() == m.times.len() {
        m.clearance = Some(clearance);
    }
    m
}
