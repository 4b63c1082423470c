//! The replay model of a program: its cell's collision scene (guard layer
//! 0), the grasps, and the forward kinematics of both arms.

// Loops over the two arms index several per-arm arrays at once.
#![allow(clippy::needless_range_loop)]

use coplan_codegen as cg;
use coplan_world::{
    Cell, CellSearchPath, Mount, Pose, SceneArms, TwoArmScene, closed_chain_error, joint_vector,
    second_tcp_from_object,
};

use super::VerifyError;
use super::cell::{find_cell, iso};
use super::grasp_path::nearest_on_path;

/// The replay model of a program: its cell, scene and grasps.
#[derive(Debug)]
pub struct Replay {
    /// The cell.
    pub cell: Cell,
    /// Collision scene (guard layer 0).
    pub scene: TwoArmScene,
    /// Per robot: `tool_from_object` entries (none for an idle robot).
    pub grasps: [Vec<Pose>; 2],
    /// The robot that holds no grasp, if one does not: idle at the cell's
    /// rest joints, which it must hold still.
    pub idle: Option<usize>,
    /// Robot names.
    pub robots: [String; 2],
    /// The object.
    pub object: String,
    /// The robot whose grasp is fixed (carries the object), if one is.
    pub carrier: usize,
    /// Kinematic states.
    pub states: [coplan_world::KinematicState; 2],
    /// Per robot: its joints with the limits of its URDF and cell (never the
    /// program's own, which are only what the program says of itself).
    pub limits: [Vec<cg::JointSetup>; 2],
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
        if grasps.iter().all(Vec::is_empty) {
            return Err(VerifyError::Unsupported(
                "a robot must hold the object (a grasp)".into(),
            ));
        }
        let idle = grasps.iter().position(Vec::is_empty);
        let carrier = match idle {
            Some(i) => 1 - i,
            None if grasps[0].len() == 1 => 0,
            None => 1,
        };
        let mut states = [coplan_world::KinematicState::default(); 2];
        for i in 0..2 {
            states[i] = program.robots[i].kinematic_state.parse().map_err(|_| {
                VerifyError::Unsupported(format!(
                    "kinematic state `{}`",
                    program.robots[i].kinematic_state
                ))
            })?;
        }
        let mount = |i: usize| match grasps[i].first() {
            Some(_) => Ok(Mount::Moving),
            None => cell
                .robot(&robots[i])
                .map(|r| Mount::Rest(r.rest_rad))
                .ok_or_else(|| VerifyError::Unsupported(format!("robot `{}`", robots[i]))),
        };
        let arms = SceneArms {
            robots: [&robots[0], &robots[1]],
            mounts: [mount(0)?, mount(1)?],
            poses: [0, 1].map(|i| grasps[i].first().map_or(Pose::identity(), Pose::inverse)),
        };
        let scene = TwoArmScene::anchored(&cell, Some(&object.name), arms, 0.0)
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
        let limits = [
            cell_limits(&cell, &robots[0])?,
            cell_limits(&cell, &robots[1])?,
        ];
        Ok(Replay {
            limits,
            bodies,
            object_body,
            cell,
            scene,
            grasps,
            idle,
            robots,
            object: object.name.clone(),
            carrier,
            states,
            radii,
        })
    }

    /// `world_from_tcp` of robot `i` at joint positions `q`.
    pub fn world_from_tcp(&self, i: usize, q: &[f64]) -> Pose {
        self.cell
            .robot(&self.robots[i])
            .map_or_else(Pose::identity, |c| c.world_from_tcp(q))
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
        let (carrier, other) = (self.carrier, 1 - self.carrier);
        let tcp = [
            self.world_from_tcp(carrier, &q[carrier]),
            self.world_from_tcp(other, &q[other]),
        ];
        if self.idle == Some(other) {
            let rest = self.rest_tcp(other);
            let e = coplan_world::PoseError::between(&tcp[1], &rest);
            return (e.position_m, e.angle_rad);
        }
        let g = &self.grasps[other];
        if g.len() == 1 {
            let e = closed_chain_error([&tcp[0], &tcp[1]], [&self.grasps[carrier][0], &g[0]]);
            return (e.position_m, e.angle_rad);
        }
        let measured = second_tcp_from_object([&tcp[0], &tcp[1]], &self.grasps[carrier][0]);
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

    /// The idle robot `i`'s tool at its rest joints.
    fn rest_tcp(&self, i: usize) -> Pose {
        self.cell
            .robot(&self.robots[i])
            .map_or_else(Pose::identity, |c| c.world_from_tcp(&c.rest_rad))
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

    /// Places every moving body at joint vectors `q` (links and tools by
    /// forward kinematics, the object carried by the carrying robot).
    fn place(&self, scratch: &mut ReplayScratch, q: &[Vec<f64>]) {
        for i in 0..2 {
            let Some(c) = self.cell.robot(&self.robots[i]) else {
                continue;
            };
            let qi = joint_vector(&q[i]);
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
    }

    /// The first colliding pair at joint vectors `q`.
    pub fn collision(
        &self,
        scratch: &mut ReplayScratch,
        q: &[Vec<f64>],
    ) -> Option<(String, String)> {
        self.place(scratch, q);
        self.scene
            .collision_scene()
            .first_collision_named(&mut scratch.placement)
            .map(|p| (p.a.to_string(), p.b.to_string()))
    }

    /// The smallest distance between any tested pair at joint vectors `q`
    /// (m), `None` when the scene tests no pairs.
    pub fn clearance_m(&self, scratch: &mut ReplayScratch, q: &[Vec<f64>]) -> Option<f64> {
        self.place(scratch, q);
        self.scene
            .collision_scene()
            .clearance(&mut scratch.placement)
            .map(|c| c.distance_m)
    }

    /// Joint vectors of both robots holding the object at `world_from_object`
    /// in the program's kinematic states (grasp entries 0), if both reach it.
    pub fn closed_chain_configuration(&self, world_from_object: &Pose) -> Option<[Vec<f64>; 2]> {
        let mut out: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
        for i in 0..2 {
            let c = self.cell.robot(&self.robots[i])?;
            if self.idle == Some(i) {
                out[i] = c.rest_rad[..c.robot.dof()].to_vec();
                continue;
            }
            let world_from_tcp = world_from_object * self.grasps[i][0].inverse();
            let sol = c
                .robot
                .solve_in_state(&c.base_from_flange(&world_from_tcp), self.states[i])?;
            out[i] = sol.q[..c.robot.dof()].to_vec();
        }
        Some(out)
    }
}

/// The joints of `robot` with the limits of the cell (the URDF's, then the
/// cell's overrides); an acceleration limit is needed, as the build needs it.
fn cell_limits(cell: &Cell, robot: &str) -> Result<Vec<cg::JointSetup>, VerifyError> {
    let c = cell
        .robot(robot)
        .ok_or_else(|| VerifyError::Unsupported(format!("no robot `{robot}` in the cell")))?;
    c.robot
        .joints()
        .iter()
        .zip(&c.limits)
        .map(|(j, l)| {
            let a = l.acceleration_rad_s2.ok_or_else(|| {
                VerifyError::Unsupported(format!(
                    "joint `{}` of `{robot}` has no acceleration limit in the cell `{}`",
                    j.name, cell.name
                ))
            })?;
            Ok(cg::JointSetup {
                name: j.name.clone(),
                lower_rad: l.lower_rad,
                upper_rad: l.upper_rad,
                velocity_rad_s: l.velocity_rad_s,
                acceleration_rad_s2: a,
            })
        })
        .collect()
}
