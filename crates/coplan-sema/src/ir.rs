//! The checked task IR: `A = (F, B, C, TB)` of thesis chapter 4 with every
//! constraint typed and every quantity in SI units (m, rad, s, N, Nm).
//!
//! Conventions:
//! - A relation `R : A -> B` is the pose of `A` in `B`'s coordinates; its
//!   transforms are named `target_from_source` (`ᴮT_A`).
//! - Poses are [`Isometry3<f64>`] with Paul's roll-pitch-yaw,
//!   `T = Trans(x, y, z) · Rot(z, RZ) · Rot(y, RY) · Rot(x, RX)`; millimetres and
//!   degrees are converted once, by [`coplan_values::pose_from_dofs`].
//! - Frames and relations are referred to by index ([`FrameId`], [`RelationId`]).
//! - Every item keeps the byte [`Span`] of the source it came from, so later
//!   phases (planner, time scaling, code generation) report at the right place.

use coplan_diagnostics::Span;
pub use coplan_syntax::ast::{CompareOp, FrameKind, InterpolationKind};
pub use coplan_syntax::builtins::{Component, Function, RealTimeKind, SetPointKind};
pub use coplan_values::Dof;
/// The SI pose conversion under its former name.
use nalgebra::Isometry3;
use serde::Serialize;

/// Index into [`TaskIr::frames`].
pub type FrameId = usize;
/// Index into [`TaskIr::relations`].
pub type RelationId = usize;

/// A checked task.
#[derive(Clone, Debug, Default, Serialize)]
pub struct TaskIr {
    /// `TASK:`.
    pub name: Option<String>,
    /// `ENVIRONMENT:`.
    pub environment: Option<String>,
    /// The frames F: declared ones in declaration order, then the world if it
    /// is used without being declared.
    pub frames: Vec<Frame>,
    /// The relations B, in graph order.
    pub relations: Vec<Relation>,
    /// The global constraint (typed), if any.
    pub global_constraint: Option<Condition>,
    /// All single termination conditions of all relations.
    pub single_terminations: Vec<SingleTermination>,
    /// The overall termination conditions TB (with the implicit `OK : T = 1`
    /// last when no overall condition is written).
    pub overall_terminations: Vec<OverallTermination>,
    /// The real variables (free parameters) with their uses.
    pub real_variables: Vec<RealVariable>,
    /// The graph with its implicit edges and closed chains.
    pub graph: TaskGraph,
    /// Whether the planner can plan the task (LANGUAGE.md §3).
    pub plannability: Plannability,
}

impl TaskIr {
    /// The frame called `name`.
    pub fn frame_id(&self, name: &str) -> Option<FrameId> {
        self.frames.iter().position(|f| f.name == name)
    }

    /// The relation called `name`.
    pub fn relation_id(&self, name: &str) -> Option<RelationId> {
        self.relations.iter().position(|r| r.name == name)
    }
}

/// A coordinate frame.
#[derive(Clone, Debug, Serialize)]
pub struct Frame {
    /// Its name.
    pub name: String,
    /// Effector (thick rounded), object (thin rounded), auxiliary (rectangle).
    pub kind: FrameKind,
    /// The declaration (for an undeclared world: its first use).
    pub span: Span,
    /// What the frame is in the cell.
    pub role: FrameRole,
}

/// What a frame stands for.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum FrameRole {
    /// `Welt` / `World`.
    World,
    /// The tool centre point of a manipulator of the cell.
    Effector {
        /// The manipulator's name in the cell.
        manipulator: String,
    },
    /// The origin frame of a cell object.
    Object {
        /// The object's name in the cell.
        cell_object: String,
    },
    /// An auxiliary frame that no relation positions: a named frame of a cell object.
    NamedFrame {
        /// The object it belongs to (`None` when no environment was available).
        object: Option<String>,
        /// Its fixed pose in the object's frame (SI), when known.
        object_from_frame: Option<Isometry3<f64>>,
        /// Its pose in the world when the cell fixes the object (an obstacle).
        world_from_frame: Option<Isometry3<f64>>,
    },
    /// A task frame, model frame, …: positioned by the task's relations.
    Auxiliary,
}

/// A relation (edge) with its constraints.
#[derive(Clone, Debug, Serialize)]
pub struct Relation {
    /// Its name.
    pub name: String,
    /// The edge `R : A -> B` in the graph.
    pub edge_span: Span,
    /// The description in `RELATIONS` (the edge when there is none).
    pub span: Span,
    /// `A`: the frame whose pose the relation describes.
    pub source: FrameId,
    /// `B`: the reference frame.
    pub target: FrameId,
    /// True when `RELATIONS` has an entry (possibly empty) for it.
    pub described: bool,
    /// The constraint IR.
    pub constraints: RelationConstraints,
    /// Indices into [`TaskIr::single_terminations`].
    pub terminations: Vec<usize>,
}

impl Relation {
    /// True when the transform is given for every t by FIXED, an interpolation,
    /// or a value/function of t for all six DOF (LANGUAGE.md §3).
    pub fn is_fully_determined(&self) -> bool {
        let c = &self.constraints;
        c.fixed.is_some() || c.interpolation.is_some() || c.determined_dofs().iter().all(|d| *d)
    }

    /// True when the transform is known for every t: fully determined, or
    /// a sensor-guided nominal ([`Relation::held_from_start`]).
    pub fn is_determined(&self) -> bool {
        self.is_fully_determined() || self.held_from_start().is_some()
    }

    /// A sensor-guided nominal (the 6.9 class): a constant START whose
    /// other constraints are values or functions of t for every t, force or
    /// torque set-points, `TRACK`, `SPEED(dof) = 0` and real-time limits.
    /// Every DOF not given for every t is held at its START value in the
    /// nominal path (the controller's compliance moves it at run time). The
    /// START pose's six values (SI), or `None`.
    pub fn held_from_start(&self) -> Option<[f64; 6]> {
        let c = &self.constraints;
        let start = c.start.as_ref()?;
        start.target_from_source?;
        let geometric_only_start = c.fixed.is_none()
            && c.goal.is_none()
            && c.interpolation.is_none()
            && c.ranges.is_empty()
            && c.other.is_empty()
            && c.values.iter().all(|v| v.at == At::Always)
            && c.functions.iter().all(|f| f.at == At::Always);
        let holds = c.real_time.iter().all(|r| match r.kind {
            RealTimeKind::Speed => r.dof.is_some() && r.value_si == Some(0.0),
            RealTimeKind::Duration | RealTimeKind::Acceleration => true,
        });
        (geometric_only_start && holds)
            .then_some(start.dofs_si)
            .flatten()
    }

    /// True when the transform changes with t (interpolated, or a function of t).
    pub fn is_time_dependent(&self) -> bool {
        let c = &self.constraints;
        c.interpolation.is_some() || c.functions.iter().any(|f| f.depends_on_t)
    }
}

/// When a DOF selector is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum At {
    /// `(t)` or no argument: for every t.
    Always,
    /// `(0)`: at the start.
    Start,
    /// `(1)`: at the end.
    End,
}

/// The constraints of one relation, sorted by what the later phases need.
/// Only the top-level `AND` conjuncts are sorted into the lists; a conjunct
/// with `OR` or `NOT` goes to [`other`](Self::other) unchanged (typed).
#[derive(Clone, Debug, Default, Serialize)]
pub struct RelationConstraints {
    /// `FIXED : (…)` or a bare pose: `target_from_source` for every t.
    pub fixed: Option<PoseConstraint>,
    /// `START : (…)`: `target_from_source` at t = 0.
    pub start: Option<PoseConstraint>,
    /// `GOAL : (…)`: `target_from_source` at t = 1.
    pub goal: Option<PoseConstraint>,
    /// `…_INTERPOLATED`: the prescribed motion.
    pub interpolation: Option<InterpolationIr>,
    /// `DOF = constant` (also `DOF(0)`, `DOF(1)`): value constraints, SI.
    pub values: Vec<ValueConstraint>,
    /// `DOF = expression` that is not a constant (a function of t or of real variables).
    pub functions: Vec<DofFunction>,
    /// Bounds on a quantity (`RX < 10`, `DIST(…) IN [20, 30] cm`).
    pub ranges: Vec<RangeConstraint>,
    /// `DURATION`, `SPEED`, `ACCELERATION`.
    pub real_time: Vec<RealTimeConstraint>,
    /// `FORCE(dof)` / `TORQUE(dof)`.
    pub set_points: Vec<SetPoint>,
    /// `TRACK(dof)`.
    pub track: Vec<TrackDof>,
    /// Conjuncts with `OR`/`NOT` and comparisons of other shapes.
    pub other: Vec<Condition>,
    /// The whole constraint as a typed tree.
    pub condition: Option<Condition>,
}

impl RelationConstraints {
    /// For each DOF: is it given for every t by a value or a function of t?
    pub fn determined_dofs(&self) -> [bool; 6] {
        let mut out = [false; 6];
        for v in &self.values {
            if v.at == At::Always {
                out[v.dof.index()] = true;
            }
        }
        for f in &self.functions {
            if f.at == At::Always {
                out[f.dof.index()] = true;
            }
        }
        out
    }
}

/// A constant pose.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PoseConstraint {
    /// The pose, `None` when an element is not a constant (a real variable).
    pub target_from_source: Option<Isometry3<f64>>,
    /// The six values as written, converted to m and rad.
    pub dofs_si: Option<[f64; 6]>,
    /// The pose literal.
    pub span: Span,
}

/// An interpolated motion.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InterpolationIr {
    /// Linear, quadratic, cubic, spline.
    pub kind: InterpolationKind,
    /// The support poses, in order.
    pub poses: Vec<PoseConstraint>,
    /// The whole block.
    pub span: Span,
}

/// `DOF = constant`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ValueConstraint {
    /// Which DOF.
    pub dof: Dof,
    /// For every t, or at t = 0 / t = 1.
    pub at: At,
    /// The value in m or rad.
    pub value_si: f64,
    /// The comparison.
    pub span: Span,
}

/// `DOF = expression` (a function of t and/or of real variables).
#[derive(Clone, Debug, Serialize)]
pub struct DofFunction {
    /// Which DOF.
    pub dof: Dof,
    /// For every t, or at t = 0 / t = 1.
    pub at: At,
    /// The value (SI, typed; may contain `t` and real variables).
    pub value: Expr,
    /// True when `t` occurs in it.
    pub depends_on_t: bool,
    /// The comparison.
    pub span: Span,
}

/// One end of an interval.
#[derive(Clone, Debug, Serialize)]
pub struct Bound {
    /// The bound (typed, SI).
    pub value: Expr,
    /// Its value when it is a constant.
    pub value_si: Option<f64>,
    /// `<=`/`>=`/`IN` (true) or `<`/`>` (false).
    pub inclusive: bool,
}

/// `quantity` between bounds (`RX < 10`, `DIST(…) > 20 cm`, `TX IN [a, b]`).
#[derive(Clone, Debug, Serialize)]
pub struct RangeConstraint {
    /// The bounded quantity (typed, SI).
    pub quantity: Expr,
    /// Lower bound.
    pub lower: Option<Bound>,
    /// Upper bound.
    pub upper: Option<Bound>,
    /// The constraint.
    pub span: Span,
}

/// `DURATION op value`, `SPEED[(dof)] op value`, `ACCELERATION[(dof)] op value`.
#[derive(Clone, Debug, Serialize)]
pub struct RealTimeConstraint {
    /// Which selector.
    pub kind: RealTimeKind,
    /// The DOF; `None` for `DURATION` and for the speed of the moving frame's origin.
    pub dof: Option<Dof>,
    /// The comparison.
    pub op: CompareOp,
    /// The right side (SI).
    pub value: Expr,
    /// The right side when it is a constant.
    pub value_si: Option<f64>,
    /// The constraint.
    pub span: Span,
}

/// `FORCE(dof) op value` / `TORQUE(dof) op value`, along the axes of the
/// relation's source frame (the task frame, De Schutter's compliance frame).
#[derive(Clone, Debug, Serialize)]
pub struct SetPoint {
    /// Force or torque.
    pub kind: SetPointKind,
    /// Which DOF.
    pub dof: Dof,
    /// `=` is a set-point; the others are bounds.
    pub op: CompareOp,
    /// The value (N or Nm).
    pub value: Expr,
    /// The value when it is a constant.
    pub value_si: Option<f64>,
    /// The constraint.
    pub span: Span,
}

/// `TRACK(dof)`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrackDof {
    /// Which DOF follows the model.
    pub dof: Dof,
    /// The constraint.
    pub span: Span,
}

/// A typed constraint or condition.
#[derive(Clone, Debug, Serialize)]
pub struct Condition {
    /// What it is.
    pub kind: ConditionKind,
    /// Where.
    pub span: Span,
}

impl Condition {
    /// The expressions a comparison or a range compares, in source order;
    /// none for the other forms.
    pub fn compared_exprs(&self) -> Vec<&Expr> {
        match &self.kind {
            ConditionKind::Compare { left, right, .. } => vec![left, right],
            ConditionKind::InRange {
                value,
                lower,
                upper,
            } => vec![value, lower, upper],
            _ => Vec::new(),
        }
    }
}

/// The forms of a condition.
#[derive(Clone, Debug, Serialize)]
pub enum ConditionKind {
    /// `a AND b AND …`.
    And(Vec<Condition>),
    /// `a OR b OR …`.
    Or(Vec<Condition>),
    /// `NOT c`.
    Not(Box<Condition>),
    /// `left op right`.
    Compare {
        /// Left side.
        left: Expr,
        /// Operator.
        op: CompareOp,
        /// Right side.
        right: Expr,
    },
    /// `value IN [lower, upper]`.
    InRange {
        /// The value.
        value: Expr,
        /// Lower bound.
        lower: Expr,
        /// Upper bound.
        upper: Expr,
    },
    /// FIXED / START / GOAL (only in relation constraints).
    Pose {
        /// Which of the three.
        kind: PoseKind,
        /// The pose.
        pose: PoseConstraint,
    },
    /// An interpolation (only in relation constraints).
    Interpolated(InterpolationIr),
    /// `TRACK(dof)`.
    Track(Dof),
    /// Did not parse or did not type-check.
    Invalid,
}

/// FIXED, START or GOAL.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum PoseKind {
    /// For all t.
    Fixed,
    /// At t = 0.
    Start,
    /// At t = 1.
    Goal,
}

/// A single termination condition of a relation.
#[derive(Clone, Debug, Serialize)]
pub struct SingleTermination {
    /// Its name.
    pub name: String,
    /// The relation it belongs to.
    pub relation: RelationId,
    /// When it holds (typed).
    pub condition: Option<Condition>,
    /// The entry.
    pub span: Span,
}

/// An overall termination condition.
#[derive(Clone, Debug, Serialize)]
pub struct OverallTermination {
    /// The result name reported when it fires (`OK` for the implicit `T = 1`).
    pub result: String,
    /// When it fires.
    pub condition: Overall,
    /// The entry (empty for the implicit one).
    pub span: Span,
}

/// An overall condition over single conditions. A chain `a AND b AND …`
/// is a balanced tree of [`Overall::And`] (its depth grows with the
/// logarithm of its length, so recursive walks stay shallow).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum Overall {
    /// `T = 1`.
    End,
    /// A single condition (index into [`TaskIr::single_terminations`]).
    Single(usize),
    /// `NOT c`.
    Not(Box<Overall>),
    /// `a AND b`.
    And(Box<Overall>, Box<Overall>),
    /// `a OR b`.
    Or(Box<Overall>, Box<Overall>),
    /// Unresolved name or missing part.
    Invalid,
}

/// A free real parameter (thesis 5.2.1).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RealVariable {
    /// Its name.
    pub name: String,
    /// The dimension it takes where it is used (from the first use that fixes one).
    pub dimension: Option<Dim>,
    /// Every use.
    pub uses: Vec<Span>,
}

/// The graph of the task: its edges (explicit relations and the implicit
/// edges of the cell) and a basis of its cycles (the closed chains).
#[derive(Clone, Debug, Default, Serialize)]
pub struct TaskGraph {
    /// All edges.
    pub edges: Vec<GraphEdge>,
    /// One fundamental cycle per independent closed chain.
    pub cycles: Vec<Cycle>,
}

/// An edge of the task graph.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GraphEdge {
    /// Tail (pose of this frame …).
    pub source: FrameId,
    /// Head (… in this frame's coordinates).
    pub target: FrameId,
    /// What the edge is.
    pub kind: EdgeKind,
}

/// Where an edge comes from.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum EdgeKind {
    /// A relation of the task.
    Relation(RelationId),
    /// The arm of a manipulator: its world-fixed base to its effector
    /// (`Welt -> effector` would be the base; drawn as `effector -> Welt`).
    Arm {
        /// The manipulator.
        manipulator: String,
    },
    /// A named frame fixed to its cell object (`frame -> object`), or to the
    /// world when the object is not part of the task.
    NamedFrame {
        /// The object.
        object: Option<String>,
        /// `target_from_source`, when known.
        transform: Option<Isometry3<f64>>,
    },
}

/// A closed chain: frames in order around the cycle, and the edges between
/// consecutive frames (`edges[i]` joins `frames[i]` and `frames[(i+1) % n]`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cycle {
    /// The frames.
    pub frames: Vec<FrameId>,
    /// Indices into [`TaskGraph::edges`].
    pub edges: Vec<usize>,
}

/// The verdict against the planner's class (LANGUAGE.md §3).
#[derive(Clone, Debug, Serialize)]
pub enum Plannability {
    /// Inside the class: what the planner builds its problem from.
    Plannable(Box<PlanningSpec>),
    /// Outside: every requirement that fails, with where.
    NotPlannable {
        /// The failing requirements.
        reasons: Vec<(Requirement, Span)>,
    },
}

impl Default for Plannability {
    fn default() -> Self {
        Plannability::NotPlannable {
            reasons: Vec::new(),
        }
    }
}

impl Plannability {
    /// True for [`Plannability::Plannable`].
    pub fn is_plannable(&self) -> bool {
        matches!(self, Plannability::Plannable(_))
    }
}

/// The planning problem's task part (LANGUAGE.md §3).
#[derive(Clone, Debug, Serialize)]
pub struct PlanningSpec {
    /// The distinguished object `Obj`.
    pub object: FrameId,
    /// Its relation to the world.
    pub object_relation: RelationId,
    /// The START of that relation, as the object's pose in the world.
    pub world_from_object_start: Isometry3<f64>,
    /// The GOAL, if given.
    pub world_from_object_goal: Option<Isometry3<f64>>,
    /// Value constraints of the object–world relation (SI, in the relation's
    /// own DOF; when the relation is written `Welt -> Obj` they refer to
    /// `object_from_world`, see [`object_relation_inverted`](Self::object_relation_inverted)).
    pub value_constraints: Vec<ValueConstraint>,
    /// Range constraints of the object–world relation.
    pub range_constraints: Vec<RangeConstraint>,
    /// True when the relation is written `Welt -> Obj`.
    pub object_relation_inverted: bool,
    /// One chain per effector (one or two).
    pub effector_chains: Vec<EffectorChain>,
}

/// The chain of fully determined relations from an effector to `Obj`.
#[derive(Clone, Debug, Serialize)]
pub struct EffectorChain {
    /// The effector frame.
    pub effector: FrameId,
    /// The manipulator.
    pub manipulator: String,
    /// The relations from the effector to the object; `true` when the
    /// relation is traversed against its direction (its inverse is used).
    pub relations: Vec<(RelationId, bool)>,
}

/// A requirement of the planner's class.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum Requirement {
    /// One or two manipulators of the cell as effectors.
    EffectorCount,
    /// One object frame with a relation to the world.
    ObjectWorldRelation,
    /// That relation has exactly one START.
    ObjectStart,
    /// That relation has only START/GOAL/value/range/real-time constraints.
    ObjectRelationShape,
    /// Each effector tied to the object by fully determined relations.
    DeterminedEffectorChain,
    /// Without GOAL, one effector relation depends on t.
    GoalOrTimeDependence,
    /// No global constraint (thesis 6.9 would be needed).
    NoGlobalConstraint,
}

impl Requirement {
    /// One sentence for messages.
    pub fn describe(self) -> &'static str {
        match self {
            Requirement::EffectorCount => "the planner needs one or two manipulators as effectors",
            Requirement::ObjectWorldRelation => {
                "the planner needs one object with a relation to the world (`Obj -> Welt`)"
            }
            Requirement::ObjectStart => "the object-world relation needs exactly one START",
            Requirement::ObjectRelationShape => {
                "the object-world relation may only hold START, GOAL, value, range and real-time constraints"
            }
            Requirement::DeterminedEffectorChain => {
                "each effector must be tied to the object by relations that are determined for every t (FIXED, interpolated, all six DOF functions of t, or a START whose other DOF force set-points or TRACK hold)"
            }
            Requirement::GoalOrTimeDependence => {
                "without a GOAL, one effector relation must depend on t"
            }
            Requirement::NoGlobalConstraint => {
                "a global constraint is outside the planner's class (thesis 6.9)"
            }
        }
    }
}

/// A typed expression; every constant is in SI units.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Expr {
    /// What it is.
    pub kind: ExprKind,
    /// Its type.
    pub ty: Type,
    /// Where.
    pub span: Span,
}

/// The types of LANGUAGE.md §2.3.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum Type {
    /// A real with a dimension.
    Real(Dim),
    /// A 3D vector (length unit, or unitless direction).
    Vector(Dim),
    /// A frame's origin.
    Point,
    /// A frame's axis.
    Axis,
    /// A frame's coordinate plane.
    Plane,
    /// Did not type-check (a diagnostic was given).
    Error,
}

/// A physical dimension as exponents of length, angle, time, force and
/// torque. `free` marks a quantity written without a unit (a bare number, a
/// real variable): it takes its unit from the context (mm for lengths,
/// degrees for angles, LANGUAGE.md §2.3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize)]
pub struct Dim {
    /// Length exponent.
    pub length: i8,
    /// Angle exponent.
    pub angle: i8,
    /// Time exponent.
    pub time: i8,
    /// Force exponent.
    pub force: i8,
    /// Torque exponent.
    pub torque: i8,
    /// No unit written: fits any dimension.
    pub free: bool,
}

/// Which frame or relation qualifies a selector.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Qualifier {
    /// `R.TZ`: a relation.
    Relation(RelationId),
    /// `F.ORIGIN`: a frame (world coordinates).
    Frame(FrameId),
}

/// Binary operators of the IR.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum BinOp {
    /// `+`.
    Add,
    /// `-`.
    Sub,
    /// Product of reals or scaling of a vector.
    Mul,
    /// Dot product of two vectors.
    Dot,
    /// `/`.
    Div,
    /// Cross product.
    Cross,
}

/// The forms of a typed expression.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum ExprKind {
    /// A constant in SI units (`value_si`) with the value as written.
    Number {
        /// As written.
        written: f64,
        /// Converted (mm → m, deg → rad, a free number by its context).
        value_si: f64,
    },
    /// The formal time `t`.
    Time,
    /// A real variable.
    Variable(String),
    /// `TX … RZ` with optional qualifier and time.
    Dof {
        /// `R.` / `F.`; `None` inside a relation (the relation itself).
        qualifier: Option<Qualifier>,
        /// Which DOF.
        dof: Dof,
        /// `(t)`, `(0)`, `(1)`.
        at: At,
    },
    /// `FORCE(dof)` / `TORQUE(dof)` sensor values.
    Sensor {
        /// Force or torque.
        kind: SetPointKind,
        /// Which DOF.
        dof: Dof,
    },
    /// `DURATION`, `SPEED[(dof)]`, `ACCELERATION[(dof)]`.
    RealTime {
        /// Which.
        kind: RealTimeKind,
        /// Which DOF.
        dof: Option<Dof>,
    },
    /// `F.ORIGIN`, `R.Z_VECTOR`, `Z_AXIS`, …
    Component {
        /// `None`: the current relation (its columns in its reference frame).
        qualifier: Option<Qualifier>,
        /// Which component.
        component: Component,
    },
    /// `(x, y, z)`.
    VectorLiteral(Vec<Expr>),
    /// `-e`.
    Neg(Box<Expr>),
    /// `a op b op c …`: operations applied from left to right,
    /// `((first op₁ x₁) op₂ x₂) …`, one node for a whole chain as in the
    /// syntax tree ([`coplan_syntax::ast::ExprKind::Binary`]); each step
    /// keeps the type and span of its result. The node's own type is the
    /// last step's.
    Binary {
        /// The leftmost operand.
        first: Box<Expr>,
        /// The operations in order (at least one).
        rest: Vec<BinaryStep>,
    },
    /// `f(x)`.
    Function {
        /// Which.
        function: Function,
        /// The argument.
        arg: Box<Expr>,
    },
    /// `DIST(a, b)` (appendix B), m.
    Dist(Box<Expr>, Box<Expr>),
    /// `ANGLE(a, b)`, rad: 0–π between two axes, 0–π/2 with a plane.
    Angle(Box<Expr>, Box<Expr>),
    /// Did not type-check.
    Error,
}

/// One operation of an [`ExprKind::Binary`] chain.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BinaryStep {
    /// The operator.
    pub op: BinOp,
    /// The right operand.
    pub right: Expr,
    /// The type of the result up to here.
    pub ty: Type,
    /// The operation up to here (from the chain's first operand to `right`).
    pub span: Span,
}
