//! The object part of the planning problem: the planner's state space,
//! START, goal space and constraints from the object–world relation.

use coplan_diagnostics::Diagnostic;
use coplan_plan::{Config, Coordinate, Dof, GoalSpace, Problem, StateSpace};
use coplan_sema::ir::{At, ExprKind, PlanningSpec, Relation, RelationId, TaskIr};
use coplan_world::Cell;

use std::sync::Arc;

use super::{codes, geometry, ranges, region, unsupported};

/// `value` of pose DOF `i`; a rotation more than half a turn from the
/// start's becomes the same orientation nearest to it, since the planner
/// compares angles as coordinates.
fn orientation_near(i: usize, start: &[f64; 6], value: f64) -> f64 {
    let d = value - start[i];
    if !Dof::ALL[i].is_rotational() || (-std::f64::consts::PI < d && d <= std::f64::consts::PI) {
        value
    } else {
        start[i] + coplan_values::wrap_angle(d)
    }
}

/// The object part of the problem: space, start, goal space, states.
#[allow(clippy::result_large_err)]
pub(super) fn object_problem(
    ir: &TaskIr,
    spec: &PlanningSpec,
    rel: &Relation,
    rel_id: RelationId,
    cell: &Cell,
) -> Result<Problem, Vec<Diagnostic>> {
    let mut errors = Vec::new();
    let c = &rel.constraints;
    let inverted = spec.object_relation_inverted;
    let dofs = |p: Option<&coplan_sema::ir::PoseConstraint>,
                iso: Option<nalgebra::Isometry3<f64>>|
     -> Option<[f64; 6]> {
        if !inverted {
            if let Some(d) = p.and_then(|p| p.dofs_si) {
                return Some(d);
            }
        }
        iso.map(|i| Config::from_isometry(&i, 0.0).pose)
    };
    let frames = geometry::Frames::new(ir, cell, rel_id).map(Arc::new);
    let reference = match (&c.start, &frames) {
        (None, Some(f)) => region::cell_reference(ir, cell, f, rel),
        _ => None,
    };
    let written_start = match (&c.start, &reference) {
        (None, Some(p)) => Some(Config::from_isometry(p, 0.0).pose),
        _ => dofs(c.start.as_ref(), Some(spec.world_from_object_start)),
    };
    let Some(start) = written_start else {
        return Err(vec![unsupported(rel.span, "START is not a constant pose")]);
    };
    let goal = dofs(c.goal.as_ref(), spec.world_from_object_goal)
        .map(|g| std::array::from_fn(|i| orientation_near(i, &start, g[i])));
    if c.goal.is_some() && goal.is_none() {
        errors.push(unsupported(
            c.goal.as_ref().map_or(rel.span, |g| g.span),
            "GOAL is not a constant pose",
        ));
    }
    let mut space = StateSpace::new(bounds(cell, &start, goal.as_ref()));
    let mut goal_space = match goal {
        Some(g) => GoalSpace::configuration(&Config::new(g, 1.0)),
        None => GoalSpace::at_time(1.0),
    };
    let mut margin_spans = Vec::new();
    if inverted
        && (!spec.value_constraints.is_empty()
            || !spec.range_constraints.is_empty()
            || !c.functions.is_empty())
    {
        errors.push(inverted_constraint(ir, spec, rel));
    } else {
        for v in &spec.value_constraints {
            let dof = Dof::ALL[v.dof.index()];
            let value = orientation_near(dof.index(), &start, v.value_si);
            match v.at {
                At::Always => space = space.fix(dof, value),
                At::End => goal_space = goal_space.with(Coordinate::Pose(dof), value),
                At::Start => {}
            }
        }
        for r in &spec.range_constraints {
            match range_or_margins(ir, frames.as_ref(), r, rel_id) {
                Ok(Bounded::Dof(rc)) => space = space.with_range(rc),
                Ok(Bounded::Margins(ms)) => {
                    for m in ms {
                        margin_spans.push(r.span);
                        space = space.with_margin(m);
                    }
                }
                Err(d) => errors.push(d),
            }
        }
        if !c.functions.is_empty() {
            match frames.as_ref().map(|f| region::dependent_dofs(ir, f, rel)) {
                Some(Ok(deps)) => {
                    for d in deps {
                        goal_space = goal_space.without(Coordinate::Pose(d.dof));
                        space = space.with_dependent(d);
                    }
                }
                Some(Err(d)) => errors.push(d),
                None => errors.push(not_static(ir, rel, c.functions[0].span)),
            }
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    let mut start_q = Config::new(start, 0.0);
    space.apply_fixed(&mut start_q);
    let start_q = if c.start.is_none() && !space.margins.is_empty() {
        region::region_start(&space, &margin_spans, reference.as_ref(), rel).map_err(|d| vec![d])?
    } else {
        space.complete(&start_q)
    };
    if goal.is_none() && !space.margins.is_empty() {
        let mut region =
            region::region_goal(&space, &margin_spans, &start_q, rel).map_err(|d| vec![d])?;
        // The goal's values of `DOF(1) = c` stay as written.
        for (i, v) in goal_space.values.iter().enumerate().take(6) {
            if v.is_some() {
                region.values[i] = *v;
            }
        }
        goal_space = region;
    }
    endpoints_in_region(&space, &margin_spans, &start_q, &goal_space, rel)?;
    Ok(Problem {
        space,
        start: start_q,
        goal: goal_space,
        states: Vec::new(),
    })
}

/// A range as the planner takes it: a bound on one coordinate (thesis
/// 6.6.6, today's numbers), else margin constraints (thesis 6.9).
enum Bounded {
    Dof(coplan_plan::RangeConstraint),
    Margins(Vec<coplan_plan::MarginConstraint>),
}

#[allow(clippy::result_large_err)]
fn range_or_margins(
    ir: &TaskIr,
    frames: Option<&Arc<geometry::Frames>>,
    r: &coplan_sema::ir::RangeConstraint,
    rel_id: RelationId,
) -> Result<Bounded, Diagnostic> {
    let why = match ranges::range_constraint(ir, r, rel_id) {
        Ok(rc) => return Ok(Bounded::Dof(rc)),
        Err(why) => why,
    };
    let Some(frames) = frames else {
        return Err(not_static(ir, &ir.relations[rel_id], r.span));
    };
    match region::margins(ir, frames, r) {
        Ok(ms) => Ok(Bounded::Margins(ms)),
        // A range on one DOF keeps the message of its own kind.
        Err(_) if matches!(r.quantity.kind, ExprKind::Dof { .. }) => Err(unsupported(r.span, why)),
        Err((span, why)) => Err(unsupported(span, why)),
    }
}

/// `CP5005`: the relation's reference frame is not static.
fn not_static(ir: &TaskIr, rel: &Relation, span: coplan_diagnostics::Span) -> Diagnostic {
    unsupported(
        span,
        format!(
            "`{}` of `{}` is not placed by the cell or by determined relations, so the constraints of `{}` cannot be evaluated",
            ir.frames[rel.target].name, rel.name, rel.name
        ),
    )
}

/// `CP5020`/`CP5021` when START or a GOAL configuration lies outside a
/// margin constraint.
fn endpoints_in_region(
    space: &StateSpace,
    spans: &[coplan_diagnostics::Span],
    start: &Config,
    goal: &GoalSpace,
    rel: &Relation,
) -> Result<(), Vec<Diagnostic>> {
    let mut out = Vec::new();
    let mut check = |q: &Config, code: &coplan_diagnostics::CodeInfo, what: &str| {
        let q = space.complete(q);
        for (m, span) in space.margins.iter().zip(spans) {
            let margin = m.margin(&q);
            if !m.holds(&q) {
                out.push(
                    Diagnostic::error(
                        code.code,
                        *span,
                        format!(
                            "the {what} of `{}` lies outside `{}` (by {:.3} in m or rad)",
                            rel.name, m.name, -margin
                        ),
                    )
                    .with_help(format!("move the {what} inside `{}`, or widen it", m.name)),
                );
            }
        }
    };
    check(start, &codes::REGION_EMPTY_AT_START, "START");
    if goal.is_configuration(space) {
        let g = goal.project(space, start);
        check(&g, &codes::REGION_EMPTY_AT_GOAL, "GOAL");
    }
    if out.is_empty() { Ok(()) } else { Err(out) }
}

/// `CP5005` at the first value or range constraint of an object relation
/// written `Welt -> Obj`: its DOF are the world's in object coordinates.
fn inverted_constraint(ir: &TaskIr, spec: &PlanningSpec, rel: &Relation) -> Diagnostic {
    let first = spec
        .value_constraints
        .iter()
        .map(|v| (v.span, format!("the value of `{}`", v.dof)))
        .chain(spec.range_constraints.iter().map(|r| {
            let what = match &r.quantity.kind {
                ExprKind::Dof { dof, .. } => format!("the range on `{dof}`"),
                _ => "a range".to_string(),
            };
            (r.span, what)
        }))
        .min_by_key(|(span, _)| span.start);
    let (span, what) = first.unwrap_or((rel.edge_span, "a constraint".into()));
    unsupported(
        span,
        format!(
            "{what} in `{}` bounds the world's pose in the object's coordinates, since the relation is written `{} -> {}`: the planner takes value and range constraints on the object's pose",
            rel.name, ir.frames[rel.source].name, ir.frames[rel.target].name
        ),
    )
    .with_label(rel.edge_span, "written against the object here")
    .with_help(format!(
        "write the relation as `{} -> {}`",
        ir.frames[rel.target].name, ir.frames[rel.source].name
    ))
}

/// Sampling box of the object position: the cell's workspace cube (both arms
/// reach it), START and GOAL, with a margin of 0.2 m; rotations in (−π, π].
fn bounds(cell: &Cell, start: &[f64; 6], goal: Option<&[f64; 6]>) -> [(f64, f64); 6] {
    let mut lo = [start[0], start[1], start[2]];
    let mut hi = lo;
    let mut grow = |p: [f64; 3]| {
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    };
    if let Some(w) = &cell.workspace {
        grow([w.min_m.x, w.min_m.y, w.min_m.z]);
        grow([w.max_m.x, w.max_m.y, w.max_m.z]);
    }
    if let Some(g) = goal {
        grow([g[0], g[1], g[2]]);
    }
    sampling_box(lo, hi)
}

/// The sampling box of positions from `lo` to `hi` with a margin of 0.2 m
/// on every side; rotations in (−π, π].
pub(super) fn sampling_box(lo: [f64; 3], hi: [f64; 3]) -> [(f64, f64); 6] {
    let m = 0.2;
    let pi = std::f64::consts::PI;
    [
        (lo[0] - m, hi[0] + m),
        (lo[1] - m, hi[1] + m),
        (lo[2] - m, hi[2] + m),
        (-pi, pi),
        (-pi, pi),
        (-pi, pi),
    ]
}
