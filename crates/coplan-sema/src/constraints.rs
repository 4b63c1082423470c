//! The constraint IR of relations, single termination conditions and the
//! global constraint, and the consistency checks (CP30xx) on it.
//!
//! The top-level `AND` conjuncts of a constraint are sorted into
//! [`RelationConstraints`]; interval reasoning runs over the conjuncts of every
//! conjunction (relation, termination condition, global constraint): each
//! bounded quantity (a DOF, a `DIST`, an `ANGLE`, any other expression,
//! compared by its canonical form) gets the intersection of its bounds,
//! including its natural range (`DIST` ≥ 0, `SQRT` ≥ 0, `ANGLE` in 0°–180°
//! between two axes and 0°–90° when a plane is involved, appendix B).
//! Bounds under `OR` and `NOT` are not reasoned about.

use coplan_diagnostics::Span;
use coplan_syntax::ast::{self, CompareOp, ConstraintKind};

use crate::codes::{self, diag};
use crate::graph::{CLOSE_TOL_M, CLOSE_TOL_RAD};
use crate::ir::{
    At, Bound, Condition, ConditionKind, Dim, Dof, DofFunction, Expr, ExprKind, Function,
    InterpolationIr, PoseConstraint, PoseKind, RangeConstraint, RealTimeConstraint, RealTimeKind,
    RelationConstraints, SetPoint, SingleTermination, TrackDof, Type, ValueConstraint,
    pose_from_dofs_si,
};
use crate::types::{describe_dim, unify_dims};
use crate::{Checker, Place};

/// A comparison's right side and its unit.
struct Side<'e> {
    expr: &'e ast::Expr,
}

impl Checker<'_> {
    pub(crate) fn lower_relations(&mut self) {
        let Some(relations) = &self.ast.relations else {
            return;
        };
        let mut described = vec![false; self.ir.relations.len()];
        for rel in &relations.items {
            let Some(&id) = self.relation_names.get(&rel.name.text) else {
                // Not an edge: still type-check it (as an unattached relation).
                continue;
            };
            if described[id] {
                continue;
            }
            described[id] = true;
            if let Some(body) = &rel.body {
                let cond = self.condition(body, Place::Relation(id));
                let mut rc = RelationConstraints::default();
                let mut conjuncts = Vec::new();
                flatten_and(&cond, &mut conjuncts);
                for c in &conjuncts {
                    self.classify(id, c, &mut rc);
                }
                self.check_intervals(&conjuncts);
                self.check_relation(id, &mut rc);
                rc.condition = Some(cond);
                self.ir.relations[id].constraints = rc;
            }
            if let Some(term) = &rel.termination {
                for item in &term.items {
                    self.single_termination(id, item);
                }
            }
        }
    }

    fn single_termination(&mut self, relation: usize, item: &ast::TerminationItem) {
        if let Some(&prev) = self.single_names.get(&item.name.text) {
            let prev = self.ir.single_terminations[prev].span;
            self.emit(
                diag(
                    &codes::DUPLICATE_TERMINATION,
                    item.name.span,
                    format!(
                        "single termination condition `{}` is defined twice",
                        item.name.text
                    ),
                )
                .with_label(prev, "first defined here"),
            );
            return;
        }
        let condition = item.body.as_ref().map(|b| {
            let c = self.condition(b, Place::Termination(relation));
            let mut conj = Vec::new();
            flatten_and(&c, &mut conj);
            self.check_intervals(&conj);
            c
        });
        let idx = self.ir.single_terminations.len();
        self.single_names.insert(item.name.text.clone(), idx);
        self.ir.single_terminations.push(SingleTermination {
            name: item.name.text.clone(),
            relation,
            condition,
            span: item.name.span,
        });
        self.ir.relations[relation].terminations.push(idx);
    }

    pub(crate) fn lower_global(&mut self) {
        let Some(g) = &self.ast.global_constraint else {
            return;
        };
        let Some(body) = &g.body else { return };
        let c = self.condition(body, Place::Global);
        let mut conj = Vec::new();
        flatten_and(&c, &mut conj);
        self.check_intervals(&conj);
        self.ir.global_constraint = Some(c);
    }

    /// Lowers a constraint tree (typed). `AND`, `OR`, `NOT` and
    /// parentheses recurse here; the other kinds are
    /// [`leaf`](Self::leaf_condition)s, in a function of their own so that a
    /// level of nesting costs little stack.
    pub(crate) fn condition(&mut self, c: &ast::Constraint, place: Place) -> Condition {
        let span = c.span;
        let kind = match &c.kind {
            ConstraintKind::And(operands) => {
                let mut items = Vec::with_capacity(operands.len());
                for x in operands {
                    let y = self.condition(x, place);
                    match y.kind {
                        ConditionKind::And(inner) => items.extend(inner),
                        _ => items.push(y),
                    }
                }
                ConditionKind::And(items)
            }
            ConstraintKind::Or(operands) => {
                let mut items = Vec::with_capacity(operands.len());
                for x in operands {
                    let y = self.condition(x, place);
                    match y.kind {
                        ConditionKind::Or(inner) => items.extend(inner),
                        _ => items.push(y),
                    }
                }
                ConditionKind::Or(items)
            }
            ConstraintKind::Not(x) => ConditionKind::Not(Box::new(self.condition(x, place))),
            ConstraintKind::Paren(x) => return self.condition(x, place),
            _ => return self.leaf_condition(c, place),
        };
        Condition { kind, span }
    }

    /// A constraint other than `AND`, `OR`, `NOT` and parentheses.
    fn leaf_condition(&mut self, c: &ast::Constraint, place: Place) -> Condition {
        let span = c.span;
        let motion_not_allowed = |s: &mut Self, what: &str| {
            let where_ = if place == Place::Global {
                "the global constraint"
            } else {
                "a termination condition"
            };
            s.emit(
                diag(
                    &codes::MOTION_IN_CONDITION,
                    span,
                    format!("{what} in {where_}"),
                )
                .with_help("poses, interpolations and TRACK describe a relation's motion; compare selectors here instead"),
            );
        };
        let kind = match &c.kind {
            ConstraintKind::Fixed(p) | ConstraintKind::Start(p) | ConstraintKind::Goal(p) => {
                let kind = match &c.kind {
                    ConstraintKind::Fixed(_) => PoseKind::Fixed,
                    ConstraintKind::Start(_) => PoseKind::Start,
                    _ => PoseKind::Goal,
                };
                if !matches!(place, Place::Relation(_)) {
                    motion_not_allowed(self, &format!("a {kind:?} pose"));
                    return Condition {
                        kind: ConditionKind::Invalid,
                        span,
                    };
                }
                ConditionKind::Pose {
                    kind,
                    pose: self.pose(p, place),
                }
            }
            ConstraintKind::Interpolated(i) => {
                if !matches!(place, Place::Relation(_)) {
                    motion_not_allowed(self, "an interpolation");
                    return Condition {
                        kind: ConditionKind::Invalid,
                        span,
                    };
                }
                ConditionKind::Interpolated(InterpolationIr {
                    kind: i.kind,
                    poses: i.poses.iter().map(|p| self.pose(p, place)).collect(),
                    span,
                })
            }
            ConstraintKind::Track(dof) => {
                if !matches!(place, Place::Relation(_)) {
                    motion_not_allowed(self, "`TRACK`");
                    return Condition {
                        kind: ConditionKind::Invalid,
                        span,
                    };
                }
                match Dof::parse(&dof.text) {
                    Some(d) => ConditionKind::Track(d),
                    None => {
                        let mut d = diag(
                            &codes::UNKNOWN_SELECTOR,
                            dof.span,
                            format!("`{}` is not a DOF", dof.text),
                        );
                        if let Some(s) = coplan_syntax::suggest::did_you_mean(
                            &dof.text,
                            ["TX", "TY", "TZ", "RX", "RY", "RZ"],
                        ) {
                            d = d.with_suggestion(format!("replace with `{s}`"), dof.span, s);
                        }
                        self.emit(d);
                        ConditionKind::Invalid
                    }
                }
            }
            ConstraintKind::Compare(cmp) => {
                let unit_side = Side { expr: &cmp.right };
                self.comparison(&cmp.left, cmp.op, unit_side.expr, cmp.unit, place, span)
            }
            ConstraintKind::Range(r) => self.in_range(r, place, span),
            ConstraintKind::Missing
            | ConstraintKind::And(_)
            | ConstraintKind::Or(_)
            | ConstraintKind::Not(_)
            | ConstraintKind::Paren(_) => ConditionKind::Invalid,
        };
        Condition { kind, span }
    }

    fn pose(&mut self, p: &ast::Pose, place: Place) -> PoseConstraint {
        let mut values = [0.0; 6];
        let mut constant = p.elements.len() == 6;
        for (i, el) in p.elements.iter().enumerate() {
            let mut x = self.expr(el, place);
            let want = if i < 3 {
                (Dim::LENGTH, 1e-3)
            } else {
                (Dim::ANGLE, std::f64::consts::PI / 180.0)
            };
            match x.ty {
                Type::Real(d) if d.free || d.same(want.0) => {}
                Type::Real(d) => {
                    let (code, what) = if unit_of(el).is_some() {
                        (&codes::UNIT_MISMATCH, "unit")
                    } else {
                        (&codes::DIMENSION_MISMATCH, "value")
                    };
                    self.emit(
                        diag(
                            code,
                            x.span,
                            format!(
                                "pose element {} needs a {}, found a {what} of {}",
                                i + 1,
                                describe_dim(want.0),
                                describe_dim(d)
                            ),
                        )
                        .with_help("a pose is (TX, TY, TZ in mm, RX, RY, RZ in degrees)"),
                    );
                    constant = false;
                }
                Type::Error => constant = false,
                t => {
                    self.emit(diag(
                        &codes::TYPE_MISMATCH,
                        x.span,
                        format!("pose element {} needs a real, found {t:?}", i + 1),
                    ));
                    constant = false;
                }
            }
            self.settle(&mut x, want);
            if i < 6 {
                match x.eval(None) {
                    Some(v) => values[i] = v,
                    None => constant = false,
                }
            }
        }
        PoseConstraint {
            target_from_source: constant.then(|| pose_from_dofs_si(&values)),
            dofs_si: constant.then_some(values),
            span: p.span,
        }
    }

    /// Types both sides of a comparison and settles their units.
    fn comparison(
        &mut self,
        left: &ast::Expr,
        op: CompareOp,
        right: &ast::Expr,
        unit: Option<ast::UnitLit>,
        place: Place,
        span: Span,
    ) -> ConditionKind {
        let mut l = self.expr(left, place);
        let mut r = self.expr(right, place);
        if !self.settle_pair(&mut l, &mut [&mut r], unit, right, span) {
            return ConditionKind::Invalid;
        }
        ConditionKind::Compare {
            left: l,
            op,
            right: r,
        }
    }

    fn in_range(&mut self, rc: &ast::RangeConstraint, place: Place, span: Span) -> ConditionKind {
        let mut v = self.expr(&rc.value, place);
        let mut lo = self.expr(&rc.lower, place);
        let mut hi = self.expr(&rc.upper, place);
        if !self.settle_pair(&mut v, &mut [&mut lo, &mut hi], rc.unit, &rc.lower, span) {
            return ConditionKind::Invalid;
        }
        ConditionKind::InRange {
            value: v,
            lower: lo,
            upper: hi,
        }
    }

    /// Checks types and units of `left op rights…` and settles free numbers.
    /// Returns false when the comparison does not type-check.
    fn settle_pair(
        &mut self,
        l: &mut Expr,
        rights: &mut [&mut Expr],
        unit: Option<ast::UnitLit>,
        first_right: &ast::Expr,
        span: Span,
    ) -> bool {
        if l.ty == Type::Error || rights.iter().any(|r| r.ty == Type::Error) {
            return false;
        }
        let is_vec = |t: Type| matches!(t, Type::Vector(_) | Type::Point);
        for r in rights.iter() {
            match (l.ty, r.ty) {
                (Type::Real(_), Type::Real(_)) => {}
                (a, b) if is_vec(a) && is_vec(b) => {}
                (a, b)
                    if (is_vec(a) && matches!(b, Type::Real(_)))
                        || (is_vec(b) && matches!(a, Type::Real(_))) =>
                {
                    let (vspan, rspan) = if is_vec(a) {
                        (l.span, r.span)
                    } else {
                        (r.span, l.span)
                    };
                    self.emit(
                        diag(
                            &codes::VECTOR_COMPARED_WITH_REAL,
                            span,
                            "a vector is compared with a real",
                        )
                        .with_label(vspan, "a vector")
                        .with_label(rspan, "a real")
                        .with_help("compare a dot product (`Z_VECTOR * (0, 0, 1) = 1`) or a DIST"),
                    );
                    return false;
                }
                (a, b) => {
                    let odd = if matches!(a, Type::Axis | Type::Plane) {
                        l.span
                    } else {
                        r.span
                    };
                    self.emit(
                        diag(
                            &codes::TYPE_MISMATCH,
                            odd,
                            format!("a comparison needs reals or vectors, found {a:?} and {b:?}"),
                        )
                        .with_help("measure axes and planes with `DIST` or `ANGLE`"),
                    );
                    return false;
                }
            }
        }
        let ld = l.dim().unwrap_or(Dim::FREE);
        // The unit written after the right side, or on a lone right literal.
        let written = unit.or_else(|| unit_of(first_right));
        let mut target = if ld.free { None } else { Some(ld) };
        let mut factor = target.map(Dim::default_factor);
        if let Some(u) = written {
            let ud = Dim::of_unit(&u.unit);
            if let Some(ld) = target
                && !ld.same(ud)
            {
                self.emit(
                    diag(
                        &codes::UNIT_MISMATCH,
                        u.span,
                        format!(
                            "unit `{}` does not fit a {} ({})",
                            u.unit.text(),
                            describe_dim(ld),
                            describe_dim(ud)
                        ),
                    )
                    .with_label(l.span, describe_dim(ld))
                    .with_help(unit_help(ld)),
                );
                return false;
            }
            // The side itself must not carry another dimension.
            for r in rights.iter() {
                if let Some(rd) = r.dim()
                    && !rd.free
                    && !rd.same(ud)
                    && unit.is_some()
                {
                    self.emit(diag(
                        &codes::UNIT_MISMATCH,
                        u.span,
                        format!(
                            "unit `{}` after a side that is a {}",
                            u.unit.text(),
                            describe_dim(rd)
                        ),
                    ));
                    return false;
                }
            }
            target = Some(ud);
            factor = Some(u.unit.si_factor);
        }
        for r in rights.iter() {
            let rd = r.dim().unwrap_or(Dim::FREE);
            match (target, rd.free) {
                (Some(t), false) if !t.same(rd) => {
                    self.emit(
                        diag(
                            &codes::DIMENSION_MISMATCH,
                            span,
                            format!(
                                "a {} is compared with a {}",
                                describe_dim(t),
                                describe_dim(rd)
                            ),
                        )
                        .with_label(l.span, describe_dim(t))
                        .with_label(r.span, describe_dim(rd)),
                    );
                    return false;
                }
                (None, false) => {
                    target = Some(rd);
                    factor = Some(rd.default_factor());
                }
                _ => {}
            }
        }
        let _ = unify_dims;
        let exp = match target {
            Some(t) => (t, factor.unwrap_or(1.0)),
            None => (Dim::FREE, 1.0),
        };
        self.settle(
            l,
            (exp.0, if ld.free { exp.1 } else { ld.default_factor() }),
        );
        for r in rights.iter_mut() {
            self.settle(r, exp);
        }
        true
    }

    /// Sorts one top-level conjunct of relation `id` into the IR.
    fn classify(&mut self, id: usize, c: &Condition, rc: &mut RelationConstraints) {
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
    fn check_relation(&mut self, id: usize, rc: &mut RelationConstraints) {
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
                        .with_note("seed 6.6.6: the constraints of a relation hold for every t, including the start and the goal"),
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
            "seed 6.6.6: a value constraint holds for every t, so START and GOAL must satisfy it",
        )
    }

    /// Interval reasoning over the conjuncts of one conjunction.
    fn check_intervals(&mut self, conjuncts: &[&Condition]) {
        let mut groups = Intervals::default();
        for c in conjuncts {
            for (q, lo, hi, is_eq) in bounded_items(c) {
                let idx = groups.of(&q);
                let (acc, dim) = &mut groups.groups[idx];
                if acc.reported {
                    continue;
                }
                if let Some(d) = acc.add(&q, lo, hi, is_eq, c.span, *dim) {
                    self.emit(d);
                }
            }
        }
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
                        .with_note("seed 5.5.2: a tracked DOF follows the geometric model"),
                );
            }
        }
    }
}

fn unit_of(e: &ast::Expr) -> Option<ast::UnitLit> {
    match &e.kind {
        ast::ExprKind::Number { unit, .. } => *unit,
        ast::ExprKind::Unary { operand, .. } => unit_of(operand),
        ast::ExprKind::Paren(x) => unit_of(x),
        _ => None,
    }
}

fn unit_help(d: Dim) -> String {
    let list = [
        (Dim::LENGTH, "mm, cm or m"),
        (Dim::ANGLE, "deg, grad, ° or rad"),
        (
            Dim {
                time: 1,
                ..Dim::NONE
            },
            "s",
        ),
        (
            Dim {
                force: 1,
                ..Dim::NONE
            },
            "N",
        ),
        (
            Dim {
                torque: 1,
                ..Dim::NONE
            },
            "Nm",
        ),
        (
            Dim {
                length: 1,
                time: -1,
                ..Dim::NONE
            },
            "mm/s, cm/s or m/s",
        ),
        (
            Dim {
                angle: 1,
                time: -1,
                ..Dim::NONE
            },
            "deg/s, grad/s or rad/s",
        ),
        (
            Dim {
                length: 1,
                time: -2,
                ..Dim::NONE
            },
            "mm/s^2, cm/s^2 or m/s^2",
        ),
        (
            Dim {
                angle: 1,
                time: -2,
                ..Dim::NONE
            },
            "deg/s^2 or rad/s^2",
        ),
    ];
    match list.iter().find(|(k, _)| k.same(d)) {
        Some((_, u)) => format!("a {} is written in {u}", describe_dim(d)),
        None => "use a unit of the quantity".into(),
    }
}

fn bound(e: &Expr, inclusive: bool) -> Bound {
    Bound {
        value: e.clone(),
        value_si: e.eval(None),
        inclusive,
    }
}

fn flip(op: CompareOp) -> CompareOp {
    match op {
        CompareOp::Lt => CompareOp::Gt,
        CompareOp::Le => CompareOp::Ge,
        CompareOp::Gt => CompareOp::Lt,
        CompareOp::Ge => CompareOp::Le,
        o => o,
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
    /// The index of `q`'s interval, which starts as its natural range.
    fn of(&mut self, q: &Expr) -> usize {
        let key = q.key();
        if let Some(&i) = self.group_of.get(&key) {
            return i;
        }
        self.group_of.insert(key, self.groups.len());
        let (lo, hi) = natural_range(q);
        let dim = q.dim().unwrap_or(Dim::FREE);
        self.groups.push((
            Interval {
                lo: lo.0,
                lo_inc: lo.1,
                hi: hi.0,
                hi_inc: hi.1,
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
        if let Some((x, inc)) = lo
            && (x > self.lo || (x == self.lo && !inc))
        {
            self.lo = x;
            self.lo_inc = inc;
        }
        if let Some((x, inc)) = hi
            && (x < self.hi || (x == self.hi && !inc))
        {
            self.hi = x;
            self.hi_inc = inc;
        }
        self.spans.push(span);
        let empty = self.lo > self.hi || (self.lo == self.hi && !(self.lo_inc && self.hi_inc));
        if !empty {
            return None;
        }
        self.reported = true;
        Some(self.empty_range(q, span, dim))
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
        if self.spans.len() == 1 {
            let (nlo, nhi) = natural_range(q);
            if nlo.0 > f64::NEG_INFINITY || nhi.0 < f64::INFINITY {
                dg = dg.with_help(format!(
                    "`{}` lies in {} … {}",
                    quantity_text(q),
                    show_dim(d, nlo.0),
                    show_dim(d, nhi.0)
                ));
            }
        }
        dg
    }
}

/// The top-level conjuncts.
pub(crate) fn flatten_and<'c>(c: &'c Condition, out: &mut Vec<&'c Condition>) {
    match &c.kind {
        ConditionKind::And(items) => items.iter().for_each(|x| flatten_and(x, out)),
        _ => out.push(c),
    }
}

/// The natural range of a quantity: `DIST` and `SQRT` ≥ 0; `ANGLE` in
/// [0, π] between two axes, [0, π/2] with a plane.
fn natural_range(q: &Expr) -> ((f64, bool), (f64, bool)) {
    let inf = ((f64::NEG_INFINITY, false), (f64::INFINITY, false));
    match &q.kind {
        ExprKind::Dist(..)
        | ExprKind::Function {
            function: Function::Sqrt,
            ..
        } => ((0.0, true), (f64::INFINITY, false)),
        ExprKind::Angle(a, b) => {
            let plane = a.ty == Type::Plane || b.ty == Type::Plane;
            let hi = if plane {
                std::f64::consts::FRAC_PI_2
            } else {
                std::f64::consts::PI
            };
            ((0.0, true), (hi, true))
        }
        _ => inf,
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

fn show(dof: Dof, v: f64) -> String {
    if dof.is_translation() {
        format!("{} mm", trim(v * 1000.0))
    } else {
        format!("{}°", trim(v.to_degrees()))
    }
}

fn show_dim(d: Dim, v: f64) -> String {
    if v.is_infinite() {
        return if v > 0.0 { "∞".into() } else { "-∞".into() };
    }
    if d.same(Dim::LENGTH) {
        format!("{} mm", trim(v * 1000.0))
    } else if d.same(Dim::ANGLE) {
        format!("{}°", trim(v.to_degrees()))
    } else {
        trim(v)
    }
}

fn trim(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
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
        _ => "the expression".into(),
    }
}
