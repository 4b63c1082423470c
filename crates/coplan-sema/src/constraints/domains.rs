//! Domains of magnitudes (CP3015, CP3016): the values a quantity can take at
//! all, and the diagnostics when a constraint leaves that domain.
//!
//! **Decision (which quantities are magnitudes).** `DURATION` is positive
//! (0 s, ∞); `SPEED` and `ACCELERATION` without a DOF are the magnitudes of
//! the origin's velocity and acceleration (LANGUAGE.md §2.3), so ≥ 0; with a
//! DOF they are signed components (`SPEED(TZ) = -5 mm/s` moves down) and
//! have no domain here. `DIST` and `SQRT` are ≥ 0; `ANGLE` lies in [0°, 180°]
//! between two axes and in [0°, 90°] when a plane is involved (appendix B).
//! The interval reasoning starts each quantity at its domain; when the
//! written bounds alone still leave values and only the domain empties them,
//! the fact is reported once, as `outside-domain`, instead of `empty-range`.
//!
//! A magnitude `SPEED` held at 0 (`SPEED = 0`, `SPEED <= 0`) while the
//! relation's START, GOAL or support poses put its origin at different
//! places, or a translational DOF is a function of t that differs at t = 0
//! and t = 1, is `speed-zero-but-moving`. `ACCELERATION = 0` is not flagged: a
//! motion at constant velocity has it.

use coplan_diagnostics::Span;
use coplan_syntax::ast::CompareOp;

use super::show_dim;
use crate::Checker;
use crate::codes::{self, diag};
use crate::graph::CLOSE_TOL_M;
use crate::ir::{At, Dim, Expr, ExprKind, Function, RealTimeKind, RelationConstraints, Type};

/// The values a quantity can take at all.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Domain {
    /// Lower end and whether it is included.
    pub lo: (f64, bool),
    /// Upper end and whether it is included.
    pub hi: (f64, bool),
    /// What the quantity is, for messages (`a duration`).
    pub what: &'static str,
}

impl Domain {
    const ALL_REALS: Domain = Domain {
        lo: (f64::NEG_INFINITY, false),
        hi: (f64::INFINITY, false),
        what: "a real",
    };

    fn non_negative(what: &'static str) -> Domain {
        Domain {
            lo: (0.0, true),
            hi: (f64::INFINITY, false),
            what,
        }
    }

    /// True when the domain bounds the quantity at all.
    pub fn is_bounded(&self) -> bool {
        self.lo.0 > f64::NEG_INFINITY || self.hi.0 < f64::INFINITY
    }

    /// `[0 mm, ∞)`, `(0 s, ∞)`, `[0°, 90°]`.
    pub fn show(&self, d: Dim) -> String {
        format!(
            "{}{}, {}{}",
            if self.lo.1 { "[" } else { "(" },
            show_quantity(d, self.lo.0),
            show_quantity(d, self.hi.0),
            if self.hi.1 { "]" } else { ")" }
        )
    }
}

/// A value of dimension `d` (SI) in the units the language writes it in.
pub(super) fn show_quantity(d: Dim, v: f64) -> String {
    let unit = |length: i8, angle: i8, time: i8| {
        d.length == length && d.angle == angle && d.time == time && d.force == 0 && d.torque == 0
    };
    if d.free || v.is_infinite() || unit(1, 0, 0) || unit(0, 1, 0) {
        return show_dim(d, v);
    }
    let (factor, name) = if unit(0, 0, 1) {
        (1.0, "s")
    } else if unit(1, 0, -1) {
        (1000.0, "mm/s")
    } else if unit(1, 0, -2) {
        (1000.0, "mm/s²")
    } else if unit(0, 1, -1) {
        (1f64.to_degrees(), "deg/s")
    } else if unit(0, 1, -2) {
        (1f64.to_degrees(), "deg/s²")
    } else {
        return show_dim(d, v);
    };
    format!("{} {name}", show_dim(Dim::NONE, v * factor))
}

/// The domain of a quantity (all reals for a signed one).
pub(super) fn domain(q: &Expr) -> Domain {
    match &q.kind {
        ExprKind::Dist(..) => Domain::non_negative("a distance"),
        ExprKind::Function {
            function: Function::Sqrt,
            ..
        } => Domain::non_negative("a square root"),
        ExprKind::Angle(a, b) => {
            let plane = a.ty == Type::Plane || b.ty == Type::Plane;
            Domain {
                lo: (0.0, true),
                hi: (
                    if plane {
                        std::f64::consts::FRAC_PI_2
                    } else {
                        std::f64::consts::PI
                    },
                    true,
                ),
                what: if plane {
                    "an angle with a plane"
                } else {
                    "an angle between two axes"
                },
            }
        }
        ExprKind::RealTime { kind, dof: None } => match kind {
            RealTimeKind::Duration => Domain {
                lo: (0.0, false),
                hi: (f64::INFINITY, false),
                what: "a duration",
            },
            RealTimeKind::Speed => Domain::non_negative("the speed of the origin (a magnitude)"),
            RealTimeKind::Acceleration => {
                Domain::non_negative("the acceleration of the origin (a magnitude)")
            }
        },
        _ => Domain::ALL_REALS,
    }
}

/// The `outside-domain` diagnostic: the bounds at `spans` (the last one
/// primary) leave `[lo, hi]`, which misses `q`'s domain.
pub(super) fn outside_domain(
    q: &Expr,
    text: &str,
    bounds: ((f64, bool), (f64, bool)),
    spans: &[Span],
    dim: Dim,
) -> coplan_diagnostics::Diagnostic {
    let dom = domain(q);
    let written = Domain {
        lo: bounds.0,
        hi: bounds.1,
        what: dom.what,
    };
    let last = *spans.last().expect("a bound");
    let mut d = diag(
        &codes::OUTSIDE_DOMAIN,
        last,
        format!(
            "`{text}` can never satisfy this: {} lies in {}",
            dom.what,
            dom.show(dim)
        ),
    )
    .with_label(last, {
        let (lo, hi) = bounds;
        if lo.0 == hi.0 {
            format!("this is {}, outside the domain", show_quantity(dim, lo.0))
        } else {
            format!("this leaves {}, outside the domain", written.show(dim))
        }
    });
    for s in &spans[..spans.len() - 1] {
        d = d.with_label(*s, "bound here");
    }
    let help = match &q.kind {
        ExprKind::RealTime { dof: None, .. } if dom.lo.1 => format!(
            "`{text}` is a magnitude; bound it by values ≥ 0, or constrain a signed component such as `{text}(TX)`"
        ),
        _ => format!("give bounds inside {}", dom.show(dim)),
    };
    d.with_help(help)
}

impl Checker<'_> {
    /// CP3016: the magnitude `SPEED` held at 0 while the poses move the origin.
    pub(super) fn check_speed_allows_motion(&mut self, name: &str, rc: &RelationConstraints) {
        let Some(still) = speed_held_at_zero(rc) else {
            return;
        };
        let mut poses: Vec<(Span, &'static str, [f64; 3])> = Vec::new();
        let mut push = |p: &crate::ir::PoseConstraint, word: &'static str| {
            if let Some(d) = p.dofs_si {
                poses.push((p.span, word, [d[0], d[1], d[2]]));
            }
        };
        if let Some(p) = &rc.start {
            push(p, "START");
        }
        if let Some(i) = &rc.interpolation {
            i.poses.iter().for_each(|p| push(p, "support pose"));
        }
        if let Some(p) = &rc.goal {
            push(p, "GOAL");
        }
        let moved = moved_between(&poses).or_else(|| moved_by_function(rc));
        let Some((what, labels)) = moved else {
            return;
        };
        let mut d = diag(
            &codes::SPEED_ZERO_BUT_MOVING,
            still,
            format!("the origin of `{name}` may not move, but {what}"),
        )
        .with_label(still, "`SPEED` (a magnitude) is held at 0 for every t");
        for (span, label) in labels {
            d = d.with_label(span, label);
        }
        self.emit(d.with_help("give a positive speed, or make the origin stay where it is"));
    }
}

/// What moves the origin, with labels: two poses at different positions.
type Motion = (String, Vec<(Span, String)>);

/// Two of the poses at different positions.
fn moved_between(poses: &[(Span, &'static str, [f64; 3])]) -> Option<Motion> {
    let &(first_span, first_word, a) = poses.first()?;
    poses.iter().skip(1).find_map(|&(span, word, b)| {
        let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
        (d > CLOSE_TOL_M).then(|| {
            (
                format!(
                    "its {first_word} and {word} are {} apart",
                    show_dim(Dim::LENGTH, d)
                ),
                vec![
                    (first_span, format!("{first_word} is here")),
                    (span, format!("{word} is here")),
                ],
            )
        })
    })
}

/// A translational DOF given as a function of t that differs at t = 0 and t = 1.
fn moved_by_function(rc: &RelationConstraints) -> Option<Motion> {
    rc.functions.iter().find_map(|f| {
        if !f.dof.is_translation() || f.at != At::Always || !f.value.is_function_of_t() {
            return None;
        }
        let change = (f.value.eval(Some(1.0))? - f.value.eval(Some(0.0))?).abs();
        (change > CLOSE_TOL_M).then(|| {
            (
                format!(
                    "`{}` changes by {} from t = 0 to t = 1",
                    f.dof.as_str(),
                    show_dim(Dim::LENGTH, change)
                ),
                vec![(
                    f.span,
                    format!("`{}` is a function of t here", f.dof.as_str()),
                )],
            )
        })
    })
}

/// The span of a constraint that holds the magnitude `SPEED` at exactly 0
/// (`= 0`, `<= 0`, `IN [a, 0]`); a bound below 0 is an `outside-domain` error instead.
fn speed_held_at_zero(rc: &RelationConstraints) -> Option<Span> {
    let is_zero = |v: Option<f64>| v.is_some_and(|v| v.abs() <= 1e-12);
    let by_compare = rc.real_time.iter().find(|r| {
        r.kind == RealTimeKind::Speed
            && r.dof.is_none()
            && matches!(r.op, CompareOp::Eq | CompareOp::Le)
            && is_zero(r.value_si)
    });
    if let Some(r) = by_compare {
        return Some(r.span);
    }
    rc.ranges
        .iter()
        .find(|r| {
            matches!(
                r.quantity.kind,
                ExprKind::RealTime {
                    kind: RealTimeKind::Speed,
                    dof: None
                }
            ) && r
                .upper
                .as_ref()
                .is_some_and(|b| b.inclusive && is_zero(b.value_si))
        })
        .map(|r| r.span)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_shown_in_the_units_of_the_language() {
        let speed = Dim {
            length: 1,
            time: -1,
            ..Dim::NONE
        };
        assert_eq!(show_quantity(speed, -0.003), "-3 mm/s");
        let time = Dim {
            time: 1,
            ..Dim::NONE
        };
        assert_eq!(show_quantity(time, 0.0), "0 s");
        assert_eq!(show_quantity(Dim::LENGTH, 0.25), "250 mm");
        assert_eq!(show_quantity(Dim::ANGLE, f64::INFINITY), "∞");
    }

    #[test]
    fn domains_show_their_open_and_closed_ends() {
        let d = Domain {
            lo: (0.0, false),
            hi: (f64::INFINITY, false),
            what: "a duration",
        };
        let time = Dim {
            time: 1,
            ..Dim::NONE
        };
        assert_eq!(d.show(time), "(0 s, ∞)");
        assert!(d.is_bounded());
        assert!(!Domain::ALL_REALS.is_bounded());
    }
}
