//! Plannability (CP5001): the task against the planner's class of
//! LANGUAGE.md §3 (thesis 6.2).
//!
//! The requirements, in the order they are checked (every failing one is a
//! reason):
//! 1. exactly two effectors, both manipulators of the cell;
//! 2. one object frame `Obj` with a relation directly to the world;
//! 3. that relation has exactly one START (and optionally a GOAL, value,
//!    range and real-time constraints — nothing else: no FIXED,
//!    interpolation, function of t, force set-point or TRACK);
//! 4. each effector is tied to `Obj` by a chain of relations (not through the
//!    world) each fully determined for every t: FIXED, interpolated, or a
//!    value or function of t for all six DOF;
//! 5. without a GOAL, one relation of the effector chains depends on t;
//! 6. no global constraint (that is thesis 6.9's generalisation).
//!
//! Sensor constraints (force/torque, termination conditions) are ignored, as
//! the planner ignores them.

use std::collections::VecDeque;

use coplan_diagnostics::Span;

use crate::Checker;
use crate::codes::{self, diag};
use crate::ir::{
    EffectorChain, FrameId, FrameKind, FrameRole, Plannability, PlanningSpec, RelationId,
    Requirement,
};

impl Checker<'_> {
    pub(crate) fn classify_plannability(&mut self) {
        let verdict = self.plannability();
        if let Plannability::NotPlannable { reasons } = &verdict {
            if let Some(((first, span), rest)) = reasons.split_first() {
                let mut d = diag(
                    &codes::NOT_PLANNABLE,
                    *span,
                    format!(
                        "the task is outside the planner's class: {}",
                        first.describe()
                    ),
                );
                for (r, s) in rest {
                    d = d.with_label(*s, r.describe());
                }
                d = d.with_note("LANGUAGE.md §3; the task can still be checked and run as a program, but `coplanc build` cannot plan it");
                self.emit(d);
            }
        }
        self.ir.plannability = verdict;
    }

    fn plannability(&self) -> Plannability {
        let ir = &self.ir;
        let mut reasons: Vec<(Requirement, Span)> = Vec::new();
        let task_span = self
            .ast
            .graph
            .as_ref()
            .map_or(self.ast.span, |g| g.keyword_span);
        let effectors: Vec<FrameId> = (0..ir.frames.len())
            .filter(|&f| ir.frames[f].kind == FrameKind::Effector)
            .collect();
        if effectors.len() != 2 {
            let span = effectors.first().map_or(task_span, |&f| ir.frames[f].span);
            reasons.push((Requirement::TwoManipulators, span));
        }
        let world = ir.frames.iter().position(|f| f.role == FrameRole::World);
        // Candidate object-world relations.
        let mut candidates: Vec<(FrameId, RelationId)> = Vec::new();
        if let Some(w) = world {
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
        }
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
            reasons.push((Requirement::ObjectWorldRelation, span));
            self.chain_reasons(&effectors, None, &mut reasons);
            if let Some(g) = &self.ast.global_constraint {
                reasons.push((Requirement::NoGlobalConstraint, g.keyword_span));
            }
            return Plannability::NotPlannable { reasons };
        };
        let r = &ir.relations[rel];
        let c = &r.constraints;
        let start = c.start.as_ref().and_then(|p| p.target_from_source);
        if start.is_none() {
            reasons.push((Requirement::ObjectStart, self.relation_name_spans[rel]));
        }
        let shape_violation = c
            .fixed
            .as_ref()
            .map(|p| p.span)
            .or(c.interpolation.as_ref().map(|p| p.span))
            .or(c.functions.first().map(|f| f.span))
            .or(c.set_points.first().map(|s| s.span))
            .or(c.track.first().map(|t| t.span))
            .or(c.other.first().map(|o| o.span));
        if let Some(span) = shape_violation {
            reasons.push((Requirement::ObjectRelationShape, span));
        }
        let chains = self.chain_reasons(&effectors, Some((object, rel)), &mut reasons);
        let has_goal = c.goal.is_some();
        if !has_goal
            && !chains
                .iter()
                .flat_map(|ch| ch.relations.iter())
                .any(|(r, _)| ir.relations[*r].is_time_dependent())
        {
            reasons.push((
                Requirement::GoalOrTimeDependence,
                self.relation_name_spans[rel],
            ));
        }
        if let Some(g) = &self.ast.global_constraint {
            reasons.push((Requirement::NoGlobalConstraint, g.keyword_span));
        }
        if !reasons.is_empty() {
            return Plannability::NotPlannable { reasons };
        }
        let inverted = ir.relations[rel].source != object;
        let world_from =
            |p: Option<nalgebra::Isometry3<f64>>| p.map(|t| if inverted { t.inverse() } else { t });
        Plannability::Plannable(Box::new(PlanningSpec {
            object,
            object_relation: rel,
            world_from_object_start: world_from(start).unwrap_or_default(),
            world_from_object_goal: world_from(c.goal.as_ref().and_then(|p| p.target_from_source)),
            value_constraints: c.values.clone(),
            range_constraints: c.ranges.clone(),
            object_relation_inverted: inverted,
            effector_chains: chains,
        }))
    }

    /// Finds for each effector a chain of fully determined relations to the
    /// object; pushes a reason for each effector without one.
    fn chain_reasons(
        &self,
        effectors: &[FrameId],
        object: Option<(FrameId, RelationId)>,
        reasons: &mut Vec<(Requirement, Span)>,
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
                        if i == object_rel || (determined_only && !r.is_fully_determined()) {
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
                    let span = find(false)
                        .and_then(|p| {
                            p.into_iter()
                                .find(|(r, _)| !ir.relations[*r].is_fully_determined())
                        })
                        .map_or(ir.frames[e].span, |(r, _)| self.relation_name_spans[r]);
                    reasons.push((Requirement::DeterminedEffectorChain, span));
                }
            }
        }
        chains
    }
}
