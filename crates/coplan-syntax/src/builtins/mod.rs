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

mod keywords;
mod selectors;

pub use keywords::KEYWORDS;
pub use selectors::BUILTINS;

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

impl Function {
    /// The function's value at `x` (angles in rad).
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Function::Exp => x.exp(),
            Function::Sqrt => x.sqrt(),
            Function::Sin => x.sin(),
            Function::Cos => x.cos(),
            Function::Tan => x.tan(),
            Function::Acos => x.acos(),
            Function::Asin => x.asin(),
            Function::Atan => x.atan(),
            Function::Log => x.ln(),
        }
    }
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

const DEG: f64 = std::f64::consts::PI / 180.0;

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
