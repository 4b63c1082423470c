//! The planner of the thesis's chapter 6: synchronous,
//! collision-free motion of two cooperating arms that hold one object,
//! planned in the object's pose space over abstract traits.
//!
//! The crate knows nothing about URDF, collision libraries, syntax or the task
//! IR (the OMPL `StateValidityChecker`/`MotionValidator` seam): a world answers
//! "is this configuration free in this composite kinematic state", "how far did
//! any point move on this step" and "where are the joints inside their
//! limits"; why a configuration is not free comes back as the world's own data.
//!
//! # Map from the seed to the modules
//!
//! | seed | what | here |
//! |---|---|---|
//! | 6.1.1, 6.3 (2b) | configuration = object pose (free DOF) × formal time × composite kinematic state | [`space`]: [`Config`], [`StateSpace`], [`KinematicStateIndex`] |
//! | 6.4 | goal spaces of any dimension, distance, projection | [`goal`]: [`GoalSpace`] |
//! | 6.6.1 | stepwise construction under the guard layer, S1/S2, `d_max < d_schutz`, step scaling `k ≈ 0.9` | [`MotionValidator`], [`StepRule`] |
//! | 6.6.2, App. D | sliding along obstacles, translational `x = √(2dh − h²)` and rotational (SO(3)) | [`local`] (`slide`, [`local::gamma_bound`], [`local::gamma_goal`]) |
//! | 6.6.3 | potential: attraction to the goal space + joint-limit repulsion `Σ 1/((og − J)(J − ug))` | [`JointLimits`], `ctx::potential` |
//! | 6.6.4 | adaptive weighting `AG` (`u ≈ 0.6`, `o ≈ 0.9`, `n ≈ 2`) | [`local`], [`Weighting`] |
//! | 6.6.5 | bounded gradient step generation, boundary heuristic (`0.8`) | [`local`] |
//! | 6.6.6 | value constraints fix DOF, range constraints reject steps | [`StateSpace::fixed`], [`RangeConstraint`] |
//! | 6.9 | range constraints as potentials `1/margin^k`; range constraints over the whole configuration by their margins, dependent DOF, the region search | [`RangePotential`], [`region`]: [`MarginConstraint`], [`DependentDof`], [`StateSpace::settle`] |
//! | 6.7.1–6.7.2 | start→goal, goal→start, random intermediate goal spaces (rotations freed), `N` nearest, components inside goal spaces (Abb. 39/40), time monotonicity | [`global`] |
//! | 6.7.3 | one graph per admissible composite kinematic state, worked quasi-parallel | [`global`] |
//! | 6.8 | the figures: time, intermediate goal spaces, checks | [`PlanStats`] |
//! | — | shortcut post-processing (halving, then random shortcuts by arc length) keeping guard layer, joint margins and time monotonicity | [`simplify()`], after [`plan()`] ([`SimplificationOptions`]) |
//! | — | component slides: the colliding step with coordinate groups dropped when no side step is free | [`local`] ([`LocalOptions::component_slides`]) |
//! | — | intermediate goal spaces near dead ends and meeting points, state shares by START's repulsion | [`global`] ([`GlobalOptions::near_dead_end_m`], [`GlobalOptions::near_meeting_share`], [`GlobalOptions::state_share_exponent`]) |
//!
//! Ablations ([`PlannerOptions`]): [`GoalMode::Configurations`] (intermediate
//! goal configurations instead of spaces), [`Weighting::Fixed`], `sliding:
//! false`, `post_process: false`.
//!
//! # Determinism
//!
//! The same problem, world, options and seed give the same path: the random
//! numbers come from `ChaCha8Rng::seed_from_u64` (one stream per kinematic
//! state), no hash-map order is used, and the only time-dependent branch is the
//! wall-clock budget. Use [`Termination::checks`] for budgets that are
//! deterministic too.
//!
//! # A two-arm closed-chain world
//!
//! A bridge maps a configuration to the object pose `world_from_object`,
//! evaluates both effector relations at the formal time, solves both inverse
//! kinematics in the composite state, and checks limits and collisions. A
//! sketch with the arm and collision parts reduced to closures:
//!
//! ```
//! use coplan_plan::*;
//! use nalgebra::{Isometry3, Point3};
//! use std::sync::atomic::AtomicBool;
//!
//! /// Why a configuration is not free (the world's vocabulary).
//! #[derive(Debug, Clone)]
//! enum Why { NoIk { arm: usize }, JointLimit { arm: usize, joint: usize }, Collision(String) }
//!
//! struct TwoArmWorld {
//!     /// object_from_tcp of both grasps as functions of the formal time.
//!     grasp: [fn(f64) -> Isometry3<f64>; 2],
//!     /// IK of arm `i` in kinematic state `k`: joint angles of world_from_tcp.
//!     ik: fn(usize, usize, &Isometry3<f64>) -> Option<[f64; 6]>,
//!     limits: [[(f64, f64); 6]; 2],
//!     /// Radii of action `l_i` per joint (thesis 6.6.1, S2), metres.
//!     radii_m: [[f64; 6]; 2],
//!     /// Corners of the object's bounding box (object frame), for S1.
//!     corners: Vec<Point3<f64>>,
//!     collides: fn(&[[f64; 6]; 2], &Isometry3<f64>) -> Option<String>,
//! }
//!
//! impl TwoArmWorld {
//!     fn joints(&self, q: &Config, k: KinematicStateIndex) -> Result<[[f64; 6]; 2], Why> {
//!         let world_from_object = q.isometry();
//!         let mut j = [[0.0; 6]; 2];
//!         for arm in 0..2 {
//!             let world_from_tcp = world_from_object * (self.grasp[arm])(q.t);
//!             // Composite state k = k1 × k2 with four states per arm.
//!             let ki = if arm == 0 { k.0 / 4 } else { k.0 % 4 };
//!             j[arm] = (self.ik)(arm, ki, &world_from_tcp).ok_or(Why::NoIk { arm })?;
//!         }
//!         Ok(j)
//!     }
//! }
//!
//! impl ValidityChecker for TwoArmWorld {
//!     type Reason = Why;
//!     fn is_valid(&mut self, q: &Config, k: KinematicStateIndex) -> Validity<Why> {
//!         let j = match self.joints(q, k) { Ok(j) => j, Err(e) => return Validity::Invalid(e) };
//!         for arm in 0..2 {
//!             for (joint, (&v, &(lo, hi))) in j[arm].iter().zip(&self.limits[arm]).enumerate() {
//!                 if !(lo < v && v < hi) {
//!                     return Validity::Invalid(Why::JointLimit { arm, joint });
//!                 }
//!             }
//!         }
//!         match (self.collides)(&j, &q.isometry()) {
//!             Some(pair) => Validity::Invalid(Why::Collision(pair)),
//!             None => Validity::Valid,
//!         }
//!     }
//! }
//!
//! impl MotionValidator for TwoArmWorld {
//!     fn max_displacement_m(&mut self, a: &Config, b: &Config, k: KinematicStateIndex) -> f64 {
//!         // S1: the object's bounding-box corners.
//!         let (pa, pb) = (a.isometry(), b.isometry());
//!         let d_obj = self.corners.iter().map(|c| (pb * c - pa * c).norm()).fold(0.0, f64::max);
//!         // S2: Σ l_i |Δj_i| per arm.
//!         let (Ok(ja), Ok(jb)) = (self.joints(a, k), self.joints(b, k)) else { return f64::INFINITY };
//!         let d_arm = |arm: usize| -> f64 {
//!             (0..6).map(|i| self.radii_m[arm][i] * (jb[arm][i] - ja[arm][i]).abs()).sum()
//!         };
//!         d_obj.max(d_arm(0)).max(d_arm(1))
//!     }
//! }
//!
//! impl JointLimits for TwoArmWorld {
//!     fn normalized_joints(&mut self, q: &Config, k: KinematicStateIndex, out: &mut Vec<f64>) -> bool {
//!         let Ok(j) = self.joints(q, k) else { return false };
//!         for arm in 0..2 {
//!             for (v, (lo, hi)) in j[arm].iter().zip(self.limits[arm]) {
//!                 out.push((v - lo) / (hi - lo));
//!             }
//!         }
//!         true
//!     }
//! }
//!
//! // The task: TRANSPORT-like, TZ and RX, RY fixed by value constraints.
//! let space = StateSpace::new([(-1.0, 1.0), (-1.0, 1.0), (0.5, 1.5), (-3.1, 3.1), (-3.1, 3.1), (-3.1, 3.1)])
//!     .fix(Dof::Tz, 1.027).fix(Dof::Rx, 0.0).fix(Dof::Ry, 0.0);
//! let start = Config::new([0.094, -0.112, 1.027, 0.0, 0.0, 0.0], 0.0);
//! let goal = GoalSpace::configuration(&Config::new([0.094, 0.9, 1.027, 0.0, 0.0, 0.0], 1.0));
//! let problem = Problem { space, start, goal, states: (0..16).map(KinematicStateIndex).collect() };
//! # let _ = &problem;
//! // let result = plan(&problem, &mut world, &PlannerOptions::default(), 7, &AtomicBool::new(false))?;
//! ```
//!
//! The bridge's remaining work is the mapping from the task IR (object frame,
//! grasps as functions of `t`, value and range constraints, START/GOAL) to a
//! [`Problem`], and from [`PlanStatus`] reasons to diagnostics.

mod ctx;
pub mod global;
pub mod goal;
mod guard;
pub mod local;
pub mod options;
pub mod region;
pub mod result;
mod shortcut;
mod simplify;
pub mod space;
pub mod world;

pub use global::{local_plan, plan};
pub use goal::GoalSpace;
pub use guard::StepRule;
pub use local::{LocalOutcome, LocalPath, TimeDirection};
pub use options::{
    GlobalOptions, GoalMode, LocalOptions, MAX_SPLIT_DEPTH, PlannerOptions, RangePotential,
    SimplificationOptions, Termination, Weighting,
};
pub use region::{ConfigFn, DependentDof, MARGIN_TOLERANCE, MarginConstraint};
pub use result::{
    Checks, PassedGoalSpace, Path, PhaseChecks, PlanResult, PlanStats, PlanStatus, Problem,
    ProblemError,
};
pub use simplify::simplify;
pub use space::{
    COORDS, Config, Coordinate, Dof, KinematicStateIndex, POSE_DOF, RangeConstraint, StateSpace,
    TIME,
};
pub use world::{JointLimits, MotionValidator, PlanningWorld, Validity, ValidityChecker};
