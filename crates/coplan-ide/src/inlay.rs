//! Inlay hints: the unit a bare number is read in — in a pose `mm` for
//! TX TY TZ and `°` for RX RY RZ (LANGUAGE.md §2.2), elsewhere the unit the
//! semantic phase settled from the other side of a comparison (`TZ = 1027`
//! is mm, `SPEED(TZ) < 5` mm/s) where that is the dimension's default unit
//! —, the transform of each
//! relation that is not FIXED at t = 0 and t = 1 where the task gives it
//! (from the checked IR), and the kinematic state the last plan chose at
//! START, after the START pose of the object's relation.

use coplan_diagnostics::Span;
use coplan_sema::ir::{
    Condition, ConditionKind, Dim, Expr as IrExpr, ExprKind as IrKind, Plannability,
    PoseConstraint, RelationConstraints, Type,
};
use coplan_syntax::ast::{Constraint, ConstraintKind, Expr, ExprKind, Pose, UnaryOp};

use super::Document;

/// What a hint shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InlayKind {
    /// The unit a bare number is read in.
    Unit,
    /// A relation's transform at t = 0 and t = 1.
    Transform,
    /// The kinematic state of the last plan at START.
    KinematicState,
}

/// One hint, shown at a byte offset.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InlayHint {
    /// Where (after the text it is about).
    pub offset: usize,
    /// The text.
    pub label: String,
    /// What it shows.
    pub kind: InlayKind,
}

/// The hints whose offset lies in `range`. `plan_start` is the kinematic
/// state of the last plan at START (`Puma_1: right/up/noflip, …`), when the
/// document's newest version was planned.
pub fn inlay_hints(doc: &Document, range: Span, plan_start: Option<&str>) -> Vec<InlayHint> {
    let mut out = Vec::new();
    if let Some(rels) = &doc.analysis.parse.ast.relations {
        for r in &rels.items {
            if let Some(body) = &r.body {
                units_in_constraint(body, &mut out);
            }
        }
    }
    units_in_conditions(doc, &mut out);
    transforms(doc, &mut out);
    if let Some(state) = plan_start {
        out.extend(start_state(doc, state));
    }
    out.retain(|h| range.start <= h.offset && h.offset <= range.end);
    out.sort_by_key(|h| h.offset);
    out
}

fn units_in_constraint(c: &Constraint, out: &mut Vec<InlayHint>) {
    match &c.kind {
        ConstraintKind::And(cs) | ConstraintKind::Or(cs) => {
            for c in cs {
                units_in_constraint(c, out);
            }
        }
        ConstraintKind::Not(c) | ConstraintKind::Paren(c) => units_in_constraint(c, out),
        ConstraintKind::Fixed(p) | ConstraintKind::Start(p) | ConstraintKind::Goal(p) => {
            units_in_pose(p, out)
        }
        ConstraintKind::Interpolated(i) => {
            for p in &i.poses {
                units_in_pose(p, out);
            }
        }
        _ => {}
    }
}

fn units_in_pose(p: &Pose, out: &mut Vec<InlayHint>) {
    for (i, e) in p.elements.iter().enumerate().take(6) {
        if is_bare_number(e) {
            out.push(InlayHint {
                offset: e.span.end,
                label: if i < 3 { "mm" } else { "°" }.into(),
                kind: InlayKind::Unit,
            });
        }
    }
}

fn is_bare_number(e: &Expr) -> bool {
    match &e.kind {
        ExprKind::Number { unit, .. } => unit.is_none(),
        ExprKind::Unary { op, operand } => {
            matches!(op, UnaryOp::Neg | UnaryOp::Plus) && is_bare_number(operand)
        }
        _ => false,
    }
}

/// The units of the bare numbers in the relations' comparisons and
/// intervals, as the semantic phase read them.
fn units_in_conditions(doc: &Document, out: &mut Vec<InlayHint>) {
    let Some(ir) = &doc.analysis.ir else { return };
    for r in &ir.relations {
        if let Some(c) = &r.constraints.condition {
            condition_units(doc.text(), c, out);
        }
    }
}

fn condition_units(text: &str, c: &Condition, out: &mut Vec<InlayHint>) {
    let sides: Vec<&IrExpr> = match &c.kind {
        ConditionKind::And(cs) | ConditionKind::Or(cs) => {
            for c in cs {
                condition_units(text, c, out);
            }
            return;
        }
        ConditionKind::Not(c) => return condition_units(text, c, out),
        ConditionKind::Compare { left, right, .. } => vec![left, right],
        ConditionKind::InRange {
            value,
            lower,
            upper,
        } => vec![value, lower, upper],
        _ => return,
    };
    // A bare number keeps a free type; its unit is the other side's.
    let Some(context) = sides.iter().find_map(|e| dimension(e)) else {
        return;
    };
    for side in sides.into_iter().filter(|e| dimension(e).is_none()) {
        side.walk(&mut |n| {
            if let IrKind::Number { written, value_si } = n.kind {
                let label = read_unit(&context, written, value_si);
                if let Some(label) = label.filter(|_| is_bare_in_text(text, n.span)) {
                    out.push(InlayHint {
                        offset: n.span.end,
                        label,
                        kind: InlayKind::Unit,
                    });
                }
            }
        });
    }
}

/// The dimension of a real expression that has one (not free).
fn dimension(e: &IrExpr) -> Option<Dim> {
    match e.ty {
        Type::Real(d) if !d.free => Some(d),
        _ => None,
    }
}

/// True when the text at `span` is a number alone, with no unit after it
/// (a unit after a comparison's right side counts as written).
fn is_bare_in_text(text: &str, span: Span) -> bool {
    let Some(number) = text.get(span.start..span.end) else {
        return false;
    };
    let numeric = number
        .chars()
        .all(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-'));
    let rest = text[span.end..].trim_start_matches([' ', '\t']);
    let word: String = rest
        .chars()
        .take_while(|c| c.is_alphabetic() || *c == '°')
        .collect();
    numeric && coplan_syntax::builtins::unit_named(&word).is_none()
}

/// The unit a number of dimension `dim` was read in, when it is the default
/// of that dimension (`mm`, `°`, `s`, `N`, `Nm`, with `/s` or `/s²`);
/// `None` for pure numbers and for numbers read with another factor.
fn read_unit(dim: &Dim, written: f64, value_si: f64) -> Option<String> {
    let rate = match dim.time {
        -1 => "/s",
        -2 => "/s²",
        _ => "",
    };
    let factor = if written == 0.0 {
        None
    } else {
        Some(value_si / written)
    };
    let near = |f: f64| factor.is_none_or(|x| (x - f).abs() <= 1e-12 * f.abs().max(1.0));
    let base = match (dim.length, dim.angle, dim.force, dim.torque, dim.time) {
        (1, 0, 0, 0, -2..=0) if near(1e-3) => "mm",
        (0, 1, 0, 0, -2..=0) if near(std::f64::consts::PI / 180.0) => "°",
        (0, 0, 1, 0, 0) if near(1.0) => "N",
        (0, 0, 0, 1, 0) if near(1.0) => "Nm",
        (0, 0, 0, 0, 1) if near(1.0) => return Some("s".into()),
        _ => return None,
    };
    Some(format!("{base}{rate}"))
}

/// `t = 0: (…) · t = 1: (…)` after the name of each described relation that
/// moves (not FIXED) and whose pose at t = 0 or t = 1 is a constant.
fn transforms(doc: &Document, out: &mut Vec<InlayHint>) {
    let (Some(ir), Some(rels)) = (&doc.analysis.ir, &doc.analysis.parse.ast.relations) else {
        return;
    };
    for entry in &rels.items {
        let Some(r) = ir.relation_id(&entry.name.text).map(|id| &ir.relations[id]) else {
            continue;
        };
        if let Some(label) = transform_label(&r.constraints) {
            out.push(InlayHint {
                offset: entry.name.span.end,
                label,
                kind: InlayKind::Transform,
            });
        }
    }
}

fn transform_label(c: &RelationConstraints) -> Option<String> {
    if c.fixed.is_some() {
        return None;
    }
    let (t0, t1) = match &c.interpolation {
        Some(i) => (i.poses.first(), i.poses.last()),
        None => (c.start.as_ref(), c.goal.as_ref()),
    };
    let (a, b) = (pose_mm_deg(t0), pose_mm_deg(t1));
    if a.is_none() && b.is_none() {
        return None;
    }
    let known = |p: Option<String>| p.unwrap_or_else(|| "?".into());
    Some(format!("t = 0: {} · t = 1: {}", known(a), known(b)))
}

fn pose_mm_deg(p: Option<&PoseConstraint>) -> Option<String> {
    Some(super::hover::pose_tuple(&p?.dofs_si?))
}

/// The planned kinematic state after the START pose (or the first
/// interpolation pose) of the object's relation to the world.
fn start_state(doc: &Document, state: &str) -> Option<InlayHint> {
    let ir = doc.analysis.ir.as_ref()?;
    let Plannability::Plannable(spec) = &ir.plannability else {
        return None;
    };
    let r = ir.relations.get(spec.object_relation)?;
    let c = &r.constraints;
    let pose = c
        .start
        .as_ref()
        .or_else(|| c.interpolation.as_ref().and_then(|i| i.poses.first()))?;
    Some(InlayHint {
        offset: pose.span.end,
        label: format!("planned START: {state}"),
        kind: InlayKind::KinematicState,
    })
}
