//! Types and units (CP20xx): the typed expression IR ([`crate::ir::Expr`]).
//!
//! Lowering is two passes. Bottom-up, every expression gets a [`Type`]; a
//! real carries a [`Dim`] (exponents of length, angle, time, force, torque),
//! and a quantity written without unit (a bare number, a real variable) is
//! *free*: it takes the dimension of its context. Top-down
//! (`Checker::settle`), every free number gets its SI value from the
//! context: mm for lengths, degrees for angles (LANGUAGE.md §2.3), the unit
//! written after a comparison's right side for that side. In a product of
//! free factors the context's unit goes to the leftmost factor
//! (`20 * (1 - t) cm` is 0.2 m · (1 − t)); a free factor next to a quantity
//! with a dimension is a pure number (`2 * TX`). The argument of `SIN`,
//! `COS`, `TAN` is an angle: free means radians.

use coplan_syntax::ast::{self, BinaryOp, Dimension, ExprKind as A, UnaryOp, Unit};
use coplan_syntax::builtins::{Argument, BUILTINS, Builtin, BuiltinKind, Measure, Quantity};
use coplan_syntax::suggest::did_you_mean;

use crate::codes::{self, diag};
use crate::ir::{
    At, BinOp, BinaryStep, Component, Dim, Dof, Expr, ExprKind, Function, Qualifier, RealTimeKind,
    SetPointKind, Type,
};
use crate::{Checker, Place};

mod calls;
mod expr;
mod operators;
mod selectors;

use operators::unify;
pub(crate) use operators::unify_dims;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The main spellings of the built-ins of the given kinds (for "did you mean").
fn builtin_names(kinds: fn(BuiltinKind) -> bool) -> impl Iterator<Item = &'static str> {
    BUILTINS
        .iter()
        .filter(move |b| kinds(b.kind))
        .map(|b| b.name)
}

/// Selectors written without arguments, and members after `F.`.
fn is_selector(kind: BuiltinKind) -> bool {
    matches!(
        kind,
        BuiltinKind::Dof(_)
            | BuiltinKind::Component(_)
            | BuiltinKind::Sensor(_)
            | BuiltinKind::RealTime(_)
    )
}

/// Members after `F.`.
fn is_member(kind: BuiltinKind) -> bool {
    matches!(kind, BuiltinKind::Dof(_) | BuiltinKind::Component(_))
}

/// The DOFs.
fn is_dof(kind: BuiltinKind) -> bool {
    matches!(kind, BuiltinKind::Dof(_))
}

/// What can be called with arguments (the cross product is lowered before).
fn is_callable(kind: BuiltinKind) -> bool {
    !matches!(
        kind,
        BuiltinKind::Component(_)
            | BuiltinKind::Cross
            | BuiltinKind::RealTime(RealTimeKind::Duration)
    )
}

/// The built-in whose main spelling is `name` (lowering has replaced the
/// aliases of unqualified calls).
fn builtin(name: &str) -> Option<&'static Builtin> {
    BUILTINS.iter().find(|b| b.name == name)
}

impl Dim {
    /// A dimensionless pure number.
    pub const NONE: Dim = Dim {
        length: 0,
        angle: 0,
        time: 0,
        force: 0,
        torque: 0,
        free: false,
    };
    /// No unit written.
    pub const FREE: Dim = Dim {
        length: 0,
        angle: 0,
        time: 0,
        force: 0,
        torque: 0,
        free: true,
    };
    /// A length.
    pub const LENGTH: Dim = Dim {
        length: 1,
        ..Dim::NONE
    };
    /// An angle.
    pub const ANGLE: Dim = Dim {
        angle: 1,
        ..Dim::NONE
    };

    /// The dimension of a unit.
    pub fn of_unit(u: &Unit) -> Dim {
        Dim::of_dimension(u.dimension, u.per_second)
    }

    /// A base dimension, per second `per_second` times.
    pub fn of_dimension(dimension: Dimension, per_second: u8) -> Dim {
        let mut d = Dim::NONE;
        match dimension {
            Dimension::Length => d.length = 1,
            Dimension::Angle => d.angle = 1,
            Dimension::Time => d.time = 1,
            Dimension::Force => d.force = 1,
            Dimension::Torque => d.torque = 1,
        }
        d.time -= per_second as i8;
        d
    }

    fn exps(self) -> [i8; 5] {
        [self.length, self.angle, self.time, self.force, self.torque]
    }

    fn from_exps(e: [i8; 5]) -> Dim {
        Dim {
            length: e[0],
            angle: e[1],
            time: e[2],
            force: e[3],
            torque: e[4],
            free: false,
        }
    }

    /// True for a fixed dimensionless quantity.
    pub fn is_none(self) -> bool {
        !self.free && self.exps() == [0; 5]
    }

    /// Same exponents (both fixed).
    pub fn same(self, other: Dim) -> bool {
        self.exps() == other.exps()
    }

    /// The SI factor of a free number in this dimension: mm, degrees, s, N, Nm.
    pub fn default_factor(self) -> f64 {
        1e-3f64.powi(self.length as i32) * DEG.powi(self.angle as i32)
    }

    fn mul(self, o: Dim) -> Dim {
        match (self.free, o.free) {
            (true, true) => Dim::FREE,
            (true, false) => {
                if o.is_none() {
                    Dim::FREE
                } else {
                    o
                }
            }
            (false, true) => {
                if self.is_none() {
                    Dim::FREE
                } else {
                    self
                }
            }
            (false, false) => {
                // Saturating: a product of hundreds of lengths has no
                // meaningful unit, but must not overflow.
                let (a, b) = (self.exps(), o.exps());
                Dim::from_exps(std::array::from_fn(|i| a[i].saturating_add(b[i])))
            }
        }
    }

    fn inv(self) -> Dim {
        if self.free {
            return self;
        }
        let a = self.exps();
        Dim::from_exps(std::array::from_fn(|i| a[i].saturating_neg()))
    }
}

/// A word for a dimension (`length`, `rotational speed`, …).
pub fn describe_dim(d: Dim) -> String {
    if d.free {
        return "no unit".into();
    }
    let named = [
        (Dim::NONE, "a pure number"),
        (Dim::LENGTH, "length"),
        (Dim::ANGLE, "angle"),
        (
            Dim {
                time: 1,
                ..Dim::NONE
            },
            "time",
        ),
        (
            Dim {
                force: 1,
                ..Dim::NONE
            },
            "force",
        ),
        (
            Dim {
                torque: 1,
                ..Dim::NONE
            },
            "torque",
        ),
        (
            Dim {
                length: 1,
                time: -1,
                ..Dim::NONE
            },
            "speed",
        ),
        (
            Dim {
                angle: 1,
                time: -1,
                ..Dim::NONE
            },
            "rotational speed",
        ),
        (
            Dim {
                length: 1,
                time: -2,
                ..Dim::NONE
            },
            "acceleration",
        ),
        (
            Dim {
                angle: 1,
                time: -2,
                ..Dim::NONE
            },
            "rotational acceleration",
        ),
    ];
    if let Some((_, n)) = named.iter().find(|(k, _)| k.same(d)) {
        return (*n).to_string();
    }
    let mut parts = Vec::new();
    for (e, u) in d.exps().iter().zip(["mm", "deg", "s", "N", "Nm"]) {
        match e {
            0 => {}
            1 => parts.push(u.to_string()),
            e => parts.push(format!("{u}^{e}")),
        }
    }
    parts.join("·")
}

/// [`describe_dim`] with its article: `a length`, `an angle`, `no unit`.
pub fn a_dim(d: Dim) -> String {
    let word = describe_dim(d);
    if word.starts_with("a ") || word.starts_with("no ") {
        word
    } else if word.starts_with(['a', 'e', 'i', 'o', 'u']) {
        format!("an {word}")
    } else {
        format!("a {word}")
    }
}

/// What is written for a quantity of dimension `d`: its units, or how to
/// make a value of it.
pub fn what_fits(d: Dim) -> String {
    let units = [
        (Dim::LENGTH, "`mm`, `cm` or `m`"),
        (Dim::ANGLE, "`deg`, `grad`, `°` or `rad`"),
        (
            Dim {
                time: 1,
                ..Dim::NONE
            },
            "`s`",
        ),
        (
            Dim {
                force: 1,
                ..Dim::NONE
            },
            "`N`",
        ),
        (
            Dim {
                torque: 1,
                ..Dim::NONE
            },
            "`Nm`",
        ),
        (
            Dim {
                length: 1,
                time: -1,
                ..Dim::NONE
            },
            "`mm/s`, `cm/s` or `m/s`",
        ),
        (
            Dim {
                angle: 1,
                time: -1,
                ..Dim::NONE
            },
            "`deg/s`, `grad/s` or `rad/s`",
        ),
    ];
    if d.free || d.is_none() {
        return "a number without a unit".into();
    }
    match units.iter().find(|(k, _)| k.same(d)) {
        Some((_, u)) => format!("{} (a number in {u})", a_dim(d)),
        None => a_dim(d),
    }
}

fn real(d: Dim) -> Type {
    Type::Real(d)
}

fn describe_type(t: Type) -> String {
    match t {
        Type::Real(d) if d.free => "a real".into(),
        Type::Real(d) => format!("a real ({})", describe_dim(d)),
        Type::Vector(_) => "a vector".into(),
        Type::Point => "a point".into(),
        Type::Axis => "an axis".into(),
        Type::Plane => "a plane".into(),
        Type::Error => "an invalid expression".into(),
    }
}

fn component(name: &str) -> Option<Component> {
    match builtin(name)?.kind {
        BuiltinKind::Component(c) => Some(c),
        _ => None,
    }
}

fn component_type(c: Component) -> Type {
    match c {
        Component::Origin => Type::Point,
        Component::Vector(_) => Type::Vector(Dim::NONE),
        Component::Axis(_) => Type::Axis,
        Component::Plane(_) => Type::Plane,
    }
}

fn dof_dim(dof: Dof) -> Dim {
    quantity_dim(Quantity::OfDof, Some(dof))
}

/// The dimension of a built-in's result; the DOF decides between length and
/// angle (none: the origin, a length). A quantity without a unit of its own
/// (a pure number, a point) is dimensionless.
fn quantity_dim(q: Quantity, dof: Option<Dof>) -> Dim {
    let rotational = dof.is_some_and(Dof::is_rotational);
    q.dimension(rotational)
        .map_or(Dim::NONE, |(d, per_second)| {
            Dim::of_dimension(d, per_second)
        })
}

/// The real-time selector and its dimension.
pub(crate) fn real_time_dim(kind: RealTimeKind, dof: Option<Dof>) -> Dim {
    match kind {
        RealTimeKind::Duration => Dim {
            time: 1,
            ..Dim::NONE
        },
        RealTimeKind::Speed | RealTimeKind::Acceleration => {
            let per = if kind == RealTimeKind::Speed { 1 } else { 2 };
            let base = dof.map_or(Dim::LENGTH, dof_dim);
            Dim { time: -per, ..base }
        }
    }
}
