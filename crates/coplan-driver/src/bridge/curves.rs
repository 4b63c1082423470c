//! Relations as poses over the formal time: `target_from_source(t)` of a
//! fully determined relation (FIXED, interpolated, or six DOF given by values
//! and functions of `t`), or the nominal path of a sensor-guided relation
//! with a START (`nominal`).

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
    // Six DOF, each a value or a function of t.
    let given = given_dofs(r)?;
    if given.iter().any(Option::is_none) && c.start.is_some() {
        // Sensor-guided: the open DOF are held at START or advanced.
        return super::nominal::nominal_curve(r, None).map(|(curve, _)| curve);
    }
    if let Some(i) = given.iter().position(Option::is_none) {
        return Err(unsupported(
            r.span,
            format!(
                "`{}` of `{}` is not determined",
                coplan_sema::ir::Dof::ALL[i].as_str(),
                r.name
            ),
        ));
    }
    if given.iter().all(|v| matches!(v, Some(DofValue::Value(_)))) {
        let d: [f64; 6] = std::array::from_fn(|i| given[i].as_ref().map_or(0.0, |v| v.at(0.0)));
        return Ok(PoseCurve::Fixed(coplan_world::pose_from_dofs(&d)));
    }
    let given = Arc::new(given);
    Ok(PoseCurve::Dofs(Arc::new(move |t| {
        std::array::from_fn(|i| given[i].as_ref().map_or(0.0, |v| v.at(t)))
    })))
}

/// A DOF given for every t: a value, or a function of `t` and constants.
#[derive(Clone, Debug)]
pub(super) enum DofValue {
    /// `DOF = c` (SI).
    Value(f64),
    /// `DOF = f(t)`.
    Function(Expr),
}

impl DofValue {
    /// The value at formal time `t`.
    pub(super) fn at(&self, t: f64) -> f64 {
        match self {
            DofValue::Value(v) => *v,
            DofValue::Function(e) => eval(e, t),
        }
    }
}

/// The DOF of `r` given for every t by a value or a function of `t` (a
/// function wins over a value); an error at a function that uses more than
/// `t` and constants.
#[allow(clippy::result_large_err)]
pub(super) fn given_dofs(r: &Relation) -> Result<[Option<DofValue>; 6], Diagnostic> {
    let c = &r.constraints;
    let mut out: [Option<DofValue>; 6] = Default::default();
    for v in c.values.iter().filter(|v| v.at == At::Always) {
        out[v.dof.index()] = Some(DofValue::Value(v.value_si));
    }
    for f in c.functions.iter().filter(|f| f.at == At::Always) {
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
        out[f.dof.index()] = Some(DofValue::Function(f.value.clone()));
    }
    Ok(out)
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
