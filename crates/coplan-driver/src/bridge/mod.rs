//! The planner bridge: checked task IR + cell → planning problem → plan →
//! diagnostics.
//!
//! [`PlanningTask::new`] turns the [`PlanningSpec`](coplan_sema::ir::PlanningSpec) of a plannable task into
//! - the two-arm collision scene of the cell ([`TwoArmScene`]) for the task's
//!   object and the manipulators of its two effector chains;
//! - the arms' anchors ([`ArmAnchor`]): a cell manipulator the task does not
//!   name is idle at its rest joints; each effector's grasp
//!   `object_from_tcp(t)` is a [`PoseCurve`]: every relation of an
//!   effector chain (FIXED, `LINEAR/QUADRATIC/CUBIC/SPLINE_INTERPOLATED`, or
//!   six DOF given by values and functions of `t`), composed along the chain
//!   and inverted where the chain runs against a relation;
//! - the [`Problem`]: START at `t = 0`; value constraints of the object
//!   relation fix their DOF (`DOF(1) = c` selects it in the goal space); range
//!   constraints on the relation's own DOF; the goal space is GOAL at `t = 1`
//!   or, without a GOAL, "any configuration at `t = 1`"; every composite
//!   kinematic state of the two arms is a candidate (the planner keeps those
//!   in which START is free);
//! - the turn windows of joints wider than a full turn
//!   ([`coplan_world::TurnWindows`]): around START, or — when a grasp turns
//!   by more than half a turn over the formal time, as PLATTE's tool frame
//!   does (270° about the plate's normal) — the lowest and the highest 2π
//!   window of each such joint, each combination a planner state of its own
//!   ([`PlanningTask::planning_states`]).
//!
//! [`PlanningTask::plan`] runs `coplan-plan` over a [`TwoArmWorld`], and
//! [`PlanningTask::failure_diagnostics`] turns an unsuccessful status into
//! `CP5xxx` diagnostics at the responsible relation. [`walk`] re-validates a
//! returned path independently of the planner.

pub mod codes;
mod curves;
pub mod dependent;
mod determined;
mod failure;
mod geometry;
pub mod nominal;
mod problem;
mod ranges;
mod region;
mod verdict;
pub mod walk;

pub use verdict::planning_verdict;

use std::path::Path as FsPath;
use std::sync::atomic::AtomicBool;

use coplan_diagnostics::{Diagnostic, Span};
use coplan_plan::{
    Config, Coordinate, KinematicStateIndex, PlanResult, PlannerOptions, Problem, ProblemError,
};
use coplan_sema::ir::{FrameRole, Plannability, TaskIr};
use coplan_world::{
    ArmAnchor, Cell, CellError, CellSearchPath, KinematicState, PlanningState, Pose, PoseCurve,
    Reason, SceneArms, TurnWindows, TwoArmScene, TwoArmWorld,
};

/// Where the planning problem came from in the source, for diagnostics.
#[derive(Debug, Clone)]
pub struct Sources {
    /// The object–world relation's name (its edge in the graph).
    pub object_relation: Span,
    /// Its START pose.
    pub start: Span,
    /// Its GOAL pose, if any.
    pub goal: Option<Span>,
    /// Per arm: the relations of its effector chain (name spans) and names.
    pub effector_relations: [Vec<(Span, String)>; 2],
    /// The object relation's name.
    pub object_relation_name: String,
    /// The support poses of a prescribed (interpolated) object motion.
    pub motion_supports: Vec<Span>,
}

/// A plannable task bound to its cell.
#[derive(Debug)]
pub struct PlanningTask {
    /// The cell.
    pub cell: Cell,
    /// The collision scene with the anchors at `t = 0`.
    pub scene: TwoArmScene,
    /// How both arms are tied to the task, in the order of [`Self::robots`]:
    /// a grasp `object_from_tcp(t)` for an arm of an effector chain, the
    /// rest joints for an arm the task does not name.
    pub anchors: [ArmAnchor; 2],
    /// The planning problem.
    pub problem: Problem,
    /// The manipulators (scene order): the task's effectors, then an idle
    /// arm of the cell.
    pub robots: [String; 2],
    /// The cell object.
    pub object: String,
    /// The guard layer `d_schutz` of the cell, metres.
    pub d_schutz_m: f64,
    /// Source locations.
    pub sources: Sources,
    /// Which turn windows the planner states use.
    pub turn_windows: TurnWindows,
    /// The planner's states: composite kinematic state and turn windows
    /// ([`KinematicStateIndex`] `k` is `planning_states[k]`).
    pub planning_states: Vec<PlanningState>,
    /// `world_from_object(t)` when the object relation prescribes the
    /// motion: it is followed instead of searched.
    pub trajectory: Option<PoseCurve>,
}

/// A grasp that turns by more than this in total over `t ∈ [0, 1]` may need
/// a wrist joint to turn by more than the ±180° around START of
/// [`TurnWindows::AroundStart`].
const HALF_TURN_RAD: f64 = std::f64::consts::PI;

/// The total angle a curve's orientation travels over `t ∈ [0, 1]` (sampled
/// at 1024 steps; the angle between consecutive samples summed).
pub fn total_turn_rad(curve: &PoseCurve) -> f64 {
    const STEPS: usize = 1024;
    let mut total = 0.0;
    let mut prev = curve.at(0.0);
    for i in 1..=STEPS {
        let p = curve.at(i as f64 / STEPS as f64);
        total += prev.rotation.angle_to(&p.rotation);
        prev = p;
    }
    total
}

/// Loads the cell named by a task's ENVIRONMENT the way `check` finds it.
pub fn load_cell(
    name: &str,
    task_path: Option<&FsPath>,
    search: &CellSearchPath,
) -> Result<Cell, CellError> {
    let search = match task_path.and_then(FsPath::parent) {
        Some(dir) => {
            let dir = if dir.as_os_str().is_empty() {
                FsPath::new(".")
            } else {
                dir
            };
            search.clone().discover_from(dir)?
        }
        None => search.clone(),
    };
    search.load(name)
}

fn unsupported(span: Span, message: impl Into<String>) -> Diagnostic {
    Diagnostic::error(codes::UNSUPPORTED.code, span, message)
}

impl PlanningTask {
    /// Builds the planning problem of a checked, plannable task in `cell`.
    /// Every problem is a diagnostic (`CP5005`, `CP5006`).
    pub fn new(ir: &TaskIr, cell: Cell) -> Result<PlanningTask, Vec<Diagnostic>> {
        let Plannability::Plannable(spec) = &ir.plannability else {
            return Err(vec![]);
        };
        let rel = &ir.relations[spec.object_relation];
        let mut errors = Vec::new();
        let object = match &ir.frames[spec.object].role {
            FrameRole::Object { cell_object } => cell_object.clone(),
            _ => ir.frames[spec.object].name.clone(),
        };
        let mut grasps = Vec::new();
        let mut effector_relations: [Vec<(Span, String)>; 2] = [Vec::new(), Vec::new()];
        for (arm, chain) in spec.effector_chains.iter().enumerate() {
            let mut curves = Vec::new();
            // The chain runs effector → … → object; object_from_effector is
            // the product of the relations from the object end.
            for &(r, against) in chain.relations.iter().rev() {
                let relation = &ir.relations[r];
                effector_relations[arm].push((relation.edge_span, relation.name.clone()));
                match curves::relation_curve(relation, r) {
                    Ok(c) => curves.push(if against { c.inverse() } else { c }),
                    Err(d) => errors.push(d),
                }
            }
            grasps.push(PoseCurve::product(curves));
        }
        let (robots, anchors) = arms_of(spec, grasps, &cell, rel.edge_span)?;
        // Per robot the relations of its chain (none for an idle arm).
        let effector_relations = robots.clone().map(|r| {
            spec.effector_chains
                .iter()
                .position(|c| c.manipulator == r)
                .map(|i| std::mem::take(&mut effector_relations[i]))
                .unwrap_or_default()
        });
        let (trajectory, problem) = match determined::problem_of(ir, spec, rel, &cell) {
            Ok((c, p)) => (c, Some(p)),
            Err(mut d) => {
                errors.append(&mut d);
                (None, None)
            }
        };
        if !errors.is_empty() {
            return Err(errors);
        }
        let Some(mut problem) = problem else {
            return Err(errors);
        };
        let curves = anchors.clone().map(|a| a.pose_curve());
        // Constant anchors and no range on `t`: formal time means nothing to
        // the world, the planner times the path by its length afterwards.
        let space = &problem.space;
        let time_independent = curves.iter().all(PoseCurve::is_constant)
            && trajectory.is_none()
            && !space
                .ranges
                .iter()
                .any(|r| r.coordinate == Coordinate::Time)
            && !space.margins.iter().any(|m| m.time_dependent)
            && !space.dependent.iter().any(|d| d.time_dependent);
        problem.space.time_independent = time_independent;
        let d_schutz_m = cell.guard_layer_m;
        let arms = SceneArms {
            robots: [&robots[0], &robots[1]],
            mounts: [anchors[0].mount(), anchors[1].mount()],
            poses: [curves[0].at(0.0), curves[1].at(0.0)],
        };
        let scene = TwoArmScene::anchored(&cell, Some(&object), arms, d_schutz_m).map_err(|e| {
            vec![Diagnostic::error(
                codes::SETUP_ERROR.code,
                rel.edge_span,
                format!(
                    "the collision world of `{}` cannot be built: {e}",
                    cell.name
                ),
            )]
        })?;
        let turn_rad = curves
            .iter()
            .chain(&trajectory)
            .map(total_turn_rad)
            .fold(0.0, f64::max);
        // A grasp that turns with the formal time: the object has to turn
        // along, driven only by the descent towards the goal's time and the
        // joint-limit repulsion, so the turn, measured in the metric, is kept
        // to at most half the formal-time axis (decision 0004).
        let space = &mut problem.space;
        if turn_rad * space.rotation_scale_m_per_rad > 0.5 * space.time_scale_m {
            space.rotation_scale_m_per_rad = 0.5 * space.time_scale_m / turn_rad;
        }
        let turn_windows = if turn_rad > HALF_TURN_RAD {
            TurnWindows::BothEnds
        } else {
            TurnWindows::AroundStart
        };
        let start = rel.constraints.start.as_ref().map_or(rel.span, |p| p.span);
        let goal = rel.constraints.goal.as_ref().map(|p| p.span);
        let mut task = PlanningTask {
            cell,
            scene,
            anchors,
            problem,
            robots,
            object,
            d_schutz_m,
            sources: Sources {
                object_relation: rel.edge_span,
                start,
                goal,
                effector_relations,
                object_relation_name: rel.name.clone(),
                motion_supports: rel
                    .constraints
                    .interpolation
                    .iter()
                    .flat_map(|i| i.poses.iter().map(|p| p.span))
                    .collect(),
            },
            turn_windows,
            planning_states: Vec::new(),
            trajectory,
        };
        // The world must build too (object in the cell, robots known); it
        // decides the planner states.
        let planning_states = TwoArmWorld::anchored(&task.scene, &task.cell, &task.anchors)
            .map(|w| {
                w.with_turn_windows(&task.problem.start, turn_windows)
                    .planning_states()
                    .to_vec()
            })
            .map_err(|e| {
                vec![Diagnostic::error(
                    codes::SETUP_ERROR.code,
                    rel.edge_span,
                    format!("the planning world cannot be built: {e}"),
                )]
            })?;
        task.problem.states = (0..planning_states.len())
            .map(KinematicStateIndex)
            .collect();
        task.planning_states = planning_states;
        Ok(task)
    }

    /// The planning world over the scene (one per planning thread).
    pub fn world(&self) -> Result<TwoArmWorld<'_>, coplan_world::SceneError> {
        Ok(
            TwoArmWorld::anchored(&self.scene, &self.cell, &self.anchors)?
                .with_planning_states(self.planning_states.clone()),
        )
    }

    /// The poses the scene's check takes at formal time `t`
    /// ([`TwoArmScene::check_with_grasps`]): per arm its grasp, or the
    /// identity for an idle arm.
    pub fn anchor_poses(&self, t: f64) -> [Pose; 2] {
        [0, 1].map(|arm| match &self.anchors[arm] {
            ArmAnchor::Carried(c) | ArmAnchor::Placed(c) => c.at(t),
            ArmAnchor::Rest(_) => Pose::identity(),
        })
    }

    /// `world_from_tcp` of `arm` at configuration `q` (the object's pose
    /// and the formal time).
    pub fn world_from_tcp(&self, arm: usize, q: &Config) -> Pose {
        self.world_from_tcp_at(arm, &q.isometry(), q.t)
    }

    /// `world_from_tcp` of `arm` with the object at `world_from_object` at
    /// formal time `t`.
    pub fn world_from_tcp_at(&self, arm: usize, world_from_object: &Pose, t: f64) -> Pose {
        match self.cell.robot(&self.robots[arm]) {
            Some(r) => self.anchors[arm].world_from_tcp(r, world_from_object, t),
            None => Pose::identity(),
        }
    }

    /// The scene's arms: names, mounts and anchor poses at `t = 0`.
    pub fn scene_arms(&self) -> SceneArms<'_> {
        SceneArms {
            robots: [&self.robots[0], &self.robots[1]],
            mounts: self.scene.mounts(),
            poses: *self.scene.anchor_poses(),
        }
    }

    /// The first arm that carries the object (whose tool pose gives it).
    pub fn carrier(&self) -> Option<usize> {
        self.anchors.iter().position(ArmAnchor::is_carried)
    }

    /// The object's pose from the carrying arm's tool pose `world_from_tcp`
    /// at formal time `t` (the tool pose itself when no arm carries it).
    pub fn world_from_object_by_tool(&self, world_from_tcp: &Pose, t: f64) -> Pose {
        match self.carrier().map(|arm| &self.anchors[arm]) {
            Some(ArmAnchor::Carried(grasp)) => world_from_tcp * grasp.at(t).inverse(),
            _ => *world_from_tcp,
        }
    }

    /// Both arms' kinematic states of planner state `k`.
    pub fn kinematic_states(&self, k: KinematicStateIndex) -> Option<[KinematicState; 2]> {
        self.planning_states.get(k.0).map(|p| p.states)
    }

    /// Planner options for this task: the defaults with the cell's guard layer.
    pub fn default_options(&self) -> PlannerOptions {
        let mut options = PlannerOptions::default();
        options.local.d_schutz_m = self.d_schutz_m;
        options
    }

    /// Plans with `options` (its `d_schutz_m` should be the task's) and
    /// simplifies the path found.
    pub fn plan(
        &self,
        options: &PlannerOptions,
        seed: u64,
        cancel: &AtomicBool,
    ) -> Result<PlanResult<Reason>, ProblemError> {
        let mut world = match self.world() {
            Ok(w) => w,
            Err(_) => return Err(ProblemError::NoKinematicStates),
        };
        let mut result = coplan_plan::plan(&self.problem, &mut world, options, seed, cancel)?;
        coplan_plan::simplify(
            &self.problem,
            &mut world,
            options,
            seed,
            cancel,
            &mut result,
        );
        Ok(result)
    }

    /// `Puma_1 right/above/noflip × Puma_2 left/below/flip`.
    /// With turn windows other than around START, each arm's windowed
    /// joints follow in parentheses:
    /// `Puma_1 right/above/flip (joint 6 in [-266°, 94°]) × …`.
    pub fn state_name(&self, k: KinematicStateIndex) -> String {
        let Some(p) = self.planning_states.get(k.0) else {
            return format!("state {}", k.0);
        };
        let arm = |i: usize| {
            let label = p.window_label(i);
            if self.turn_windows == TurnWindows::AroundStart || label.is_empty() {
                format!("{} {}", self.robots[i], p.states[i])
            } else {
                format!("{} {} ({label})", self.robots[i], p.states[i])
            }
        };
        format!("{} × {}", arm(0), arm(1))
    }
}

/// The robots of the program and their anchors: the effector chains'
/// manipulators with their grasps, and where the task names one effector,
/// the cell's other manipulator, idle at its rest joints.
fn arms_of(
    spec: &coplan_sema::ir::PlanningSpec,
    grasps: Vec<PoseCurve>,
    cell: &Cell,
    at: Span,
) -> Result<([String; 2], [ArmAnchor; 2]), Vec<Diagnostic>> {
    let mut named: Vec<(String, ArmAnchor)> = spec
        .effector_chains
        .iter()
        .zip(grasps)
        .map(|(chain, g)| (chain.manipulator.clone(), ArmAnchor::Carried(g)))
        .collect();
    if named.len() == 1 {
        let idle: Vec<_> = cell
            .robots
            .iter()
            .filter(|r| r.name != named[0].0)
            .collect();
        let [idle] = idle[..] else {
            return Err(vec![unsupported(
                at,
                format!(
                    "the cell `{}` has {} manipulators: a task of one effector is planned in a cell of two, the other one idle",
                    cell.name,
                    cell.robots.len()
                ),
            )]);
        };
        named.push((idle.name.clone(), ArmAnchor::Rest(idle.rest_rad)));
        // The program lists the robots in the cell's order.
        if cell.robots.first().is_some_and(|r| r.name == idle.name) {
            named.swap(0, 1);
        }
    }
    let [(r0, a0), (r1, a1)]: [(String, ArmAnchor); 2] = named.try_into().map_err(|_| {
        vec![unsupported(
            at,
            "the planner needs one or two effector chains",
        )]
    })?;
    Ok(([r0, r1], [a0, a1]))
}

/// The pose of the object at a configuration.
pub fn world_from_object(q: &Config) -> Pose {
    q.isometry()
}

/// The planning task of a checked task text, or the diagnostics that say why
/// there is none: the check's errors, the plannability verdict (`CP5001`), a
/// missing or broken cell, or a constraint the bridge cannot express.
pub fn prepare(
    analysis: &crate::Analysis,
    task_path: Option<&FsPath>,
    search: &CellSearchPath,
) -> Result<PlanningTask, Vec<Diagnostic>> {
    let Some(ir) = &analysis.ir else {
        return Err(analysis.diagnostics.clone());
    };
    if analysis.has_errors() {
        return Err(analysis.diagnostics.clone());
    }
    if !ir.plannability.is_plannable() {
        let mut d: Vec<Diagnostic> = analysis
            .diagnostics
            .iter()
            .filter(|d| d.code.code.starts_with("CP5"))
            .cloned()
            .collect();
        if d.is_empty() {
            d = analysis.diagnostics.clone();
        }
        return Err(d);
    }
    let span = analysis
        .parse
        .ast
        .environment
        .as_ref()
        .map_or(Span::empty(0), |e| e.span);
    let Some(env) = ir.environment.as_deref() else {
        return Err(vec![Diagnostic::error(
            codes::SETUP_ERROR.code,
            span,
            "the task names no ENVIRONMENT: there is no cell to plan in",
        )]);
    };
    if analysis.environment.is_none() {
        let mut d = analysis.diagnostics.clone();
        d.push(Diagnostic::error(
            codes::SETUP_ERROR.code,
            span,
            format!("no cell named `{env}`: there is no world to plan in"),
        ));
        return Err(d);
    }
    let cell = load_cell(env, task_path, search).map_err(|e| {
        vec![Diagnostic::error(
            crate::CELL_ERROR.code,
            span,
            format!("the cell `{env}` cannot be loaded: {e}"),
        )]
    })?;
    PlanningTask::new(ir, cell)
}

impl PlanningTask {
    /// The validity checks a straight traversal of `path` at guard-layer
    /// resolution needs: per step `⌈d_max / d_schutz⌉` (at least one), plus
    /// the start. The numerator of the check efficiency of `coplanc bench`.
    pub fn traversal_checks(&self, path: &coplan_plan::Path) -> u64 {
        use coplan_plan::MotionValidator as _;
        let Ok(mut world) = self.world() else {
            return 0;
        };
        let mut n = 1u64;
        for w in path.configs.windows(2) {
            let d = world.max_displacement_m(&w[0], &w[1], path.state);
            n += if d.is_finite() {
                ((d / self.d_schutz_m).ceil() as u64).max(1)
            } else {
                1
            };
        }
        n
    }
}
