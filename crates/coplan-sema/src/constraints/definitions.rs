//! One transform, two definitions (CP3019, CP3020, CP3021).
//!
//! At t = 0 and t = 1 every edge of the graph whose transform the task fixes
//! there (FIXED, START, GOAL, a support pose, six value constraints, a named
//! frame of the cell; never an arm) joins a spanning forest, FIXED edges
//! first. An edge that closes a cycle in that forest defines a transform that
//! the forest already gives through another path — parallel relations are the
//! shortest such cycles — and the two must agree within the tolerance of
//! CP3010 (0.01 mm, 0.001°). Cycles of FIXED edges alone are left to CP3010;
//! a cycle of transforms that hold for every t is reported at t = 0 only.
//! The same forest places frames in the world for the global constraint, and
//! gives a relation without a pose of its own at that t the transform of the
//! path between its frames, against which its constraints are checked
//! (CP3021, translations only).
//!
//! Within one relation, the last support pose of an interpolation and GOAL
//! both give the transform at t = 1 (CP3020; the first pose and START are
//! CP3009).

use coplan_diagnostics::Span;
use nalgebra::Isometry3;

use super::flatten_and;
use super::poses::{
    FramePlace, Instant, KnownPose, PoseRole, code_of, pose_at, pose_violation, violation,
};
use crate::Checker;
use crate::codes::{self, diag};
use crate::graph::{CLOSE_TOL_M, CLOSE_TOL_RAD, tree_path};
use crate::ir::{Condition, EdgeKind, ExprKind, FrameId, FrameRole, RelationConstraints};

/// An edge of the graph with the transform the task fixes for it at one t.
struct EdgeAt {
    source: FrameId,
    target: FrameId,
    target_from_source: Isometry3<f64>,
    /// FIXED or a named frame: cycles of these alone are CP3010's.
    fixed: bool,
    /// Holds for every t.
    constant: bool,
    /// Where the transform is given.
    span: Span,
    /// `the START of `Transport``.
    what: String,
}

/// The spanning forest of the edges known at one t.
struct Forest {
    /// `tree[f]`: (index into the edges, neighbour) of frame `f`.
    tree: Vec<Vec<(usize, FrameId)>>,
    /// The edges that close a cycle, in order.
    chords: Vec<usize>,
}

impl Forest {
    fn grow(n: usize, edges: &[EdgeAt]) -> Forest {
        let mut parent: Vec<usize> = (0..n).collect();
        fn root(p: &mut [usize], mut x: usize) -> usize {
            while p[x] != x {
                p[x] = p[p[x]];
                x = p[x];
            }
            x
        }
        let mut tree = vec![Vec::new(); n];
        let mut chords = Vec::new();
        for (k, e) in edges.iter().enumerate() {
            let (a, b) = (root(&mut parent, e.source), root(&mut parent, e.target));
            if a == b {
                chords.push(k);
            } else {
                parent[a] = b;
                tree[e.source].push((k, e.target));
                tree[e.target].push((k, e.source));
            }
        }
        Forest { tree, chords }
    }
}

/// True when a comparison or range reads a translational DOF of its own relation.
fn reads_own_translation(c: &Condition) -> bool {
    let mut found = false;
    let mut visit = |e: &crate::ir::Expr| {
        e.walk(&mut |x| {
            if let ExprKind::Dof {
                qualifier: None,
                dof,
                ..
            } = x.kind
            {
                found |= dof.is_translation();
            }
        })
    };
    for e in c.compared_exprs() {
        visit(e);
    }
    found
}

/// `u_from_v` across edge `e` from frame `u` to its other end `v`.
fn step(e: &EdgeAt, u: FrameId) -> Isometry3<f64> {
    if e.target == u {
        e.target_from_source
    } else {
        e.target_from_source.inverse()
    }
}

impl Checker<'_> {
    /// The edges whose transform the task fixes at `t`, FIXED ones first.
    fn edges_at(&self, t: f64) -> Vec<EdgeAt> {
        let mut out = Vec::new();
        for e in &self.ir.graph.edges {
            let known = match &e.kind {
                EdgeKind::Relation(r) => {
                    let rel = &self.ir.relations[*r];
                    pose_at(&rel.constraints, t).map(|p| EdgeAt {
                        source: e.source,
                        target: e.target,
                        target_from_source: coplan_values::pose_from_dofs(&p.dofs),
                        fixed: p.role == PoseRole::Fixed,
                        constant: p.constant,
                        span: p.span,
                        what: format!("the {} of `{}`", p.role.describe(), rel.name),
                    })
                }
                EdgeKind::NamedFrame {
                    transform: Some(tf),
                    ..
                } => Some(EdgeAt {
                    source: e.source,
                    target: e.target,
                    target_from_source: *tf,
                    fixed: true,
                    constant: true,
                    span: self.ir.frames[e.source].span,
                    what: format!("the cell's placement of `{}`", self.edge_label(e)),
                }),
                _ => None,
            };
            out.extend(known);
        }
        out.sort_by_key(|e| !e.fixed);
        out
    }

    /// CP3019: at t = 0 and t = 1, every transform defined twice must agree;
    /// CP3021: a relation placed by a chain meets its constraints.
    pub(crate) fn check_two_definitions(&mut self) {
        let mut reported = Vec::new();
        for t in [0.0, 1.0] {
            let edges = self.edges_at(t);
            let forest = Forest::grow(self.ir.frames.len(), &edges);
            self.check_relations_placed_by_chains(t, &edges, &forest, &mut reported);
            for &k in &forest.chords {
                let chord = &edges[k];
                if chord.fixed {
                    continue;
                }
                let Some(path) = tree_path(&forest.tree, chord.target, chord.source) else {
                    continue;
                };
                if t == 1.0 && chord.constant && path.iter().all(|(e, _)| edges[*e].constant) {
                    continue;
                }
                let mut target_from_v = Isometry3::identity();
                let mut u = chord.target;
                for &(e, v) in &path {
                    target_from_v *= step(&edges[e], u);
                    u = v;
                }
                let residual = chord.target_from_source.inverse() * target_from_v;
                let (dt, dr) = (
                    residual.translation.vector.norm(),
                    residual.rotation.angle(),
                );
                if dt > CLOSE_TOL_M || dr > CLOSE_TOL_RAD {
                    let others: Vec<&EdgeAt> = path.iter().map(|(e, _)| &edges[*e]).collect();
                    let d = self.defined_twice(t, chord, &others, dt, dr);
                    self.emit(d);
                }
            }
        }
    }

    /// CP3021 at `t`: each relation without a pose of its own there, placed
    /// by the path of the forest between its frames. `reported` keeps the
    /// (relation, conjunct) pairs already reported, so a constant chain is
    /// reported at t = 0 only.
    fn check_relations_placed_by_chains(
        &mut self,
        t: f64,
        edges: &[EdgeAt],
        forest: &Forest,
        reported: &mut Vec<(usize, Span)>,
    ) {
        for r in 0..self.ir.relations.len() {
            let rel = &self.ir.relations[r];
            let Some(cond) = &rel.constraints.condition else {
                continue;
            };
            let mut conjuncts = Vec::new();
            flatten_and(cond, &mut conjuncts);
            conjuncts.retain(|c| reads_own_translation(c));
            if conjuncts.is_empty() || pose_at(&rel.constraints, t).is_some() {
                continue;
            }
            let Some(path) = tree_path(&forest.tree, rel.target, rel.source) else {
                continue;
            };
            let mut target_from_v = Isometry3::identity();
            let mut u = rel.target;
            for &(e, v) in &path {
                target_from_v *= step(&edges[e], u);
                u = v;
            }
            let chain: Vec<&EdgeAt> = path.iter().map(|(e, _)| &edges[*e]).collect();
            let pose = KnownPose {
                role: PoseRole::Chain,
                dofs: coplan_values::dofs_from_pose(&target_from_v),
                span: chain.last().map_or(rel.span, |e| e.span),
                constant: false,
                rotations: false,
            };
            let mut found = Vec::new();
            for c in conjuncts {
                if reported.contains(&(r, c.span)) {
                    continue;
                }
                let at = Instant {
                    t,
                    own: Some((&rel.name, &pose)),
                    relations: &[],
                    frames: &[],
                };
                if let Some(v) = violation(c, &at) {
                    let list: Vec<&str> = chain.iter().map(|e| e.what.as_str()).collect();
                    let verb = if list.len() == 1 { "fixes" } else { "fix" };
                    let what = format!(
                        "the transform of `{}` that {} {verb}",
                        rel.name,
                        list.join(" and ")
                    );
                    let mut d =
                        pose_violation((&what, false), code_of(PoseRole::Chain), c.span, t, &v);
                    for e in &chain[..chain.len().saturating_sub(1)] {
                        d = d.with_label(e.span, format!("part of the chain: {}", e.what));
                    }
                    found.push((r, c.span, d));
                }
            }
            for (r, span, d) in found {
                reported.push((r, span));
                self.emit(d);
            }
        }
    }

    fn defined_twice(
        &self,
        t: f64,
        chord: &EdgeAt,
        others: &[&EdgeAt],
        dt: f64,
        dr: f64,
    ) -> coplan_diagnostics::Diagnostic {
        let (s, g) = (
            &self.ir.frames[chord.source].name,
            &self.ir.frames[chord.target].name,
        );
        let other = match others {
            [one] => one.what.clone(),
            _ => {
                let list: Vec<&str> = others.iter().map(|o| o.what.as_str()).collect();
                format!("the chain of {}", list.join(", "))
            }
        };
        let mut d = diag(
            &codes::TRANSFORM_DEFINED_TWICE,
            chord.span,
            format!(
                "at t = {} {} and {other} place `{s}` in `{g}` differently: {:.3} mm, {:.4}° apart",
                super::trim(t),
                chord.what,
                dt * 1000.0,
                dr.to_degrees()
            ),
        )
        .with_label(chord.span, format!("this definition: {}", chord.what));
        for o in others {
            d = d.with_label(o.span, format!("the other definition: {}", o.what));
        }
        d.with_help("make the two definitions agree, or drop one of them")
            .with_note("both fix the same transform at this t; around a cycle the transforms must compose to the identity (tolerance 0.01 mm, 0.001°)")
    }

    /// Each frame's position in the world at `t`, through the forest of known transforms.
    pub(super) fn world_places(&self, t: f64) -> Vec<Option<FramePlace>> {
        let n = self.ir.frames.len();
        let mut out: Vec<Option<(Isometry3<f64>, Vec<Span>)>> = vec![None; n];
        let Some(world) = self
            .ir
            .frames
            .iter()
            .position(|f| f.role == FrameRole::World)
        else {
            return vec![None; n];
        };
        let edges = self.edges_at(t);
        let forest = Forest::grow(n, &edges);
        out[world] = Some((Isometry3::identity(), Vec::new()));
        let mut queue = std::collections::VecDeque::from([world]);
        while let Some(u) = queue.pop_front() {
            let Some((world_from_u, via)) = out[u].clone() else {
                continue;
            };
            for &(k, v) in &forest.tree[u] {
                if out[v].is_none() {
                    let mut via = via.clone();
                    via.push(edges[k].span);
                    out[v] = Some((world_from_u * step(&edges[k], u), via));
                    queue.push_back(v);
                }
            }
        }
        out.into_iter()
            .map(|p| {
                p.map(|(pose, via)| FramePlace {
                    position: pose.translation.vector.into(),
                    via,
                })
            })
            .collect()
    }

    /// CP3020: the interpolation ends at the relation's GOAL.
    pub(super) fn check_interpolation_goal(&mut self, name: &str, rc: &RelationConstraints) {
        let (Some(g), Some(i)) = (&rc.goal, &rc.interpolation) else {
            return;
        };
        let (Some(goal), Some(last)) = (
            g.target_from_source,
            i.poses.last().and_then(|p| p.target_from_source),
        ) else {
            return;
        };
        let d = goal.inverse() * last;
        let (dt, dr) = (d.translation.vector.norm(), d.rotation.angle());
        if dt > CLOSE_TOL_M || dr > CLOSE_TOL_RAD {
            let lspan = i.poses.last().map_or(i.span, |p| p.span);
            self.emit(
                diag(
                    &codes::INTERPOLATION_GOAL_MISMATCH,
                    lspan,
                    format!(
                        "the interpolation of `{name}` ends {:.3} mm, {:.4}° away from its GOAL",
                        dt * 1000.0,
                        dr.to_degrees()
                    ),
                )
                .with_label(lspan, "reached at t = 1")
                .with_label(g.span, "GOAL, also at t = 1, is here")
                .with_help("end the interpolation at the GOAL pose, or drop GOAL"),
            );
        }
    }
}
