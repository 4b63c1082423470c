//! The planner bridge: checked task IR + cell → planning problem → plan →
//! diagnostics.
//!
//! [`PlanningTask::new`] turns the [`PlanningSpec`] of a plannable task into
//! - the two-arm collision scene of the cell ([`TwoArmScene`]) for the task's
//!   object and the manipulators of its two effector chains;
//! - both grasps `object_from_tcp(t)` as [`PoseCurve`]s: every relation of an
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
mod failure;
mod ranges;
mod verdict;
pub mod walk;

pub use verdict::planning_verdict;

use std::path::Path as FsPath;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use coplan_diagnostics::{Diagnostic, Span};
use coplan_plan::{
    Config, Coordinate, Dof, GoalSpace, KinematicStateIndex, PlanResult, PlannerOptions, Problem,
    ProblemError, StateSpace,
};
use coplan_sema::ir::{
    At, BinOp, Expr, ExprKind, FrameRole, InterpolationKind, Plannability, PlanningSpec, Relation,
    RelationId, TaskIr,
};
use coplan_world::{
    Cell, CellError, CellSearchPath, Interpolation, KinematicState, PlanningState, Pose, PoseCurve,
    Reason, TurnWindows, TwoArmScene, TwoArmWorld,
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
}

/// A plannable task bound to its cell.
#[derive(Debug)]
pub struct PlanningTask {
    /// The cell.
    pub cell: Cell,
    /// The collision scene with the grasps at `t = 0`.
    pub scene: TwoArmScene,
    /// `object_from_tcp(t)` of both arms, in the order of [`Self::robots`].
    pub grasps: [PoseCurve; 2],
    /// The planning problem.
    pub problem: Problem,
    /// The manipulators (scene order).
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
        if spec.effector_chains.len() != 2 {
            return Err(vec![unsupported(
                rel.edge_span,
                "the planner needs two effector chains",
            )]);
        }
        let mut grasps = Vec::new();
        let mut effector_relations: [Vec<(Span, String)>; 2] = [Vec::new(), Vec::new()];
        for (arm, chain) in spec.effector_chains.iter().enumerate() {
            let mut curves = Vec::new();
            // The chain runs effector → … → object; object_from_effector is
            // the product of the relations from the object end.
            for &(r, against) in chain.relations.iter().rev() {
                let relation = &ir.relations[r];
                effector_relations[arm].push((relation.edge_span, relation.name.clone()));
                match relation_curve(relation, r) {
                    Ok(c) => curves.push(if against { c.inverse() } else { c }),
                    Err(d) => errors.push(d),
                }
            }
            grasps.push(PoseCurve::product(curves));
        }
        let robots = [
            spec.effector_chains[0].manipulator.clone(),
            spec.effector_chains[1].manipulator.clone(),
        ];
        let problem = match object_problem(ir, spec, rel, spec.object_relation, &cell) {
            Ok(p) => Some(p),
            Err(mut d) => {
                errors.append(&mut d);
                None
            }
        };
        if !errors.is_empty() {
            return Err(errors);
        }
        let Some(mut problem) = problem else {
            return Err(errors);
        };
        let grasps: [PoseCurve; 2] = [grasps.remove(0), grasps.remove(0)];
        // Constant grasps and no range on `t`: formal time means nothing to
        // the world, the planner times the path by its length afterwards.
        let time_independent = grasps.iter().all(PoseCurve::is_constant)
            && !problem
                .space
                .ranges
                .iter()
                .any(|r| r.coordinate == Coordinate::Time);
        problem.space.time_independent = time_independent;
        let d_schutz_m = cell.guard_layer_m;
        let scene = TwoArmScene::new(
            &cell,
            &object,
            [&robots[0], &robots[1]],
            [grasps[0].at(0.0), grasps[1].at(0.0)],
            d_schutz_m,
        )
        .map_err(|e| {
            vec![Diagnostic::error(
                codes::SETUP_ERROR.code,
                rel.edge_span,
                format!(
                    "the collision world of `{}` cannot be built: {e}",
                    cell.name
                ),
            )]
        })?;
        let turn_rad = grasps.iter().map(total_turn_rad).fold(0.0, f64::max);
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
            grasps,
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
            },
            turn_windows,
            planning_states: Vec::new(),
        };
        // The world must build too (object in the cell, robots known); it
        // decides the planner states.
        let planning_states = TwoArmWorld::new(&task.scene, &task.cell, task.grasps.clone())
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
            TwoArmWorld::new(&self.scene, &self.cell, self.grasps.clone())?
                .with_planning_states(self.planning_states.clone()),
        )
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

/// `value` of pose DOF `i`; a rotation more than half a turn from the
/// start's becomes the same orientation nearest to it, since the planner
/// compares angles as coordinates.
fn orientation_near(i: usize, start: &[f64; 6], value: f64) -> f64 {
    let d = value - start[i];
    if !Dof::ALL[i].is_rotational() || (-std::f64::consts::PI < d && d <= std::f64::consts::PI) {
        value
    } else {
        start[i] + coplan_values::wrap_angle(d)
    }
}

/// The object part of the problem: space, start, goal space, states.
fn object_problem(
    ir: &TaskIr,
    spec: &PlanningSpec,
    rel: &Relation,
    rel_id: RelationId,
    cell: &Cell,
) -> Result<Problem, Vec<Diagnostic>> {
    let mut errors = Vec::new();
    let c = &rel.constraints;
    let inverted = spec.object_relation_inverted;
    let dofs = |p: Option<&coplan_sema::ir::PoseConstraint>,
                iso: Option<nalgebra::Isometry3<f64>>|
     -> Option<[f64; 6]> {
        if !inverted {
            if let Some(d) = p.and_then(|p| p.dofs_si) {
                return Some(d);
            }
        }
        iso.map(|i| Config::from_isometry(&i, 0.0).pose)
    };
    let Some(start) = dofs(c.start.as_ref(), Some(spec.world_from_object_start)) else {
        return Err(vec![unsupported(rel.span, "START is not a constant pose")]);
    };
    let goal = dofs(c.goal.as_ref(), spec.world_from_object_goal)
        .map(|g| std::array::from_fn(|i| orientation_near(i, &start, g[i])));
    if c.goal.is_some() && goal.is_none() {
        errors.push(unsupported(
            c.goal.as_ref().map_or(rel.span, |g| g.span),
            "GOAL is not a constant pose",
        ));
    }
    let mut space = StateSpace::new(bounds(cell, &start, goal.as_ref()));
    let mut goal_space = match goal {
        Some(g) => GoalSpace::configuration(&Config::new(g, 1.0)),
        None => GoalSpace::at_time(1.0),
    };
    if inverted && (!spec.value_constraints.is_empty() || !spec.range_constraints.is_empty()) {
        errors.push(inverted_constraint(ir, spec, rel));
    } else {
        for v in &spec.value_constraints {
            let dof = Dof::ALL[v.dof.index()];
            let value = orientation_near(dof.index(), &start, v.value_si);
            match v.at {
                At::Always => space = space.fix(dof, value),
                At::End => goal_space = goal_space.with(Coordinate::Pose(dof), value),
                At::Start => {}
            }
        }
        for r in &spec.range_constraints {
            match ranges::range_constraint(ir, r, rel_id) {
                Ok(rc) => space = space.with_range(rc),
                Err(why) => errors.push(unsupported(r.span, why)),
            }
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    let mut start_q = Config::new(start, 0.0);
    space.apply_fixed(&mut start_q);
    let states = Vec::new();
    Ok(Problem {
        space,
        start: start_q,
        goal: goal_space,
        states,
    })
}

/// `CP5005` at the first value or range constraint of an object relation
/// written `Welt -> Obj`: its DOF are the world's in object coordinates.
fn inverted_constraint(ir: &TaskIr, spec: &PlanningSpec, rel: &Relation) -> Diagnostic {
    let first = spec
        .value_constraints
        .iter()
        .map(|v| (v.span, format!("the value of `{}`", v.dof)))
        .chain(spec.range_constraints.iter().map(|r| {
            let what = match &r.quantity.kind {
                ExprKind::Dof { dof, .. } => format!("the range on `{dof}`"),
                _ => "a range".to_string(),
            };
            (r.span, what)
        }))
        .min_by_key(|(span, _)| span.start);
    let (span, what) = first.unwrap_or((rel.edge_span, "a constraint".into()));
    unsupported(
        span,
        format!(
            "{what} in `{}` bounds the world's pose in the object's coordinates, since the relation is written `{} -> {}`: the planner takes value and range constraints on the object's pose",
            rel.name, ir.frames[rel.source].name, ir.frames[rel.target].name
        ),
    )
    .with_label(rel.edge_span, "written against the object here")
    .with_help(format!(
        "write the relation as `{} -> {}`",
        ir.frames[rel.target].name, ir.frames[rel.source].name
    ))
}

/// Sampling box of the object position: the cell's workspace cube (both arms
/// reach it), START and GOAL, with a margin of 0.2 m; rotations in (−π, π].
fn bounds(cell: &Cell, start: &[f64; 6], goal: Option<&[f64; 6]>) -> [(f64, f64); 6] {
    let mut lo = [start[0], start[1], start[2]];
    let mut hi = lo;
    let mut grow = |p: [f64; 3]| {
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    };
    if let Some(w) = &cell.workspace {
        grow([w.min_m.x, w.min_m.y, w.min_m.z]);
        grow([w.max_m.x, w.max_m.y, w.max_m.z]);
    }
    if let Some(g) = goal {
        grow([g[0], g[1], g[2]]);
    }
    let m = 0.2;
    let pi = std::f64::consts::PI;
    [
        (lo[0] - m, hi[0] + m),
        (lo[1] - m, hi[1] + m),
        (lo[2] - m, hi[2] + m),
        (-pi, pi),
        (-pi, pi),
        (-pi, pi),
    ]
}

/// `target_from_source(t)` of a fully determined relation.
#[allow(clippy::result_large_err)]
fn relation_curve(r: &Relation, _id: RelationId) -> Result<PoseCurve, Diagnostic> {
    let c = &r.constraints;
    if let Some(f) = &c.fixed {
        return f
            .target_from_source
            .map(PoseCurve::Fixed)
            .ok_or_else(|| unsupported(f.span, "the FIXED pose is not constant"));
    }
    if let Some(i) = &c.interpolation {
        let mut supports = Vec::with_capacity(i.poses.len());
        for p in &i.poses {
            supports.push(
                p.dofs_si
                    .ok_or_else(|| unsupported(p.span, "a support pose is not constant"))?,
            );
        }
        let kind = match i.kind {
            InterpolationKind::Linear => Interpolation::Linear,
            InterpolationKind::Quadratic => Interpolation::Quadratic,
            InterpolationKind::Cubic => Interpolation::Cubic,
            _ => Interpolation::Spline,
        };
        return Ok(PoseCurve::interpolated(kind, &supports));
    }
    // Six DOF, each a value or a function of t.
    let mut exprs: [Option<Expr>; 6] = Default::default();
    let mut values: [Option<f64>; 6] = [None; 6];
    for v in &c.values {
        if v.at == At::Always {
            values[v.dof.index()] = Some(v.value_si);
        }
    }
    for f in &c.functions {
        if f.at == At::Always {
            if let Err(span) = evaluable(&f.value) {
                return Err(unsupported(
                    span,
                    format!(
                        "`{}` of `{}` must be a function of `t` and constants for planning",
                        f.dof.as_str(),
                        r.name
                    ),
                ));
            }
            exprs[f.dof.index()] = Some(f.value.clone());
        }
    }
    for i in 0..6 {
        if values[i].is_none() && exprs[i].is_none() {
            return Err(unsupported(
                r.span,
                format!(
                    "`{}` of `{}` is not determined",
                    coplan_sema::ir::Dof::ALL[i].as_str(),
                    r.name
                ),
            ));
        }
    }
    if exprs.iter().all(Option::is_none) {
        let d: [f64; 6] = std::array::from_fn(|i| values[i].unwrap_or(0.0));
        return Ok(PoseCurve::Fixed(coplan_world::pose_from_dofs(&d)));
    }
    let exprs = Arc::new(exprs);
    Ok(PoseCurve::Dofs(Arc::new(move |t| {
        std::array::from_fn(|i| match (&exprs[i], values[i]) {
            (Some(e), _) => eval(e, t),
            (None, Some(v)) => v,
            (None, None) => 0.0,
        })
    })))
}

/// Whether `e` uses only constants, `t`, arithmetic and the built-in functions.
fn evaluable(e: &Expr) -> Result<(), Span> {
    match &e.kind {
        ExprKind::Number { .. } | ExprKind::Time => Ok(()),
        ExprKind::Neg(x) | ExprKind::Function { arg: x, .. } => evaluable(x),
        ExprKind::Binary { first, rest } => {
            evaluable(first)?;
            for step in rest {
                match step.op {
                    BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div => evaluable(&step.right)?,
                    _ => return Err(step.span),
                }
            }
            Ok(())
        }
        _ => Err(e.span),
    }
}

fn eval(e: &Expr, t: f64) -> f64 {
    match &e.kind {
        ExprKind::Number { value_si, .. } => *value_si,
        ExprKind::Time => t,
        ExprKind::Neg(x) => -eval(x, t),
        ExprKind::Binary { first, rest } => rest.iter().fold(eval(first, t), |a, step| {
            let b = eval(&step.right, t);
            match step.op {
                BinOp::Add => a + b,
                BinOp::Sub => a - b,
                BinOp::Mul => a * b,
                BinOp::Div => a / b,
                _ => f64::NAN,
            }
        }),
        ExprKind::Function { function, arg } => {
            let x = eval(arg, t);
            function.apply(x)
        }
        _ => f64::NAN,
    }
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
