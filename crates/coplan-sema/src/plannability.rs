//! Plannability (CP5001): the task against the planner's class of
//! LANGUAGE.md §3 (thesis 6.2).
//!
//! The requirements, in the order they are checked (every failing one is a
//! reason):
//! 1. one or two effectors, manipulators of the cell (a manipulator of the
//!    cell that the task does not name holds its rest joints);
//! 2. one object frame `Obj` with a relation directly to the world, and no
//!    other object that moves against the world (a START, GOAL or
//!    prescribed motion on its own world relation) which the planner would
//!    leave where it is;
//! 3. that relation has exactly one START (and optionally a GOAL, value,
//!    range and real-time constraints, and dependent DOF: `DOF = expression`
//!    of its own DOF and t — nothing else: no FIXED, interpolation, other
//!    expression, force set-point or TRACK); or it prescribes the object's
//!    motion (interpolated, or all six DOF values or functions of t), which
//!    the driver follows from its pose at t = 0;
//! 4. each effector is tied to `Obj` by a chain of relations (not through the
//!    world) each determined for every t: FIXED, interpolated, a value or
//!    function of t for all six DOF, or a sensor-guided nominal (a START,
//!    the DOF it leaves to force set-points or `TRACK` held there,
//!    [`Relation::held_from_start`]);
//! 5. without a GOAL, one relation of the effector chains depends on t, or
//!    a range or dependent DOF of the object relation does (a goal region);
//! 6. no global constraint (that is thesis 6.9's generalisation).
//!
//! Sensor constraints (force/torque, termination conditions) are ignored, as
//! the planner ignores them.
//!
//! Each reason points at the constraint that breaks the class (the relation's
//! description, not its edge in the GRAPH, where there is one) and says which
//! DOF or constraint it is. This is the structural first stage, without the
//! cell; the driver then builds the planning problem with the planner's own
//! code, which refuses what this stage cannot see (a range the planner does
//! not take, START or GOAL out of reach).

use std::collections::VecDeque;

use coplan_diagnostics::Span;

use crate::Checker;
use crate::codes::{self, diag};
use crate::ir::{
    Dof, EffectorChain, FrameId, FrameKind, FrameRole, Plannability, PlanningSpec, Relation,
    RelationConstraints, RelationId, Requirement,
};

/// A failing requirement, where, and what exactly breaks it.
type Reason = (Requirement, Span, String);

impl Checker<'_> {
    pub(crate) fn classify_plannability(&mut self) {
        let (verdict, reasons) = self.plannability();
        if let Some(((_, span, first), rest)) = reasons.split_first() {
            let mut d = diag(
                &codes::NOT_PLANNABLE,
                *span,
                format!("the task is outside the planner's class: {first}"),
            );
            for (_, s, detail) in rest {
                d = d.with_label(*s, detail.clone());
            }
            d = d.with_note("LANGUAGE.md §3; the task can still be checked and run as a program, but `coplanc build` cannot plan it");
            self.emit(d);
        }
        self.ir.plannability = verdict;
    }

    /// Where the constraints of relation `r` are written: its description
    /// in RELATIONS, or its edge when it has none.
    fn described_at(&self, r: RelationId) -> Span {
        let rel = &self.ir.relations[r];
        if rel.described {
            rel.span
        } else {
            self.relation_name_spans[r]
        }
    }

    fn plannability(&self) -> (Plannability, Vec<Reason>) {
        let ir = &self.ir;
        let mut reasons: Vec<Reason> = Vec::new();
        let task_span = self
            .ast
            .graph
            .as_ref()
            .map_or(self.ast.span, |g| g.keyword_span);
        let effectors = self.effectors(task_span, &mut reasons);
        let candidates = self.object_world_relations();
        let Some(&(object, rel)) = candidates
            .iter()
            .find(|(_, r)| ir.relations[*r].constraints.start.is_some())
            .or(candidates.first())
        else {
            let span = ir
                .frames
                .iter()
                .find(|f| f.kind == FrameKind::Object)
                .map_or(task_span, |f| f.span);
            reasons.push(described(Requirement::ObjectWorldRelation, span));
            self.chain_reasons(&effectors, None, &mut reasons);
            if let Some(g) = &self.ast.global_constraint {
                reasons.push(described(Requirement::NoGlobalConstraint, g.keyword_span));
            }
            return not_plannable(reasons);
        };
        let r = &ir.relations[rel];
        let c = &r.constraints;
        // A prescribed motion of the object is followed, not searched: its
        // START is the motion at t = 0.
        let followed = followed_motion(r);
        let start = c.start.as_ref().and_then(|p| p.target_from_source);
        if start.is_none() && !followed {
            let detail = match &c.start {
                Some(_) => format!("the START of `{}` is not a constant pose", r.name),
                None => format!(
                    "`{}` has no START: the planner starts the object there",
                    r.name
                ),
            };
            let span = c.start.as_ref().map_or(self.described_at(rel), |p| p.span);
            reasons.push((Requirement::ObjectStart, span, detail));
        }
        let start = start.or_else(|| {
            c.interpolation
                .as_ref()
                .filter(|_| followed)
                .and_then(|i| i.poses.first())
                .and_then(|p| p.target_from_source)
        });
        if let Some((span, what)) = shape_violation(c, followed) {
            reasons.push((
                Requirement::ObjectRelationShape,
                span,
                format!(
                    "{what} on `{}`: {}",
                    r.name,
                    Requirement::ObjectRelationShape.describe()
                ),
            ));
        }
        for (other, other_rel) in candidates.iter().filter(|(_, i)| *i != rel) {
            if let Some((span, what)) = self.moves_against_world(*other_rel) {
                reasons.push((
                    Requirement::ObjectWorldRelation,
                    span,
                    format!(
                        "`{}` moves too ({what} in `{}`), but the planner moves only `{}` and would leave `{}` where it is",
                        ir.frames[*other].name,
                        ir.relations[*other_rel].name,
                        ir.frames[object].name,
                        ir.frames[*other].name
                    ),
                ));
            }
        }
        let chains = self.chain_reasons(&effectors, Some((object, rel)), &mut reasons);
        let has_goal = c.goal.is_some();
        // A bound in `t` on the object relation makes a goal region at t = 1 (thesis 6.9).
        let timed_region = c.ranges.iter().any(|r| {
            r.quantity.depends_on_t()
                || [&r.lower, &r.upper]
                    .into_iter()
                    .flatten()
                    .any(|b| b.value.depends_on_t())
        }) || c.functions.iter().any(|f| f.depends_on_t);
        if !has_goal
            && !followed
            && !timed_region
            && !chains
                .iter()
                .flat_map(|ch| ch.relations.iter())
                .any(|(r, _)| ir.relations[*r].is_time_dependent())
        {
            reasons.push((
                Requirement::GoalOrTimeDependence,
                self.described_at(rel),
                format!(
                    "`{}` has no GOAL and no effector relation depends on t: the planner would have no goal",
                    r.name
                ),
            ));
        }
        if let Some(g) = &self.ast.global_constraint {
            reasons.push(described(Requirement::NoGlobalConstraint, g.keyword_span));
        }
        if !reasons.is_empty() {
            return not_plannable(reasons);
        }
        let inverted = ir.relations[rel].source != object;
        let world_from =
            |p: Option<nalgebra::Isometry3<f64>>| p.map(|t| if inverted { t.inverse() } else { t });
        let spec = Plannability::Plannable(Box::new(PlanningSpec {
            object,
            object_relation: rel,
            world_from_object_start: world_from(start).unwrap_or_default(),
            world_from_object_goal: world_from(c.goal.as_ref().and_then(|p| p.target_from_source)),
            value_constraints: c.values.clone(),
            range_constraints: c.ranges.clone(),
            object_relation_inverted: inverted,
            effector_chains: chains,
        }));
        (spec, reasons)
    }

    /// The task's effectors; a reason when there are none or more than two.
    fn effectors(&self, task_span: Span, reasons: &mut Vec<Reason>) -> Vec<FrameId> {
        let ir = &self.ir;
        let effectors: Vec<FrameId> = (0..ir.frames.len())
            .filter(|&f| ir.frames[f].kind == FrameKind::Effector)
            .collect();
        if effectors.is_empty() || effectors.len() > 2 {
            let span = effectors.first().map_or(task_span, |&f| ir.frames[f].span);
            reasons.push((
                Requirement::EffectorCount,
                span,
                format!(
                    "the task has {} effector(s); {}",
                    effectors.len(),
                    Requirement::EffectorCount.describe()
                ),
            ));
        }
        effectors
    }

    /// The relations of an object directly to the world, with the object.
    fn object_world_relations(&self) -> Vec<(FrameId, RelationId)> {
        let ir = &self.ir;
        let Some(w) = ir.frames.iter().position(|f| f.role == FrameRole::World) else {
            return Vec::new();
        };
        let mut candidates = Vec::new();
        for (i, r) in ir.relations.iter().enumerate() {
            let other = if r.target == w {
                r.source
            } else if r.source == w {
                r.target
            } else {
                continue;
            };
            if ir.frames[other].kind == FrameKind::Object {
                candidates.push((other, i));
            }
        }
        candidates
    }

    /// The first constraint by which relation `r` (of another object to the
    /// world) moves that object: its START, GOAL, interpolation or function
    /// of t, with what it is.
    fn moves_against_world(&self, r: RelationId) -> Option<(Span, String)> {
        let c = &self.ir.relations[r].constraints;
        if let Some(p) = &c.start {
            return Some((p.span, "a START".into()));
        }
        if let Some(p) = &c.goal {
            return Some((p.span, "a GOAL".into()));
        }
        if let Some(i) = &c.interpolation {
            return Some((i.span, "a prescribed motion".into()));
        }
        c.functions
            .iter()
            .find(|f| f.depends_on_t)
            .map(|f| (f.span, format!("`{}` a function of t", f.dof)))
    }

    /// Finds for each effector a chain of fully determined relations to the
    /// object; pushes a reason for each effector without one.
    fn chain_reasons(
        &self,
        effectors: &[FrameId],
        object: Option<(FrameId, RelationId)>,
        reasons: &mut Vec<Reason>,
    ) -> Vec<EffectorChain> {
        let ir = &self.ir;
        let Some((object, object_rel)) = object else {
            return Vec::new();
        };
        let world = ir.frames.iter().position(|f| f.role == FrameRole::World);
        let mut chains = Vec::new();
        for &e in effectors {
            // BFS over relations, not through the world, not the object relation.
            let find = |determined_only: bool| -> Option<Vec<(RelationId, bool)>> {
                let n = ir.frames.len();
                let mut prev: Vec<Option<(RelationId, bool, FrameId)>> = vec![None; n];
                let mut seen = vec![false; n];
                seen[e] = true;
                let mut q = VecDeque::from([e]);
                while let Some(u) = q.pop_front() {
                    if u == object {
                        break;
                    }
                    for (i, r) in ir.relations.iter().enumerate() {
                        if i == object_rel || (determined_only && !r.is_determined()) {
                            continue;
                        }
                        let (v, against) = if r.source == u {
                            (r.target, false)
                        } else if r.target == u {
                            (r.source, true)
                        } else {
                            continue;
                        };
                        if Some(v) == world || seen[v] {
                            continue;
                        }
                        // Do not pass through the other effector.
                        if v != object && ir.frames[v].kind == FrameKind::Effector {
                            continue;
                        }
                        seen[v] = true;
                        prev[v] = Some((i, against, u));
                        q.push_back(v);
                    }
                }
                if !seen[object] {
                    return None;
                }
                let mut path = Vec::new();
                let mut v = object;
                while v != e {
                    let (r, against, u) = prev[v]?;
                    path.push((r, against));
                    v = u;
                }
                path.reverse();
                Some(path)
            };
            match find(true) {
                Some(relations) => chains.push(EffectorChain {
                    effector: e,
                    manipulator: match &ir.frames[e].role {
                        FrameRole::Effector { manipulator } => manipulator.clone(),
                        _ => ir.frames[e].name.clone(),
                    },
                    relations,
                }),
                None => {
                    // Point at the first undetermined relation of any chain.
                    let undetermined = find(false).and_then(|p| {
                        p.into_iter()
                            .find(|(r, _)| !ir.relations[*r].is_determined())
                    });
                    reasons.push(match undetermined {
                        Some((r, _)) => (
                            Requirement::DeterminedEffectorChain,
                            self.described_at(r),
                            undetermined_dofs(&ir.relations[r], &ir.frames[e].name),
                        ),
                        None => (
                            Requirement::DeterminedEffectorChain,
                            ir.frames[e].span,
                            format!(
                                "`{}` is tied to `{}` by no chain of relations (the world does not count): {}",
                                ir.frames[e].name,
                                ir.frames[object].name,
                                Requirement::DeterminedEffectorChain.describe()
                            ),
                        ),
                    });
                }
            }
        }
        chains
    }
}

/// A reason with the requirement's own sentence as its detail.
fn described(requirement: Requirement, span: Span) -> Reason {
    (requirement, span, requirement.describe().to_string())
}

fn not_plannable(reasons: Vec<Reason>) -> (Plannability, Vec<Reason>) {
    let verdict = Plannability::NotPlannable {
        reasons: reasons.iter().map(|(r, s, _)| (*r, *s)).collect(),
    };
    (verdict, reasons)
}

/// Whether the object relation prescribes the object's motion for every t
/// (interpolated, or all six DOF values or functions of t with one of them
/// depending on t): the driver follows it instead of searching.
fn followed_motion(r: &Relation) -> bool {
    r.constraints.fixed.is_none() && r.is_fully_determined() && r.is_time_dependent()
}

/// The first constraint of the object relation outside its class, and what
/// it is ("FIXED", "`TX` a function of t", …); an interpolation and functions
/// of t belong to a `followed` motion.
fn shape_violation(c: &RelationConstraints, followed: bool) -> Option<(Span, String)> {
    if let Some(p) = &c.fixed {
        return Some((p.span, "FIXED".into()));
    }
    if let Some(i) = c.interpolation.as_ref().filter(|_| !followed) {
        return Some((i.span, "an interpolation".into()));
    }
    if let Some(f) = c
        .functions
        .iter()
        .find(|f| !is_dependent_dof(f))
        .filter(|_| !followed)
    {
        let what = if f.depends_on_t {
            "a function of t"
        } else {
            "an expression that is not a constant"
        };
        return Some((f.span, format!("`{}` {what}", f.dof)));
    }
    if let Some(s) = c.set_points.first() {
        return Some((s.span, format!("a set-point on `{}`", s.dof)));
    }
    if let Some(t) = c.track.first() {
        return Some((t.span, format!("`TRACK({})`", t.dof)));
    }
    c.other
        .first()
        .map(|o| (o.span, "a condition with OR or NOT".into()))
}

/// `DOF = expression` for every t over the relation's own DOF, `t` and
/// constants: a dependent DOF the planner computes from the others (thesis
/// 6.9).
fn is_dependent_dof(f: &crate::ir::DofFunction) -> bool {
    use crate::ir::{At, ExprKind};
    let mut ok = f.at == At::Always;
    f.value.walk(&mut |x| {
        ok &= matches!(
            x.kind,
            ExprKind::Number { .. }
                | ExprKind::Time
                | ExprKind::Neg(_)
                | ExprKind::Binary { .. }
                | ExprKind::Function { .. }
                | ExprKind::Dof {
                    qualifier: None,
                    at: At::Always,
                    ..
                }
        )
    });
    ok
}

/// "`RZ`, `TZ` of `Greifpunkt_1` are not determined for every t …".
fn undetermined_dofs(r: &Relation, effector: &str) -> String {
    let determined = r.constraints.determined_dofs();
    let open: Vec<String> = Dof::ALL
        .iter()
        .filter(|d| !determined[d.index()])
        .map(|d| format!("`{d}`"))
        .collect();
    let verb = if open.len() == 1 { "is" } else { "are" };
    let what = if open.len() == Dof::ALL.len() {
        format!("`{}` determines none of its DOF for every t", r.name)
    } else {
        format!(
            "{} of `{}` {verb} not determined for every t",
            open.join(", "),
            r.name
        )
    };
    format!(
        "{what}, so `{effector}`'s grasp is not known: {}",
        Requirement::DeterminedEffectorChain.describe()
    )
}
