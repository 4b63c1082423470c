//! The constraints of one relation: sorting its conjuncts into
//! [`RelationConstraints`] and the checks between them (FIXED alone, the
//! interpolation's start, values, functions and ranges against START, GOAL
//! and FIXED, one control mode per DOF, TRACK with a model path).

use coplan_diagnostics::Span;
use coplan_syntax::ast::CompareOp;

use super::{bound, flip, show};
use crate::Checker;
use crate::codes::{self, diag};
use crate::graph::{CLOSE_TOL_M, CLOSE_TOL_RAD};
use crate::ir::{
    At, Condition, ConditionKind, Dof, DofFunction, Expr, ExprKind, PoseKind, RangeConstraint,
    RealTimeConstraint, RealTimeKind, RelationConstraints, SetPoint, TrackDof, ValueConstraint,
};

impl Checker<'_> {
    /// Sorts one top-level conjunct of relation `id` into the IR.
    pub(super) fn classify(&mut self, id: usize, c: &Condition, rc: &mut RelationConstraints) {
        match &c.kind {
            ConditionKind::Pose { kind, pose } => {
                let slot = match kind {
                    PoseKind::Fixed => &mut rc.fixed,
                    PoseKind::Start => &mut rc.start,
                    PoseKind::Goal => &mut rc.goal,
                };
                if let Some(prev) = slot {
                    let code = match kind {
                        PoseKind::Fixed => &codes::FIXED_WITH_START_OR_GOAL,
                        PoseKind::Start => &codes::DUPLICATE_START,
                        PoseKind::Goal => &codes::DUPLICATE_GOAL,
                    };
                    let prev = prev.span;
                    self.emit(
                        diag(
                            code,
                            c.span,
                            format!(
                                "`{}` has a second {} pose",
                                self.ir.relations[id].name,
                                format!("{kind:?}").to_uppercase()
                            ),
                        )
                        .with_label(prev, "first given here"),
                    );
                } else {
                    *slot = Some(pose.clone());
                }
            }
            ConditionKind::Interpolated(i) => {
                if rc.interpolation.is_some() {
                    self.emit(
                        diag(
                            &codes::INTERPOLATION_START_MISMATCH,
                            c.span,
                            format!(
                                "`{}` has a second interpolation",
                                self.ir.relations[id].name
                            ),
                        )
                        .with_help("join the support poses into one interpolation"),
                    );
                } else {
                    rc.interpolation = Some(i.clone());
                }
            }
            ConditionKind::Track(dof) => rc.track.push(TrackDof {
                dof: *dof,
                span: c.span,
            }),
            ConditionKind::Compare { left, op, right } => {
                self.classify_compare(left, *op, right, c, rc);
            }
            ConditionKind::InRange {
                value,
                lower,
                upper,
            } => rc.ranges.push(RangeConstraint {
                quantity: value.clone(),
                lower: Some(bound(lower, true)),
                upper: Some(bound(upper, true)),
                span: c.span,
            }),
            ConditionKind::Invalid => {}
            _ => rc.other.push(c.clone()),
        }
    }

    fn classify_compare(
        &mut self,
        left: &Expr,
        op: CompareOp,
        right: &Expr,
        c: &Condition,
        rc: &mut RelationConstraints,
    ) {
        // Put the selector on the left.
        let (q, op, v) = if right.is_constant() && !left.is_constant()
            || !matches!(
                right.kind,
                ExprKind::Dof {
                    qualifier: None,
                    ..
                } | ExprKind::Sensor { .. }
                    | ExprKind::RealTime { .. }
            ) {
            (left, op, right)
        } else {
            (right, flip(op), left)
        };
        match &q.kind {
            ExprKind::Dof {
                qualifier: None,
                dof,
                at,
            } if op == CompareOp::Eq => {
                if v.is_constant() {
                    if let Some(value) = v.eval(None) {
                        rc.values.push(ValueConstraint {
                            dof: *dof,
                            at: *at,
                            value_si: value,
                            span: c.span,
                        });
                        return;
                    }
                }
                rc.functions.push(DofFunction {
                    dof: *dof,
                    at: *at,
                    value: v.clone(),
                    depends_on_t: v.depends_on_t(),
                    span: c.span,
                });
            }
            ExprKind::Sensor { kind, dof } => rc.set_points.push(SetPoint {
                kind: *kind,
                dof: *dof,
                op,
                value: v.clone(),
                value_si: v.eval(None),
                span: c.span,
            }),
            ExprKind::RealTime { kind, dof } => rc.real_time.push(RealTimeConstraint {
                kind: *kind,
                dof: *dof,
                op,
                value: v.clone(),
                value_si: v.eval(None),
                span: c.span,
            }),
            _ => match op {
                CompareOp::Eq => rc.ranges.push(RangeConstraint {
                    quantity: q.clone(),
                    lower: Some(bound(v, true)),
                    upper: Some(bound(v, true)),
                    span: c.span,
                }),
                CompareOp::Lt | CompareOp::Le => rc.ranges.push(RangeConstraint {
                    quantity: q.clone(),
                    lower: None,
                    upper: Some(bound(v, op == CompareOp::Le)),
                    span: c.span,
                }),
                CompareOp::Gt | CompareOp::Ge => rc.ranges.push(RangeConstraint {
                    quantity: q.clone(),
                    lower: Some(bound(v, op == CompareOp::Ge)),
                    upper: None,
                    span: c.span,
                }),
                CompareOp::Ne => rc.other.push(c.clone()),
            },
        }
    }

    /// Per-relation consistency: FIXED with START/GOAL, values against
    /// START/GOAL/FIXED, interpolation start, control modes.
    pub(super) fn check_relation(&mut self, id: usize, rc: &mut RelationConstraints) {
        let name = self.ir.relations[id].name.clone();
        self.check_fixed_alone(&name, rc);
        self.check_interpolation_start(&name, rc);
        // Values, functions and ranges against START, GOAL, FIXED.
        let poses = [
            (
                rc.start.clone(),
                At::Start,
                &codes::VALUE_CONTRADICTS_START,
                "START",
                Some(0.0),
            ),
            (
                rc.goal.clone(),
                At::End,
                &codes::VALUE_CONTRADICTS_GOAL,
                "GOAL",
                Some(1.0),
            ),
            (
                rc.fixed.clone(),
                At::Always,
                &codes::VALUE_CONTRADICTS_FIXED,
                "FIXED",
                None,
            ),
        ];
        for (pose, when, code, word, t) in poses {
            let Some(pose) = pose else { continue };
            let Some(dofs) = pose.dofs_si else { continue };
            let against = PoseCheck {
                name: &name,
                span: pose.span,
                dofs,
                when,
                code,
                word,
                t,
            };
            self.check_values_against(&against, rc);
            self.check_functions_against(&against, rc);
            self.check_ranges_against(&against, rc);
        }
        self.check_control_modes(&name, rc);
    }

    /// FIXED gives the transform for every t: no START, GOAL or interpolation beside it.
    fn check_fixed_alone(&mut self, name: &str, rc: &RelationConstraints) {
        let Some(f) = &rc.fixed else { return };
        let others = [
            rc.start.as_ref().map(|p| (p.span, "START")),
            rc.goal.as_ref().map(|p| (p.span, "GOAL")),
            rc.interpolation
                .as_ref()
                .map(|p| (p.span, "an interpolation")),
        ];
        for (span, what) in others.into_iter().flatten() {
            self.emit(
                diag(
                    &codes::FIXED_WITH_START_OR_GOAL,
                    span,
                    format!("`{name}` is FIXED and also has {what}"),
                )
                .with_label(f.span, "FIXED for every t here")
                .with_help("FIXED gives the transform for all t; drop one of them"),
            );
        }
    }

    /// An interpolation starts at the relation's START.
    fn check_interpolation_start(&mut self, name: &str, rc: &RelationConstraints) {
        if let (Some(s), Some(i)) = (&rc.start, &rc.interpolation)
            && let (Some(a), Some(first)) = (
                s.target_from_source,
                i.poses.first().and_then(|p| p.target_from_source),
            )
        {
            let d = a.inverse() * first;
            let (dt, dr) = (d.translation.vector.norm(), d.rotation.angle());
            if dt > CLOSE_TOL_M || dr > CLOSE_TOL_RAD {
                let fspan = i.poses[0].span;
                self.emit(
                    diag(
                        &codes::INTERPOLATION_START_MISMATCH,
                        fspan,
                        format!("the interpolation of `{name}` starts {:.3} mm, {:.4}° away from its START", dt * 1000.0, dr.to_degrees()),
                    )
                    .with_label(s.span, "START is here"),
                );
            }
        }
    }

    /// Value constraints (`TX = 5 mm`) against a START, GOAL or FIXED pose.
    fn check_values_against(&mut self, p: &PoseCheck<'_>, rc: &RelationConstraints) {
        for v in &rc.values {
            if !p.applies(v.at) {
                continue;
            }
            let pose_value = p.dofs[v.dof.index()];
            if !same_value(v.dof, v.value_si, pose_value) {
                self.emit(self.contradiction(p, v.span, v.dof, v.value_si, pose_value));
            }
        }
    }

    /// Functions of t against a START, GOAL or FIXED pose, at the times it holds.
    fn check_functions_against(&mut self, p: &PoseCheck<'_>, rc: &RelationConstraints) {
        for f in &rc.functions {
            if !p.applies(f.at) || !f.value.is_function_of_t() {
                continue;
            }
            let times: Vec<f64> = match p.t {
                Some(t) => vec![t],
                None => vec![0.0, 1.0],
            };
            for t in times {
                if let Some(val) = f.value.eval(Some(t))
                    && !same_value(f.dof, val, p.dofs[f.dof.index()])
                {
                    let pose_value = p.dofs[f.dof.index()];
                    self.emit(self.contradiction(p, f.span, f.dof, val, pose_value));
                    break;
                }
            }
        }
    }

    /// Ranges of a DOF against a START, GOAL or FIXED pose.
    fn check_ranges_against(&mut self, p: &PoseCheck<'_>, rc: &RelationConstraints) {
        let (name, word) = (p.name, p.word);
        for r in &rc.ranges {
            let ExprKind::Dof {
                qualifier: None,
                dof,
                at,
            } = r.quantity.kind
            else {
                continue;
            };
            if !p.applies(at) {
                continue;
            }
            let value = p.dofs[dof.index()];
            let tol = if dof.is_translation() {
                CLOSE_TOL_M
            } else {
                CLOSE_TOL_RAD
            };
            let below = r
                .lower
                .as_ref()
                .and_then(|b| b.value_si.map(|v| (v, b.inclusive)))
                .is_some_and(|(v, inc)| {
                    if inc {
                        value < v - tol
                    } else {
                        value <= v - tol
                    }
                });
            let above = r
                .upper
                .as_ref()
                .and_then(|b| b.value_si.map(|v| (v, b.inclusive)))
                .is_some_and(|(v, inc)| {
                    if inc {
                        value > v + tol
                    } else {
                        value >= v + tol
                    }
                });
            if below || above {
                let shown = show(dof, value);
                self.emit(
                    diag(p.code, r.span, format!("{word} of `{name}` has {} = {shown}, outside this range", dof.as_str()))
                        .with_label(p.span, format!("{word} is here"))
                        .with_note("thesis 6.6.6: the constraints of a relation hold for every t, including the start and the goal"),
                );
            }
        }
    }

    /// Each DOF is controlled in one way: force/torque, speed or TRACK.
    fn check_control_modes(&mut self, name: &str, rc: &RelationConstraints) {
        let mut modes: Vec<(Dof, &'static str, Span)> = Vec::new();
        for s in &rc.set_points {
            if s.op == CompareOp::Eq {
                modes.push((
                    s.dof,
                    if s.kind == crate::ir::SetPointKind::Force {
                        "force-controlled"
                    } else {
                        "torque-controlled"
                    },
                    s.span,
                ));
            }
        }
        for r in &rc.real_time {
            if let (RealTimeKind::Speed, Some(d), CompareOp::Eq) = (r.kind, r.dof, r.op) {
                modes.push((d, "velocity-controlled", r.span));
            }
        }
        for t in &rc.track {
            modes.push((t.dof, "tracked", t.span));
        }
        // The first use of each mode per DOF (at most 6 × 4): a use conflicts
        // with the first earlier use of another mode on its DOF.
        let mut firsts: Vec<(Dof, &'static str, Span, usize)> = Vec::new();
        for (i, &(dof, mode, span)) in modes.iter().enumerate() {
            let earlier = firsts
                .iter()
                .filter(|f| f.0 == dof && f.1 != mode && f.3 < i)
                .min_by_key(|f| f.3)
                .map(|f| (f.1, f.2));
            if !firsts.iter().any(|f| f.0 == dof && f.1 == mode) {
                firsts.push((dof, mode, span, i));
            }
            if let Some((m0, s0)) = earlier {
                self.emit(
                    diag(
                        &codes::CONFLICTING_CONTROL,
                        span,
                        format!("{} of `{name}` is {m0} and {mode}", dof.as_str()),
                    )
                    .with_label(s0, format!("{m0} here"))
                    .with_help("each DOF is controlled in one way: force/torque, speed, or TRACK"),
                );
            }
        }
    }

    /// A value of `dof` at `span` that the pose of `p` contradicts.
    fn contradiction(
        &self,
        p: &PoseCheck<'_>,
        span: Span,
        dof: Dof,
        value: f64,
        pose_value: f64,
    ) -> coplan_diagnostics::Diagnostic {
        let (name, word) = (p.name, p.word);
        diag(
            p.code,
            span,
            format!(
                "{} = {} contradicts the {word} of `{name}` ({} = {})",
                dof.as_str(),
                show(dof, value),
                dof.as_str(),
                show(dof, pose_value)
            ),
        )
        .with_label(p.span, format!("{word} is here"))
        .with_note(
            "thesis 6.6.6: a value constraint holds for every t, so START and GOAL must satisfy it",
        )
    }

    /// CP2011: TRACK needs a model path.
    pub(crate) fn check_track(&mut self) {
        for id in 0..self.ir.relations.len() {
            let r = &self.ir.relations[id];
            let Some(first) = r.constraints.track.first() else {
                continue;
            };
            let (s, t) = (r.source, r.target);
            let has_model = self.ir.relations.iter().enumerate().any(|(j, o)| {
                j != id
                    && (o.source == s || o.source == t || o.target == s || o.target == t)
                    && o.is_time_dependent()
            });
            if !has_model {
                let span = first.span;
                let name = r.name.clone();
                self.emit(
                    diag(&codes::TRACK_WITHOUT_MODEL, span, format!("`TRACK` in `{name}`, which is attached to no model path"))
                        .with_help("relate the task frame to a model frame whose path is interpolated (`Bahn : Modellframe -> Werkstück`)")
                        .with_note("thesis 5.5.2: a tracked DOF follows the geometric model"),
                );
            }
        }
    }
}

/// A START, GOAL or FIXED pose of a relation that its other constraints are checked against.
struct PoseCheck<'a> {
    /// The relation's name.
    name: &'a str,
    /// Where the pose is given.
    span: Span,
    /// The pose's six DOF values (SI).
    dofs: [f64; 6],
    /// When the pose holds.
    when: At,
    /// The code of a contradiction.
    code: &'static coplan_diagnostics::CodeInfo,
    /// `START`, `GOAL` or `FIXED`.
    word: &'static str,
    /// The formal time of the pose (`None`: every t).
    t: Option<f64>,
}

impl PoseCheck<'_> {
    /// Whether a constraint that holds `at` meets the pose.
    fn applies(&self, at: At) -> bool {
        at == At::Always || at == self.when || self.when == At::Always
    }
}

fn same_value(dof: Dof, a: f64, b: f64) -> bool {
    if dof.is_translation() {
        (a - b).abs() <= CLOSE_TOL_M
    } else {
        let d = (a - b).rem_euclid(std::f64::consts::TAU);
        d.min(std::f64::consts::TAU - d) <= CLOSE_TOL_RAD
    }
}
