//! Dependent DOF: a DOF left open in its relation and fixed by an equation
//! of the GLOBAL_CONSTRAINT (thesis 6.9), solved per formal time into a
//! curve.
//!
//! The global constraint is read as alternatives (the operands of a
//! top-level `OR`, in order), each a conjunction of comparisons. An
//! alternative *solves* the DOF `R.D` at `t` when one of its equations is
//! linear in `R.D(t)` (one explicit equation per DOF: the first such
//! equation counts) and every other comparison of the alternative holds
//! with the solved value; the first alternative that solves it gives the
//! value at `t`. Linearity is tested numerically: with every other quantity
//! fixed at `t`, `left − right` at `R.D = 0, 1, 2` must lie on a line with a
//! slope that is not zero. Other relations' DOF come from their known
//! curves (`known`); real variables must have their values already.

use std::sync::Arc;

use coplan_diagnostics::{Diagnostic, Span};
use coplan_sema::ir::{
    At, BinOp, CompareOp, Condition, ConditionKind, Expr, ExprKind, Qualifier, RelationId,
};
use coplan_values::Dof;

use super::codes;

/// Formal-time samples at which a dependent DOF must be solvable.
pub const SOLVE_SAMPLES: usize = 256;

/// Tolerance of the linearity test and of an equation holding.
const TOLERANCE: f64 = 1e-9;

/// The value of another relation's DOF at formal time t, when known.
pub type Known<'a> = dyn Fn(RelationId, Dof, f64) -> Option<f64> + 'a;

/// [`Known`] to keep in a curve.
pub type SharedKnown = Arc<dyn Fn(RelationId, Dof, f64) -> Option<f64> + Send + Sync>;

/// A dependent DOF as a function of formal time.
pub type DofCurve = Arc<dyn Fn(f64) -> f64 + Send + Sync>;

/// A DOF to solve: `relation.dof`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Unknown {
    /// The relation that leaves it open.
    pub relation: RelationId,
    /// The DOF.
    pub dof: Dof,
}

/// One alternative of the global constraint: its comparisons.
fn alternatives(global: &Condition) -> Vec<Vec<&Condition>> {
    match &global.kind {
        ConditionKind::Or(alts) => alts.iter().map(conjuncts).collect(),
        _ => vec![conjuncts(global)],
    }
}

fn conjuncts(c: &Condition) -> Vec<&Condition> {
    match &c.kind {
        ConditionKind::And(parts) => parts.iter().flat_map(conjuncts).collect(),
        _ => vec![c],
    }
}

/// The value of `unknown` at `t` from the first alternative that solves it.
pub fn solve_at(global: &Condition, unknown: Unknown, t: f64, known: &Known<'_>) -> Option<f64> {
    alternatives(global)
        .into_iter()
        .find_map(|alt| solve_alternative(&alt, unknown, t, known))
}

/// The value the first equation of `alt` linear in `unknown` gives, when
/// the alternative's other comparisons hold with it.
fn solve_alternative(
    alt: &[&Condition],
    unknown: Unknown,
    t: f64,
    known: &Known<'_>,
) -> Option<f64> {
    let (i, x) = alt.iter().enumerate().find_map(|(i, c)| {
        let ConditionKind::Compare {
            left,
            op: CompareOp::Eq,
            right,
        } = &c.kind
        else {
            return None;
        };
        solve_linear(left, right, unknown, t, known).map(|x| (i, x))
    })?;
    let holds = alt
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != i)
        .all(|(_, c)| holds(c, unknown, x, t, known) == Some(true));
    holds.then_some(x)
}

/// `x` with `left(x) = right(x)` when the difference is linear in `x` with
/// a non-zero slope.
fn solve_linear(
    left: &Expr,
    right: &Expr,
    unknown: Unknown,
    t: f64,
    known: &Known<'_>,
) -> Option<f64> {
    if !mentions(left, unknown) && !mentions(right, unknown) {
        return None;
    }
    let f = |x: f64| {
        let env = Env {
            unknown,
            x,
            t,
            known,
        };
        Some(env.eval(left)? - env.eval(right)?)
    };
    let (f0, f1, f2) = (f(0.0)?, f(1.0)?, f(2.0)?);
    let slope = f1 - f0;
    let scale = 1.0 + f0.abs() + f1.abs() + f2.abs();
    if slope.abs() <= TOLERANCE * scale || (f2 - f1 - slope).abs() > TOLERANCE * scale {
        return None;
    }
    Some(-f0 / slope)
}

/// Whether comparison `c` holds with `unknown = x` (`None`: not evaluable).
fn holds(c: &Condition, unknown: Unknown, x: f64, t: f64, known: &Known<'_>) -> Option<bool> {
    let env = Env {
        unknown,
        x,
        t,
        known,
    };
    match &c.kind {
        ConditionKind::Compare { left, op, right } => {
            let (a, b) = (env.eval(left)?, env.eval(right)?);
            Some(if *op == CompareOp::Eq {
                (a - b).abs() <= TOLERANCE * (1.0 + a.abs() + b.abs())
            } else {
                op.holds(a, b)
            })
        }
        ConditionKind::InRange {
            value,
            lower,
            upper,
        } => {
            let v = env.eval(value)?;
            Some(env.eval(lower)? <= v && v <= env.eval(upper)?)
        }
        ConditionKind::Not(inner) => holds(inner, unknown, x, t, known).map(|b| !b),
        ConditionKind::And(parts) => parts
            .iter()
            .map(|p| holds(p, unknown, x, t, known))
            .try_fold(true, |acc, h| h.map(|h| acc && h)),
        ConditionKind::Or(parts) => parts
            .iter()
            .map(|p| holds(p, unknown, x, t, known))
            .try_fold(false, |acc, h| h.map(|h| acc || h)),
        _ => None,
    }
}

/// Whether `e` uses `unknown` for every t.
fn mentions(e: &Expr, unknown: Unknown) -> bool {
    match &e.kind {
        ExprKind::Dof {
            qualifier: Some(Qualifier::Relation(r)),
            dof,
            at: At::Always,
        } => *r == unknown.relation && *dof == unknown.dof,
        ExprKind::Neg(x) | ExprKind::Function { arg: x, .. } => mentions(x, unknown),
        ExprKind::Binary { first, rest } => {
            mentions(first, unknown) || rest.iter().any(|s| mentions(&s.right, unknown))
        }
        _ => false,
    }
}

/// What an expression of the global constraint is evaluated with.
struct Env<'a, 'k> {
    unknown: Unknown,
    x: f64,
    t: f64,
    known: &'a Known<'k>,
}

impl Env<'_, '_> {
    fn eval(&self, e: &Expr) -> Option<f64> {
        match &e.kind {
            ExprKind::Number { value_si, .. } => Some(*value_si),
            ExprKind::Time => Some(self.t),
            ExprKind::Dof {
                qualifier: Some(Qualifier::Relation(r)),
                dof,
                at,
            } => {
                let t = match at {
                    At::Always => self.t,
                    At::Start => 0.0,
                    At::End => 1.0,
                };
                if *r == self.unknown.relation && *dof == self.unknown.dof && *at == At::Always {
                    Some(self.x)
                } else {
                    (self.known)(*r, *dof, t)
                }
            }
            ExprKind::Neg(x) => self.eval(x).map(|v| -v),
            ExprKind::Function { function, arg } => self.eval(arg).map(|v| function.apply(v)),
            ExprKind::Binary { first, rest } => {
                rest.iter().try_fold(self.eval(first)?, |a, step| {
                    let b = self.eval(&step.right)?;
                    match step.op {
                        BinOp::Add => Some(a + b),
                        BinOp::Sub => Some(a - b),
                        BinOp::Mul => Some(a * b),
                        BinOp::Div => Some(a / b),
                        _ => None,
                    }
                })
            }
            _ => None,
        }
    }
}

/// The curve of `unknown` over t ∈ [0, 1]: solvable at every one of
/// [`SOLVE_SAMPLES`] + 1 equal steps, else `CP5012` at the global constraint
/// naming the DOF and the first formal time where no alternative solves it.
#[allow(clippy::result_large_err)]
pub fn dependent_curve(
    global: &Condition,
    unknown: Unknown,
    name: &str,
    known: SharedKnown,
) -> Result<DofCurve, Diagnostic> {
    for i in 0..=SOLVE_SAMPLES {
        let t = i as f64 / SOLVE_SAMPLES as f64;
        if solve_at(global, unknown, t, &*known).is_none() {
            return Err(unsolved(global.span, unknown, name, Some(t), global));
        }
    }
    let global = global.clone();
    Ok(Arc::new(move |t| {
        solve_at(&global, unknown, t, &*known).unwrap_or(f64::NAN)
    }))
}

/// `CP5012`: no alternative solves `name.dof` (at `t`, or at all).
fn unsolved(
    span: Span,
    unknown: Unknown,
    name: &str,
    t: Option<f64>,
    global: &Condition,
) -> Diagnostic {
    let dof = unknown.dof;
    let linear_somewhere = alternatives(global).iter().any(|alt| {
        alt.iter().any(|c| {
            matches!(&c.kind, ConditionKind::Compare { left, op: CompareOp::Eq, right }
                if mentions(left, unknown) || mentions(right, unknown))
        })
    });
    let message = match (linear_somewhere, t) {
        (true, Some(t)) => format!(
            "`{dof}` of `{name}` is open and the global constraint does not solve it at t = {t:.3}: no alternative has an equation linear in `{name}.{dof}(t)` whose other conditions hold there"
        ),
        _ => {
            format!("`{dof}` of `{name}` is open and no equation of the global constraint gives it")
        }
    };
    Diagnostic::error(codes::DEPENDENT_UNSOLVED.code, span, message).with_help(format!(
        "give `{dof}` in `{name}`, or write an equation linear in `{name}.{dof}(t)` that some alternative of the global constraint satisfies at every t"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use coplan_sema::ir::TaskIr;
    use coplan_world::CellSearchPath;

    fn dipstick(global: &str) -> TaskIr {
        let text = format!(
            "TASK: Peilstab_Test
ENVIRONMENT: Zwei_Pumas
GRAPH:
  EFFECTOR Puma_1, Puma_2
  OBJECT   Peilstab
  FRAME    Peilöffnung, Welt
  Greifpunkt       : Puma_1 -> Peilstab
  Haltepunkt       : Puma_2 -> Peilstab
  Peilöffnungslage : Peilöffnung -> Welt
  Einführen        : Peilöffnung -> Peilstab
RELATIONS:
  Greifpunkt : FIXED : (0, 0, 100, 90, 0, 0)
  Haltepunkt :
    START : (0, 0, -100, 90, 0, 180) AND
    TX(t) = 0 AND
    TY(t) = 0 AND
    RX(t) = 90 AND
    RY(t) = 0 AND
    RZ(t) = 180
  Peilöffnungslage : FIXED : (100, 80, 100, 0, 0, 0)
  Einführen :
    LINEAR_INTERPOLATED :
      (0, 0, 100, 0, 0, 0),
      (0, 0, -80, 0, 0, 0)
    END_INTERPOLATED
GLOBAL_CONSTRAINT:
  {global}
"
        );
        crate::check_source_at(&text, None, &CellSearchPath::new())
            .ir
            .expect("the task has an IR")
    }

    /// `Einführen.TZ(t)`: from 100 mm to -80 mm.
    fn known(ir: &TaskIr) -> SharedKnown {
        let insertion = ir.relation_id("Einführen").unwrap();
        Arc::new(move |r, dof, t| (r == insertion && dof == Dof::Tz).then_some(0.1 - 0.18 * t))
    }

    fn unknown(ir: &TaskIr) -> Unknown {
        Unknown {
            relation: ir.relation_id("Haltepunkt").unwrap(),
            dof: Dof::Tz,
        }
    }

    #[test]
    fn a_linear_equation_gives_the_dof_and_alternatives_count_in_order() {
        let ir = dipstick(
            "((Haltepunkt.TZ(t) - Einführen.TZ(t) > 50) AND (Haltepunkt.TZ(t) = 100)) OR
  (Haltepunkt.TZ(t) - Einführen.TZ(t) = 50)",
        );
        let global = ir.global_constraint.as_ref().expect("a global constraint");
        let curve = dependent_curve(global, unknown(&ir), "Haltepunkt", known(&ir)).unwrap();
        // t = 0: 100 − 100 > 50 fails, the second alternative solves TZ = 150 mm.
        assert!((curve(0.0) - 0.15).abs() < 1e-12, "{}", curve(0.0));
        // t = 1: 100 + 80 > 50 holds: the first alternative, TZ = 100 mm.
        assert!((curve(1.0) - 0.1).abs() < 1e-12, "{}", curve(1.0));
        // The first alternative holds from Einführen.TZ < 50 mm on, t > 5/18.
        assert!((curve(0.2) - (0.1 - 0.036 + 0.05)).abs() < 1e-12);
        assert!((curve(0.3) - 0.1).abs() < 1e-12);
    }

    #[test]
    fn an_equation_that_does_not_solve_for_the_dof_is_cp5012() {
        let ir = dipstick("Haltepunkt.TZ(t) - Haltepunkt.TZ(t) = 50");
        let global = ir.global_constraint.as_ref().unwrap();
        let d = dependent_curve(global, unknown(&ir), "Haltepunkt", known(&ir))
            .map(|_| ())
            .unwrap_err();
        assert_eq!(d.code.code, "CP5012");
        assert!(d.message.contains("`TZ` of `Haltepunkt`"), "{}", d.message);
        let ir = dipstick("Einführen.TZ(t) < 200");
        let global = ir.global_constraint.as_ref().unwrap();
        let d = dependent_curve(global, unknown(&ir), "Haltepunkt", known(&ir))
            .map(|_| ())
            .unwrap_err();
        assert!(d.message.contains("no equation"), "{}", d.message);
    }
}
