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

use coplan_diagnostics::Span;
use coplan_syntax::ast::{self, BinaryOp, Dimension, ExprKind as A, UnaryOp, Unit};
use coplan_syntax::builtins::{Argument, BUILTINS, Builtin, BuiltinKind, Measure, Quantity};
use coplan_syntax::suggest::did_you_mean;

use crate::codes::{self, diag};
use crate::ir::{
    At, BinOp, BinaryStep, Component, Dim, Dof, Expr, ExprKind, Function, Qualifier, RealTimeKind,
    SetPointKind, Type,
};
use crate::{Checker, Place};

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

impl Expr {
    fn new(kind: ExprKind, ty: Type, span: Span) -> Expr {
        Expr { kind, ty, span }
    }

    fn error(span: Span) -> Expr {
        Expr::new(ExprKind::Error, Type::Error, span)
    }

    /// The dimension of a real expression.
    pub fn dim(&self) -> Option<Dim> {
        match self.ty {
            Type::Real(d) | Type::Vector(d) => Some(d),
            Type::Point => Some(Dim::LENGTH),
            _ => None,
        }
    }

    /// True when the formal time `t` occurs.
    pub fn depends_on_t(&self) -> bool {
        let mut found = false;
        self.walk(&mut |e| {
            if matches!(e.kind, ExprKind::Time) {
                found = true;
            }
        });
        found
    }

    /// True when no selector, variable or `t` occurs (a constant).
    pub fn is_constant(&self) -> bool {
        let mut constant = true;
        self.walk(&mut |e| match e.kind {
            ExprKind::Number { .. } | ExprKind::Neg(_) | ExprKind::Binary { .. } => {}
            ExprKind::Function { .. } | ExprKind::VectorLiteral(_) => {}
            _ => constant = false,
        });
        constant
    }

    /// True when the only non-constant leaves are `t` and numbers.
    pub fn is_function_of_t(&self) -> bool {
        let mut ok = true;
        self.walk(&mut |e| match e.kind {
            ExprKind::Number { .. } | ExprKind::Neg(_) | ExprKind::Binary { .. } => {}
            ExprKind::Function { .. } | ExprKind::Time => {}
            _ => ok = false,
        });
        ok
    }

    /// Visits every node (a chain once, then its operands in order).
    pub fn walk(&self, f: &mut dyn FnMut(&Expr)) {
        f(self);
        match &self.kind {
            ExprKind::VectorLiteral(v) => v.iter().for_each(|e| e.walk(f)),
            ExprKind::Neg(e) | ExprKind::Function { arg: e, .. } => e.walk(f),
            ExprKind::Binary { first, rest } => {
                first.walk(f);
                for step in rest {
                    step.right.walk(f);
                }
            }
            ExprKind::Dist(left, right) | ExprKind::Angle(left, right) => {
                left.walk(f);
                right.walk(f);
            }
            _ => {}
        }
    }

    /// Evaluates a real expression (SI) at formal time `t` (`None`: `t` unknown).
    pub fn eval(&self, t: Option<f64>) -> Option<f64> {
        Some(match &self.kind {
            ExprKind::Number { value_si, .. } => *value_si,
            ExprKind::Time => t?,
            ExprKind::Neg(e) => -e.eval(t)?,
            ExprKind::Binary { first, rest } => {
                let mut a = first.eval(t)?;
                for step in rest {
                    let b = step.right.eval(t)?;
                    a = match step.op {
                        BinOp::Add => a + b,
                        BinOp::Sub => a - b,
                        BinOp::Mul => a * b,
                        BinOp::Div if b != 0.0 => a / b,
                        _ => return None,
                    };
                    // Every intermediate result is finite, as each node of
                    // a tree of binary operations would check.
                    if !a.is_finite() {
                        return None;
                    }
                }
                a
            }
            ExprKind::Function { function, arg } => {
                let x = arg.eval(t)?;
                match function {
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
            _ => return None,
        })
        .filter(|v| v.is_finite())
    }

    /// A canonical text of the expression (spans ignored), used to group
    /// constraints on the same quantity.
    pub fn key(&self) -> String {
        let mut out = String::new();
        self.write_key(&mut out);
        out
    }

    fn write_key(&self, out: &mut String) {
        use std::fmt::Write as _;
        match &self.kind {
            ExprKind::Number { value_si, .. } => {
                let _ = write!(out, "{value_si}");
            }
            ExprKind::Time => out.push('t'),
            ExprKind::Variable(v) => out.push_str(v),
            ExprKind::Dof { qualifier, dof, at } => {
                let _ = write!(out, "{}{}({at:?})", qual_key(*qualifier), dof.as_str());
            }
            ExprKind::Sensor { kind, dof } => {
                let _ = write!(out, "{kind:?}({})", dof.as_str());
            }
            ExprKind::RealTime { kind, dof } => {
                let _ = write!(out, "{kind:?}({})", dof.map_or("", |d| d.as_str()));
            }
            ExprKind::Component {
                qualifier,
                component,
            } => {
                let _ = write!(out, "{}{component:?}", qual_key(*qualifier));
            }
            ExprKind::VectorLiteral(v) => {
                out.push('(');
                for (i, e) in v.iter().enumerate() {
                    if i > 0 {
                        out.push(',');
                    }
                    e.write_key(out);
                }
                out.push(')');
            }
            ExprKind::Neg(e) => {
                out.push_str("-(");
                e.write_key(out);
                out.push(')');
            }
            // `((a Add b) Add c)`: the text of the tree of binary operations.
            ExprKind::Binary { first, rest } => {
                out.extend(std::iter::repeat_n('(', rest.len()));
                first.write_key(out);
                for step in rest {
                    let _ = write!(out, " {:?} ", step.op);
                    step.right.write_key(out);
                    out.push(')');
                }
            }
            ExprKind::Function { function, arg } => {
                let _ = write!(out, "{function:?}(");
                arg.write_key(out);
                out.push(')');
            }
            ExprKind::Dist(a, b) | ExprKind::Angle(a, b) => {
                out.push_str(if matches!(self.kind, ExprKind::Dist(..)) {
                    "DIST("
                } else {
                    "ANGLE("
                });
                a.write_key(out);
                out.push(',');
                b.write_key(out);
                out.push(')');
            }
            ExprKind::Error => out.push('?'),
        }
    }
}

fn qual_key(q: Option<Qualifier>) -> String {
    match q {
        None => String::new(),
        Some(Qualifier::Relation(r)) => format!("r{r}."),
        Some(Qualifier::Frame(f)) => format!("f{f}."),
    }
}

impl Checker<'_> {
    /// Lowers and types an expression (bottom-up). Call [`settle`](Self::settle) afterwards.
    pub(crate) fn expr(&mut self, e: &ast::Expr, place: Place) -> Expr {
        let span = e.span;
        match &e.kind {
            A::Number { value, unit } => match unit {
                Some(u) => Expr::new(
                    ExprKind::Number {
                        written: *value,
                        value_si: value * u.unit.si_factor,
                    },
                    real(Dim::of_unit(&u.unit)),
                    span,
                ),
                None => Expr::new(
                    ExprKind::Number {
                        written: *value,
                        value_si: *value,
                    },
                    real(Dim::FREE),
                    span,
                ),
            },
            A::Pi => Expr::new(
                ExprKind::Number {
                    written: std::f64::consts::PI,
                    value_si: std::f64::consts::PI,
                },
                real(Dim::NONE),
                span,
            ),
            A::Name(id) => self.name_expr(id, place),
            A::Vector(elems) => self.vector(elems, place, span),
            A::Paren(inner) => {
                let mut x = self.expr(inner, place);
                x.span = span;
                x
            }
            A::Unary { op, operand } => {
                let x = self.expr(operand, place);
                self.unary(*op, x, span)
            }
            A::Binary { first, rest } => self.chain(first, rest, place, span),
            A::Call {
                qualifier,
                function,
                args,
            } => self.call(qualifier.as_ref(), function, args, place, span),
            A::Member { object, member } => self.member(object, member, place, span),
            A::Missing => Expr::error(span),
        }
    }

    fn vector(&mut self, elems: &[ast::Expr], place: Place, span: Span) -> Expr {
        let items = elems.iter().map(|el| self.expr(el, place)).collect();
        self.vector_type(items, span)
    }

    fn vector_type(&mut self, items: Vec<Expr>, span: Span) -> Expr {
        let mut dim = Dim::FREE;
        let mut ok = true;
        for x in &items {
            match x.ty {
                Type::Real(d) => match unify(dim, d) {
                    Some(u) => dim = u,
                    None => {
                        self.emit(diag(
                            &codes::DIMENSION_MISMATCH,
                            x.span,
                            format!(
                                "vector components of different dimensions ({} and {})",
                                describe_dim(dim),
                                describe_dim(d)
                            ),
                        ));
                        ok = false;
                    }
                },
                Type::Error => ok = false,
                t => {
                    self.type_mismatch(x.span, "a vector component", "a real", t);
                    ok = false;
                }
            }
        }
        if items.len() != 3 || !ok {
            return Expr::new(ExprKind::VectorLiteral(items), Type::Error, span);
        }
        Expr::new(ExprKind::VectorLiteral(items), Type::Vector(dim), span)
    }

    fn unary(&mut self, op: UnaryOp, x: Expr, span: Span) -> Expr {
        match (op, x.ty) {
            (_, Type::Error) => Expr::error(span),
            (UnaryOp::Plus, _) => x,
            (UnaryOp::Neg, Type::Real(_) | Type::Vector(_)) => {
                let ty = x.ty;
                Expr::new(ExprKind::Neg(Box::new(x)), ty, span)
            }
            (UnaryOp::Neg, Type::Point) => {
                Expr::new(ExprKind::Neg(Box::new(x)), Type::Vector(Dim::LENGTH), span)
            }
            (UnaryOp::Neg, t) => {
                self.type_mismatch(span, "`-`", "a real or a vector", t);
                Expr::error(span)
            }
        }
    }

    fn type_mismatch(&mut self, span: Span, what: &str, expected: &str, found: Type) {
        self.emit(diag(
            &codes::TYPE_MISMATCH,
            span,
            format!("{what} needs {expected}, found {}", describe_type(found)),
        ));
    }

    fn name_expr(&mut self, id: &ast::Ident, place: Place) -> Expr {
        let span = id.span;
        let name = id.text.as_str();
        if name == "t" {
            return Expr::new(ExprKind::Time, real(Dim::NONE), span);
        }
        if let Some(dof) = Dof::parse(name) {
            self.unqualified(place, span, name);
            return Expr::new(
                ExprKind::Dof {
                    qualifier: None,
                    dof,
                    at: At::Always,
                },
                real(dof_dim(dof)),
                span,
            );
        }
        if let Some(c) = component(name) {
            self.unqualified(place, span, name);
            return Expr::new(
                ExprKind::Component {
                    qualifier: None,
                    component: c,
                },
                component_type(c),
                span,
            );
        }
        match builtin(name).map(|b| b.kind) {
            Some(BuiltinKind::RealTime(kind)) => {
                if kind != RealTimeKind::Duration {
                    self.unqualified(place, span, name);
                }
                return Expr::new(
                    ExprKind::RealTime { kind, dof: None },
                    real(real_time_dim(kind, None)),
                    span,
                );
            }
            Some(BuiltinKind::Sensor(_)) => {
                self.emit(
                    diag(
                        &codes::WRONG_ARGUMENT_COUNT,
                        span,
                        format!("`{name}` needs a DOF argument"),
                    )
                    .with_help(format!("write `{name}(TZ)` or similar")),
                );
                return Expr::error(span);
            }
            _ => {}
        }
        if self.frame_names.contains_key(name) || self.relation_names.contains_key(name) {
            let what = if self.relation_names.contains_key(name) {
                "relation"
            } else {
                "frame"
            };
            self.emit(
                diag(
                    &codes::SELECTOR_AS_VALUE,
                    span,
                    format!("{what} `{name}` is used as a value"),
                )
                .with_help(format!(
                    "select a component: `{name}.ORIGIN`, `{name}.Z_AXIS`, `{name}.TZ(t)`, …"
                )),
            );
            return Expr::error(span);
        }
        let selector_like = name.len() >= 2
            && name
                .chars()
                .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_');
        if selector_like && let Some(s) = did_you_mean(name, builtin_names(is_selector)) {
            self.emit(
                diag(
                    &codes::UNKNOWN_SELECTOR,
                    span,
                    format!("unknown selector `{name}`"),
                )
                .with_suggestion(format!("replace with `{s}`"), span, s)
                .with_note("an upper-case name close to a selector is taken as a misspelt selector; real variables are written in lower case"),
            );
            return Expr::error(span);
        }
        self.use_variable(name, span);
        Expr::new(ExprKind::Variable(name.to_string()), real(Dim::FREE), span)
    }

    fn unqualified(&mut self, place: Place, span: Span, name: &str) {
        if place == Place::Global {
            self.emit(
                diag(
                    &codes::UNQUALIFIED_IN_GLOBAL,
                    span,
                    format!("`{name}` in the global constraint does not say which relation it belongs to"),
                )
                .with_help(format!("qualify it: `<relation>.{name}`")),
            );
        }
    }

    fn qualifier(&mut self, q: &ast::Ident) -> Option<Qualifier> {
        if let Some(&r) = self.relation_names.get(&q.text) {
            return Some(Qualifier::Relation(r));
        }
        if let Some(&f) = self.frame_names.get(&q.text) {
            return Some(Qualifier::Frame(f));
        }
        if Self::is_world_name(&q.text) {
            let f = self.world_frame(q.span, &q.text);
            return Some(Qualifier::Frame(f));
        }
        let mut d = diag(
            &codes::UNDEFINED_FRAME,
            q.span,
            format!("`{}` is neither a frame nor a relation", q.text),
        );
        let mut names: Vec<String> = self.frame_names.keys().cloned().collect();
        names.extend(self.relation_names.keys().cloned());
        names.sort();
        if let Some(s) = did_you_mean(&q.text, names.iter().map(String::as_str)) {
            d = d.with_suggestion(format!("replace with `{s}`"), q.span, s);
        }
        self.emit(d);
        None
    }

    /// A qualified DOF selector is meaningful in the global constraint, in
    /// termination conditions, and inside its own relation.
    fn check_qualified_dof(&mut self, q: Qualifier, place: Place, span: Span, text: &str) {
        if let Place::Relation(r) = place
            && q != Qualifier::Relation(r)
        {
            self.emit(
                diag(
                    &codes::QUALIFIED_IN_RELATION,
                    span,
                    format!(
                        "`{text}` selects another relation's DOF inside a relation's constraint"
                    ),
                )
                .with_help("constraints between relations belong in GLOBAL_CONSTRAINT"),
            );
        }
    }

    fn member(
        &mut self,
        object: &ast::Ident,
        member: &ast::Ident,
        place: Place,
        span: Span,
    ) -> Expr {
        let name = member.text.as_str();
        let known = Dof::parse(name).is_some() || component(name).is_some();
        if !known {
            let mut d = diag(
                &codes::UNKNOWN_SELECTOR,
                member.span,
                format!("unknown selector `{}.{name}`", object.text),
            );
            let members = builtin_names(is_member);
            if let Some(s) = did_you_mean(name, members) {
                d = d.with_suggestion(format!("replace with `{s}`"), member.span, s);
            } else {
                d = d.with_help("frame selectors are `ORIGIN`, `X_VECTOR`…`Z_VECTOR`, `X_AXIS`…`Z_AXIS`, `XY_PLANE`, `XZ_PLANE`, `YZ_PLANE` and `TX`…`RZ`");
            }
            self.emit(d);
            return Expr::error(span);
        }
        let Some(q) = self.qualifier(object) else {
            return Expr::error(span);
        };
        if let Some(dof) = Dof::parse(name) {
            self.check_qualified_dof(q, place, span, &format!("{}.{name}", object.text));
            return Expr::new(
                ExprKind::Dof {
                    qualifier: Some(q),
                    dof,
                    at: At::Always,
                },
                real(dof_dim(dof)),
                span,
            );
        }
        let c = component(name).unwrap_or(Component::Origin);
        Expr::new(
            ExprKind::Component {
                qualifier: Some(q),
                component: c,
            },
            component_type(c),
            span,
        )
    }

    fn dof_arg(&mut self, what: &str, args: &[ast::Expr], span: Span) -> Option<Dof> {
        if args.len() != 1 {
            self.emit(diag(
                &codes::WRONG_ARGUMENT_COUNT,
                span,
                format!("`{what}` takes one DOF, found {} arguments", args.len()),
            ));
            return None;
        }
        let a = &args[0];
        if let A::Name(id) = &a.kind {
            if let Some(d) = Dof::parse(&id.text) {
                return Some(d);
            }
            let mut d = diag(
                &codes::UNKNOWN_SELECTOR,
                a.span,
                format!("`{}` is not a DOF", id.text),
            );
            if let Some(s) = did_you_mean(&id.text, builtin_names(is_dof)) {
                d = d.with_suggestion(format!("replace with `{s}`"), a.span, s);
            } else {
                d = d.with_help("the DOF are `TX`, `TY`, `TZ`, `RX`, `RY`, `RZ`");
            }
            self.emit(d);
            return None;
        }
        if matches!(a.kind, A::Missing) {
            return None;
        }
        self.emit(
            diag(
                &codes::UNKNOWN_SELECTOR,
                a.span,
                format!("`{what}` takes a DOF (`TX` … `RZ`)"),
            )
            .with_help("the DOF are `TX`, `TY`, `TZ`, `RX`, `RY`, `RZ`"),
        );
        None
    }

    /// A call: each kind of callee in a function of its own, the recursion
    /// into the arguments apart from the checks (small stack frames on the
    /// recursive path, see `coplan_syntax::ast::MAX_NESTING`).
    fn call(
        &mut self,
        qualifier: Option<&ast::Ident>,
        function_id: &ast::Ident,
        args: &[ast::Expr],
        place: Place,
        span: Span,
    ) -> Expr {
        let fname = function_id.text.as_str();
        // DOF with time argument.
        if let Some(dof) = Dof::parse(fname) {
            return self.dof_call(dof, qualifier, function_id, args, place, span);
        }
        if let Some(qid) = qualifier {
            self.no_qualifier(qid, fname);
        }
        match builtin(fname).map(|b| (b, b.kind)) {
            Some((_, BuiltinKind::Sensor(kind))) => self.sensor_call(kind, function_id, args, span),
            Some((_, BuiltinKind::RealTime(kind))) if kind != RealTimeKind::Duration => {
                self.real_time_call(kind, fname, args, span)
            }
            Some((_, BuiltinKind::Measure(measure))) => {
                if !self.measure_arity(fname, args, span) {
                    return Expr::error(span);
                }
                let a = self.expr(&args[0], place);
                let b = self.expr(&args[1], place);
                self.measure(measure, fname, a, b, span)
            }
            _ => {
                let Some((b, f)) = self.function_arity(function_id, args, span) else {
                    return Expr::error(span);
                };
                let x = self.expr(&args[0], place);
                self.function(b, f, x, span)
            }
        }
    }

    fn dof_call(
        &mut self,
        dof: Dof,
        qualifier: Option<&ast::Ident>,
        function_id: &ast::Ident,
        args: &[ast::Expr],
        place: Place,
        span: Span,
    ) -> Expr {
        let fname = function_id.text.as_str();
        let q = match qualifier {
            Some(qid) => match self.qualifier(qid) {
                Some(q) => {
                    self.check_qualified_dof(q, place, span, &format!("{}.{fname}", qid.text));
                    Some(q)
                }
                None => return Expr::error(span),
            },
            None => {
                self.unqualified(place, function_id.span, fname);
                None
            }
        };
        let at = self.time_argument(fname, args, span);
        Expr::new(
            ExprKind::Dof {
                qualifier: q,
                dof,
                at: at.unwrap_or(At::Always),
            },
            real(dof_dim(dof)),
            span,
        )
    }

    fn no_qualifier(&mut self, qid: &ast::Ident, fname: &str) {
        self.emit(
            diag(
                &codes::QUALIFIED_IN_RELATION,
                qid.span,
                format!("`{fname}` takes no qualifier"),
            )
            .with_help(format!("write `{fname}(…)`; sensor and real-time selectors refer to the relation they are written in")),
        );
    }

    fn sensor_call(
        &mut self,
        kind: SetPointKind,
        function_id: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Expr {
        let fname = function_id.text.as_str();
        let dof = self.dof_arg(fname, args, span);
        let Some(dof) = dof else {
            return Expr::error(span);
        };
        match (kind, dof.is_translation()) {
            (SetPointKind::Torque, true) => {
                let rot = ["RX", "RY", "RZ"][dof.index()];
                self.emit(
                    diag(
                        &codes::TORQUE_ON_TRANSLATION,
                        span,
                        format!(
                            "`TORQUE({})` is not a torque: `{}` is a translation",
                            dof.as_str(),
                            dof.as_str()
                        ),
                    )
                    .with_suggestion("a force along it", function_id.span, "FORCE")
                    .with_help(format!("the torque about that axis is `TORQUE({rot})`")),
                );
                return Expr::error(span);
            }
            (SetPointKind::Force, false) => {
                let tr = ["TX", "TY", "TZ"][dof.index() - 3];
                self.emit(
                    diag(
                        &codes::FORCE_ON_ROTATION,
                        span,
                        format!(
                            "`FORCE({})` is not a force: `{}` is a rotation",
                            dof.as_str(),
                            dof.as_str()
                        ),
                    )
                    .with_suggestion("a torque about it", function_id.span, "TORQUE")
                    .with_help(format!("the force along that axis is `FORCE({tr})`")),
                );
                return Expr::error(span);
            }
            _ => {}
        }
        let result = builtin(fname).map_or(Quantity::PureNumber, |b| b.result);
        Expr::new(
            ExprKind::Sensor { kind, dof },
            real(quantity_dim(result, Some(dof))),
            span,
        )
    }

    fn real_time_call(
        &mut self,
        kind: RealTimeKind,
        fname: &str,
        args: &[ast::Expr],
        span: Span,
    ) -> Expr {
        let Some(dof) = self.dof_arg(fname, args, span) else {
            return Expr::error(span);
        };
        Expr::new(
            ExprKind::RealTime {
                kind,
                dof: Some(dof),
            },
            real(real_time_dim(kind, Some(dof))),
            span,
        )
    }

    /// Whether `DIST`/`ANGLE` has its two arguments (else a diagnostic).
    fn measure_arity(&mut self, fname: &str, args: &[ast::Expr], span: Span) -> bool {
        if args.len() != 2 {
            self.emit(diag(
                &codes::WRONG_ARGUMENT_COUNT,
                span,
                format!(
                    "`{fname}` takes two frame components, found {} arguments",
                    args.len()
                ),
            ));
            return false;
        }
        true
    }

    /// `DIST(a, b)` / `ANGLE(a, b)` of typed arguments.
    fn measure(&mut self, measure: Measure, fname: &str, a: Expr, b: Expr, span: Span) -> Expr {
        let mut ok = true;
        for x in [&a, &b] {
            match x.ty {
                Type::Error => ok = false,
                Type::Point | Type::Vector(_) if measure == Measure::Angle => {
                    self.emit(
                        diag(
                            &codes::ANGLE_WITH_POINT,
                            x.span,
                            "`ANGLE` with a point has no meaning",
                        )
                        .with_help("use an axis (`Z_AXIS`) or a plane (`XY_PLANE`); for a point use `DIST`")
                        .with_note("seed 5.2.2 and appendix B define angles between axes and planes only"),
                    );
                    ok = false;
                }
                Type::Point | Type::Vector(_) | Type::Axis | Type::Plane => {}
                t => {
                    self.type_mismatch(
                        x.span,
                        &format!("`{fname}`"),
                        "a point, an axis or a plane",
                        t,
                    );
                    ok = false;
                }
            }
        }
        if !ok {
            return Expr::error(span);
        }
        if measure == Measure::Dist {
            Expr::new(
                ExprKind::Dist(Box::new(a), Box::new(b)),
                real(quantity_dim(Quantity::Length, None)),
                span,
            )
        } else {
            Expr::new(
                ExprKind::Angle(Box::new(a), Box::new(b)),
                real(Dim::ANGLE),
                span,
            )
        }
    }

    /// The function called, when it is one and has one argument (else a diagnostic).
    fn function_arity(
        &mut self,
        function_id: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Option<(&'static Builtin, Function)> {
        let fname = function_id.text.as_str();
        let function = builtin(fname).and_then(|b| match b.kind {
            BuiltinKind::Function(f) => Some((b, f)),
            _ => None,
        });
        let Some(function) = function else {
            let mut d = diag(
                &codes::UNKNOWN_SELECTOR,
                function_id.span,
                format!("unknown function `{fname}`"),
            );
            if let Some(s) = did_you_mean(fname, builtin_names(is_callable)) {
                d = d.with_suggestion(format!("replace with `{s}`"), function_id.span, s);
            } else {
                d = d.with_help("the functions are EXP, SQRT, SIN, COS, TAN, ACOS, ASIN, ATAN, LOG, DIST and ANGLE");
            }
            self.emit(d);
            return None;
        };
        if args.len() != 1 {
            self.emit(diag(
                &codes::WRONG_ARGUMENT_COUNT,
                span,
                format!("`{fname}` takes one argument, found {}", args.len()),
            ));
            return None;
        }
        Some(function)
    }

    /// `f(x)` of a typed argument, by the argument and result of its built-in.
    fn function(&mut self, b: &Builtin, f: Function, x: Expr, span: Span) -> Expr {
        let fname = b.name;
        let Type::Real(d) = x.ty else {
            if x.ty != Type::Error {
                self.type_mismatch(x.span, &format!("`{fname}`"), "a real", x.ty);
            }
            return Expr::error(span);
        };
        let accepted = match b.argument {
            Argument::Angle => d.free || d.is_none() || d.same(Dim::ANGLE),
            Argument::PureNumber => d.free || d.is_none(),
            _ => true,
        };
        if !accepted {
            let wanted = if b.argument == Argument::Angle {
                "an angle"
            } else {
                "a pure number"
            };
            self.emit(diag(
                &codes::DIMENSION_MISMATCH,
                x.span,
                format!("`{fname}` takes {wanted}, found {}", describe_dim(d)),
            ));
            return Expr::error(span);
        }
        let result = match b.result {
            Quantity::SquareRoot if d.free => Dim::FREE,
            Quantity::SquareRoot => {
                let e = d.exps();
                if e.iter().any(|x| x % 2 != 0) {
                    self.emit(diag(
                        &codes::DIMENSION_MISMATCH,
                        x.span,
                        format!("`{fname}` of {} has no unit", describe_dim(d)),
                    ));
                    return Expr::error(span);
                }
                Dim::from_exps(e.map(|x| x / 2))
            }
            q => quantity_dim(q, None),
        };
        Expr::new(
            ExprKind::Function {
                function: f,
                arg: Box::new(x),
            },
            real(result),
            span,
        )
    }

    fn time_argument(&mut self, fname: &str, args: &[ast::Expr], span: Span) -> Option<At> {
        if args.len() != 1 {
            self.emit(diag(
                &codes::WRONG_ARGUMENT_COUNT,
                span,
                format!(
                    "`{fname}` takes one time argument (`t`, `0` or `1`), found {}",
                    args.len()
                ),
            ));
            return None;
        }
        let a = &args[0];
        let at = match &a.kind {
            A::Name(id) if id.text == "t" => Some(At::Always),
            A::Number { value, unit: None } if *value == 0.0 => Some(At::Start),
            A::Number { value, unit: None } if *value == 1.0 => Some(At::End),
            _ => None,
        };
        if at.is_none() {
            self.emit(
                diag(
                    &codes::BAD_TIME_ARGUMENT,
                    a.span,
                    format!("`{fname}` takes the time `t`, `0` or `1`"),
                )
                .with_help(format!("write `{fname}(t)` for all times, `{fname}(0)` for the start, `{fname}(1)` for the end")),
            );
        }
        at
    }

    /// Types a chain of binary operations step by step (no recursion along
    /// the chain, however long it is). The first failing step makes the
    /// whole chain an error; the right operands after it are still typed.
    fn chain(
        &mut self,
        first: &ast::Expr,
        rest: &[ast::BinaryStep],
        place: Place,
        span: Span,
    ) -> Expr {
        let first = self.expr(first, place);
        let (mut ty, mut left_span) = (first.ty, first.span);
        let mut steps: Vec<BinaryStep> = Vec::with_capacity(rest.len());
        let mut ok = true;
        for step in rest {
            let right = self.expr(&step.right, place);
            if !ok {
                continue;
            }
            match self.binary(step.op, ty, left_span, &right, step.span) {
                Some((op, result)) => {
                    ty = result;
                    left_span = step.span;
                    steps.push(BinaryStep {
                        op,
                        right,
                        ty,
                        span: step.span,
                    });
                }
                None => ok = false,
            }
        }
        if !ok || steps.is_empty() {
            return Expr::error(span);
        }
        Expr::new(
            ExprKind::Binary {
                first: Box::new(first),
                rest: steps,
            },
            ty,
            span,
        )
    }

    /// The operator and result type of `left op right` (`left` of type
    /// `lt` at `lspan`, the operation at `span`); `None` after a diagnostic,
    /// or silently when an operand is already an error.
    fn binary(
        &mut self,
        op: BinaryOp,
        lt: Type,
        lspan: Span,
        r: &Expr,
        span: Span,
    ) -> Option<(BinOp, Type)> {
        if lt == Type::Error || r.ty == Type::Error {
            return None;
        }
        let vec_of = |t: Type| match t {
            Type::Vector(d) => Some(d),
            Type::Point => Some(Dim::LENGTH),
            _ => None,
        };
        let rt = r.ty;
        match op {
            BinaryOp::Add | BinaryOp::Sub => {
                let iop = if op == BinaryOp::Add {
                    BinOp::Add
                } else {
                    BinOp::Sub
                };
                let (ld, rd, vector) = match (lt, rt) {
                    (Type::Real(a), Type::Real(b)) => (a, b, false),
                    _ => match (vec_of(lt), vec_of(rt)) {
                        (Some(a), Some(b)) => (a, b, true),
                        _ => {
                            self.emit(diag(
                                &codes::TYPE_MISMATCH,
                                span,
                                format!(
                                    "`{}` between {} and {}",
                                    op.as_str(),
                                    describe_type(lt),
                                    describe_type(rt)
                                ),
                            ));
                            return None;
                        }
                    },
                };
                match unify(ld, rd) {
                    Some(d) => {
                        let ty = if vector {
                            Type::Vector(d)
                        } else {
                            Type::Real(d)
                        };
                        Some((iop, ty))
                    }
                    None => {
                        self.emit(
                            diag(
                                &codes::DIMENSION_MISMATCH,
                                span,
                                format!(
                                    "`{}` between a {} and a {}",
                                    op.as_str(),
                                    describe_dim(ld),
                                    describe_dim(rd)
                                ),
                            )
                            .with_label(lspan, describe_dim(ld))
                            .with_label(r.span, describe_dim(rd)),
                        );
                        None
                    }
                }
            }
            BinaryOp::Mul => match (lt, rt) {
                (Type::Real(a), Type::Real(b)) => Some((BinOp::Mul, real(a.mul(b)))),
                (Type::Real(a), _) if vec_of(rt).is_some() => {
                    let b = vec_of(rt).unwrap_or(Dim::NONE);
                    Some((BinOp::Mul, Type::Vector(a.mul(b))))
                }
                (_, Type::Real(b)) if vec_of(lt).is_some() => {
                    let a = vec_of(lt).unwrap_or(Dim::NONE);
                    Some((BinOp::Mul, Type::Vector(a.mul(b))))
                }
                _ => match (vec_of(lt), vec_of(rt)) {
                    (Some(a), Some(b)) => Some((BinOp::Dot, real(a.mul(b)))),
                    _ => {
                        self.emit(diag(
                            &codes::TYPE_MISMATCH,
                            span,
                            format!(
                                "`*` between {} and {}",
                                describe_type(lt),
                                describe_type(rt)
                            ),
                        ));
                        None
                    }
                },
            },
            BinaryOp::Div => match (lt, rt) {
                (Type::Real(a), Type::Real(b)) => {
                    let d = if b.free {
                        if a.free { Dim::FREE } else { a }
                    } else {
                        a.mul(b.inv())
                    };
                    Some((BinOp::Div, real(d)))
                }
                (_, Type::Real(b)) if vec_of(lt).is_some() => {
                    let a = vec_of(lt).unwrap_or(Dim::NONE);
                    let d = if b.free { a } else { a.mul(b.inv()) };
                    Some((BinOp::Div, Type::Vector(d)))
                }
                _ => {
                    self.emit(diag(
                        &codes::TYPE_MISMATCH,
                        span,
                        format!(
                            "`/` between {} and {}",
                            describe_type(lt),
                            describe_type(rt)
                        ),
                    ));
                    None
                }
            },
            BinaryOp::Cross => match (vec_of(lt), vec_of(rt)) {
                (Some(a), Some(b)) => Some((BinOp::Cross, Type::Vector(a.mul(b)))),
                _ => {
                    self.emit(diag(
                        &codes::TYPE_MISMATCH,
                        span,
                        format!(
                            "`×` between {} and {}: the cross product takes two vectors",
                            describe_type(lt),
                            describe_type(rt)
                        ),
                    ));
                    None
                }
            },
        }
    }

    /// Top-down: gives every free number its SI value from the context
    /// (`expected`: the dimension and the factor of a free number there) and
    /// records the dimension real variables take.
    pub(crate) fn settle(&mut self, e: &mut Expr, expected: (Dim, f64)) {
        let own = e.dim();
        let exp = match own {
            Some(d) if !d.free => (d, d.default_factor()),
            _ => expected,
        };
        match &mut e.kind {
            ExprKind::Number { written, value_si } if own.is_some_and(|d| d.free) => {
                *value_si = *written * exp.1;
            }
            ExprKind::Variable(name) => {
                if !exp.0.free
                    && let Some(&i) = self.variables.get(name.as_str())
                    && self.ir.real_variables[i].dimension.is_none()
                {
                    self.ir.real_variables[i].dimension = Some(exp.0);
                }
            }
            ExprKind::Neg(x) => self.settle(x, exp),
            ExprKind::VectorLiteral(items) => {
                for x in items {
                    self.settle(x, exp);
                }
            }
            ExprKind::Binary { first, rest } => self.settle_chain(first, rest, exp),
            ExprKind::Function { function, arg } => {
                let ae = match function {
                    Function::Sqrt => {
                        let d = exp.0;
                        let a = d.exps();
                        (
                            Dim::from_exps(a.map(|x| x.saturating_mul(2))),
                            exp.1 * exp.1,
                        )
                    }
                    _ => (Dim::NONE, 1.0),
                };
                self.settle(arg, ae);
            }
            ExprKind::Dist(a, b) | ExprKind::Angle(a, b) => {
                self.settle(a, (Dim::LENGTH, 1e-3));
                self.settle(b, (Dim::LENGTH, 1e-3));
            }
            _ => {}
        }
    }
    /// Settles a chain: `exp` is what the whole chain expects.
    fn settle_chain(&mut self, first: &mut Expr, rest: &mut [BinaryStep], exp: (Dim, f64)) {
        // The expectations of the steps, from the last (the whole
        // chain) down: a step's left operand is the chain before it.
        let mut expected = vec![(Dim::NONE, 1.0); rest.len()];
        let mut exp = exp;
        for i in (0..rest.len()).rev() {
            let step_dim = dim_of(rest[i].ty);
            if i + 1 < rest.len() {
                exp = match step_dim {
                    Some(d) if !d.free => (d, d.default_factor()),
                    _ => exp,
                };
            }
            let left_dim = if i == 0 {
                first.dim()
            } else {
                dim_of(rest[i - 1].ty)
            };
            let (le, re) = operand_expectations(rest[i].op, left_dim, rest[i].right.dim(), exp);
            expected[i] = re;
            exp = le;
        }
        // Settled left to right, as a tree would be (a real
        // variable takes the dimension of its first use).
        self.settle(first, exp);
        for (step, re) in rest.iter_mut().zip(expected) {
            self.settle(&mut step.right, re);
        }
    }
}

/// The dimension of a value of type `ty` (as [`Expr::dim`]).
fn dim_of(ty: Type) -> Option<Dim> {
    match ty {
        Type::Real(d) | Type::Vector(d) => Some(d),
        Type::Point => Some(Dim::LENGTH),
        _ => None,
    }
}

/// What the left and right operand of `op` expect, given their dimensions
/// and what the operation expects (`settle`): a sum passes the expectation
/// to both sides; in a product of free factors it goes to the leftmost
/// factor, a free factor next to a quantity with a dimension is a pure number.
fn operand_expectations(
    op: BinOp,
    left: Option<Dim>,
    right: Option<Dim>,
    exp: (Dim, f64),
) -> ((Dim, f64), (Dim, f64)) {
    match op {
        BinOp::Add | BinOp::Sub => (exp, exp),
        BinOp::Mul | BinOp::Dot | BinOp::Cross | BinOp::Div => {
            let lf = left.is_some_and(|d| d.free);
            let rf = right.is_some_and(|d| d.free);
            let pure = (Dim::NONE, 1.0);
            let r_none = right.is_some_and(Dim::is_none);
            let l_none = left.is_some_and(Dim::is_none);
            match (lf, rf) {
                (true, true) => (exp, pure),
                (true, false) => (if r_none { exp } else { pure }, pure),
                (false, true) if op != BinOp::Div => (pure, if l_none { exp } else { pure }),
                _ => (pure, pure),
            }
        }
    }
}

/// The common dimension of `a + b`.
fn unify(a: Dim, b: Dim) -> Option<Dim> {
    if a.free {
        Some(b)
    } else if b.free || a.same(b) {
        Some(a)
    } else {
        None
    }
}

pub(crate) fn unify_dims(a: Dim, b: Dim) -> Option<Dim> {
    unify(a, b)
}
