//! The planner's traits for a two-arm closed-chain task (the
//! `StateValidityChecker`/`MotionValidator` seam of `coplan-plan`).
//!
//! A configuration of the planner is the object pose `world_from_object`
//! (six DOF, Paul roll–pitch–yaw as in the language) and the formal time `t`;
//! a [`KinematicStateIndex`] is an index into
//! [`TwoArmScene::composite_states`]. [`TwoArmWorld`] answers
//!
//! - validity: the scene's check ([`TwoArmScene::check_with_grasps`]) with
//!   both grasps `object_from_tcp(t)` evaluated at the configuration's time;
//! - the step measure of thesis 6.6.1: S1, the largest displacement of a corner
//!   of the object's bounding boxes (a rigid motion moves no point of a convex
//!   hull farther than its farthest vertex), and S2 per arm: by default
//!   ([`RadiiOfAction::LinkPoses`]) the largest `|Δorigin| + θ · r` of its
//!   links between the step's ends (the independent walk's bound), never
//!   more than the thesis's `Σ l_i |Δj_i|` with the configuration-independent
//!   radii of action ([`coplan_robot::Robot::max_radii_of_action`], tool
//!   included; [`RadiiOfAction::Maximal`]), revolute joint differences taken
//!   modulo 2π (the same pose of the arm);
//! - the normalised joint positions for the repulsive potential, relative to
//!   the joint limits narrowed to each arm's kinematic state
//!   ([`Robot::limits_in_state`]: the wrist and elbow singularities bound
//!   joints 5 and 3), so that the potential keeps a path, which never
//!   changes state (thesis 6.7.3), away from the singular configurations that
//!   bound its state as well as from the joint limits.
//!
//! Inverse kinematics results are cached for the last few configurations
//! (the planner measures a step and then checks its end); nothing allocates
//! per query.

use std::f64::consts::{PI, TAU};
use std::sync::Arc;

use coplan_plan::{
    Config, JointLimits, KinematicStateIndex, MotionValidator, Validity as PlanValidity,
    ValidityChecker,
};
use coplan_robot::{JointKind, JointVector, KinematicState, Robot};
use nalgebra::Point3;

use crate::anchor::{ArmAnchor, Mount};
use crate::cell::Cell;
use crate::curve::PoseCurve;
use crate::geometry::{Geometry, Solid};
use crate::pose::Pose;
use crate::scene::SceneError;
use crate::two_arm::{Reason, TwoArmScene, TwoArmScratch, Validity};

mod limits;
#[cfg(test)]
mod tests;

const CACHE: usize = 4;

/// Links per arm that [`RadiiOfAction::LinkPoses`] measures (a PUMA has 7;
/// an arm with more falls back to [`RadiiOfAction::Maximal`]).
const MAX_LINKS: usize = 12;

#[derive(Debug, Clone)]
struct ArmKinematics {
    robot: Arc<Robot>,
    base_from_world: Pose,
    tcp_from_flange: Pose,
    revolute: [bool; 6],
    dof: usize,
    radii_m: JointVector,
    tool_extent_m: f64,
    /// Per link of [`Robot::links`]: the radius of its collision shapes
    /// about its origin (the last link: at least the tool's extent).
    link_radii_m: Vec<f64>,
    lower_rad: JointVector,
    upper_rad: JointVector,
    /// Per [`KinematicState::index`]: the joint limits narrowed to the state
    /// ([`Robot::limits_in_state`]), for the repulsive potential.
    state_limits: [(JointVector, JointVector); 8],
    /// How the arm is tied to the task.
    mount: Mount,
}

impl ArmKinematics {
    /// An idle arm holds its rest joints.
    fn is_idle(&self) -> bool {
        matches!(self.mount, Mount::Rest(_))
    }
}

/// Per arm and joint: the 2π window `(lower, upper)` of a joint wider than a
/// turn, `None` for the others.
pub type ArmWindows = [[Option<(f64, f64)>; 6]; 2];

/// Which 2π windows a joint wider than a full turn is planned in (see
/// [`TwoArmWorld::with_turn_windows`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum TurnWindows {
    /// One window per composite state, centred on the joint's START angle
    /// (moved inside the limits where it would stick out): the joint turns
    /// at most ±180° from START. One planner state per composite state.
    #[default]
    AroundStart,
    /// Two windows per such joint, the lowest `[lower, lower + 2π)` and the
    /// highest `(upper − 2π, upper]` of its range, each combination of them
    /// a planner state of its own (thesis 6.7.3 plans one graph per state):
    /// the joint may turn through nearly its whole range (the PUMA's joint
    /// 6: 352° of 532°), at the price of more graphs.
    BothEnds,
}

/// A state of the planner ([`KinematicStateIndex`] indexes the world's
/// [`TwoArmWorld::planning_states`]): a composite kinematic state of the
/// scene and the turn window of every joint wider than a full turn.
///
/// The inverse kinematics answers a joint angle only modulo 2π; inside a
/// window the angle is a function of the configuration, so a path in one
/// planner state is continuous in joint space, and a joint can leave its
/// window only by a 2π jump, which no step under the guard layer makes (the
/// windows are sheets of the covering of the circle, like the thesis's
/// kinematic states are branches of the inverse kinematics).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanningState {
    /// Index into [`TwoArmScene::composite_states`].
    pub composite: usize,
    /// Both arms' kinematic states.
    pub states: [KinematicState; 2],
    /// The windows, per arm and joint (`None`: measured modulo 2π).
    pub windows: ArmWindows,
}

impl PlanningState {
    /// `"joint 6 in [-86°, 266°]"` per windowed joint of `arm`, comma
    /// separated (empty without windows).
    pub fn window_label(&self, arm: usize) -> String {
        self.windows[arm]
            .iter()
            .enumerate()
            .filter_map(|(i, w)| {
                w.map(|(lo, hi)| {
                    format!(
                        "joint {} in [{:.0}°, {:.0}°]",
                        i + 1,
                        lo.to_degrees(),
                        hi.to_degrees()
                    )
                })
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Which radii of action S2 uses (thesis 6.6.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum RadiiOfAction {
    /// The radii at both ends of the step, the larger per joint
    /// ([`coplan_robot::Robot::radii_of_action`]; the thesis's `l_i`), widened
    /// by how much a radius can change along the step (see
    /// [`TwoArmWorld::arm_displacement_m`]), so the bound holds exactly, not
    /// only to first order. Not the default: on KISTE the independent walk
    /// (`coplan-driver`'s `bridge::walk`, rigid-body bound per link) measured
    /// a step at 10.13 mm against this bound's 10 mm; the two bounds come
    /// from different geometry (bounding spheres of the links here, the
    /// collision shapes there).
    AtConfiguration,
    /// From the link poses at both ends of the step: per link
    /// `|Δorigin| + θ · r` (θ the rotation angle between the two poses, `r`
    /// the radius of the link's collision shapes about its origin; for the
    /// last link at least the tool's extent), the bound by which the
    /// independent walk (`coplan-driver`'s `bridge::walk`) re-checks every
    /// path, and never more than [`RadiiOfAction::Maximal`]'s. It bounds the
    /// displacement between the step's ends exactly, the motion in between
    /// to first order (a point on a circular arc moves monotonically away
    /// from its start over less than half a turn); a step in which a joint
    /// with a turn window moves by more than half a turn falls back to
    /// `Maximal`. The default: its steps are about 3.5 times as long as
    /// `Maximal`'s (the median of `d_max` falls to 0.25–0.3 on PLATTE,
    /// TRANSPORT and STANGE), and the planner needs 1.4–5 times fewer world
    /// queries.
    #[default]
    LinkPoses,
    /// Configuration-independent bounds
    /// ([`coplan_robot::Robot::max_radii_of_action`]; valid for steps of any
    /// size, more conservative).
    Maximal,
}

/// Counters of world queries (for statistics; the planner counts its own).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct WorldCounters {
    /// Calls of the scene's collision check.
    pub scene_checks: u64,
    /// Inverse kinematics solutions computed (both arms count one each).
    pub ik_solutions: u64,
    /// Inverse kinematics answers served from the cache.
    pub ik_cache_hits: u64,
}

/// A two-arm task as a planning world: the scene, both grasps as functions of
/// the formal time, and the guard-layer measure.
#[derive(Debug, Clone)]
pub struct TwoArmWorld<'a> {
    scene: &'a TwoArmScene,
    scratch: TwoArmScratch,
    grasps: [PoseCurve; 2],
    constant_grasps: Option<[Pose; 2]>,
    arms: [ArmKinematics; 2],
    corners: Vec<Point3<f64>>,
    cache: [(Config, usize, Option<[JointVector; 2]>); CACHE],
    cache_len: usize,
    cache_next: usize,
    counters: WorldCounters,
    radii: RadiiOfAction,
    /// Per arm: the radii of action of the last few joint vectors (a step is
    /// measured from the same configuration many times while it is scaled).
    radii_cache: [[(JointVector, JointVector); CACHE]; 2],
    radii_next: [usize; 2],
    link_cache: [[(JointVector, [Pose; MAX_LINKS]); CACHE]; 2],
    link_next: [usize; 2],
    link_scratch: Vec<Pose>,
    /// The planner's states ([`KinematicStateIndex`] indexes them): per
    /// composite state and choice of turn windows, see
    /// [`TwoArmWorld::with_turn_windows`].
    planning: Vec<PlanningState>,
}

impl<'a> TwoArmWorld<'a> {
    /// Chooses the radii of action of S2.
    pub fn with_radii(mut self, radii: RadiiOfAction) -> Self {
        self.radii = radii;
        self
    }

    /// Plans joints whose range is wider than a full turn (the PUMA's joint
    /// 6, ±266°) inside 2π windows ([`TurnWindows`]); `start` chooses the
    /// window of [`TurnWindows::AroundStart`]. Replaces the planner states:
    /// see [`TwoArmWorld::planning_states`].
    ///
    /// The inverse kinematics answers angles modulo 2π, so without windows a
    /// path could turn such a joint continuously past its limit while every
    /// configuration looks valid (the angle reported modulo 2π lies inside
    /// the limits). Inside a window the joint's angle is a function of the
    /// configuration, S2 measures it without the modulo (a crossing of the
    /// window's edge is a 2π jump, which no step under the guard layer
    /// makes). Every path of the planner is then continuous in joint space
    /// and inside the limits. The repulsive potential keeps the joint's own
    /// limits (with the window's edges as its limits STANGE's direct path was
    /// lost: 1 of 4 runs instead of 4 of 4).
    pub fn with_turn_windows(mut self, start: &Config, turns: TurnWindows) -> Self {
        let scene = self.scene;
        let mut planning = Vec::new();
        for (c, states) in scene.composite_states().iter().enumerate() {
            // START's joint vectors as the solver reports them.
            let start_joints = self.solve_states(start, *states);
            let mut variants: Vec<ArmWindows> = vec![[[None; 6]; 2]];
            for arm in 0..2 {
                let a = &self.arms[arm];
                for i in 0..a.dof {
                    let (lo, hi) = (a.lower_rad[i], a.upper_rad[i]);
                    if !a.revolute[i] || hi - lo <= TAU + 1e-9 || !lo.is_finite() || !hi.is_finite()
                    {
                        continue;
                    }
                    let choices: Vec<(f64, f64)> = match (turns, &start_joints) {
                        (TurnWindows::AroundStart, Some(j)) => {
                            // The start's angle: its turn inside the limits
                            // nearest to the middle of the range.
                            let mid = 0.5 * (lo + hi);
                            let q = mid + (j[arm][i] - mid + PI).rem_euclid(TAU) - PI;
                            let c = q.clamp(lo + PI, hi - PI);
                            vec![(c - PI, c + PI)]
                        }
                        // START is not reachable in this state: it is not
                        // admissible, the windows do not matter.
                        (TurnWindows::AroundStart, None) => continue,
                        (TurnWindows::BothEnds, _) => vec![(lo, lo + TAU), (hi - TAU, hi)],
                    };
                    variants = variants
                        .iter()
                        .flat_map(|v| {
                            choices.iter().map(move |w| {
                                let mut v = *v;
                                v[arm][i] = Some(*w);
                                v
                            })
                        })
                        .collect();
                }
            }
            planning.extend(variants.into_iter().map(|windows| PlanningState {
                composite: c,
                states: *states,
                windows,
            }));
        }
        self.planning = planning;
        self.cache_len = 0;
        self
    }

    /// Replaces the planner states (for example by those of another world
    /// of the same task, [`TwoArmWorld::planning_states`]).
    pub fn with_planning_states(mut self, states: Vec<PlanningState>) -> Self {
        self.planning = states;
        self.cache_len = 0;
        self
    }

    /// The planner's states: [`KinematicStateIndex`] `k` is
    /// `planning_states()[k]`. Without turn windows, one per composite state
    /// of the scene, in its order.
    pub fn planning_states(&self) -> &[PlanningState] {
        &self.planning
    }

    /// Moves the joints of `j` with a turn window in state `k` into it.
    fn place_in_windows(&self, k: KinematicStateIndex, j: &mut [JointVector; 2]) {
        let Some(p) = self.planning.get(k.0) else {
            return;
        };
        for (ja, wa) in j.iter_mut().zip(&p.windows) {
            for (v, win) in ja.iter_mut().zip(wa) {
                if let Some((lo, _)) = win {
                    *v = lo + (*v - lo).rem_euclid(TAU);
                }
            }
        }
    }

    /// The world of `scene` (built from `cell` for the scene's object and
    /// robots) with the arms' anchors: the curves their mounts read
    /// ([`ArmAnchor::pose_curve`]).
    pub fn anchored(
        scene: &'a TwoArmScene,
        cell: &Cell,
        anchors: &[ArmAnchor; 2],
    ) -> Result<Self, SceneError> {
        Self::new(
            scene,
            cell,
            [anchors[0].pose_curve(), anchors[1].pose_curve()],
        )
    }

    /// The world of `scene` (built from `cell` for the scene's object and
    /// robots) with the curves both arms' mounts read: for arms that carry,
    /// the grasps `object_from_tcp(t)`.
    pub fn new(
        scene: &'a TwoArmScene,
        cell: &Cell,
        grasps: [PoseCurve; 2],
    ) -> Result<Self, SceneError> {
        let names = scene.robot_names();
        let mounts = scene.mounts();
        let mut arms = Vec::with_capacity(2);
        for (name, mount) in names.into_iter().zip(mounts) {
            let r = cell.robot(name).ok_or_else(|| SceneError::UnknownRobot {
                name: name.to_string(),
            })?;
            let tool_extent_m = r.flange_from_tcp.translation.vector.norm().max(
                r.tool
                    .iter()
                    .map(|s| {
                        s.body_from_shape.translation.vector.norm() + s.geometry.bounding_radius_m()
                    })
                    .fold(0.0, f64::max),
            );
            let robot = r.robot.clone();
            let mut revolute = [false; 6];
            for (i, j) in robot.joints().iter().enumerate().take(6) {
                revolute[i] = j.kind != JointKind::Prismatic;
            }
            let (lower_rad, upper_rad) = (r.lower_rad(), r.upper_rad());
            let state_limits = KinematicState::ALL
                .map(|state| robot.limits_in_state(state, &lower_rad, &upper_rad));
            let n_links = robot.links().len();
            let link_radii_m = robot
                .links()
                .iter()
                .enumerate()
                .map(|(k, l)| {
                    // A mesh counts with 0.5 m, as in the independent walk.
                    let r = l.radius_about_origin_m(0.5);
                    if k + 1 == n_links {
                        r.max(tool_extent_m)
                    } else {
                        r
                    }
                })
                .collect();
            arms.push(ArmKinematics {
                link_radii_m,
                state_limits,
                lower_rad,
                upper_rad,
                base_from_world: r.world_from_base.inverse(),
                tcp_from_flange: r.flange_from_tcp.inverse(),
                revolute,
                dof: robot.dof().min(6),
                radii_m: robot.max_radii_of_action(tool_extent_m),
                tool_extent_m,
                robot,
                mount,
            });
        }
        let corners = if scene.has_object_body() {
            let object =
                cell.object(scene.object_name())
                    .ok_or_else(|| SceneError::UnknownObject {
                        name: scene.object_name().to_string(),
                    })?;
            bounding_corners(&object.solids)
        } else {
            Vec::new()
        };
        let constant_grasps = (grasps[0].is_constant() && grasps[1].is_constant())
            .then(|| [grasps[0].at(0.0), grasps[1].at(0.0)]);
        let arms: [ArmKinematics; 2] = [arms.remove(0), arms.remove(0)];
        Ok(TwoArmWorld {
            scratch: scene.scratch(),
            scene,
            grasps,
            constant_grasps,
            arms,
            corners,
            cache: [(Config::new([0.0; 6], 0.0), usize::MAX, None); CACHE],
            cache_len: 0,
            cache_next: 0,
            counters: WorldCounters::default(),
            radii: RadiiOfAction::default(),
            radii_cache: [[([f64::NAN; 6], [0.0; 6]); CACHE]; 2],
            radii_next: [0; 2],
            link_cache: [[([f64::NAN; 6], [Pose::identity(); MAX_LINKS]); CACHE]; 2],
            link_next: [0; 2],
            link_scratch: Vec::with_capacity(MAX_LINKS),
            planning: scene
                .composite_states()
                .iter()
                .enumerate()
                .map(|(composite, states)| PlanningState {
                    composite,
                    states: *states,
                    windows: [[None; 6]; 2],
                })
                .collect(),
        })
    }

    /// The scene.
    pub fn scene(&self) -> &'a TwoArmScene {
        self.scene
    }

    /// The corners of the object's bounding boxes (object frame), for S1.
    pub fn object_corners(&self) -> &[Point3<f64>] {
        &self.corners
    }

    /// Query counters so far.
    pub fn counters(&self) -> WorldCounters {
        self.counters
    }

    /// The composite kinematic state of a planner state index.
    pub fn states(&self, k: KinematicStateIndex) -> Option<[KinematicState; 2]> {
        self.planning.get(k.0).map(|p| p.states)
    }

    /// All planner state indices, in the order of
    /// [`TwoArmWorld::planning_states`].
    pub fn state_indices(&self) -> Vec<KinematicStateIndex> {
        (0..self.planning.len()).map(KinematicStateIndex).collect()
    }

    /// Both grasps `object_from_tcp` at formal time `t`.
    pub fn grasps_at(&self, t: f64) -> [Pose; 2] {
        match self.constant_grasps {
            Some(g) => g,
            None => [self.grasps[0].at(t), self.grasps[1].at(t)],
        }
    }

    /// The full validity check of `q` in `k`, with the joint vectors when valid.
    pub fn check(&mut self, q: &Config, k: KinematicStateIndex) -> Validity {
        let Some(states) = self.states(k) else {
            return Validity::Invalid(Reason::NoIk {
                robot: self.scene.robot_names()[0].clone(),
                state: KinematicState::ALL[0],
            });
        };
        let grasps = self.grasps_at(q.t);
        self.counters.scene_checks += 1;
        // Joint vectors solved for this configuration moments ago (the
        // planner measures a step, then checks its end): the scene checks
        // them without solving again.
        if let Some(Some(j)) = self.cached(q, k) {
            // And the link poses, when the step measure placed the links.
            let links = [self.cached_links(0, &j[0]), self.cached_links(1, &j[1])];
            let links = match links {
                [Some(a), Some(b)] => Some([
                    &self.link_cache[0][a].1[..self.arms[0].link_radii_m.len()],
                    &self.link_cache[1][b].1[..self.arms[1].link_radii_m.len()],
                ]),
                _ => None,
            };
            return match self.scene.check_joints_at(
                &mut self.scratch,
                &j,
                links,
                &q.isometry(),
                &grasps,
            ) {
                None => Validity::Valid { q: j },
                Some(reason) => Validity::Invalid(reason),
            };
        }
        match self
            .scene
            .check_with_grasps(&mut self.scratch, states, &q.isometry(), &grasps)
        {
            Validity::Valid { mut q } => {
                self.place_in_windows(k, &mut q);
                Validity::Valid { q }
            }
            invalid => invalid,
        }
    }

    /// The joint vectors of both arms at `q` in `k` (inverse kinematics only,
    /// limits not checked); `None` when an arm cannot reach its grasp.
    pub fn joints(&mut self, q: &Config, k: KinematicStateIndex) -> Option<[JointVector; 2]> {
        if let Some(j) = self.cached(q, k) {
            return j;
        }
        let j = self.solve(q, k);
        self.remember(q, k, j);
        j
    }

    /// The cached answer of [`TwoArmWorld::joints`] for `q` in `k`, if any
    /// (counted as a cache hit).
    fn cached(&mut self, q: &Config, k: KinematicStateIndex) -> Option<Option<[JointVector; 2]>> {
        let j = self.cache[..self.cache_len]
            .iter()
            .find(|(c, s, _)| *s == k.0 && c == q)
            .map(|(_, _, j)| *j)?;
        self.counters.ik_cache_hits += 1;
        Some(j)
    }

    /// Caches the joint vectors of `q` in `k` (unless they are cached).
    fn remember(&mut self, q: &Config, k: KinematicStateIndex, j: Option<[JointVector; 2]>) {
        if self.cache[..self.cache_len]
            .iter()
            .any(|(c, s, _)| *s == k.0 && c == q)
        {
            return;
        }
        self.cache[self.cache_next] = (*q, k.0, j);
        self.cache_next = (self.cache_next + 1) % CACHE;
        self.cache_len = (self.cache_len + 1).min(CACHE);
    }

    /// Both inverse kinematics at `q` in planner state `k`, joints with a
    /// turn window moved into it.
    fn solve(&mut self, q: &Config, k: KinematicStateIndex) -> Option<[JointVector; 2]> {
        let states = self.states(k)?;
        let mut out = self.solve_states(q, states)?;
        self.place_in_windows(k, &mut out);
        Some(out)
    }

    /// Both inverse kinematics at `q` in the arms' kinematic states `states`
    /// (angles as the solver reports them, no windows).
    fn solve_states(
        &mut self,
        q: &Config,
        states: [KinematicState; 2],
    ) -> Option<[JointVector; 2]> {
        let world_from_object = q.isometry();
        let grasps = self.grasps_at(q.t);
        let mut out = [[0.0; 6]; 2];
        for i in 0..2 {
            let arm = &self.arms[i];
            let base_from_flange = match arm.mount {
                Mount::Moving => {
                    arm.base_from_world * world_from_object * grasps[i] * arm.tcp_from_flange
                }
                Mount::Static => arm.base_from_world * grasps[i] * arm.tcp_from_flange,
                Mount::Rest(q) => {
                    out[i] = q;
                    continue;
                }
            };
            self.counters.ik_solutions += 1;
            out[i] = arm.robot.solve_in_state(&base_from_flange, states[i])?.q;
        }
        Some(out)
    }

    /// S1: the largest displacement of an object bounding-box corner, metres.
    pub fn object_displacement_m(&self, a: &Config, b: &Config) -> f64 {
        let (pa, pb) = (a.isometry(), b.isometry());
        self.corners
            .iter()
            .map(|c| (pb * c - pa * c).norm())
            .fold(0.0, f64::max)
    }

    /// S2 of one arm: `Σ l_i |Δj_i|`, metres.
    ///
    /// With [`RadiiOfAction::AtConfiguration`] `l_i` is the larger radius
    /// of both ends plus `2·D`, where `D = Σ L_i |Δj_i|` is the bound with the
    /// configuration-independent radii `L_i`: along the step no point and no
    /// axis moves farther than `D`, so no radius grows by more than `2·D`
    /// between the ends. The result never exceeds `D` itself (which is
    /// valid for any step).
    pub fn arm_displacement_m(&mut self, arm: usize, ja: &JointVector, jb: &JointVector) -> f64 {
        self.arm_step_m(arm, ja, jb, &[None; 6])
    }

    /// [`TwoArmWorld::arm_displacement_m`]; joints with a turn window are
    /// measured without the modulo 2π.
    fn arm_step_m(
        &mut self,
        arm: usize,
        ja: &JointVector,
        jb: &JointVector,
        windows: &[Option<(f64, f64)>; 6],
    ) -> f64 {
        let a = &self.arms[arm];
        let mut delta = [0.0; 6];
        for (i, d) in delta.iter_mut().enumerate().take(a.dof) {
            let mut v = (jb[i] - ja[i]).abs();
            if a.revolute[i] && windows[i].is_none() {
                v %= std::f64::consts::TAU;
                v = v.min(std::f64::consts::TAU - v);
            }
            *d = v;
        }
        let dof = a.dof;
        let maximal: f64 = (0..dof).map(|i| a.radii_m[i] * delta[i]).sum();
        match self.radii {
            RadiiOfAction::Maximal => maximal,
            RadiiOfAction::LinkPoses => {
                let turned = (0..dof).any(|i| windows[i].is_some() && delta[i] > PI);
                if turned || self.arms[arm].link_radii_m.len() > MAX_LINKS {
                    maximal
                } else {
                    self.link_bound_m(arm, ja, jb).min(maximal)
                }
            }
            RadiiOfAction::AtConfiguration => {
                let ra = self.radii_at(arm, ja);
                let rb = self.radii_at(arm, jb);
                let at: f64 = (0..dof)
                    .map(|i| (ra[i].max(rb[i]) + 2.0 * maximal) * delta[i])
                    .sum();
                at.min(maximal)
            }
        }
    }

    /// [`RadiiOfAction::LinkPoses`]: the largest `|Δorigin| + θ · r` over
    /// the links of `arm` between `ja` and `jb`.
    fn link_bound_m(&mut self, arm: usize, ja: &JointVector, jb: &JointVector) -> f64 {
        let a = self.link_poses_at(arm, ja, usize::MAX);
        let b = self.link_poses_at(arm, jb, a);
        let (a, b) = (&self.link_cache[arm][a].1, &self.link_cache[arm][b].1);
        let radii = &self.arms[arm].link_radii_m;
        let mut bound = 0.0f64;
        for (k, r) in radii.iter().enumerate() {
            let moved = (b[k].translation.vector - a[k].translation.vector).norm();
            // The turn between the poses (`angle_to`'s `b a⁻¹`) is
            // `(cos θ/2, sin θ/2 · axis)`, and `θ ≤ 2 tan(θ/2)`: a link whose
            // bound with that cannot exceed the largest so far is not
            // measured exactly (no `atan2`); the result is the exact
            // maximum all the same.
            let turn = b[k].rotation / a[k].rotation;
            let (s, c) = (turn.imag().norm(), turn.scalar().abs());
            if c > 0.5 && moved + 2.0 * s / c * r <= bound {
                continue;
            }
            bound = bound.max(moved + turn.angle() * r);
        }
        bound
    }

    /// The slot of `arm`'s link cache that holds [`Robot::link_poses`] at
    /// `j`: cached when `j` was measured recently, computed otherwise (into
    /// the oldest slot other than `keep`).
    fn link_poses_at(&mut self, arm: usize, j: &JointVector, keep: usize) -> usize {
        if let Some(slot) = self.cached_links(arm, j) {
            return slot;
        }
        self.arms[arm].robot.link_poses(j, &mut self.link_scratch);
        let mut slot = self.link_next[arm];
        if slot == keep {
            slot = (slot + 1) % CACHE;
        }
        let entry = &mut self.link_cache[arm][slot];
        entry.0 = *j;
        for (o, p) in entry.1.iter_mut().zip(&self.link_scratch) {
            *o = *p;
        }
        self.link_next[arm] = (slot + 1) % CACHE;
        slot
    }

    /// The slot of `arm`'s link cache that holds its link poses at `j`, if
    /// any (only arms with at most `MAX_LINKS` links are cached, and the NaN
    /// keys of empty slots never match).
    fn cached_links(&self, arm: usize, j: &JointVector) -> Option<usize> {
        if self.arms[arm].link_radii_m.len() > MAX_LINKS {
            return None;
        }
        self.link_cache[arm].iter().position(|(k, _)| k == j)
    }

    /// [`Robot::radii_of_action`] of `arm` at `j`, from the cache when `j`
    /// was measured recently (NaN keys of empty slots never match).
    fn radii_at(&mut self, arm: usize, j: &JointVector) -> JointVector {
        if let Some((_, r)) = self.radii_cache[arm].iter().find(|(k, _)| k == j) {
            return *r;
        }
        let a = &self.arms[arm];
        let r = a.robot.radii_of_action(j, a.tool_extent_m);
        let slot = self.radii_next[arm];
        self.radii_cache[arm][slot] = (*j, r);
        self.radii_next[arm] = (slot + 1) % CACHE;
        r
    }
}

impl ValidityChecker for TwoArmWorld<'_> {
    type Reason = Reason;

    fn is_valid(&mut self, q: &Config, state: KinematicStateIndex) -> PlanValidity<Reason> {
        match self.check(q, state) {
            Validity::Valid { q: j } => {
                // The check solved the IK: keep it for the next step measure.
                self.remember(q, state, Some(j));
                PlanValidity::Valid
            }
            Validity::Invalid(r) => PlanValidity::Invalid(r),
        }
    }
}

impl MotionValidator for TwoArmWorld<'_> {
    fn max_displacement_m(
        &mut self,
        from: &Config,
        to: &Config,
        state: KinematicStateIndex,
    ) -> f64 {
        let d_obj = self.object_displacement_m(from, to);
        let (Some(ja), Some(jb)) = (self.joints(from, state), self.joints(to, state)) else {
            return f64::INFINITY;
        };
        let w = self
            .planning
            .get(state.0)
            .map_or([[None; 6]; 2], |p| p.windows);
        d_obj
            .max(self.arm_step_m(0, &ja[0], &jb[0], &w[0]))
            .max(self.arm_step_m(1, &ja[1], &jb[1], &w[1]))
    }
}

/// The corners of the bounding boxes of `solids` (body frame).
pub fn bounding_corners(solids: &[Solid]) -> Vec<Point3<f64>> {
    let mut out = Vec::new();
    for s in solids {
        let (lo, hi) = match &s.geometry {
            Geometry::Box { half_extents_m } => (-*half_extents_m, *half_extents_m),
            Geometry::Cylinder { radius_m, length_m } => {
                let h = nalgebra::Vector3::new(*radius_m, *radius_m, length_m / 2.0);
                (-h, h)
            }
            Geometry::Sphere { radius_m } => {
                let h = nalgebra::Vector3::repeat(*radius_m);
                (-h, h)
            }
            Geometry::ConvexMesh { vertices_m, .. } => {
                let mut lo = nalgebra::Vector3::repeat(f64::INFINITY);
                let mut hi = -lo;
                for v in vertices_m.iter() {
                    lo = lo.inf(&v.coords);
                    hi = hi.sup(&v.coords);
                }
                (lo, hi)
            }
        };
        if !(lo.iter().all(|v| v.is_finite()) && hi.iter().all(|v| v.is_finite())) {
            continue;
        }
        for c in 0..8 {
            let p = Point3::new(
                if c & 1 == 0 { lo.x } else { hi.x },
                if c & 2 == 0 { lo.y } else { hi.y },
                if c & 4 == 0 { lo.z } else { hi.z },
            );
            out.push(s.body_from_shape * p);
        }
    }
    out
}
