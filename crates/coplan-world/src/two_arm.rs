//! The two-arm closed-chain validity check (thesis 6.1.1, 6.3 method 2b).
//!
//! A configuration is the object pose `world_from_object` plus one kinematic
//! state per arm. It is valid when both inverse kinematics exist in their
//! states, every joint lies inside its limits, and no pair of bodies (links
//! of both arms, their tools, the grasped object, the obstacles) comes closer
//! than the guard layer allows (thesis 6.6.1: arms and object inflated by
//! `d_schutz`, obstacles not).

use std::fmt;
use std::sync::Arc;

use coplan_robot::{JointVector, KinematicState, Robot};

use crate::anchor::{Mount, mount_states};
use crate::cell::{Cell, CellRobot};
use crate::geometry::Solid;
use crate::pose::Pose;
use crate::scene::{BodyId, CollisionScene, Mobility, Placement, SceneBuilder, SceneError};

/// Outcome of one validity check.
#[derive(Debug, Clone, PartialEq)]
pub enum Validity {
    /// Free: the joint vectors of both arms.
    Valid {
        q: [JointVector; 2],
    },
    Invalid(Reason),
}

impl Validity {
    pub fn is_valid(&self) -> bool {
        matches!(self, Validity::Valid { .. })
    }
}

/// Why a configuration is not free. Carries names as data (no allocation:
/// the names are shared).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Reason {
    /// The arm cannot reach its tool pose in the requested kinematic state.
    NoIk {
        robot: Arc<str>,
        state: KinematicState,
    },
    /// A joint of the solution lies outside its limits.
    JointLimit {
        robot: Arc<str>,
        joint: usize,
        joint_name: Arc<str>,
        value_rad: f64,
        limit_rad: f64,
    },
    /// Two bodies come closer than their guard layers allow.
    Collision { a: Arc<str>, b: Arc<str> },
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Reason::NoIk { robot, state } => {
                write!(f, "`{robot}` cannot reach the pose in state {state}")
            }
            Reason::JointLimit {
                robot,
                joint_name,
                value_rad,
                limit_rad,
                ..
            } => write!(
                f,
                "`{robot}` joint `{joint_name}` at {:.2}° beyond its limit {:.2}°",
                value_rad.to_degrees(),
                limit_rad.to_degrees()
            ),
            Reason::Collision { a, b } => write!(f, "`{a}` collides with `{b}`"),
        }
    }
}

#[derive(Debug, Clone)]
struct Arm {
    name: Arc<str>,
    robot: Arc<Robot>,
    world_from_base: Pose,
    base_from_world: Pose,
    tcp_from_flange: Pose,
    lower_rad: JointVector,
    upper_rad: JointVector,
    joint_names: Vec<Arc<str>>,
    /// Per link of the robot: its moving body, if it has geometry and moves.
    link_bodies: Vec<Option<BodyId>>,
    tool_body: Option<BodyId>,
    /// How the arm is tied to the task.
    mount: Mount,
    /// For an idle arm: its flange pose at rest.
    world_from_rest_flange: Pose,
}

/// Scratch space for [`TwoArmScene::check`]; make one per thread with
/// [`TwoArmScene::scratch`] and reuse it.
#[derive(Debug, Clone)]
pub struct TwoArmScratch {
    placement: Placement,
    link_poses: Vec<Pose>,
}

/// The world of one two-arm task: a cell, the grasped object, the two arms
/// and their anchors ([`crate::ArmAnchor`]). Immutable and `Sync`; see the
/// module documentation.
#[derive(Debug, Clone)]
pub struct TwoArmScene {
    scene: CollisionScene,
    arms: [Arm; 2],
    object_name: Arc<str>,
    /// The moving frame's body, when it has one.
    object_body: Option<BodyId>,
    /// Per arm the pose its mount reads, at construction.
    anchor_poses: [Pose; 2],
    composite: Vec<[KinematicState; 2]>,
}

/// The arms of a scene: names, mounts and the poses the mounts read at `t = 0`.
#[derive(Debug, Clone, Copy)]
pub struct SceneArms<'a> {
    /// The manipulators of the cell.
    pub robots: [&'a str; 2],
    /// How each is tied to the task.
    pub mounts: [Mount; 2],
    /// The pose each mount reads (a grasp, a world pose, unused at rest).
    pub poses: [Pose; 2],
}

impl TwoArmScene {
    /// Builds the scene of `cell` for `object` held by `robots` with the
    /// grasps `object_from_tcp` (the task's relations `Greifpunkt_i`:
    /// the arm's TCP in object coordinates). `d_schutz_m` is the guard layer.
    ///
    /// Allowed contacts: links of one arm joined by one joint (or rigidly),
    /// pairs of one arm that already touch at the zero configuration (the
    /// arm's structure), the object against both tools, and the cell's
    /// `allowed_contact` list.
    pub fn new(
        cell: &Cell,
        object: &str,
        robots: [&str; 2],
        object_from_tcp: [Pose; 2],
        d_schutz_m: f64,
    ) -> Result<Self, SceneError> {
        let arms = SceneArms {
            robots,
            mounts: [Mount::Moving; 2],
            poses: object_from_tcp,
        };
        Self::anchored(cell, Some(object), arms, d_schutz_m)
    }

    /// The scene of `cell` with the moving frame's body `object` (none for
    /// a moving frame without a body) and the arms tied to the task by
    /// their mounts: only a carrying arm's tool may touch the object, an
    /// idle arm is planned in the kinematic state of its rest joints alone.
    pub fn anchored(
        cell: &Cell,
        object: Option<&str>,
        arms: SceneArms<'_>,
        d_schutz_m: f64,
    ) -> Result<Self, SceneError> {
        let SceneArms {
            robots,
            mounts,
            poses: object_from_tcp,
        } = arms;
        if robots[0] == robots[1] {
            return Err(SceneError::SameRobot {
                name: robots[0].to_owned(),
            });
        }
        let cell_robots = [
            cell.robot(robots[0])
                .ok_or_else(|| SceneError::UnknownRobot {
                    name: robots[0].to_owned(),
                })?,
            cell.robot(robots[1])
                .ok_or_else(|| SceneError::UnknownRobot {
                    name: robots[1].to_owned(),
                })?,
        ];
        let cell_object = object
            .map(|name| {
                cell.object(name).ok_or_else(|| SceneError::UnknownObject {
                    name: name.to_owned(),
                })
            })
            .transpose()?;
        let mut b = SceneBuilder::new(d_schutz_m)?;

        for o in &cell.obstacles {
            b.add_body(
                o.name.as_str(),
                &o.solids,
                false,
                Mobility::Fixed {
                    world_from_body: o.world_from_obstacle,
                },
            )?;
        }
        let object_body = match (object, cell_object) {
            (Some(name), Some(o)) => Some(b.add_body(name, &o.solids, true, Mobility::Moving)?),
            _ => None,
        };
        let arm0 = add_arm(&mut b, cell_robots[0], mounts[0])?;
        let arm1 = add_arm(&mut b, cell_robots[1], mounts[1])?;
        for arm in [&arm0, &arm1] {
            if let (Some(t), Some(o), Mount::Moving) = (arm.tool_body, object_body, arm.mount) {
                b.allow(o, t);
            }
        }
        // the cell's allowed contacts
        for (x, y) in &cell.allowed_contacts {
            for bx in expand(&b, x) {
                for by in expand(&b, y) {
                    b.allow(bx, by);
                }
            }
        }
        // pairs of one arm touching at its zero configuration are structural
        for arm in [&arm0, &arm1] {
            structural_pairs(&mut b, arm, d_schutz_m)?;
        }
        let scene = b.build();
        let states1 = mount_states(cell_robots[1], &mounts[1]);
        let composite = mount_states(cell_robots[0], &mounts[0])
            .into_iter()
            .flat_map(|s0| states1.iter().map(move |s1| [s0, *s1]))
            .collect();
        Ok(TwoArmScene {
            scene,
            arms: [arm0, arm1],
            object_name: Arc::from(object.unwrap_or("")),
            object_body,
            anchor_poses: object_from_tcp,
            composite,
        })
    }

    /// Per-thread scratch space.
    pub fn scratch(&self) -> TwoArmScratch {
        let links = self
            .arms
            .iter()
            .map(|a| a.robot.links().len())
            .max()
            .unwrap_or(0);
        TwoArmScratch {
            placement: self.scene.placement(),
            link_poses: Vec::with_capacity(links),
        }
    }

    /// The underlying collision scene.
    pub fn collision_scene(&self) -> &CollisionScene {
        &self.scene
    }

    /// The same scene checked without the broad phase
    /// ([`CollisionScene::without_broad_phase`]): the reference the broad
    /// phase is tested and measured against.
    pub fn without_broad_phase(mut self) -> Self {
        self.scene = self.scene.without_broad_phase();
        self
    }

    /// Names of the two arms.
    pub fn robot_names(&self) -> [&Arc<str>; 2] {
        [&self.arms[0].name, &self.arms[1].name]
    }

    /// The robot models of the two arms.
    pub fn robots(&self) -> [&Arc<Robot>; 2] {
        [&self.arms[0].robot, &self.arms[1].robot]
    }

    /// The moving frame's body (empty when it has none).
    pub fn object_name(&self) -> &Arc<str> {
        &self.object_name
    }

    /// Whether the moving frame has a body in the scene.
    pub fn has_object_body(&self) -> bool {
        self.object_body.is_some()
    }

    /// The poses the arms' mounts read, given at construction (for arms
    /// that carry: the grasps `object_from_tcp`).
    pub fn anchor_poses(&self) -> &[Pose; 2] {
        &self.anchor_poses
    }

    /// How each arm is tied to the task.
    pub fn mounts(&self) -> [Mount; 2] {
        [self.arms[0].mount, self.arms[1].mount]
    }

    /// Every composite kinematic state `k1 × k2`, in a fixed order.
    pub fn composite_states(&self) -> &[[KinematicState; 2]] {
        &self.composite
    }

    /// `world_from_tcp` of arm `i` for an object pose, with the anchor
    /// poses of the scene.
    pub fn world_from_tcp(&self, i: usize, world_from_object: &Pose) -> Pose {
        let arm = &self.arms[i];
        arm.mount
            .world_from_tcp(world_from_object, &self.anchor_poses[i])
            .unwrap_or(arm.world_from_rest_flange * arm.tcp_from_flange.inverse())
    }

    /// The validity check with the grasps given at construction.
    /// Allocation-free after [`scratch`](Self::scratch).
    pub fn check(
        &self,
        scratch: &mut TwoArmScratch,
        states: [KinematicState; 2],
        world_from_object: &Pose,
    ) -> Validity {
        self.check_with_grasps(scratch, states, world_from_object, &self.anchor_poses)
    }

    /// The validity check with grasps for this one call (for effector relations
    /// that depend on the formal time, e.g. STANGE's `Bearbeitung`).
    pub fn check_with_grasps(
        &self,
        scratch: &mut TwoArmScratch,
        states: [KinematicState; 2],
        world_from_object: &Pose,
        object_from_tcp: &[Pose; 2],
    ) -> Validity {
        let mut q = [[0.0; 6]; 2];
        for i in 0..2 {
            let arm = &self.arms[i];
            let Some(world_from_tcp) = arm
                .mount
                .world_from_tcp(world_from_object, &object_from_tcp[i])
            else {
                // An idle arm: its rest joints, no inverse kinematics.
                if let Mount::Rest(rest) = arm.mount {
                    q[i] = rest;
                }
                if let Some(t) = arm.tool_body {
                    scratch.placement.set(t, arm.world_from_rest_flange);
                }
                continue;
            };
            let world_from_flange = world_from_tcp * arm.tcp_from_flange;
            let base_from_flange = arm.base_from_world * world_from_flange;
            let Some(sol) = arm.robot.solve_in_state(&base_from_flange, states[i]) else {
                return Validity::Invalid(Reason::NoIk {
                    robot: arm.name.clone(),
                    state: states[i],
                });
            };
            if let Some(reason) = arm.limit_violation(&sol.q) {
                return Validity::Invalid(reason);
            }
            q[i] = sol.q;
            if let Some(t) = arm.tool_body {
                scratch.placement.set(t, world_from_flange);
            }
        }
        self.place_object(scratch, world_from_object);
        match self.collide(scratch, &q) {
            Some(reason) => Validity::Invalid(reason),
            None => Validity::Valid { q },
        }
    }

    /// The validity check for joint vectors `q` already solved for
    /// `world_from_object` and the grasps `object_from_tcp` (the closed
    /// chain is the caller's promise): joint limits, then every collision
    /// pair; `None` when valid. The same answer as
    /// [`TwoArmScene::check_with_grasps`] for its own joint vectors.
    pub fn check_joints(
        &self,
        scratch: &mut TwoArmScratch,
        q: &[JointVector; 2],
        world_from_object: &Pose,
        object_from_tcp: &[Pose; 2],
    ) -> Option<Reason> {
        self.check_joints_at(scratch, q, None, world_from_object, object_from_tcp)
    }

    /// [`TwoArmScene::check_joints`] with both arms' link poses at `q`
    /// (`Robot::link_poses`, base frame) when the caller has them.
    pub fn check_joints_at(
        &self,
        scratch: &mut TwoArmScratch,
        q: &[JointVector; 2],
        base_from_links: Option<[&[Pose]; 2]>,
        world_from_object: &Pose,
        object_from_tcp: &[Pose; 2],
    ) -> Option<Reason> {
        for (i, arm) in self.arms.iter().enumerate() {
            if let Some(reason) = arm.limit_violation(&q[i]) {
                return Some(reason);
            }
            if let Some(t) = arm.tool_body {
                let world_from_flange = arm
                    .mount
                    .world_from_tcp(world_from_object, &object_from_tcp[i])
                    .map_or(arm.world_from_rest_flange, |p| p * arm.tcp_from_flange);
                scratch.placement.set(t, world_from_flange);
            }
        }
        self.place_object(scratch, world_from_object);
        match base_from_links {
            Some(links) => {
                for (arm, links) in self.arms.iter().zip(links) {
                    Self::set_links(&mut scratch.placement, arm, links);
                }
                self.first_collision(scratch)
            }
            None => self.collide(scratch, q),
        }
    }

    /// Collision test alone for given joint vectors (the tools follow the
    /// arms' forward kinematics, the object is at `world_from_object`).
    pub fn collision_only(
        &self,
        scratch: &mut TwoArmScratch,
        q: &[JointVector; 2],
        world_from_object: &Pose,
    ) -> Option<Reason> {
        self.place(scratch, q, world_from_object);
        self.scene
            .first_collision(&mut scratch.placement)
            .map(|(a, b)| Reason::Collision {
                a: self.scene.body_name(a).clone(),
                b: self.scene.body_name(b).clone(),
            })
    }

    /// Smallest distance to any tested pair for given joint vectors.
    pub fn clearance(
        &self,
        scratch: &mut TwoArmScratch,
        q: &[JointVector; 2],
        world_from_object: &Pose,
    ) -> Option<crate::scene::Clearance> {
        self.place(scratch, q, world_from_object);
        self.scene.clearance(&mut scratch.placement)
    }

    fn place(&self, scratch: &mut TwoArmScratch, q: &[JointVector; 2], world_from_object: &Pose) {
        for (arm, qi) in self.arms.iter().zip(q) {
            if let Some(t) = arm.tool_body {
                let world_from_flange = arm.world_from_base * arm.robot.forward(qi);
                scratch.placement.set(t, world_from_flange);
            }
        }
        self.place_links(scratch, q);
        self.place_object(scratch, world_from_object);
    }

    fn place_object(&self, scratch: &mut TwoArmScratch, world_from_object: &Pose) {
        if let Some(o) = self.object_body {
            scratch.placement.set(o, *world_from_object);
        }
    }

    /// Places the link bodies of both arms at the joint vectors `q`.
    fn place_links(&self, scratch: &mut TwoArmScratch, q: &[JointVector; 2]) {
        for (arm, qi) in self.arms.iter().zip(q) {
            arm.robot.link_poses(qi, &mut scratch.link_poses);
            Self::set_links(&mut scratch.placement, arm, &scratch.link_poses);
        }
    }

    fn set_links(placement: &mut Placement, arm: &Arm, base_from_links: &[Pose]) {
        for (body, base_from_link) in arm.link_bodies.iter().zip(base_from_links) {
            if let Some(body) = body {
                placement.set(*body, arm.world_from_base * base_from_link);
            }
        }
    }

    fn collide(&self, scratch: &mut TwoArmScratch, q: &[JointVector; 2]) -> Option<Reason> {
        self.place_links(scratch, q);
        self.first_collision(scratch)
    }

    fn first_collision(&self, scratch: &mut TwoArmScratch) -> Option<Reason> {
        self.scene
            .first_collision_after_update(&mut scratch.placement)
            .map(|(a, b)| Reason::Collision {
                a: self.scene.body_name(a).clone(),
                b: self.scene.body_name(b).clone(),
            })
    }

    /// Checks every composite kinematic state; appends `(states, validity)` to `out`.
    pub fn check_all_states(
        &self,
        scratch: &mut TwoArmScratch,
        world_from_object: &Pose,
        out: &mut Vec<([KinematicState; 2], Validity)>,
    ) {
        for states in &self.composite {
            out.push((*states, self.check(scratch, *states, world_from_object)));
        }
    }

    /// Whether some composite kinematic state is valid (stops at the first).
    pub fn any_state_valid(&self, scratch: &mut TwoArmScratch, world_from_object: &Pose) -> bool {
        self.composite
            .iter()
            .any(|s| self.check(scratch, *s, world_from_object).is_valid())
    }
}

impl Arm {
    fn limit_violation(&self, q: &JointVector) -> Option<Reason> {
        let dof = self.robot.dof();
        for (j, ((v, lo), hi)) in q
            .iter()
            .zip(&self.lower_rad)
            .zip(&self.upper_rad)
            .take(dof)
            .enumerate()
        {
            let (v, lo, hi) = (*v, *lo, *hi);
            if v < lo - coplan_robot::LIMIT_TOLERANCE || v > hi + coplan_robot::LIMIT_TOLERANCE {
                return Some(Reason::JointLimit {
                    robot: self.name.clone(),
                    joint: j,
                    joint_name: self.joint_names[j].clone(),
                    value_rad: v,
                    limit_rad: if v < lo { lo } else { hi },
                });
            }
        }
        None
    }
}

fn add_arm(b: &mut SceneBuilder, r: &CellRobot, mount: Mount) -> Result<Arm, SceneError> {
    let robot = r.robot.clone();
    let mut link_poses = Vec::new();
    robot.link_poses(&[0.0; 6], &mut link_poses);
    let mut link_bodies = Vec::new();
    for (k, link) in robot.links().iter().enumerate() {
        let mut solids = Vec::new();
        for c in &link.collision {
            let geometry =
                crate::collide::robot_geometry(&c.geometry).ok_or_else(|| SceneError::BadLink {
                    robot: r.name.clone(),
                    link: link.name.clone(),
                    message:
                        "mesh collision geometry in a URDF is not supported yet; use primitives"
                            .to_owned(),
                })?;
            solids.push(Solid {
                body_from_shape: c.link_from_shape,
                geometry,
            });
        }
        if solids.is_empty() {
            link_bodies.push(None);
            continue;
        }
        let name = format!("{}/{}", r.name, link.name);
        if robot.link_joint_count(k) == 0 {
            // moves with no joint: fixed at the base
            b.add_body(
                name,
                &solids,
                true,
                Mobility::Fixed {
                    world_from_body: r.world_from_base * link_poses[k],
                },
            )?;
            link_bodies.push(None);
        } else {
            link_bodies.push(Some(b.add_body(name, &solids, true, Mobility::Moving)?));
        }
    }
    let tool_body = if r.tool.is_empty() {
        None
    } else {
        Some(b.add_body(format!("{}/tool", r.name), &r.tool, true, Mobility::Moving)?)
    };
    let dof = robot.dof();
    // links of one arm joined by at most one joint never collide with each other
    let mut ids: Vec<(usize, BodyId)> = Vec::new();
    for (k, _) in robot.links().iter().enumerate() {
        let name = format!("{}/{}", r.name, robot.links()[k].name);
        if let Some(id) = b.body(&name) {
            ids.push((robot.link_joint_count(k), id));
        }
    }
    if let Some(t) = tool_body {
        ids.push((dof, t));
    }
    for (i, (fi, bi)) in ids.iter().enumerate() {
        for (fj, bj) in ids.iter().skip(i + 1) {
            if fi.abs_diff(*fj) <= 2 {
                b.allow(*bi, *bj);
            }
        }
    }
    Ok(Arm {
        name: Arc::from(r.name.as_str()),
        world_from_base: r.world_from_base,
        base_from_world: r.world_from_base.inverse(),
        tcp_from_flange: r.flange_from_tcp.inverse(),
        lower_rad: r.lower_rad(),
        upper_rad: r.upper_rad(),
        joint_names: robot
            .joints()
            .iter()
            .map(|j| Arc::from(j.name.as_str()))
            .collect(),
        link_bodies,
        tool_body,
        world_from_rest_flange: match mount {
            Mount::Rest(q) => r.world_from_base * robot.forward(&q),
            _ => Pose::identity(),
        },
        mount,
        robot,
    })
}

/// Expands a cell body name: a bare robot name means all its bodies.
fn expand(b: &SceneBuilder, name: &str) -> Vec<BodyId> {
    if let Some(id) = b.body(name) {
        return vec![id];
    }
    let prefix = format!("{name}/");
    b.body_names()
        .enumerate()
        .filter(|(_, n)| n.starts_with(&prefix))
        .map(|(i, _)| BodyId(i as u32))
        .collect()
}

/// Allows pairs of one arm that touch at its zero configuration.
fn structural_pairs(b: &mut SceneBuilder, arm: &Arm, d_schutz_m: f64) -> Result<(), SceneError> {
    let mut probe = SceneBuilder::new(d_schutz_m)?;
    let mut link_poses = Vec::new();
    arm.robot.link_poses(&[0.0; 6], &mut link_poses);
    let mut map = Vec::new();
    for (k, link) in arm.robot.links().iter().enumerate() {
        let solids: Vec<Solid> = link
            .collision
            .iter()
            .filter_map(|c| {
                crate::collide::robot_geometry(&c.geometry).map(|geometry| Solid {
                    body_from_shape: c.link_from_shape,
                    geometry,
                })
            })
            .collect();
        let name = format!("{}/{}", arm.name, link.name);
        if solids.is_empty() || b.body(&name).is_none() {
            continue;
        }
        let id = probe.add_body(name.as_str(), &solids, true, Mobility::Moving)?;
        map.push((id, b.body(&name), arm.world_from_base * link_poses[k]));
    }
    let scene = probe.build();
    let mut pl = scene.placement();
    for (id, _, pose) in &map {
        pl.set(*id, *pose);
    }
    let mut hits = Vec::new();
    scene.all_collisions(&mut pl, &mut hits);
    for (x, y) in hits {
        let bx = map.iter().find(|m| m.0 == x).and_then(|m| m.1);
        let by = map.iter().find(|m| m.0 == y).and_then(|m| m.1);
        if let (Some(bx), Some(by)) = (bx, by) {
            b.allow(bx, by);
        }
    }
    Ok(())
}
