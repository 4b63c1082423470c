//! Verifying an emitted program without the planner (`coplanc verify`).
//!
//! The JSON replay file names the robots (with base poses and tool
//! transforms), the obstacles, the object with its grasps and the timed
//! samples. [`verify_input`] finds the cell on the search path whose robots
//! and obstacles are the program's (for the robots' URDF models and tool
//! shapes), and checks, sample by sample in time order:
//!
//! 1. joint positions within their limits;
//! 2. no sample "teleports" (a joint moving more than twice what its
//!    velocity limit allows in the interval);
//! 3. joint velocities and accelerations (finite differences of the
//!    positions, which a continuous motion within its limits never exceeds)
//!    within their limits, with a tolerance for the printed decimals;
//! 4. the closed chain: both effector poses agree with the grasps within
//!    0.1 mm and 0.01° (a grasp with several entries is a path of the tool
//!    along the object: the nearest point of that path counts);
//! 5. no collision (guard layer 0), checked between samples at a resolution
//!    where no point moves more than 1 mm (joint-space interpolation,
//!    bounded with the robots' radii of action);
//! 6. START: the first sample holds the object at the program's start pose;
//!    GOAL: the last one at the first transform of the result record (the
//!    object relation's).
//!
//! The first violation is reported with its time, robot and joint or pair.

// Loops over the two arms index several per-arm arrays at once.
#![allow(clippy::needless_range_loop)]

use std::path::Path;

use coplan_codegen as cg;
use coplan_world::{Cell, CellSearchPath, Pose, TwoArmScene};
use nalgebra::{Translation3, UnitQuaternion};

/// Position tolerance of the closed chain and START/GOAL (m).
pub const CHAIN_POSITION_TOLERANCE_M: f64 = 1e-4;
/// Angle tolerance of the closed chain and START/GOAL (rad): 0.01°.
pub const CHAIN_ANGLE_TOLERANCE_RAD: f64 = 0.01 * std::f64::consts::PI / 180.0;
/// Collision-check resolution: no point moves more than this between checks (m).
pub const COLLISION_RESOLUTION_M: f64 = 1e-3;

/// The first violation found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Violation {
    /// A joint beyond its position limit.
    #[error(
        "t = {time_s:.4} s: `{robot}` joint `{joint}` at {value:.6} rad beyond its limit {limit:.6} rad"
    )]
    PositionLimit {
        /// Time (s).
        time_s: f64,
        /// Robot.
        robot: String,
        /// Joint.
        joint: String,
        /// Value (rad).
        value: f64,
        /// Limit (rad).
        limit: f64,
    },
    /// A sample jumps.
    #[error(
        "t = {time_s:.4} s: `{robot}` joint `{joint}` jumps {delta_rad:.6} rad in {dt_s:.6} s (teleporting sample; its velocity limit allows {allowed_rad:.6} rad)"
    )]
    Jump {
        /// Time (s).
        time_s: f64,
        /// Robot.
        robot: String,
        /// Joint.
        joint: String,
        /// The step (rad).
        delta_rad: f64,
        /// The interval (s).
        dt_s: f64,
        /// What the velocity limit allows (rad).
        allowed_rad: f64,
    },
    /// A velocity beyond its limit.
    #[error(
        "t = {time_s:.4} s: `{robot}` joint `{joint}` velocity {value:.6} rad/s beyond its limit {limit:.6} rad/s"
    )]
    VelocityLimit {
        /// Time (s).
        time_s: f64,
        /// Robot.
        robot: String,
        /// Joint.
        joint: String,
        /// |velocity| (rad/s).
        value: f64,
        /// Limit (rad/s).
        limit: f64,
    },
    /// An acceleration beyond its limit.
    #[error(
        "t = {time_s:.4} s: `{robot}` joint `{joint}` acceleration {value:.6} rad/s² beyond its limit {limit:.6} rad/s²"
    )]
    AccelerationLimit {
        /// Time (s).
        time_s: f64,
        /// Robot.
        robot: String,
        /// Joint.
        joint: String,
        /// |acceleration| (rad/s²).
        value: f64,
        /// Limit (rad/s²).
        limit: f64,
    },
    /// The closed chain is broken.
    #[error(
        "t = {time_s:.4} s: closed chain broken: `{robot}` is {position_mm:.4} mm and {angle_deg:.4}° off its grasp of `{object}`"
    )]
    ClosedChain {
        /// Time (s).
        time_s: f64,
        /// The robot whose effector is off.
        robot: String,
        /// The object.
        object: String,
        /// Position error (mm).
        position_mm: f64,
        /// Angle error (°).
        angle_deg: f64,
    },
    /// Two bodies collide.
    #[error("t = {time_s:.4} s: collision: `{a}` with `{b}`")]
    Collision {
        /// Time (s).
        time_s: f64,
        /// One body.
        a: String,
        /// The other.
        b: String,
    },
    /// START or GOAL is not met.
    #[error(
        "t = {time_s:.4} s: {which} not met: the object is {position_mm:.4} mm and {angle_deg:.4}° away"
    )]
    Endpoint {
        /// `START` or `GOAL`.
        which: &'static str,
        /// Time (s).
        time_s: f64,
        /// Position error (mm).
        position_mm: f64,
        /// Angle error (°).
        angle_deg: f64,
    },
    /// Times do not increase.
    #[error("sample {index}: time {time_s} s does not increase")]
    TimeNotIncreasing {
        /// Sample index.
        index: usize,
        /// Its time.
        time_s: f64,
    },
}

/// Why a program could not be verified at all.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum VerifyError {
    /// The JSON is not a coplan program.
    #[error("not a coplan program: {0}")]
    Json(String),
    /// The CSV does not fit the program.
    #[error("line {line}: {message}")]
    Csv {
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// No cell on the search path has the program's robots and obstacles.
    #[error("no cell on the search path has the robots {robots} and the obstacles of the program")]
    NoCell {
        /// The robot names.
        robots: String,
    },
    /// The program is not a two-arm program with one held object.
    #[error("unsupported program: {0}")]
    Unsupported(String),
}

/// What [`verify_input`] checked.
#[derive(Clone, Debug, PartialEq)]
pub struct VerifyReport {
    /// The task.
    pub task: String,
    /// The cell used.
    pub cell: String,
    /// Samples checked.
    pub samples: usize,
    /// Duration (s).
    pub duration_s: f64,
    /// Collision checks made.
    pub collision_checks: usize,
    /// Largest closed-chain error (mm).
    pub max_chain_error_mm: f64,
    /// The first violation, if any.
    pub violation: Option<Violation>,
}

/// One sample: time and positions per robot.
#[derive(Clone, Debug, PartialEq)]
pub struct PositionSample {
    /// Time (s).
    pub time_s: f64,
    /// Positions per robot (rad).
    pub positions_rad: Vec<Vec<f64>>,
}

/// Reads a JSON replay file.
pub fn read_program_json(text: &str) -> Result<cg::ControllerProgram, VerifyError> {
    let v: serde_json::Value =
        serde_json::from_str(text).map_err(|e| VerifyError::Json(e.to_string()))?;
    if v.get("format").and_then(|f| f.as_str()) != Some(cg::JSON_FORMAT) {
        return Err(VerifyError::Json(format!(
            "the `format` field is not `{}`",
            cg::JSON_FORMAT
        )));
    }
    let p = v
        .get("program")
        .ok_or_else(|| VerifyError::Json("no `program` field".into()))?;
    serde_json::from_value(p.clone()).map_err(|e| VerifyError::Json(e.to_string()))
}

/// Reads a CSV joint stream of `program` (columns must be its joints).
pub fn read_csv(
    text: &str,
    program: &cg::ControllerProgram,
    degrees: bool,
) -> Result<Vec<PositionSample>, VerifyError> {
    let mut lines = text.lines();
    let header = lines.next().ok_or(VerifyError::Csv {
        line: 1,
        message: "empty file".into(),
    })?;
    let mut expected = vec!["time_s".to_string()];
    for r in &program.robots {
        for j in &r.joints {
            expected.push(format!("{}.{}", r.name, j.name));
        }
    }
    let got: Vec<&str> = header.split(',').collect();
    if got != expected {
        return Err(VerifyError::Csv {
            line: 1,
            message: format!("the header is not the program's `{}`", expected.join(",")),
        });
    }
    let scale = if degrees {
        std::f64::consts::PI / 180.0
    } else {
        1.0
    };
    let mut out = Vec::new();
    for (k, l) in lines.enumerate() {
        if l.trim().is_empty() {
            continue;
        }
        let values: Result<Vec<f64>, _> = l.split(',').map(|x| x.trim().parse::<f64>()).collect();
        let values = values.map_err(|e| VerifyError::Csv {
            line: k + 2,
            message: format!("not a number: {e}"),
        })?;
        if values.len() != expected.len() || values.iter().any(|v| !v.is_finite()) {
            return Err(VerifyError::Csv {
                line: k + 2,
                message: format!("expected {} finite numbers", expected.len()),
            });
        }
        let mut positions = Vec::new();
        let mut i = 1;
        for r in &program.robots {
            positions.push(
                values[i..i + r.joints.len()]
                    .iter()
                    .map(|v| v * scale)
                    .collect(),
            );
            i += r.joints.len();
        }
        out.push(PositionSample {
            time_s: values[0],
            positions_rad: positions,
        });
    }
    Ok(out)
}

/// The samples of the program itself.
pub fn program_samples(program: &cg::ControllerProgram) -> Vec<PositionSample> {
    program
        .trajectory
        .samples
        .iter()
        .map(|s| PositionSample {
            time_s: s.time_s,
            positions_rad: s.positions_rad.clone(),
        })
        .collect()
}

/// A pose of the program as an isometry.
pub fn iso(p: &cg::Pose) -> Pose {
    let [x, y, z] = p.translation_m;
    let [rx, ry, rz] = p.rpy_rad;
    Pose::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(rx, ry, rz),
    )
}

/// The point of the grasp path `g` (entries joined by segments, linear in
/// position and slerp in rotation) nearest to `measured` among the segments
/// `segments` (segment `k` joins entries `k` and `k + 1`): its metric (the
/// larger of position and angle error, each in units of its tolerance, ≤ 1
/// within both), the errors (m, rad) and the segment.
///
/// Every segment that can beat the best so far is searched: the position
/// alone bounds the metric from below (a segment's positions form a line
/// segment), so a far segment is skipped without a search. A rim path
/// (PLATTE) turns at its corners and passes the same tool poses at other
/// times, so the nearest entry's neighbours alone are not enough.
fn nearest_on_path(
    g: &[Pose],
    measured: &Pose,
    segments: std::ops::Range<usize>,
) -> (f64, (f64, f64), usize) {
    let metric = |p: &Pose| {
        let (d, r) = pose_error(p, measured);
        (d / CHAIN_POSITION_TOLERANCE_M).max(r / CHAIN_ANGLE_TOLERANCE_RAD)
    };
    let mut best = (
        f64::INFINITY,
        (f64::INFINITY, f64::INFINITY),
        segments.start,
    );
    let consider = |p: Pose, seg: usize, best: &mut (f64, (f64, f64), usize)| {
        let m = metric(&p);
        if m < best.0 {
            *best = (m, pose_error(&p, measured), seg);
        }
    };
    for k in segments.clone() {
        consider(g[k], k, &mut best);
        consider(g[k + 1], k, &mut best);
    }
    let p = measured.translation.vector;
    for k in segments {
        let (a, b) = (g[k], g[k + 1]);
        let (pa, pb) = (a.translation.vector, b.translation.vector);
        let ab = pb - pa;
        let l = if ab.norm_squared() > 0.0 {
            ((p - pa).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let bound = (pa + ab * l - p).norm() / CHAIN_POSITION_TOLERANCE_M;
        if bound >= best.0 {
            continue;
        }
        let at = |l: f64| {
            Pose::from_parts(
                Translation3::from(pa.lerp(&pb, l)),
                a.rotation.slerp(&b.rotation, l),
            )
        };
        // Golden-section search on [0, 1].
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        let r = 0.618_033_988_749_895;
        for _ in 0..40 {
            let (x1, x2) = (hi - r * (hi - lo), lo + r * (hi - lo));
            if metric(&at(x1)) < metric(&at(x2)) {
                hi = x2;
            } else {
                lo = x1;
            }
        }
        consider(at((lo + hi) / 2.0), k, &mut best);
    }
    best
}

fn pose_error(a: &Pose, b: &Pose) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation),
    )
}

fn close(a: &cg::Pose, b: &Pose) -> bool {
    let (d, r) = pose_error(&iso(a), b);
    d < 1e-6 && r < 1e-6
}

/// The cell of the search path whose robots (names, bases, tools), object
/// and obstacles (names, poses) are the program's.
pub fn find_cell(
    program: &cg::ControllerProgram,
    search: &CellSearchPath,
) -> Result<Cell, VerifyError> {
    let mut names: Vec<String> = CellSearchPath::builtin_cells()
        .iter()
        .map(|s| s.to_string())
        .collect();
    for d in search.dirs() {
        for dir in [d.clone(), d.join("cells")] {
            if let Ok(rd) = std::fs::read_dir(&dir) {
                let mut found: Vec<String> = rd
                    .filter_map(|e| e.ok())
                    .filter_map(|e| {
                        let p = e.path();
                        (p.extension().and_then(|x| x.to_str()) == Some("toml"))
                            .then(|| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
                            .flatten()
                    })
                    .collect();
                found.sort();
                names.extend(found);
            }
        }
    }
    names.dedup();
    for name in names {
        let Ok(cell) = search.load(&name) else {
            continue;
        };
        let robots_match = program.robots.iter().all(|r| {
            cell.robot(&r.name).is_some_and(|c| {
                close(&r.world_from_base, &c.world_from_base)
                    && close(&r.flange_from_tool, &c.flange_from_tcp)
                    && c.robot.dof() == r.joints.len()
            })
        });
        let obstacles_match = cell.obstacles.len() == program.obstacles.len()
            && program.obstacles.iter().all(|o| {
                cell.obstacle(&o.name)
                    .is_some_and(|c| close(&o.world_from_obstacle, &c.world_from_obstacle))
            });
        let objects_match = program
            .objects
            .iter()
            .all(|o| cell.object(&o.name).is_some());
        if robots_match && obstacles_match && objects_match {
            return Ok(cell);
        }
    }
    Err(VerifyError::NoCell {
        robots: program
            .robots
            .iter()
            .map(|r| format!("`{}`", r.name))
            .collect::<Vec<_>>()
            .join(", "),
    })
}

/// The replay model of a program: its cell, scene and grasps.
#[derive(Debug)]
pub struct Replay {
    /// The cell.
    pub cell: Cell,
    /// Collision scene (guard layer 0).
    pub scene: TwoArmScene,
    /// Per robot: `tool_from_object` entries.
    pub grasps: [Vec<Pose>; 2],
    /// Robot names.
    pub robots: [String; 2],
    /// The object.
    pub object: String,
    /// The robot whose grasp is fixed (carries the object), if one is.
    pub carrier: usize,
    /// Kinematic states.
    pub states: [coplan_world::KinematicState; 2],
    radii: [[f64; 6]; 2],
    /// Per robot: (link index, body) of its moving links, and its tool body.
    bodies: [ArmBodies; 2],
    object_body: Option<coplan_world::BodyId>,
}

/// The moving links (link index, body) and the tool body of one arm.
type ArmBodies = (
    Vec<(usize, coplan_world::BodyId)>,
    Option<coplan_world::BodyId>,
);

/// Scratch space of [`Replay::collision`].
#[derive(Debug, Clone)]
pub struct ReplayScratch {
    placement: coplan_world::Placement,
    link_poses: Vec<Pose>,
}

fn q6(q: &[f64]) -> [f64; 6] {
    let mut out = [0.0; 6];
    for (o, v) in out.iter_mut().zip(q) {
        *o = *v;
    }
    out
}

impl Replay {
    /// Builds the replay model of `program` with the cell from `search`.
    pub fn new(
        program: &cg::ControllerProgram,
        search: &CellSearchPath,
    ) -> Result<Replay, VerifyError> {
        if program.robots.len() != 2 || program.objects.len() != 1 {
            return Err(VerifyError::Unsupported(
                "a program of two robots holding one object is needed".into(),
            ));
        }
        let cell = find_cell(program, search)?;
        let object = &program.objects[0];
        let robots = [
            program.robots[0].name.clone(),
            program.robots[1].name.clone(),
        ];
        let mut grasps: [Vec<Pose>; 2] = [Vec::new(), Vec::new()];
        for g in &object.grasps {
            if let Some(i) = robots.iter().position(|r| *r == g.robot) {
                grasps[i].push(iso(&g.tool_from_object));
            }
        }
        if grasps.iter().any(Vec::is_empty) {
            return Err(VerifyError::Unsupported(
                "both robots must hold the object (a grasp per robot)".into(),
            ));
        }
        let carrier = if grasps[0].len() == 1 { 0 } else { 1 };
        let mut states = [coplan_world::KinematicState::default(); 2];
        for i in 0..2 {
            states[i] = program.robots[i].kinematic_state.parse().map_err(|_| {
                VerifyError::Unsupported(format!(
                    "kinematic state `{}`",
                    program.robots[i].kinematic_state
                ))
            })?;
        }
        let scene = TwoArmScene::new(
            &cell,
            &object.name,
            [&robots[0], &robots[1]],
            [grasps[0][0].inverse(), grasps[1][0].inverse()],
            0.0,
        )
        .map_err(|e| VerifyError::Unsupported(e.to_string()))?;
        // Radii of action with the object's farthest point as tool extent.
        let object_radius = cell.object(&object.name).map_or(0.0, |o| {
            o.solids
                .iter()
                .map(|s| {
                    s.body_from_shape.translation.vector.norm() + s.geometry.bounding_radius_m()
                })
                .fold(0.0, f64::max)
        });
        let mut radii = [[0.0; 6]; 2];
        for i in 0..2 {
            let c = cell
                .robot(&robots[i])
                .ok_or_else(|| VerifyError::Unsupported("robot".into()))?;
            let reach = grasps[i]
                .iter()
                .map(|g| g.translation.vector.norm())
                .fold(0.0, f64::max);
            let tool = c
                .tool
                .iter()
                .map(|s| {
                    s.body_from_shape.translation.vector.norm() + s.geometry.bounding_radius_m()
                })
                .fold(0.0, f64::max);
            let extent =
                (c.flange_from_tcp.translation.vector.norm() + reach + object_radius).max(tool);
            radii[i] = c.robot.max_radii_of_action(extent);
        }
        let cs = scene.collision_scene();
        let mut bodies: [ArmBodies; 2] = Default::default();
        for i in 0..2 {
            let c = cell
                .robot(&robots[i])
                .ok_or_else(|| VerifyError::Unsupported("robot".into()))?;
            for (k, link) in c.robot.links().iter().enumerate() {
                if c.robot.link_joint_count(k) == 0 {
                    continue;
                }
                if let Some(id) = cs.body(&format!("{}/{}", robots[i], link.name)) {
                    bodies[i].0.push((k, id));
                }
            }
            bodies[i].1 = cs.body(&format!("{}/tool", robots[i]));
        }
        let object_body = cs.body(&object.name);
        Ok(Replay {
            bodies,
            object_body,
            cell,
            scene,
            grasps,
            robots,
            object: object.name.clone(),
            carrier,
            states,
            radii,
        })
    }

    /// `world_from_tcp` of robot `i` at joint positions `q`.
    pub fn world_from_tcp(&self, i: usize, q: &[f64]) -> Pose {
        let c = self.cell.robot(&self.robots[i]);
        match c {
            Some(c) => c.world_from_base * c.robot.forward(&q6(q)) * c.flange_from_tcp,
            None => Pose::identity(),
        }
    }

    /// The object pose the carrying robot gives.
    pub fn world_from_object(&self, q: &[Vec<f64>]) -> Pose {
        let i = self.carrier;
        self.world_from_tcp(i, &q[i]) * self.grasps[i][0]
    }

    /// Closed-chain error of the other robot (m, rad): distance of its
    /// effector from the nearest point of its grasp path.
    pub fn chain_error(&self, q: &[Vec<f64>]) -> (f64, f64) {
        self.chain_error_near(q, &mut None)
    }

    /// [`Replay::chain_error`] for samples in time order: `hint` holds the
    /// grasp-path segment nearest to the previous sample. The segments around
    /// it are searched first; only when none holds the chain within the
    /// tolerances is the whole path searched (so the answer is the same as
    /// the full search's whenever the chain is broken).
    pub fn chain_error_near(&self, q: &[Vec<f64>], hint: &mut Option<usize>) -> (f64, f64) {
        const AROUND: usize = 4;
        let other = 1 - self.carrier;
        let object = self.world_from_object(q);
        let measured = self.world_from_tcp(other, &q[other]).inverse() * object; // tool_from_object
        let g = &self.grasps[other];
        if g.len() == 1 {
            return pose_error(&g[0], &measured);
        }
        if let Some(h) = *hint {
            let lo = h.saturating_sub(AROUND);
            let hi = (h + AROUND + 1).min(g.len() - 1);
            let (m, err, seg) = nearest_on_path(g, &measured, lo..hi);
            if m <= 1.0 {
                *hint = Some(seg);
                return err;
            }
        }
        let (_, err, seg) = nearest_on_path(g, &measured, 0..g.len() - 1);
        *hint = Some(seg);
        err
    }

    /// A bound of how far any point moves between two joint vectors (m).
    pub fn displacement_bound_m(&self, a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
        let mut m: f64 = 0.0;
        for i in 0..2 {
            let d: f64 = a[i]
                .iter()
                .zip(&b[i])
                .zip(&self.radii[i])
                .map(|((x, y), r)| (x - y).abs() * r)
                .sum();
            m = m.max(d);
        }
        m
    }

    /// Scratch space for [`Replay::collision`].
    pub fn scratch(&self) -> ReplayScratch {
        ReplayScratch {
            placement: self.scene.collision_scene().placement(),
            link_poses: Vec::new(),
        }
    }

    /// The first colliding pair at joint vectors `q` (links and tools by
    /// forward kinematics, the object carried by the carrying robot).
    pub fn collision(
        &self,
        scratch: &mut ReplayScratch,
        q: &[Vec<f64>],
    ) -> Option<(String, String)> {
        for i in 0..2 {
            let Some(c) = self.cell.robot(&self.robots[i]) else {
                continue;
            };
            let qi = q6(&q[i]);
            c.robot.link_poses(&qi, &mut scratch.link_poses);
            for (k, id) in &self.bodies[i].0 {
                if let Some(p) = scratch.link_poses.get(*k) {
                    scratch.placement.set(*id, c.world_from_base * p);
                }
            }
            if let Some(t) = self.bodies[i].1 {
                scratch
                    .placement
                    .set(t, c.world_from_base * c.robot.forward(&qi));
            }
        }
        if let Some(o) = self.object_body {
            scratch.placement.set(o, self.world_from_object(q));
        }
        self.scene
            .collision_scene()
            .first_collision_named(&mut scratch.placement)
            .map(|p| (p.a.to_string(), p.b.to_string()))
    }

    /// Joint vectors of both robots holding the object at `world_from_object`
    /// in the program's kinematic states (grasp entries 0), if both reach it.
    pub fn closed_chain_configuration(&self, world_from_object: &Pose) -> Option<[Vec<f64>; 2]> {
        let mut out: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
        for i in 0..2 {
            let c = self.cell.robot(&self.robots[i])?;
            let world_from_tcp = world_from_object * self.grasps[i][0].inverse();
            let base_from_flange =
                c.world_from_base.inverse() * world_from_tcp * c.flange_from_tcp.inverse();
            let sol = c.robot.solve_in_state(&base_from_flange, self.states[i])?;
            out[i] = sol.q[..c.robot.dof()].to_vec();
        }
        Some(out)
    }
}

/// Verifies `samples` (the program's own, or a CSV's) of `program`.
/// `position_eps` is the rounding of the positions (rad) and `time_eps` of
/// the times (s): 5e-10 for the CSV's nine decimals, ~0 for the JSON.
pub fn verify_samples(
    program: &cg::ControllerProgram,
    samples: &[PositionSample],
    replay: &Replay,
    position_eps: f64,
    time_eps: f64,
) -> VerifyReport {
    let mut report = VerifyReport {
        task: program.task.clone(),
        cell: replay.cell.name.clone(),
        samples: samples.len(),
        duration_s: samples.last().map_or(0.0, |s| s.time_s),
        collision_checks: 0,
        max_chain_error_mm: 0.0,
        violation: None,
    };
    report.violation = check(
        program,
        samples,
        replay,
        position_eps,
        time_eps,
        &mut report,
    );
    report
}

fn check(
    program: &cg::ControllerProgram,
    samples: &[PositionSample],
    replay: &Replay,
    eps: f64,
    time_eps: f64,
    report: &mut VerifyReport,
) -> Option<Violation> {
    let rel = 1e-4;
    let mut scratch = replay.scratch();
    let mut chain_hint = None;
    for (k, s) in samples.iter().enumerate() {
        let t = s.time_s;
        // 1. Positions.
        for (r, q) in program.robots.iter().zip(&s.positions_rad) {
            for (j, v) in r.joints.iter().zip(q) {
                let tol = 1e-9 + eps;
                if *v < j.lower_rad - tol || *v > j.upper_rad + tol {
                    return Some(Violation::PositionLimit {
                        time_s: t,
                        robot: r.name.clone(),
                        joint: j.name.clone(),
                        value: *v,
                        limit: if *v < j.lower_rad {
                            j.lower_rad
                        } else {
                            j.upper_rad
                        },
                    });
                }
            }
        }
        if k >= 1 {
            let p = &samples[k - 1];
            let h = t - p.time_s;
            if h <= 0.0 {
                return Some(Violation::TimeNotIncreasing {
                    index: k,
                    time_s: t,
                });
            }
            // 2. Jumps, 3. velocities.
            for (ri, r) in program.robots.iter().enumerate() {
                for (ji, j) in r.joints.iter().enumerate() {
                    let d = s.positions_rad[ri][ji] - p.positions_rad[ri][ji];
                    let allowed = j.velocity_rad_s * h;
                    if d.abs() > 2.0 * allowed + 2.0 * eps + 1e-6 {
                        return Some(Violation::Jump {
                            time_s: t,
                            robot: r.name.clone(),
                            joint: j.name.clone(),
                            delta_rad: d.abs(),
                            dt_s: h,
                            allowed_rad: allowed,
                        });
                    }
                    let v = d.abs() / h;
                    let tol = j.velocity_rad_s * rel + 2.0 * eps / h + v * 2.0 * time_eps / h;
                    if v > j.velocity_rad_s + tol {
                        return Some(Violation::VelocityLimit {
                            time_s: t,
                            robot: r.name.clone(),
                            joint: j.name.clone(),
                            value: v,
                            limit: j.velocity_rad_s,
                        });
                    }
                }
            }
        }
        if k >= 2 {
            let (a0, a1) = (&samples[k - 2], &samples[k - 1]);
            let (h1, h2) = (a1.time_s - a0.time_s, t - a1.time_s);
            for (ri, r) in program.robots.iter().enumerate() {
                for (ji, j) in r.joints.iter().enumerate() {
                    let v1 = (a1.positions_rad[ri][ji] - a0.positions_rad[ri][ji]) / h1;
                    let v2 = (s.positions_rad[ri][ji] - a1.positions_rad[ri][ji]) / h2;
                    let a = 2.0 * (v2 - v1) / (h1 + h2);
                    let vmax = v1.abs().max(v2.abs());
                    let tol = j.acceleration_rad_s2 * rel
                        + 2.0 * (2.0 * eps / h1 + 2.0 * eps / h2) / (h1 + h2)
                        + 2.0 * (vmax * 2.0 * time_eps / h1.min(h2)) / (h1 + h2);
                    if a.abs() > j.acceleration_rad_s2 + tol {
                        return Some(Violation::AccelerationLimit {
                            time_s: t,
                            robot: r.name.clone(),
                            joint: j.name.clone(),
                            value: a.abs(),
                            limit: j.acceleration_rad_s2,
                        });
                    }
                }
            }
        }
        // 4. Closed chain.
        let (d, r) = replay.chain_error_near(&s.positions_rad, &mut chain_hint);
        report.max_chain_error_mm = report.max_chain_error_mm.max(d * 1000.0);
        if d > CHAIN_POSITION_TOLERANCE_M || r > CHAIN_ANGLE_TOLERANCE_RAD {
            return Some(Violation::ClosedChain {
                time_s: t,
                robot: replay.robots[1 - replay.carrier].clone(),
                object: replay.object.clone(),
                position_mm: d * 1000.0,
                angle_deg: r.to_degrees(),
            });
        }
        // 5. Collisions from the previous sample to this one.
        let steps = if k == 0 {
            0
        } else {
            let prev = &samples[k - 1].positions_rad;
            (replay.displacement_bound_m(prev, &s.positions_rad) / COLLISION_RESOLUTION_M)
                .ceil()
                .max(1.0) as usize
        };
        for m in 1..=steps.max(1) {
            let (q, tm) = if k == 0 {
                (s.positions_rad.clone(), t)
            } else {
                let l = m as f64 / steps as f64;
                let prev = &samples[k - 1];
                let q: Vec<Vec<f64>> = prev
                    .positions_rad
                    .iter()
                    .zip(&s.positions_rad)
                    .map(|(a, b)| a.iter().zip(b).map(|(x, y)| x + (y - x) * l).collect())
                    .collect();
                (q, prev.time_s + (t - prev.time_s) * l)
            };
            report.collision_checks += 1;
            if let Some((a, b)) = replay.collision(&mut scratch, &q) {
                return Some(Violation::Collision { time_s: tm, a, b });
            }
        }
        // 6. START.
        if k == 0 {
            if let Some(v) = endpoint(
                "START",
                t,
                &replay.world_from_object(&s.positions_rad),
                &iso(&program.objects[0].world_from_object),
            ) {
                return Some(v);
            }
        }
    }
    let last = samples.last()?;
    let goal = program.result.relations.first()?;
    let reached = replay.world_from_object(&last.positions_rad);
    let g = iso(&goal.pose);
    let direct = endpoint("GOAL", last.time_s, &reached, &g);
    let inverse = endpoint("GOAL", last.time_s, &reached, &g.inverse());
    match (direct, inverse) {
        (Some(v), Some(_)) => Some(v),
        _ => None,
    }
}

fn endpoint(which: &'static str, time_s: f64, reached: &Pose, wanted: &Pose) -> Option<Violation> {
    let (d, r) = pose_error(reached, wanted);
    (d > CHAIN_POSITION_TOLERANCE_M || r > CHAIN_ANGLE_TOLERANCE_RAD).then(|| Violation::Endpoint {
        which,
        time_s,
        position_mm: d * 1000.0,
        angle_deg: r.to_degrees(),
    })
}

/// What `coplanc verify` is given: a JSON program (its samples), or a CSV
/// with the JSON next to it (same stem).
#[derive(Clone, Debug, PartialEq)]
pub struct VerifyInput {
    /// The JSON file's text.
    pub json: String,
    /// The CSV's text, when a CSV was given.
    pub csv: Option<String>,
}

/// Verifies one input: the JSON's samples or the CSV's.
pub fn verify_input(
    input: &VerifyInput,
    search: &CellSearchPath,
    degrees: bool,
) -> Result<VerifyReport, VerifyError> {
    let program = read_program_json(&input.json)?;
    let replay = Replay::new(&program, search)?;
    match &input.csv {
        Some(csv) => {
            let samples = read_csv(csv, &program, degrees)?;
            let eps = if degrees {
                5e-10f64.to_radians()
            } else {
                5e-10
            };
            Ok(verify_samples(&program, &samples, &replay, eps, 5e-10))
        }
        None => Ok(verify_samples(
            &program,
            &program_samples(&program),
            &replay,
            1e-12,
            1e-15,
        )),
    }
}

/// Parses a RAIL program back (`coplan_codegen::rail::parse`) and compares
/// its paths point by point with the CSV joint stream of the same program
/// (radians): the same times and positions, robot `i` in group `i + 1`.
/// Returns the number of samples compared.
pub fn rail_matches_csv(
    rail: &str,
    csv: &str,
    program: &cg::ControllerProgram,
) -> Result<usize, String> {
    let parsed =
        cg::rail::parse(rail).map_err(|e| format!("the RAIL program does not parse: {e}"))?;
    let rows = read_csv(csv, program, false).map_err(|e| e.to_string())?;
    for (i, _) in program.robots.iter().enumerate() {
        let path = parsed
            .paths
            .iter()
            .find(|p| p.group == i + 1)
            .ok_or_else(|| format!("no path in group {}", i + 1))?;
        if path.points.len() != rows.len() {
            return Err(format!(
                "group {}: {} points, the CSV has {} rows",
                i + 1,
                path.points.len(),
                rows.len()
            ));
        }
        for (k, (p, r)) in path.points.iter().zip(&rows).enumerate() {
            if p.time_s != r.time_s || p.positions_rad != r.positions_rad[i] {
                return Err(format!(
                    "group {}: point {k} differs from CSV row {}",
                    i + 1,
                    k + 2
                ));
            }
        }
    }
    Ok(rows.len())
}

/// The JSON file that belongs to a CSV (`x.csv` → `x.json`).
pub fn json_next_to(csv: &Path) -> std::path::PathBuf {
    csv.with_extension("json")
}

#[cfg(test)]
mod tests;
