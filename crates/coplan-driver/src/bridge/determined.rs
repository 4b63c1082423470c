//! A prescribed object motion: an object relation that gives the object's
//! pose for every t (interpolated, or all six DOF values or functions of t)
//! is followed, not searched (`crate::build` follows it). Its curve
//! `world_from_object(t)` and the planning problem that documents it (START
//! the curve at t = 0, GOAL the curve at t = 1, the relation's ranges).

use coplan_diagnostics::Diagnostic;
use coplan_plan::{Config, GoalSpace, Problem, StateSpace};
use coplan_sema::ir::{PlanningSpec, Relation, RelationId, TaskIr};
use coplan_world::{Cell, PoseCurve};

use super::{curves, ranges, unsupported};

/// Samples of the curve for the sampling box.
const BOX_SAMPLES: usize = 64;

/// The object part of the problem, with the curve of a prescribed motion
/// (followed) or without one (searched, `problem::object_problem`).
pub(super) fn problem_of(
    ir: &TaskIr,
    spec: &PlanningSpec,
    rel: &Relation,
    cell: &Cell,
) -> Result<(Option<PoseCurve>, Problem), Vec<Diagnostic>> {
    match object_trajectory(spec, rel, spec.object_relation) {
        Some(Ok(c)) => followed_problem(ir, spec, &c).map(|p| (Some(c), p)),
        Some(Err(d)) => Err(vec![d]),
        None => super::problem::object_problem(ir, spec, rel, spec.object_relation, cell)
            .map(|p| (None, p)),
    }
}

/// `world_from_object(t)` when the object relation prescribes the motion
/// (time-dependent and fully determined, not FIXED), else `None`.
#[allow(clippy::result_large_err)]
fn object_trajectory(
    spec: &PlanningSpec,
    rel: &Relation,
    rel_id: RelationId,
) -> Option<Result<PoseCurve, Diagnostic>> {
    let prescribed =
        rel.constraints.fixed.is_none() && rel.is_fully_determined() && rel.is_time_dependent();
    if !prescribed {
        return None;
    }
    Some(curves::relation_curve(rel, rel_id).map(|c| {
        if spec.object_relation_inverted {
            c.inverse()
        } else {
            c
        }
    }))
}

/// The problem of a followed motion: START and GOAL on the curve, the
/// relation's range constraints (the follower checks them per sample), a
/// sampling box around the curve with a margin of 0.2 m.
fn followed_problem(
    ir: &TaskIr,
    spec: &PlanningSpec,
    curve: &PoseCurve,
) -> Result<Problem, Vec<Diagnostic>> {
    let start = Config::from_isometry(&curve.at(0.0), 0.0);
    let goal = Config::from_isometry(&curve.at(1.0), 1.0);
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for i in 0..=BOX_SAMPLES {
        let p = curve.at(i as f64 / BOX_SAMPLES as f64).translation.vector;
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let mut space = StateSpace::new(super::problem::sampling_box(lo, hi));
    if let Some(r) = spec
        .range_constraints
        .first()
        .filter(|_| spec.object_relation_inverted)
    {
        return Err(vec![unsupported(
            r.span,
            "a range on a prescribed motion written `Welt -> Obj` bounds the world's pose in the object's coordinates: write the relation as `Obj -> Welt`",
        )]);
    }
    let mut errors = Vec::new();
    for r in &spec.range_constraints {
        match ranges::range_constraint(ir, r, spec.object_relation) {
            Ok(rc) => space = space.with_range(rc),
            Err(why) => errors.push(unsupported(r.span, why)),
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    Ok(Problem {
        space,
        start,
        goal: GoalSpace::configuration(&goal),
        states: Vec::new(),
    })
}
