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
//!
//! This file lowers the constraints of the syntax tree; `relation` sorts a
//! relation's conjuncts and checks them against each other, `intervals`
//! does the interval reasoning, `domains` the domains of magnitudes, `poses`
//! the poses against the constraints at their time, `definitions` the
//! transforms that two relations or paths define.

mod definitions;
mod domains;
mod intervals;
mod poses;
mod relation;

use coplan_diagnostics::Span;
use coplan_syntax::ast::{self, CompareOp, ConstraintKind};

use crate::codes::{self, diag};
use crate::ir::{
    Bound, Condition, ConditionKind, Dim, Dof, Expr, InterpolationIr, PoseConstraint, PoseKind,
    RelationConstraints, SingleTermination, Type,
};
use crate::types::{a_dim, describe_dim, unify_dims, what_fits};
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
                let impossible = self.check_intervals(&conjuncts);
                self.check_relation(id, &mut rc);
                conjuncts.retain(|c| !impossible.contains(&c.span));
                self.check_relation_at_its_times(id, &conjuncts, &rc);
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
                .with_label(prev, "first defined here")
                .with_help(
                    "rename one of them; an overall condition names each single condition once",
                ),
            );
            return;
        }
        let condition = item.body.as_ref().map(|b| {
            let c = self.condition(b, Place::Termination(relation));
            let mut conj = Vec::new();
            flatten_and(&c, &mut conj);
            let _ = self.check_intervals(&conj);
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
        let impossible = self.check_intervals(&conj);
        conj.retain(|c| !impossible.contains(&c.span));
        self.check_global_at_poses(&conj);
        self.ir.global_constraint = Some(c);
    }

    /// The checks of one relation against its own times: the speed against
    /// its poses, its GOAL against its interpolation, every written pose
    /// against its conjuncts.
    fn check_relation_at_its_times(
        &mut self,
        id: usize,
        conjuncts: &[&Condition],
        rc: &RelationConstraints,
    ) {
        let name = self.ir.relations[id].name.clone();
        self.check_speed_allows_motion(&name, rc);
        self.check_interpolation_goal(&name, rc);
        self.check_poses_at_their_time(id, conjuncts, rc);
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
                            d = d.with_help(format!("did you mean `{s}`?")).with_suggestion(
                                format!("replace with `{s}`"),
                                dof.span,
                                s,
                            );
                        } else {
                            d = d.with_help("the DOF are `TX`, `TY`, `TZ`, `RX`, `RY`, `RZ`");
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
            target_from_source: constant.then(|| coplan_values::pose_from_dofs(&values)),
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
                            "unit `{}` ({}) does not fit {}",
                            u.unit.text(),
                            a_dim(ud),
                            a_dim(ld)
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
                    self.emit(
                        diag(
                            &codes::UNIT_MISMATCH,
                            u.span,
                            format!(
                                "unit `{}` after a side that is {}",
                                u.unit.text(),
                                a_dim(rd)
                            ),
                        )
                        .with_help(format!("that side fits {}", what_fits(rd))),
                    );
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
                            format!("{} is compared with {}", a_dim(t), a_dim(rd)),
                        )
                        .with_label(l.span, describe_dim(t))
                        .with_label(r.span, describe_dim(rd))
                        .with_help(format!("compare it with {}", what_fits(t))),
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
        Some((_, u)) => format!("{} is written in {u}", a_dim(d)),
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

/// The top-level conjuncts.
pub(crate) fn flatten_and<'c>(c: &'c Condition, out: &mut Vec<&'c Condition>) {
    match &c.kind {
        ConditionKind::And(items) => items.iter().for_each(|x| flatten_and(x, out)),
        _ => out.push(c),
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

pub(super) fn trim(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}
