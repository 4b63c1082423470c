//! Typing of binary operations and the top-down pass that gives every free
//! number its SI value from its context (`settle`).

use coplan_diagnostics::Span;

use super::*;

impl Checker<'_> {
    /// Types a chain of binary operations step by step (no recursion along
    /// the chain, however long it is). The first failing step makes the
    /// whole chain an error; the right operands after it are still typed.
    pub(super) fn chain(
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
    pub(super) fn binary(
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
        let rt = r.ty;
        match op {
            BinaryOp::Add | BinaryOp::Sub => self.add_or_sub(op, lt, lspan, r, span),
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
                        self.emit(
                            diag(
                                &codes::TYPE_MISMATCH,
                                span,
                                format!(
                                    "`*` between {} and {}",
                                    describe_type(lt),
                                    describe_type(rt)
                                ),
                            )
                            .with_help("`*` multiplies reals, scales a vector by a real, or is the dot product of two vectors; measure axes and planes with `DIST` or `ANGLE`"),
                        );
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
                    self.emit(
                        diag(
                            &codes::TYPE_MISMATCH,
                            span,
                            format!(
                                "`/` between {} and {}",
                                describe_type(lt),
                                describe_type(rt)
                            ),
                        )
                        .with_help("`/` divides a real or a vector by a real"),
                    );
                    None
                }
            },
            BinaryOp::Cross => match (vec_of(lt), vec_of(rt)) {
                (Some(a), Some(b)) => Some((BinOp::Cross, Type::Vector(a.mul(b)))),
                _ => {
                    self.emit(
                        diag(
                            &codes::TYPE_MISMATCH,
                            span,
                            format!(
                                "`×` between {} and {}: the cross product takes two vectors",
                                describe_type(lt),
                                describe_type(rt)
                            ),
                        )
                        .with_help("write two vectors (`X_VECTOR`, `(0, 0, 1)`, a difference of points); for a real, use `*`"),
                    );
                    None
                }
            },
        }
    }

    /// `left + right`, `left - right`: two reals or two vectors of one dimension.
    fn add_or_sub(
        &mut self,
        op: BinaryOp,
        lt: Type,
        lspan: Span,
        r: &Expr,
        span: Span,
    ) -> Option<(BinOp, Type)> {
        let rt = r.ty;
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
                    self.emit(
                        diag(
                            &codes::TYPE_MISMATCH,
                            span,
                            format!(
                                "`{}` between {} and {}",
                                op.as_str(),
                                describe_type(lt),
                                describe_type(rt)
                            ),
                        )
                        .with_help(format!(
                            "`{}` takes two reals or two vectors (a point is a vector of lengths)",
                            op.as_str()
                        )),
                    );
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
                        format!("`{}` between {} and {}", op.as_str(), a_dim(ld), a_dim(rd)),
                    )
                    .with_label(lspan, describe_dim(ld))
                    .with_label(r.span, describe_dim(rd))
                    .with_help(format!(
                        "`{}` takes two quantities of one kind: here {}",
                        op.as_str(),
                        what_fits(ld)
                    )),
                );
                None
            }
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
    pub(super) fn settle_chain(
        &mut self,
        first: &mut Expr,
        rest: &mut [BinaryStep],
        exp: (Dim, f64),
    ) {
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
pub(super) fn dim_of(ty: Type) -> Option<Dim> {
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
pub(super) fn operand_expectations(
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
pub(super) fn unify(a: Dim, b: Dim) -> Option<Dim> {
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

/// The vector a vector or point stands for (a point is a vector of lengths).
fn vec_of(t: Type) -> Option<Dim> {
    match t {
        Type::Vector(d) => Some(d),
        Type::Point => Some(Dim::LENGTH),
        _ => None,
    }
}
