//! The planned relation's constraints as thesis 6.9 takes them (decision
//! 0014): range constraints of any form become margin constraints of the
//! planner, explicit equations dependent DOF, and a relation without START
//! or GOAL gets its start and goal from the region the constraints bound.
//!
//! - A range `f < g` (or `≤`, `>`, `IN`) over the relation's DOF, `t`,
//!   other determined relations and frames, `DIST` and `ANGLE`, is the
//!   margin `g − f` (per bound), `≥ 0` inside; strict and inclusive bounds
//!   are both their closure, so a bound that closes to nothing at t = 1
//!   (`< 20 · (1 − t) cm`) is reached there at the limit.
//! - An equality on a quantity other than one DOF (`DIST(…) = 0 cm`) is a
//!   band of [`EQUALITY_BAND_M`] / [`EQUALITY_BAND_RAD`] around its value.
//! - `DOF = expression` of the relation's own other DOF and `t`
//!   (`TX(t) = TY(t) + 100`) is a dependent DOF, computed from the others in
//!   the order the equations need.
//! - Without START, the start is the configuration at t = 0 that the region
//!   search reaches from the pose the cell gives A (`StateSpace::settle`);
//!   without GOAL, the goal is the configuration of the region at t = 1 the
//!   search reaches from the start (`StateSpace::region_goal`).

// Diagnostics are returned by value, as the rest of the bridge does.
#![allow(clippy::result_large_err)]

use std::sync::Arc;

use coplan_diagnostics::{Diagnostic, Span};
use coplan_plan::{Config, DependentDof, Dof, GoalSpace, MarginConstraint, StateSpace};
use coplan_sema::ir::{
    Bound, Dim, Expr, ExprKind, FrameRole, Qualifier, RangeConstraint as IrRange, Relation,
    RelationId, TaskIr,
};
use coplan_world::{Cell, Pose};

use super::codes;
use super::geometry::{self, Frames, Place, Unsupported};

/// Half-width of the band an equality on a length becomes (m).
pub const EQUALITY_BAND_M: f64 = 1e-3;
/// Half-width of the band an equality on an angle becomes (rad, 0.1°).
pub const EQUALITY_BAND_RAD: f64 = 0.1 * std::f64::consts::PI / 180.0;

/// The margin constraints of one range of the planned relation, with
/// `frames` placing what its expressions name.
pub(super) fn margins(
    ir: &TaskIr,
    frames: &Arc<Frames>,
    r: &IrRange,
) -> Result<Vec<MarginConstraint>, Unsupported> {
    let quantity = r.quantity.clone();
    let mut timed = geometry::check(ir, frames, &quantity)?;
    for b in [&r.lower, &r.upper].into_iter().flatten() {
        timed |= geometry::check(ir, frames, &b.value)?;
    }
    let text = geometry::text(ir, &quantity);
    let f = Arc::new(quantity);
    if let (Some(lo), Some(hi)) = (&r.lower, &r.upper) {
        if lo.inclusive && hi.inclusive && lo.value == hi.value {
            let band = band_of(r.quantity.dim());
            let (frames, v) = (frames.clone(), Arc::new(lo.value.clone()));
            let name = format!("{text} = {}", geometry::text(ir, &lo.value));
            let m = MarginConstraint::new(name, move |q| {
                band - (geometry::real(&frames, &f, q) - geometry::real(&frames, &v, q)).abs()
            });
            return Ok(vec![m.with_time_dependence(timed)]);
        }
    }
    let mut out = Vec::new();
    for (bound, lower) in [(&r.lower, true), (&r.upper, false)] {
        let Some(bound) = bound else { continue };
        out.push(bound_margin(ir, frames, &f, &text, bound, lower).with_time_dependence(timed));
    }
    Ok(out)
}

/// The margin of one bound: `f − lower` or `upper − f`.
fn bound_margin(
    ir: &TaskIr,
    frames: &Arc<Frames>,
    f: &Arc<Expr>,
    text: &str,
    bound: &Bound,
    lower: bool,
) -> MarginConstraint {
    let op = match (lower, bound.inclusive) {
        (true, true) => ">=",
        (true, false) => ">",
        (false, true) => "<=",
        (false, false) => "<",
    };
    let name = format!("{text} {op} {}", geometry::text(ir, &bound.value));
    let (frames, f, g) = (frames.clone(), f.clone(), Arc::new(bound.value.clone()));
    let sign = if lower { 1.0 } else { -1.0 };
    MarginConstraint::new(name, move |q| {
        sign * (geometry::real(&frames, &f, q) - geometry::real(&frames, &g, q))
    })
}

/// The band of an equality on a quantity of dimension `dim`.
fn band_of(dim: Option<Dim>) -> f64 {
    match dim {
        Some(d) if d.same(Dim::ANGLE) && !d.free => EQUALITY_BAND_RAD,
        _ => EQUALITY_BAND_M,
    }
}

/// The dependent DOF of relation `rel` (`DOF = expression` for every t that
/// is not a constant), ordered so that each reads only DOF computed before
/// it; a diagnostic at an equation that names another relation's DOF, an
/// instant, or a cycle of equations.
pub(super) fn dependent_dofs(
    ir: &TaskIr,
    frames: &Arc<Frames>,
    rel: &Relation,
) -> Result<Vec<DependentDof>, Diagnostic> {
    let mut pending = Vec::new();
    for f in &rel.constraints.functions {
        if f.at != coplan_sema::ir::At::Always {
            return Err(unsupported(
                f.span,
                format!(
                    "`{}` of `{}` is given at one instant by an expression: the planner takes equations that hold for every t",
                    f.dof, rel.name
                ),
            ));
        }
        let timed =
            geometry::check(ir, frames, &f.value).map_err(|(s, why)| unsupported(s, why))?;
        pending.push((
            Dof::ALL[f.dof.index()],
            f,
            reads(&f.value, frames.planned),
            timed,
        ));
    }
    let mut done: Vec<DependentDof> = Vec::new();
    while !pending.is_empty() {
        let ready = pending.iter().position(|(_, _, reads, _)| {
            reads.iter().all(|d| !pending.iter().any(|(p, ..)| p == d))
        });
        let Some(i) = ready else {
            let (dof, f, ..) = &pending[0];
            return Err(Diagnostic::error(
                codes::UNSUPPORTED.code,
                f.span,
                format!(
                    "the equations of `{}` cannot be solved for `{dof}`: each of them needs another of them first",
                    rel.name
                ),
            )
            .with_help(format!(
                "give `{dof}` by the other DOF and `t` alone, or by a constant"
            )));
        };
        let (dof, f, _, timed) = pending.remove(i);
        let name = format!("{dof} = {}", geometry::text(ir, &f.value));
        let (frames, e) = (frames.clone(), Arc::new(f.value.clone()));
        done.push(
            DependentDof::new(dof, name, move |q| geometry::real(&frames, &e, q))
                .with_time_dependence(timed),
        );
    }
    Ok(done)
}

/// The DOF of relation `planned` that `e` reads.
fn reads(e: &Expr, planned: RelationId) -> Vec<Dof> {
    let mut out = Vec::new();
    e.walk(&mut |x| {
        if let ExprKind::Dof { qualifier, dof, .. } = &x.kind {
            if qualifier.is_none() || *qualifier == Some(Qualifier::Relation(planned)) {
                out.push(Dof::ALL[dof.index()]);
            }
        }
    });
    out
}

/// The pose of A in B that the cell gives when the task does not: A's
/// resting pose, or for a frame rigidly on an effector the tool centre
/// point of the arm at its zero joints, at t = 0.
pub(super) fn cell_reference(
    ir: &TaskIr,
    cell: &Cell,
    frames: &Frames,
    rel: &Relation,
) -> Option<Pose> {
    let world_from_b = frames.world_from_b.at(0.0);
    let a = &ir.frames[rel.source];
    if let FrameRole::Object { cell_object } = &a.role {
        if let Some(p) = cell.object(cell_object).and_then(|o| o.world_from_object) {
            return Some(world_from_b.inverse() * p);
        }
    }
    ir.frames.iter().enumerate().find_map(|(i, f)| {
        let FrameRole::Effector { manipulator } = &f.role else {
            return None;
        };
        let Some(Place::Moving(a_from_e)) = &frames.places[i] else {
            return None;
        };
        let robot = cell.robot(manipulator)?;
        let zero: coplan_world::JointVector = Default::default();
        let world_from_tcp =
            robot.world_from_base * robot.robot.forward(&zero) * robot.flange_from_tcp;
        Some(world_from_b.inverse() * world_from_tcp * a_from_e.at(0.0).inverse())
    })
}

/// The start of a relation without START: the region at t = 0 reached from
/// `reference` (the cell's pose, else the centre of the sampling box).
pub(super) fn region_start(
    space: &StateSpace,
    spans: &[Span],
    reference: Option<&Pose>,
    rel: &Relation,
) -> Result<Config, Diagnostic> {
    let from = match reference {
        Some(p) => Config::from_isometry(p, 0.0),
        None => {
            if let Some(dof) = open_dof(space) {
                return Err(open_dof_diagnostic(rel, dof));
            }
            let centre = std::array::from_fn(|i| 0.5 * (space.bounds[i].0 + space.bounds[i].1));
            Config::new(centre, 0.0)
        }
    };
    let mut from = from;
    space.apply_fixed(&mut from);
    space
        .settle(&from)
        .ok_or_else(|| empty_region(space, spans, &from, rel, 0.0))
}

/// The goal of a relation without GOAL: the region at t = 1 reached from
/// the start.
pub(super) fn region_goal(
    space: &StateSpace,
    spans: &[Span],
    start: &Config,
    rel: &Relation,
) -> Result<GoalSpace, Diagnostic> {
    space
        .region_goal(start, 1.0)
        .ok_or_else(|| empty_region(space, spans, start, rel, 1.0))
}

/// A free DOF that no margin constraint bounds (moving it changes no margin).
fn open_dof(space: &StateSpace) -> Option<Dof> {
    let probe = Config::new(
        std::array::from_fn(|i| 0.5 * (space.bounds[i].0 + space.bounds[i].1)),
        0.0,
    );
    Dof::ALL.into_iter().find(|d| {
        let i = d.index();
        space.is_free(i)
            && space.margins.iter().all(|m| {
                let mut p = probe;
                p.pose[i] += 0.37;
                (m.margin(&space.complete(&p)) - m.margin(&space.complete(&probe))).abs() < 1e-12
            })
    })
}

/// `CP5022` for a DOF without START, reference pose or bound.
fn open_dof_diagnostic(rel: &Relation, dof: Dof) -> Diagnostic {
    Diagnostic::error(
        codes::OPEN_DOF.code,
        rel.span,
        format!(
            "`{dof}` of `{}` is left open: no START, no pose of the cell and no constraint gives it a value or a range to choose from",
            rel.name
        ),
    )
    .with_help(format!(
        "give `{}` a START, a value (`{dof} = …`) or a range (`{dof} IN […]`)",
        rel.name
    ))
}

/// `CP5020`/`CP5021` at the constraint the region search ends outside of
/// (`spans`: where each margin constraint of `space` is written).
fn empty_region(
    space: &StateSpace,
    spans: &[Span],
    from: &Config,
    rel: &Relation,
    t: f64,
) -> Diagnostic {
    let mut at = *from;
    at.t = t;
    let worst = space.margins.iter().enumerate().min_by(|a, b| {
        a.1.margin(&space.complete(&at))
            .total_cmp(&b.1.margin(&space.complete(&at)))
    });
    let code = if t == 0.0 {
        codes::REGION_EMPTY_AT_START
    } else {
        codes::REGION_EMPTY_AT_GOAL
    };
    let (span, name) = worst
        .and_then(|(i, m)| Some((*spans.get(i)?, m.name.clone())))
        .unwrap_or((rel.span, String::from("its constraints")));
    Diagnostic::error(
        code.code,
        span,
        format!(
            "no pose of `{}` satisfies the constraints together at t = {t}: the search for one ends outside `{name}`",
            rel.name
        ),
    )
    .with_help(format!(
        "widen `{name}` or the constraints it meets at t = {t}, so that some pose satisfies all of them"
    ))
}

fn unsupported(span: Span, why: String) -> Diagnostic {
    Diagnostic::error(codes::UNSUPPORTED.code, span, why)
}

#[cfg(test)]
#[path = "region_tests.rs"]
mod tests;
