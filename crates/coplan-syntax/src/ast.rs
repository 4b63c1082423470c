//! The typed syntax tree of a task file.
//!
//! Every node carries its byte [`Span`]. Syntactic aliases are resolved here
//! (`ZIEL` is a [`ConstraintKind::Goal`], `·` a [`BinaryOp::Mul`], `×` and
//! `CROSS(a, b)` a [`BinaryOp::Cross`], `∈` a range, `DISTANCE` the function
//! `DIST`, `π` [`ExprKind::Pi`]), so two files that differ only in alias
//! spelling have equal trees apart from spans. Numbers keep the value and
//! the unit as written: conversion to SI happens in the semantic phase.
//! Parts that did not parse are absent (`None`, or [`ExprKind::Missing`]);
//! the syntax diagnostics say why.

use coplan_diagnostics::Span;
pub use coplan_values::CompareOp;
use serde::Serialize;

/// How deeply expressions, constraints and termination conditions may nest
/// (levels from the top of a relation's constraint, the global constraint or
/// an overall condition; every nested construct is a level, a chain such as
/// `1 + 1 + … + 1` or `a AND b AND …` is one level however long it is).
///
/// Lowering replaces what lies deeper by a missing part and reports
/// `nesting-too-deep` (CP0018), so every later phase may recurse over the
/// tree: real tasks nest a few levels, and 256 levels fit the 2 MB stack
/// of a worker thread in every phase (see `docs/benchmarks.md`).
pub const MAX_NESTING: usize = 256;

/// A name as written.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct Ident {
    /// The text.
    pub text: String,
    /// Where.
    pub span: Span,
}

/// A whole task file.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Task {
    /// `TASK: name`.
    pub name: Option<Ident>,
    /// `ENVIRONMENT: name`.
    pub environment: Option<Ident>,
    /// `GRAPH:`.
    pub graph: Option<Graph>,
    /// `RELATIONS:`.
    pub relations: Option<Relations>,
    /// `GLOBAL_CONSTRAINT:`.
    pub global_constraint: Option<GlobalConstraint>,
    /// `TERMINATION_CONDITIONS:`.
    pub termination_conditions: Option<TerminationConditions>,
    /// The whole file.
    pub span: Span,
}

/// The `GRAPH:` section.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Graph {
    /// Declarations and edges in source order.
    pub items: Vec<GraphItem>,
    /// The `GRAPH` keyword.
    pub keyword_span: Span,
    /// The section.
    pub span: Span,
}

/// One line of the graph.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum GraphItem {
    /// `EFFECTOR a, b`, `OBJECT o`, `FRAME f`.
    Frames(FrameDeclaration),
    /// `R : A -> B`.
    Edge(Edge),
}

/// The three kinds of frames (the thesis's three drawing styles).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum FrameKind {
    /// An effector (tool centre point) frame of a manipulator: thick rounded.
    Effector,
    /// The origin frame of a manipulated object: thin rounded.
    Object,
    /// An auxiliary frame (task frame, model frame, the world): rectangle.
    Auxiliary,
}

impl FrameKind {
    /// The keyword that declares it.
    pub fn keyword(self) -> &'static str {
        match self {
            FrameKind::Effector => "EFFECTOR",
            FrameKind::Object => "OBJECT",
            FrameKind::Auxiliary => "FRAME",
        }
    }
}

/// `EFFECTOR a, b`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrameDeclaration {
    /// Which kind.
    pub kind: FrameKind,
    /// The keyword.
    pub kind_span: Span,
    /// The declared names.
    pub names: Vec<Ident>,
    /// The line.
    pub span: Span,
}

/// `R : A -> B`: relation `R`, the pose of `A` in `B`'s coordinates.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Edge {
    /// The relation.
    pub name: Ident,
    /// The frame whose pose the relation describes.
    pub source: Ident,
    /// The reference frame (the arrow head).
    pub target: Ident,
    /// The line.
    pub span: Span,
}

/// The `RELATIONS:` section.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Relations {
    /// The relations in source order.
    pub items: Vec<Relation>,
    /// The `RELATIONS` keyword.
    pub keyword_span: Span,
    /// The section.
    pub span: Span,
}

/// `Name : constraint TERMINATION: …`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Relation {
    /// The relation's name (an edge of the graph).
    pub name: Ident,
    /// The constraint; `None` means unconstrained.
    pub body: Option<Constraint>,
    /// The `TERMINATION:` list.
    pub termination: Option<TerminationClause>,
    /// The whole relation.
    pub span: Span,
}

/// A relation's `TERMINATION:` list.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TerminationClause {
    /// The entries.
    pub items: Vec<TerminationItem>,
    /// The `TERMINATION` keyword.
    pub keyword_span: Span,
    /// The clause.
    pub span: Span,
}

/// `NAME : constraint` in a `TERMINATION:` list: a single termination condition.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TerminationItem {
    /// The condition's name.
    pub name: Ident,
    /// When it holds.
    pub body: Option<Constraint>,
    /// The entry.
    pub span: Span,
}

/// `GLOBAL_CONSTRAINT: constraint`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GlobalConstraint {
    /// The constraint.
    pub body: Option<Constraint>,
    /// The keyword.
    pub keyword_span: Span,
    /// The section.
    pub span: Span,
}

/// `TERMINATION_CONDITIONS:`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TerminationConditions {
    /// The overall conditions.
    pub items: Vec<OverallItem>,
    /// The keyword.
    pub keyword_span: Span,
    /// The section.
    pub span: Span,
}

/// `NAME : overall condition`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OverallItem {
    /// The result name reported when it fires.
    pub name: Ident,
    /// When it fires.
    pub body: Option<Overall>,
    /// The entry.
    pub span: Span,
}

/// An overall termination condition.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Overall {
    /// What it is.
    pub kind: OverallKind,
    /// Where.
    pub span: Span,
}

/// The forms of an overall condition.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum OverallKind {
    /// `T = 1`, the end of formal time (result `OK`).
    End,
    /// A single condition by name.
    Reference(Ident),
    /// `NOT c`.
    Not(Box<Overall>),
    /// `a AND b AND …`: two or more operands (a flat conjunction is one node).
    And(Vec<Overall>),
    /// `a OR b OR …`: two or more operands.
    Or(Vec<Overall>),
    /// `( c )`.
    Paren(Box<Overall>),
    /// Did not parse.
    Missing,
}

/// A constraint.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Constraint {
    /// What it is.
    pub kind: ConstraintKind,
    /// Where.
    pub span: Span,
}

/// The forms of a constraint (LANGUAGE.md §2.2).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum ConstraintKind {
    /// `a AND b AND …`: two or more operands. The operators are
    /// left-associative, so a flat conjunction of any length is one node;
    /// `a AND b OR c` is an `Or` whose first operand is an `And`.
    And(Vec<Constraint>),
    /// `a OR b OR …`: two or more operands.
    Or(Vec<Constraint>),
    /// `NOT c`.
    Not(Box<Constraint>),
    /// `( c )`.
    Paren(Box<Constraint>),
    /// `(…)` or `FIXED : (…)`: constant for all t.
    Fixed(Pose),
    /// `START : (…)`: at t = 0.
    Start(Pose),
    /// `GOAL : (…)` / `ZIEL : (…)`: at t = 1.
    Goal(Pose),
    /// `LINEAR_INTERPOLATED … END_INTERPOLATED` and friends.
    Interpolated(Interpolation),
    /// `left op right [unit]` (boxed, as `Range`: the other kinds are small,
    /// and every level of nesting holds a few constraints on the stack).
    Compare(Box<Comparison>),
    /// `value IN [lower, upper] [unit]`.
    Range(Box<RangeConstraint>),
    /// `TRACK(dof)`.
    Track(Ident),
    /// Did not parse.
    Missing,
}

/// A pose 6-tuple `(TX, TY, TZ, RX, RY, RZ)` in mm and degrees.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Pose {
    /// The elements as written (six when well-formed).
    pub elements: Vec<Expr>,
    /// Where.
    pub span: Span,
}

/// The four interpolation types of thesis 5.3.3.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum InterpolationKind {
    /// `LINEAR_INTERPOLATED`.
    Linear,
    /// `QUADRATIC_INTERPOLATED`.
    Quadratic,
    /// `CUBIC_INTERPOLATED`.
    Cubic,
    /// `SPLINE_INTERPOLATED`.
    Spline,
}

impl InterpolationKind {
    /// The opening keyword.
    pub fn keyword(self) -> &'static str {
        match self {
            InterpolationKind::Linear => "LINEAR_INTERPOLATED",
            InterpolationKind::Quadratic => "QUADRATIC_INTERPOLATED",
            InterpolationKind::Cubic => "CUBIC_INTERPOLATED",
            InterpolationKind::Spline => "SPLINE_INTERPOLATED",
        }
    }

    /// Parses an opening keyword.
    pub fn from_keyword(text: &str) -> Option<Self> {
        Some(match text {
            "LINEAR_INTERPOLATED" => InterpolationKind::Linear,
            "QUADRATIC_INTERPOLATED" => InterpolationKind::Quadratic,
            "CUBIC_INTERPOLATED" => InterpolationKind::Cubic,
            "SPLINE_INTERPOLATED" => InterpolationKind::Spline,
            _ => return None,
        })
    }
}

/// An interpolation through given poses.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Interpolation {
    /// The type.
    pub kind: InterpolationKind,
    /// The opening keyword.
    pub kind_span: Span,
    /// The support poses.
    pub poses: Vec<Pose>,
}

/// `left op right [unit]`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// Left side.
    pub left: Expr,
    /// The operator.
    pub op: CompareOp,
    /// Where the operator is.
    pub op_span: Span,
    /// Right side.
    pub right: Expr,
    /// A unit after the right side, applying to the whole side.
    pub unit: Option<UnitLit>,
}

/// `value IN [lower, upper] [unit]`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RangeConstraint {
    /// The constrained value.
    pub value: Expr,
    /// Lower bound.
    pub lower: Expr,
    /// Upper bound.
    pub upper: Expr,
    /// A unit after the interval, applying to both bounds.
    pub unit: Option<UnitLit>,
}

/// A unit as written.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct UnitLit {
    /// Which unit.
    pub unit: Unit,
    /// Where.
    pub span: Span,
}

/// The base quantity of a unit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum Dimension {
    /// mm, cm, m.
    Length,
    /// grad, deg, °, rad.
    Angle,
    /// s.
    Time,
    /// N.
    Force,
    /// Nm.
    Torque,
}

/// A unit: a base, per second to the power 0, 1 or 2 (`mm/s`, `grad/s²`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Unit {
    /// The spelling of the base (`mm`, `grad`, `°`, …).
    pub base: &'static str,
    /// Base dimension.
    pub dimension: Dimension,
    /// Factor from the base to SI (m, rad, s, N, Nm).
    pub si_factor: f64,
    /// 0 for a plain quantity, 1 for a speed, 2 for an acceleration.
    pub per_second: u8,
}

impl Unit {
    /// Parses a unit token.
    pub fn parse(text: &str) -> Option<Unit> {
        let (base, per_second) = if let Some(b) = text
            .strip_suffix("/s^2")
            .or_else(|| text.strip_suffix("/s²"))
        {
            (b, 2)
        } else if let Some(b) = text.strip_suffix("/s") {
            (b, 1)
        } else {
            (text, 0)
        };
        let spelling = crate::builtins::unit_named(base)?;
        if per_second > 0 && !spelling.has_rates {
            return None;
        }
        let (base, dimension, si_factor) = (spelling.text, spelling.dimension, spelling.si_factor);
        Some(Unit {
            base,
            dimension,
            si_factor,
            per_second,
        })
    }

    /// The canonical spelling (`mm/s`, `grad/s^2`).
    pub fn text(&self) -> String {
        match self.per_second {
            0 => self.base.to_string(),
            1 => format!("{}/s", self.base),
            _ => format!("{}/s^2", self.base),
        }
    }
}

/// An expression.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Expr {
    /// What it is.
    pub kind: ExprKind,
    /// Where.
    pub span: Span,
}

/// The forms of an expression (LANGUAGE.md §2.3).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum ExprKind {
    /// A number, maybe with a unit (`20 cm`).
    Number {
        /// The value as written (no unit conversion).
        value: f64,
        /// The unit directly after it.
        unit: Option<UnitLit>,
    },
    /// `PI` or `π`.
    Pi,
    /// A name: a real variable, the formal time `t`, a selector without
    /// arguments (`TZ`, `SPEED`, `DURATION`, `Z_VECTOR`), …
    Name(Ident),
    /// `(x, y, z)` (with optional `^T`).
    Vector(Vec<Expr>),
    /// `( e )`.
    Paren(Box<Expr>),
    /// `-e`, `+e`.
    Unary {
        /// The operator.
        op: UnaryOp,
        /// The operand.
        operand: Box<Expr>,
    },
    /// `a op b op c …`: binary operations applied from left to right,
    /// `((first op₁ x₁) op₂ x₂) …`. The operators are left-associative and a
    /// left operand that is itself a binary operation continues the chain,
    /// so `1 + 1 + … + 1` is one node however long it is, and `1 + 2 - 3 * 4`
    /// is the chain `1`, `+ 2`, `- (3 * 4)`. `CROSS(a, b)` is a step `× b`
    /// after `a` (continuing `a` when it is a chain, as `a × b` does).
    Binary {
        /// The leftmost operand.
        first: Box<Expr>,
        /// The operations in order (at least one).
        rest: Vec<BinaryStep>,
    },
    /// `f(args)`: functions, DOF selectors with time (`TX(t)`), sensors
    /// (`FORCE(TZ)`), measures (`DIST(a, b)`), qualified selectors (`R.TZ(1)`).
    Call {
        /// Qualifying frame or relation (`R` in `R.TZ(1)`).
        qualifier: Option<Ident>,
        /// The function or selector, upper-cased where it is a known alias (`DISTANCE` → `DIST`).
        function: Ident,
        /// The arguments.
        args: Vec<Expr>,
    },
    /// `frame.MEMBER`.
    Member {
        /// The frame or relation.
        object: Ident,
        /// The selector.
        member: Ident,
    },
    /// Did not parse.
    Missing,
}

/// One operation of an [`ExprKind::Binary`] chain.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BinaryStep {
    /// The operator.
    pub op: BinaryOp,
    /// The right operand.
    pub right: Expr,
    /// The operation up to here, from the chain's first operand to `right`
    /// (the span a binary node of this step would have).
    pub span: Span,
}

/// Unary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum UnaryOp {
    /// `-`.
    Neg,
    /// `+`.
    Plus,
}

/// Binary operators (`·` is `*`; `×` and `CROSS(a, b)` are `Cross`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum BinaryOp {
    /// `+`.
    Add,
    /// `-`.
    Sub,
    /// `*` or `·`: product of reals, scaling, or dot product.
    Mul,
    /// `/`.
    Div,
    /// `×` or `CROSS(a, b)`.
    Cross,
}

impl BinaryOp {
    /// The main spelling (`Cross` is written as `CROSS(a, b)`).
    pub fn as_str(self) -> &'static str {
        match self {
            BinaryOp::Add => "+",
            BinaryOp::Sub => "-",
            BinaryOp::Mul => "*",
            BinaryOp::Div => "/",
            BinaryOp::Cross => "×",
        }
    }
}

pub use crate::builtins::canonical_function;
