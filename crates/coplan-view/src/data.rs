//! The data a page carries: the cell's bodies with their shapes, the frames
//! of the motion (body poses per displayed frame), the object's path and the
//! clearance over time. Serialised as JSON into the page, read by
//! `js/src/main.js`.
//!
//! A pose is `[x, y, z, qx, qy, qz, qw]`: metres and a unit quaternion,
//! rounded to 10 µm and 1e-6 (far below the 1 mm / 0.1° the page is checked to).

use serde::Serialize;

use coplan_driver::world::Pose;

/// Everything one page shows.
#[derive(Debug, Clone, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct ViewData {
    /// Raised on incompatible changes of this format.
    pub version: u32,
    /// `task` (a task file: the cell at START) or `program` (a built program).
    pub kind: &'static str,
    /// The task's name.
    pub task: String,
    /// The cell's name.
    pub cell: String,
    /// The robots, each with its moving bodies (links with shapes, the tool).
    pub robots: Vec<RobotView>,
    /// The fixed obstacles.
    pub obstacles: Vec<BodyView>,
    /// The manipulated object, if the task has one.
    pub object: Option<BodyView>,
    /// The object's START pose (world).
    pub start: Option<[f64; 7]>,
    /// The object's GOAL pose (world), when the task fixes all six DOF.
    pub goal: Option<[f64; 7]>,
    /// The intermediate goal spaces the planner's path passes through
    /// (the program's planning record; none for a task page).
    pub goal_spaces: Vec<GoalSpaceView>,
    /// The displayed frames.
    pub motion: Motion,
}

/// An intermediate goal space of the planner: the object's position it
/// fixes (free coordinates taken from where the path arrives), the
/// coordinates it leaves free and the formal time.
#[derive(Debug, Clone, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct GoalSpaceView {
    /// Its point (m, world): the fixed translation, the arrival's elsewhere.
    pub position: [f64; 3],
    /// The object's pose where the path arrives in it (world).
    pub reached: [f64; 7],
    /// The DOF it leaves free (`RX`, …).
    pub free: Vec<String>,
    /// The formal time it fixes, if any.
    pub t: Option<f64>,
    /// The formal time of the arrival.
    pub reached_t: f64,
}

/// One robot.
#[derive(Debug, Clone, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct RobotView {
    /// Its name in the cell.
    pub name: String,
    /// The kinematic state of the motion (`right/above/flip`), if known.
    pub state: Option<String>,
    /// Its bodies, in the order of [`Motion::bodies`].
    pub bodies: Vec<BodyView>,
}

/// One rigid body: shapes in its frame, named frames, and (for fixed bodies)
/// its world pose.
#[derive(Debug, Clone, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct BodyView {
    /// `Puma_1/link3`, `Puma_1/tool`, `Tisch`, `Block`.
    pub name: String,
    /// World pose of a fixed body (obstacles); moving bodies take theirs from the motion.
    pub pose: Option<[f64; 7]>,
    /// The shapes.
    pub shapes: Vec<ShapeView>,
    /// Named frames in the body's frame.
    pub frames: Vec<FrameView>,
}

/// One primitive in its body's frame.
#[derive(Debug, Clone, Serialize)]
pub struct ShapeView {
    /// `body_from_shape`.
    pub pose: [f64; 7],
    /// The primitive.
    #[serde(flatten)]
    pub geometry: GeometryView,
}

/// A primitive solid (cylinders along their z axis).
#[derive(Debug, Clone, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum GeometryView {
    /// Full edge lengths (m).
    Box { size: [f64; 3] },
    /// Radius and full length (m).
    Cylinder { radius: f64, length: f64 },
    /// Radius (m).
    Sphere { radius: f64 },
    /// A convex hull: vertices `x y z …` (m).
    Mesh { vertices: Vec<f64> },
}

/// A named frame of a body.
#[derive(Debug, Clone, Serialize)]
pub struct FrameView {
    /// Its name.
    pub name: String,
    /// `body_from_frame`.
    pub pose: [f64; 7],
}

/// The displayed frames of the motion (one frame for a task without a build).
#[derive(Debug, Clone, Default, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Motion {
    /// Real time of each frame (s), first 0.
    pub times: Vec<f64>,
    /// Formal time of each frame (0 at START, 1 at the end; 1e-6), or
    /// empty when the program does not record it.
    pub formal: Vec<f64>,
    /// Per frame, the world poses of every robot body (robots in order,
    /// bodies in order), concatenated: 7 numbers per body.
    pub bodies: Vec<f64>,
    /// Per frame, the object's world pose: 7 numbers.
    pub object: Vec<f64>,
    /// The real duration of the program (s).
    pub duration: f64,
    /// How many controller samples the frames were taken from.
    pub samples: usize,
    /// The smallest distance of any tested pair per frame, if computed.
    pub clearance: Option<ClearanceTrack>,
}

/// The minimum clearance per frame and the pair that has it.
#[derive(Debug, Clone, Default, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct ClearanceTrack {
    /// Distance per frame (mm, 0.01 mm).
    pub distance_mm: Vec<f64>,
    /// Per frame, the pair's index into [`ClearanceTrack::pairs`].
    pub pair: Vec<usize>,
    /// The distinct pairs of body names.
    pub pairs: Vec<[String; 2]>,
}

impl ClearanceTrack {
    /// Appends one frame's clearance.
    pub fn push(&mut self, distance_m: f64, a: &str, b: &str) {
        let index = match self.pairs.iter().position(|p| p[0] == a && p[1] == b) {
            Some(i) => i,
            None => {
                self.pairs.push([a.to_string(), b.to_string()]);
                self.pairs.len() - 1
            }
        };
        self.distance_mm.push(round(distance_m * 1000.0, 100.0));
        self.pair.push(index);
    }
}

/// `x` rounded to `1 / per_unit`.
pub fn round(x: f64, per_unit: f64) -> f64 {
    let r = (x * per_unit).round() / per_unit;
    if r == 0.0 { 0.0 } else { r }
}

/// A pose as `[x, y, z, qx, qy, qz, qw]`, rounded.
pub fn pose7(p: &Pose) -> [f64; 7] {
    let t = p.translation.vector;
    let q = p.rotation;
    let m = 1e5;
    let u = 1e6;
    [
        round(t.x, m),
        round(t.y, m),
        round(t.z, m),
        round(q.i, u),
        round(q.j, u),
        round(q.k, u),
        round(q.w, u),
    ]
}
