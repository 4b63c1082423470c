//! The typed expression's queries: its dimension, its dependence on t,
//! its value, and its key for comparing expressions.

use coplan_diagnostics::Span;

use super::*;

impl Expr {
    pub(super) fn new(kind: ExprKind, ty: Type, span: Span) -> Expr {
        Expr { kind, ty, span }
    }

    pub(super) fn error(span: Span) -> Expr {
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
                function.apply(x)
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

    pub(super) fn write_key(&self, out: &mut String) {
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
