//! Relations as poses over the formal time: `target_from_source(t)` of a
//! fully determined relation (FIXED, interpolated, or six DOF given by values
//! and functions of `t`).

use std::sync::Arc;

use coplan_diagnostics::{Diagnostic, Span};
use coplan_sema::ir::{At, BinOp, Expr, ExprKind, InterpolationKind, Relation, RelationId};
use coplan_world::{Interpolation, PoseCurve};

use super::unsupported;

/// `target_from_source(t)` of a fully determined relation.
#[allow(clippy::result_large_err)]
pub(super) fn relation_curve(r: &Relation, _id: RelationId) -> Result<PoseCurve, Diagnostic> {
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
    // Six DOF, each a value or a function of t; a sensor-guided nominal
    // holds the others at START.
    let mut exprs: [Option<Expr>; 6] = Default::default();
    let mut values: [Option<f64>; 6] = match r.held_from_start() {
        Some(start) if !r.is_fully_determined() => start.map(Some),
        _ => [None; 6],
    };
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
