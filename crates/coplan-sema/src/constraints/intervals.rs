//! Interval reasoning over the conjuncts of one conjunction: each bounded
//! quantity, by canonical form, gets the intersection of its bounds and its
//! domain ([`domains`](super::domains)); a second `=` value or an empty
//! intersection is reported.

use coplan_diagnostics::Span;
use coplan_syntax::ast::CompareOp;

use super::domains::{domain, outside_domain};
use super::{flip, show_dim};
use crate::Checker;
use crate::codes::{self, diag};
use crate::ir::{Condition, ConditionKind, Dim, Expr, ExprKind};

impl Checker<'_> {
    /// Interval reasoning over the conjuncts of one conjunction; returns the
    /// conjuncts it reported (they can never hold, so nothing more is said of them).
    pub(super) fn check_intervals(&mut self, conjuncts: &[&Condition]) -> Vec<Span> {
        let mut groups = Intervals::default();
        let mut reported = Vec::new();
        for c in conjuncts {
            for (q, lo, hi, is_eq) in bounded_items(c) {
                let idx = groups.of(&q);
                let (acc, dim) = &mut groups.groups[idx];
                if acc.reported {
                    continue;
                }
                if let Some(d) = acc.add(&q, lo, hi, is_eq, c.span, *dim) {
                    self.emit(d);
                    reported.push(c.span);
                }
            }
        }
        reported
    }
}

/// A bounded quantity: (quantity, lower, upper, is an `=`); a bound is (value, inclusive).
type BoundedItem = (Expr, Option<(f64, bool)>, Option<(f64, bool)>, bool);

/// At most this many earlier bounds are labelled in an `empty-range` diagnostic.
const MAX_BOUND_LABELS: usize = 16;

/// The bounds that a conjunct puts on its quantity: a comparison with a
/// constant side, or an `IN` range with constant ends.
fn bounded_items(c: &Condition) -> Vec<BoundedItem> {
    match &c.kind {
        ConditionKind::Compare { left, op, right } => {
            let (q, op, v) = if right.is_constant() {
                (left, *op, right)
            } else if left.is_constant() {
                (right, flip(*op), left)
            } else {
                return Vec::new();
            };
            if q.is_constant() {
                return Vec::new();
            }
            let Some(x) = v.eval(None) else {
                return Vec::new();
            };
            match op {
                CompareOp::Eq => vec![(q.clone(), Some((x, true)), Some((x, true)), true)],
                CompareOp::Lt => vec![(q.clone(), None, Some((x, false)), false)],
                CompareOp::Le => vec![(q.clone(), None, Some((x, true)), false)],
                CompareOp::Gt => vec![(q.clone(), Some((x, false)), None, false)],
                CompareOp::Ge => vec![(q.clone(), Some((x, true)), None, false)],
                CompareOp::Ne => Vec::new(),
            }
        }
        ConditionKind::InRange {
            value,
            lower,
            upper,
        } => {
            let (Some(a), Some(b)) = (lower.eval(None), upper.eval(None)) else {
                return Vec::new();
            };
            vec![(value.clone(), Some((a, true)), Some((b, true)), false)]
        }
        _ => Vec::new(),
    }
}

/// The bounds of every quantity of one conjunction, by canonical form.
#[derive(Default)]
struct Intervals {
    groups: Vec<(Interval, Dim)>,
    group_of: std::collections::HashMap<String, usize>,
}

impl Intervals {
    /// The index of `q`'s interval, which starts as its domain.
    fn of(&mut self, q: &Expr) -> usize {
        let key = q.key();
        if let Some(&i) = self.group_of.get(&key) {
            return i;
        }
        self.group_of.insert(key, self.groups.len());
        let dom = domain(q);
        let dim = q.dim().unwrap_or(Dim::FREE);
        self.groups.push((
            Interval {
                lo: dom.lo.0,
                lo_inc: dom.lo.1,
                hi: dom.hi.0,
                hi_inc: dom.hi.1,
                written: ((f64::NEG_INFINITY, false), (f64::INFINITY, false)),
                eq: None,
                spans: Vec::new(),
                reported: false,
            },
            dim,
        ));
        self.groups.len() - 1
    }
}

/// The intersection of a quantity's bounds so far.
struct Interval {
    lo: f64,
    lo_inc: bool,
    hi: f64,
    hi_inc: bool,
    /// The intersection of the written bounds alone (without the domain).
    written: ((f64, bool), (f64, bool)),
    /// The first `=` value and where it was given.
    eq: Option<(f64, Span)>,
    /// Every bound, in order.
    spans: Vec<Span>,
    /// A contradiction was reported: later bounds are not checked.
    reported: bool,
}

impl Interval {
    /// Narrows the interval by one bound of `q` at `span`; the diagnostic if
    /// that contradicts an earlier value or leaves no value.
    fn add(
        &mut self,
        q: &Expr,
        lo: Option<(f64, bool)>,
        hi: Option<(f64, bool)>,
        is_eq: bool,
        span: Span,
        dim: Dim,
    ) -> Option<coplan_diagnostics::Diagnostic> {
        if is_eq {
            if let Some((x, _)) = lo
                && let Some((prev, pspan)) = self.eq
                && (prev - x).abs() > 1e-9 * (1.0 + prev.abs())
            {
                self.reported = true;
                return Some(
                    diag(
                        &codes::CONTRADICTORY_VALUES,
                        span,
                        format!("`{}` is given two different values", quantity_text(q)),
                    )
                    .with_label(pspan, "the other value"),
                );
            }
            if let Some((x, _)) = lo {
                self.eq = Some((x, span));
            }
        }
        if let Some(lo) = lo {
            narrow_lower((&mut self.lo, &mut self.lo_inc), lo);
            narrow_lower((&mut self.written.0.0, &mut self.written.0.1), lo);
        }
        if let Some(hi) = hi {
            narrow_upper((&mut self.hi, &mut self.hi_inc), hi);
            narrow_upper((&mut self.written.1.0, &mut self.written.1.1), hi);
        }
        self.spans.push(span);
        if !is_empty((self.lo, self.lo_inc), (self.hi, self.hi_inc)) {
            return None;
        }
        self.reported = true;
        if is_empty(self.written.0, self.written.1) {
            Some(self.empty_range(q, span, dim))
        } else {
            Some(outside_domain(
                q,
                &quantity_text(q),
                self.written,
                &self.spans,
                dim,
            ))
        }
    }

    /// The `empty-range` diagnostic; it labels the last earlier bounds (a
    /// generated conjunction may have thousands).
    fn empty_range(&self, q: &Expr, span: Span, d: Dim) -> coplan_diagnostics::Diagnostic {
        let mut dg = diag(
            &codes::EMPTY_RANGE,
            span,
            format!("no value of `{}` satisfies these bounds", quantity_text(q)),
        )
        .with_note(format!(
            "the bounds leave {} {} … {} {}",
            if self.lo_inc { "[" } else { "(" },
            show_dim(d, self.lo),
            show_dim(d, self.hi),
            if self.hi_inc { "]" } else { ")" }
        ));
        let earlier = &self.spans[..self.spans.len() - 1];
        let shown = earlier.len().min(MAX_BOUND_LABELS);
        for s in &earlier[earlier.len() - shown..] {
            dg = dg.with_label(*s, "bound here");
        }
        if shown < earlier.len() {
            dg = dg.with_note(format!("and {} earlier bounds", earlier.len() - shown));
        }
        let dom = domain(q);
        if dom.is_bounded() {
            dg = dg.with_help(format!("`{}` lies in {}", quantity_text(q), dom.show(d)));
        }
        dg
    }
}

/// Raises a lower end to `(x, inclusive)` when that is tighter.
fn narrow_lower(end: (&mut f64, &mut bool), (x, inc): (f64, bool)) {
    if x > *end.0 || (x == *end.0 && !inc) {
        *end.0 = x;
        *end.1 = inc;
    }
}

/// Lowers an upper end to `(x, inclusive)` when that is tighter.
fn narrow_upper(end: (&mut f64, &mut bool), (x, inc): (f64, bool)) {
    if x < *end.0 || (x == *end.0 && !inc) {
        *end.0 = x;
        *end.1 = inc;
    }
}

/// True when no value lies between the two ends.
fn is_empty(lo: (f64, bool), hi: (f64, bool)) -> bool {
    lo.0 > hi.0 || (lo.0 == hi.0 && !(lo.1 && hi.1))
}

fn quantity_text(q: &Expr) -> String {
    match &q.kind {
        ExprKind::Dof { dof, .. } => dof.as_str().to_string(),
        ExprKind::Dist(..) => "DIST(…)".into(),
        ExprKind::Angle(..) => "ANGLE(…)".into(),
        ExprKind::Sensor { kind, dof } => {
            format!("{}({})", format!("{kind:?}").to_uppercase(), dof.as_str())
        }
        ExprKind::RealTime { kind, dof } => match dof {
            Some(d) => format!("{}({})", format!("{kind:?}").to_uppercase(), d.as_str()),
            None => format!("{kind:?}").to_uppercase(),
        },
        ExprKind::Variable(v) => v.clone(),
        ExprKind::Function { function, .. } => format!("{function:?}(…)").to_uppercase(),
        _ => "the expression".into(),
    }
}
