//! The language's vocabulary, defined once: its keywords ([`KEYWORDS`]),
//! its built-in selectors and functions ([`BUILTINS`]) and its units
//! ([`UNITS`]), each with its aliases, what it takes, what it gives, one
//! sentence of documentation and the thesis section it comes from.
//!
//! Lowering reads the reserved words and the aliases from here, semantic
//! analysis types calls by [`Builtin::kind`], [`Builtin::argument`] and
//! [`Builtin::result`], and the IDE completes, highlights and documents the
//! entries. Adding a function is one entry here plus its evaluation.

use coplan_values::Dof;
use serde::Serialize;

use crate::ast::Dimension;

/// What a keyword does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum KeywordKind {
    /// Starts a section (`TASK:` … `TERMINATION_CONDITIONS:`).
    Section,
    /// Declares frames in the GRAPH (`EFFECTOR`, `OBJECT`, `FRAME`).
    FrameDeclaration,
    /// A constraint or clause that only a relation's description has
    /// (`FIXED`, `START`, `GOAL`, `TRACK`, `TERMINATION`).
    RelationClause,
    /// Opens or closes a prescribed motion (`LINEAR_INTERPOLATED` …).
    Interpolation,
    /// Joins or tests constraints (`AND`, `OR`, `NOT`, `IN`).
    Operator,
    /// A constant (`PI`).
    Constant,
    /// The end of formal time in overall termination conditions (`T`); a
    /// name elsewhere, so not reserved.
    EndOfTime,
}

/// A keyword of the language.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Keyword {
    /// The main spelling.
    pub name: &'static str,
    /// Other spellings of the same keyword.
    pub aliases: &'static [&'static str],
    /// What it does.
    pub kind: KeywordKind,
    /// One sentence: what it means.
    pub doc: &'static str,
    /// Where the thesis introduces it.
    pub thesis: &'static str,
}

impl Keyword {
    /// True when `text` is this keyword in any spelling.
    pub fn is_spelled(&self, text: &str) -> bool {
        self.name == text || self.aliases.contains(&text)
    }

    /// True for the words that are never names.
    pub fn is_reserved(&self) -> bool {
        self.kind != KeywordKind::EndOfTime
    }
}

/// Frame components (thesis 5.2.2), by axis index 0–2.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum Component {
    /// `ORIGIN` (point, or position vector).
    Origin,
    /// `X_VECTOR` … `Z_VECTOR` (unit vectors, by axis index 0–2).
    Vector(u8),
    /// `X_AXIS` … `Z_AXIS`.
    Axis(u8),
    /// `YZ_PLANE` (normal X = 0), `XZ_PLANE` (1), `XY_PLANE` (2).
    Plane(u8),
}

/// Force or torque.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum SetPointKind {
    /// `FORCE` (N), on `TX TY TZ`.
    Force,
    /// `TORQUE` (Nm), on `RX RY RZ`.
    Torque,
}

/// The real-time selectors (thesis 5.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum RealTimeKind {
    /// `DURATION` (s).
    Duration,
    /// `SPEED[(dof)]` (m/s or rad/s).
    Speed,
    /// `ACCELERATION[(dof)]` (m/s² or rad/s²).
    Acceleration,
}

/// The measures between two frame components (thesis appendix B).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Measure {
    /// `DIST(a, b)`.
    Dist,
    /// `ANGLE(a, b)`.
    Angle,
}

/// Built-in real functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum Function {
    /// `EXP`.
    Exp,
    /// `SQRT`.
    Sqrt,
    /// `SIN`.
    Sin,
    /// `COS`.
    Cos,
    /// `TAN`.
    Tan,
    /// `ACOS` (result in rad).
    Acos,
    /// `ASIN` (result in rad).
    Asin,
    /// `ATAN` (result in rad).
    Atan,
    /// `LOG` (natural).
    Log,
}

/// What a built-in is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BuiltinKind {
    /// A DOF selector of a relation, `TX(t)`.
    Dof(Dof),
    /// A frame component, `F.Z_AXIS`.
    Component(Component),
    /// A force/torque sensor, `FORCE(TZ)`.
    Sensor(SetPointKind),
    /// A real-time selector, `SPEED(TX)`, `DURATION`.
    RealTime(RealTimeKind),
    /// A measure between two frame components, `DIST(a, b)`.
    Measure(Measure),
    /// The cross product `CROSS(a, b)`, lowered to `a × b`.
    Cross,
    /// A real function, `SIN(x)`.
    Function(Function),
}

impl BuiltinKind {
    /// True for the built-ins the IDE shows as functions (sensors, real-time
    /// selectors, measures, functions), false for selectors of a pose.
    pub fn is_function(self) -> bool {
        !matches!(self, BuiltinKind::Dof(_) | BuiltinKind::Component(_))
    }
}

/// What a built-in takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Argument {
    /// Nothing (`DURATION`, a component after `F.`).
    None,
    /// An optional time: `t`, `0` or `1` (a DOF selector).
    Time,
    /// One of `dofs`; without it when `optional` (`SPEED` of the origin).
    Dof {
        /// The DOFs it accepts.
        dofs: &'static [Dof],
        /// Whether it may be left out.
        optional: bool,
    },
    /// Two frame components (points, vectors, axes, planes).
    Components,
    /// A pure number.
    PureNumber,
    /// An angle; a unitless argument is radians.
    Angle,
    /// A real of any dimension.
    Real,
}

/// The quantity a built-in gives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// A length or an angle, by the DOF (mm or degrees).
    OfDof,
    /// A length (mm).
    Length,
    /// An angle (degrees).
    Angle,
    /// A force (N).
    Force,
    /// A torque (Nm).
    Torque,
    /// A time (s).
    Time,
    /// The speed of the DOF, or of the origin without one (mm/s, deg/s).
    Speed,
    /// The acceleration of the DOF, or of the origin (mm/s², deg/s²).
    Acceleration,
    /// A pure number.
    PureNumber,
    /// The square root of the argument's dimension.
    SquareRoot,
    /// A point (or position vector).
    Point,
    /// A vector.
    Vector,
    /// An axis.
    Axis,
    /// A plane.
    Plane,
}

impl Quantity {
    /// The dimension of the quantity, with the rate (0, 1 = per second,
    /// 2 = per second squared); `rotational` for a DOF `RX RY RZ`. `None` for
    /// the quantities without a unit of their own.
    pub fn dimension(self, rotational: bool) -> Option<(Dimension, u8)> {
        let of_dof = if rotational {
            Dimension::Angle
        } else {
            Dimension::Length
        };
        Some(match self {
            Quantity::OfDof => (of_dof, 0),
            Quantity::Length => (Dimension::Length, 0),
            Quantity::Angle => (Dimension::Angle, 0),
            Quantity::Force => (Dimension::Force, 0),
            Quantity::Torque => (Dimension::Torque, 0),
            Quantity::Time => (Dimension::Time, 0),
            Quantity::Speed => (of_dof, 1),
            Quantity::Acceleration => (of_dof, 2),
            _ => return None,
        })
    }
}

/// A built-in selector or function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Builtin {
    /// The main spelling.
    pub name: &'static str,
    /// Other spellings (`DISTANCE`, lower-case function names).
    pub aliases: &'static [&'static str],
    /// What it is.
    pub kind: BuiltinKind,
    /// What it takes.
    pub argument: Argument,
    /// What it gives.
    pub result: Quantity,
    /// The type and unit as the documentation writes them (`Real, mm`).
    pub signature: &'static str,
    /// One sentence: what it means.
    pub doc: &'static str,
    /// Where the thesis introduces it.
    pub thesis: &'static str,
}

impl Builtin {
    /// True when `text` is this built-in in any spelling.
    pub fn is_spelled(&self, text: &str) -> bool {
        self.name == text || self.aliases.contains(&text)
    }
}

/// A unit spelling (rates are a base unit with `/s` or `/s^2`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitSpelling {
    /// The spelling.
    pub text: &'static str,
    /// The base quantity.
    pub dimension: Dimension,
    /// One unit in SI (m, rad, s, N, Nm).
    pub si_factor: f64,
    /// Whether it takes `/s` and `/s^2`.
    pub has_rates: bool,
}

const TRANSLATIONS: &[Dof] = &[Dof::Tx, Dof::Ty, Dof::Tz];
const ROTATIONS: &[Dof] = &[Dof::Rx, Dof::Ry, Dof::Rz];
const DEG: f64 = std::f64::consts::PI / 180.0;

const fn keyword(
    name: &'static str,
    aliases: &'static [&'static str],
    kind: KeywordKind,
    doc: &'static str,
    thesis: &'static str,
) -> Keyword {
    Keyword {
        name,
        aliases,
        kind,
        doc,
        thesis,
    }
}

/// Every keyword, sections first.
pub const KEYWORDS: &[Keyword] = {
    use KeywordKind::*;
    &[
        keyword(
            "TASK",
            &[],
            Section,
            "Names the task: one elementary operation A = (F, B, C, TB).",
            "4.2",
        ),
        keyword(
            "ENVIRONMENT",
            &[],
            Section,
            "Names the cell (geometric database): robots with their bases, obstacles, manipulated objects and their frames.",
            "5.1",
        ),
        keyword(
            "GRAPH",
            &[],
            Section,
            "The task structure: frames (EFFECTOR, OBJECT, FRAME) and relations `R : A -> B` (the pose of A in B's coordinates); cycles are closed kinematic chains.",
            "5.1",
        ),
        keyword(
            "RELATIONS",
            &[],
            Section,
            "Describes every GRAPH edge by constraints on its time-dependent transformation space.",
            "5.2",
        ),
        keyword(
            "GLOBAL_CONSTRAINT",
            &[],
            Section,
            "One constraint that ties several relations together; selectors are qualified (`R.TZ(t)`).",
            "5.2.2",
        ),
        keyword(
            "TERMINATION_CONDITIONS",
            &[],
            Section,
            "Named overall termination conditions over the single conditions; `T = 1` (result `OK`) is always implicit.",
            "4.4, 5.5.1",
        ),
        keyword(
            "EFFECTOR",
            &[],
            FrameDeclaration,
            "Declares effector (tool centre point) frames: manipulators of the ENVIRONMENT (thick rounded box).",
            "5.1",
        ),
        keyword(
            "OBJECT",
            &[],
            FrameDeclaration,
            "Declares origin frames of manipulated objects of the ENVIRONMENT (thin rounded box).",
            "5.1",
        ),
        keyword(
            "FRAME",
            &[],
            FrameDeclaration,
            "Declares auxiliary frames: the world, task frames, model frames, named frames of objects (rectangle).",
            "5.1",
        ),
        keyword(
            "FIXED",
            &[],
            RelationClause,
            "A constant transform for every t: `FIXED : (TX, TY, TZ, RX, RY, RZ)` in mm and degrees.",
            "5.3.1",
        ),
        keyword(
            "START",
            &[],
            RelationClause,
            "The transform at t = 0: `START : (TX, TY, TZ, RX, RY, RZ)`.",
            "5.3.2",
        ),
        keyword(
            "GOAL",
            &["ZIEL"],
            RelationClause,
            "The transform at t = 1: `GOAL : (TX, TY, TZ, RX, RY, RZ)` (alias `ZIEL`).",
            "5.3.2",
        ),
        keyword(
            "LINEAR_INTERPOLATED",
            &[],
            Interpolation,
            "A prescribed motion, linear between the given poses; closed by `END_INTERPOLATED`.",
            "5.3.3",
        ),
        keyword(
            "QUADRATIC_INTERPOLATED",
            &[],
            Interpolation,
            "A prescribed motion, quadratic through the given poses; closed by `END_INTERPOLATED`.",
            "5.3.3",
        ),
        keyword(
            "CUBIC_INTERPOLATED",
            &[],
            Interpolation,
            "A prescribed motion, cubic through the given poses; closed by `END_INTERPOLATED`.",
            "5.3.3",
        ),
        keyword(
            "SPLINE_INTERPOLATED",
            &[],
            Interpolation,
            "A prescribed motion, a spline through the given poses; closed by `END_INTERPOLATED`.",
            "5.3.3",
        ),
        keyword(
            "END_INTERPOLATED",
            &[
                "END_LINEAR_INTERPOLATED",
                "END_QUADRATIC_INTERPOLATED",
                "END_CUBIC_INTERPOLATED",
                "END_SPLINE_INTERPOLATED",
            ],
            Interpolation,
            "Closes an interpolation block (also `END_<TYPE>`).",
            "5.3.3",
        ),
        keyword(
            "TRACK",
            &[],
            RelationClause,
            "`TRACK(dof)`: the DOF follows the geometric model (compliant motion).",
            "5.5.2",
        ),
        keyword(
            "AND",
            &[],
            Operator,
            "Both constraints hold (binds tighter than `OR`).",
            "5.2",
        ),
        keyword(
            "OR",
            &[],
            Operator,
            "At least one constraint holds (weakest binding).",
            "5.2",
        ),
        keyword(
            "NOT",
            &[],
            Operator,
            "The constraint does not hold (binds tightest).",
            "5.2",
        ),
        keyword(
            "IN",
            &["∈"],
            Operator,
            "`value IN [lower, upper]`: a range constraint (alias `∈`).",
            "5.2.1",
        ),
        keyword(
            "TERMINATION",
            &[],
            RelationClause,
            "A relation's named single termination conditions (geometric, force/torque or real-time).",
            "5.5.1",
        ),
        keyword(
            "PI",
            &["π"],
            Constant,
            "The constant π (also `π`).",
            "5.2.1",
        ),
        keyword(
            "T",
            &[],
            EndOfTime,
            "`T = 1`: the end of formal time, always an overall termination condition (result `OK`).",
            "4.4",
        ),
    ]
};

#[allow(clippy::too_many_arguments)]
const fn builtin(
    name: &'static str,
    aliases: &'static [&'static str],
    kind: BuiltinKind,
    argument: Argument,
    result: Quantity,
    signature: &'static str,
    doc: &'static str,
    thesis: &'static str,
) -> Builtin {
    Builtin {
        name,
        aliases,
        kind,
        argument,
        result,
        signature,
        doc,
        thesis,
    }
}

const fn dof(name: &'static str, dof: Dof, signature: &'static str, doc: &'static str) -> Builtin {
    builtin(
        name,
        &[],
        BuiltinKind::Dof(dof),
        Argument::Time,
        Quantity::OfDof,
        signature,
        doc,
        "5.2.1",
    )
}

const fn component(
    name: &'static str,
    component: Component,
    result: Quantity,
    signature: &'static str,
    doc: &'static str,
) -> Builtin {
    builtin(
        name,
        &[],
        BuiltinKind::Component(component),
        Argument::None,
        result,
        signature,
        doc,
        "5.2.2",
    )
}

const fn function(
    name: &'static str,
    alias: &'static [&'static str],
    function: Function,
    (argument, result): (Argument, Quantity),
    signature: &'static str,
    doc: &'static str,
) -> Builtin {
    builtin(
        name,
        alias,
        BuiltinKind::Function(function),
        argument,
        result,
        signature,
        doc,
        "5.2.1",
    )
}

/// Every built-in selector and function: the DOFs, the frame components,
/// the sensors and real-time selectors, the measures, the real functions.
pub const BUILTINS: &[Builtin] = {
    use Argument as A;
    use Quantity as Q;
    &[
        dof(
            "TX",
            Dof::Tx,
            "Real, mm",
            "Translation along X of the relation's transform (in the reference frame); `TX(t)`, `TX(0)`, `TX(1)`.",
        ),
        dof(
            "TY",
            Dof::Ty,
            "Real, mm",
            "Translation along Y of the relation's transform; `TY(t)`, `TY(0)`, `TY(1)`.",
        ),
        dof(
            "TZ",
            Dof::Tz,
            "Real, mm",
            "Translation along Z of the relation's transform; `TZ(t)`, `TZ(0)`, `TZ(1)`.",
        ),
        dof(
            "RX",
            Dof::Rx,
            "Real, degrees",
            "Roll: rotation about X (Paul's roll-pitch-yaw); `RX(t)`, `RX(0)`, `RX(1)`.",
        ),
        dof(
            "RY",
            Dof::Ry,
            "Real, degrees",
            "Pitch: rotation about Y (Paul's roll-pitch-yaw); `RY(t)`, `RY(0)`, `RY(1)`.",
        ),
        dof(
            "RZ",
            Dof::Rz,
            "Real, degrees",
            "Yaw: rotation about Z (Paul's roll-pitch-yaw); `RZ(t)`, `RZ(0)`, `RZ(1)`.",
        ),
        component(
            "ORIGIN",
            Component::Origin,
            Q::Point,
            "Point / Vector, mm",
            "`F.ORIGIN`: the frame's origin (in world coordinates; for a relation, in its reference frame).",
        ),
        component(
            "X_VECTOR",
            Component::Vector(0),
            Q::Vector,
            "Vector, unitless",
            "`F.X_VECTOR`: the frame's X unit vector.",
        ),
        component(
            "Y_VECTOR",
            Component::Vector(1),
            Q::Vector,
            "Vector, unitless",
            "`F.Y_VECTOR`: the frame's Y unit vector.",
        ),
        component(
            "Z_VECTOR",
            Component::Vector(2),
            Q::Vector,
            "Vector, unitless",
            "`F.Z_VECTOR`: the frame's Z unit vector.",
        ),
        component(
            "X_AXIS",
            Component::Axis(0),
            Q::Axis,
            "Axis",
            "`F.X_AXIS`: the line through the origin along X.",
        ),
        component(
            "Y_AXIS",
            Component::Axis(1),
            Q::Axis,
            "Axis",
            "`F.Y_AXIS`: the line through the origin along Y.",
        ),
        component(
            "Z_AXIS",
            Component::Axis(2),
            Q::Axis,
            "Axis",
            "`F.Z_AXIS`: the line through the origin along Z.",
        ),
        component(
            "XY_PLANE",
            Component::Plane(2),
            Q::Plane,
            "Plane",
            "`F.XY_PLANE`: the plane through the origin with normal Z.",
        ),
        component(
            "XZ_PLANE",
            Component::Plane(1),
            Q::Plane,
            "Plane",
            "`F.XZ_PLANE`: the plane through the origin with normal Y.",
        ),
        component(
            "YZ_PLANE",
            Component::Plane(0),
            Q::Plane,
            "Plane",
            "`F.YZ_PLANE`: the plane through the origin with normal X.",
        ),
        builtin(
            "FORCE",
            &[],
            BuiltinKind::Sensor(SetPointKind::Force),
            A::Dof {
                dofs: TRANSLATIONS,
                optional: false,
            },
            Q::Force,
            "Real, N",
            "`FORCE(TX|TY|TZ)`: the measured force along an axis of the relation's frame (set-point with `=`, bound otherwise).",
            "5.5",
        ),
        builtin(
            "TORQUE",
            &[],
            BuiltinKind::Sensor(SetPointKind::Torque),
            A::Dof {
                dofs: ROTATIONS,
                optional: false,
            },
            Q::Torque,
            "Real, Nm",
            "`TORQUE(RX|RY|RZ)`: the measured torque about an axis of the relation's frame (set-point with `=`, bound otherwise).",
            "5.5",
        ),
        builtin(
            "SPEED",
            &[],
            BuiltinKind::RealTime(RealTimeKind::Speed),
            A::Dof {
                dofs: &Dof::ALL,
                optional: true,
            },
            Q::Speed,
            "Real, mm/s or deg/s",
            "`SPEED[(dof)]`: speed of one DOF, or without a DOF the speed of the moving frame's origin.",
            "5.4",
        ),
        builtin(
            "ACCELERATION",
            &[],
            BuiltinKind::RealTime(RealTimeKind::Acceleration),
            A::Dof {
                dofs: &Dof::ALL,
                optional: true,
            },
            Q::Acceleration,
            "Real, mm/s² or deg/s²",
            "`ACCELERATION[(dof)]`: acceleration of one DOF, or of the moving frame's origin.",
            "5.4",
        ),
        builtin(
            "DURATION",
            &[],
            BuiltinKind::RealTime(RealTimeKind::Duration),
            A::None,
            Q::Time,
            "Real, s",
            "The real time the task takes (after time scaling).",
            "5.4",
        ),
        builtin(
            "DIST",
            &["DISTANCE"],
            BuiltinKind::Measure(Measure::Dist),
            A::Components,
            Q::Length,
            "Real, mm",
            "`DIST(a, b)`: distance between two frame components (points, axes, planes; appendix B). Alias `DISTANCE`.",
            "5.2.2, appendix B",
        ),
        builtin(
            "ANGLE",
            &[],
            BuiltinKind::Measure(Measure::Angle),
            A::Components,
            Q::Angle,
            "Real, degrees",
            "`ANGLE(a, b)`: angle between two axes or planes (a point has no angle).",
            "5.2.2, appendix B",
        ),
        builtin(
            "CROSS",
            &[],
            BuiltinKind::Cross,
            A::Components,
            Q::Vector,
            "Vector",
            "`CROSS(a, b)`: the cross product (also `a × b`).",
            "5.2.2",
        ),
        function(
            "EXP",
            &["exp"],
            Function::Exp,
            (A::PureNumber, Q::PureNumber),
            "Real → Real",
            "The exponential function.",
        ),
        function(
            "SQRT",
            &["sqrt"],
            Function::Sqrt,
            (A::Real, Q::SquareRoot),
            "Real → Real",
            "The square root.",
        ),
        function(
            "SIN",
            &["sin"],
            Function::Sin,
            (A::Angle, Q::PureNumber),
            "angle → Real",
            "Sine; a unitless argument is radians, an angle argument is converted.",
        ),
        function(
            "COS",
            &["cos"],
            Function::Cos,
            (A::Angle, Q::PureNumber),
            "angle → Real",
            "Cosine; a unitless argument is radians, an angle argument is converted.",
        ),
        function(
            "TAN",
            &["tan"],
            Function::Tan,
            (A::Angle, Q::PureNumber),
            "angle → Real",
            "Tangent; a unitless argument is radians, an angle argument is converted.",
        ),
        function(
            "ACOS",
            &["acos"],
            Function::Acos,
            (A::PureNumber, Q::Angle),
            "Real → angle",
            "Arc cosine; returns an angle.",
        ),
        function(
            "ASIN",
            &["asin"],
            Function::Asin,
            (A::PureNumber, Q::Angle),
            "Real → angle",
            "Arc sine; returns an angle.",
        ),
        function(
            "ATAN",
            &["atan"],
            Function::Atan,
            (A::PureNumber, Q::Angle),
            "Real → angle",
            "Arc tangent; returns an angle.",
        ),
        function(
            "LOG",
            &["log"],
            Function::Log,
            (A::PureNumber, Q::PureNumber),
            "Real → Real",
            "The natural logarithm.",
        ),
    ]
};

const fn unit(
    text: &'static str,
    dimension: Dimension,
    si_factor: f64,
    has_rates: bool,
) -> UnitSpelling {
    UnitSpelling {
        text,
        dimension,
        si_factor,
        has_rates,
    }
}

/// Every base unit, lengths first (LANGUAGE.md 2.3).
pub const UNITS: &[UnitSpelling] = &[
    unit("mm", Dimension::Length, 1e-3, true),
    unit("cm", Dimension::Length, 1e-2, true),
    unit("m", Dimension::Length, 1.0, true),
    unit("deg", Dimension::Angle, DEG, true),
    unit("grad", Dimension::Angle, DEG, true),
    unit("°", Dimension::Angle, DEG, true),
    unit("rad", Dimension::Angle, 1.0, true),
    unit("s", Dimension::Time, 1.0, false),
    unit("N", Dimension::Force, 1.0, false),
    unit("Nm", Dimension::Torque, 1.0, false),
];

/// The keyword spelled `text` (any spelling).
pub fn keyword_named(text: &str) -> Option<&'static Keyword> {
    KEYWORDS.iter().find(|k| k.is_spelled(text))
}

/// True for a word that is a keyword and never a name.
pub fn is_reserved(text: &str) -> bool {
    keyword_named(text).is_some_and(Keyword::is_reserved)
}

/// The built-in spelled `text` (any spelling).
pub fn builtin_named(text: &str) -> Option<&'static Builtin> {
    BUILTINS.iter().find(|b| b.is_spelled(text))
}

/// The main spelling of a function name (`DISTANCE` → `DIST`, `sin` → `SIN`);
/// any other name unchanged.
pub fn canonical_function(name: &str) -> &str {
    builtin_named(name).map_or(name, |b| b.name)
}

/// The base unit spelled `text`.
pub fn unit_named(text: &str) -> Option<&'static UnitSpelling> {
    UNITS.iter().find(|u| u.text == text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_spelling_names_one_entry() {
        let mut seen = std::collections::HashSet::new();
        for k in KEYWORDS {
            for s in std::iter::once(&k.name).chain(k.aliases) {
                assert!(seen.insert(*s), "`{s}` twice");
            }
        }
        for b in BUILTINS {
            for s in std::iter::once(&b.name).chain(b.aliases) {
                assert!(seen.insert(*s), "`{s}` twice");
            }
        }
    }

    #[test]
    fn dof_selectors_are_named_after_their_dof() {
        for b in BUILTINS {
            if let BuiltinKind::Dof(d) = b.kind {
                assert_eq!(b.name, d.as_str());
            }
        }
        assert_eq!(canonical_function("DISTANCE"), "DIST");
        assert_eq!(canonical_function("sin"), "SIN");
        assert_eq!(canonical_function("Greifer"), "Greifer");
    }
}
