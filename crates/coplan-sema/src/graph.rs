//! The graph (CP11xx): implicit edges of the cell, connectivity to the
//! world, the closed chains (a cycle basis), and the closure of cycles of
//! fixed transforms (CP3010).
//!
//! **Decision (implicit edges).** Besides the task's relations the graph has
//! the edges that the cell contributes:
//! - the *arm* of every effector, `effector -> Welt`: the manipulator's base is
//!   fixed in the world (LANGUAGE.md §3), so two arms holding one object that
//!   is itself related to the world close chains through `Welt` (thesis 4.2,
//!   Abb. 17);
//! - for a named frame of a cell object: `frame -> object` with the cell's
//!   fixed transform when the object is a frame of the task, otherwise
//!   `frame -> Welt` (an object the task does not mention rests where the
//!   cell puts it).
//!
//! The closed chains reported are a fundamental cycle basis: a spanning
//! forest built from the task's relations first, then the implicit edges;
//! each edge outside the forest closes one chain. For Glasplattentransport
//! this gives exactly the two chains `Welt – Glasplatte – Puma_i – (arm) – Welt`.

use std::collections::VecDeque;

use nalgebra::Isometry3;

use crate::Checker;
use crate::codes::{self, diag};
use crate::ir::{Cycle, EdgeKind, FrameId, FrameRole, GraphEdge};

/// Translation tolerance for closing fixed chains (0.01 mm).
pub const CLOSE_TOL_M: f64 = 1e-5;
/// Rotation tolerance for closing fixed chains (0.001°).
pub const CLOSE_TOL_RAD: f64 = 0.001 * std::f64::consts::PI / 180.0;

impl Checker<'_> {
    pub(crate) fn build_graph(&mut self) {
        let mut edges = Vec::new();
        for (i, r) in self.ir.relations.iter().enumerate() {
            edges.push(GraphEdge {
                source: r.source,
                target: r.target,
                kind: EdgeKind::Relation(i),
            });
        }
        let needs_world = self.ir.frames.iter().any(|f| {
            matches!(f.role, FrameRole::Effector { .. })
                || matches!(
                    f.role,
                    FrameRole::NamedFrame {
                        object: Some(_),
                        ..
                    }
                )
        });
        if needs_world {
            let span = self
                .ast
                .environment
                .as_ref()
                .map_or(self.ast.span, |e| e.span);
            let world = self.world_frame(span, "Welt");
            for id in 0..self.ir.frames.len() {
                match &self.ir.frames[id].role {
                    FrameRole::Effector { manipulator } => edges.push(GraphEdge {
                        source: id,
                        target: world,
                        kind: EdgeKind::Arm {
                            manipulator: manipulator.clone(),
                        },
                    }),
                    FrameRole::NamedFrame {
                        object: Some(object),
                        object_from_frame,
                        world_from_frame,
                    } => {
                        let (target, transform) = match self.frame_names.get(object) {
                            Some(&o) => (o, *object_from_frame),
                            None => (world, *world_from_frame),
                        };
                        edges.push(GraphEdge {
                            source: id,
                            target,
                            kind: EdgeKind::NamedFrame {
                                object: Some(object.clone()),
                                transform,
                            },
                        });
                    }
                    _ => {}
                }
            }
        }
        self.ir.graph.edges = edges;
        self.check_connected();
        self.find_cycles();
    }

    fn adjacency(&self) -> Vec<Vec<(usize, FrameId)>> {
        let mut adj = vec![Vec::new(); self.ir.frames.len()];
        for (i, e) in self.ir.graph.edges.iter().enumerate() {
            adj[e.source].push((i, e.target));
            adj[e.target].push((i, e.source));
        }
        adj
    }

    fn check_connected(&mut self) {
        let adj = self.adjacency();
        let n = self.ir.frames.len();
        let mut seen = vec![false; n];
        let mut queue = VecDeque::new();
        for (id, f) in self.ir.frames.iter().enumerate() {
            let anchored = !matches!(f.role, FrameRole::Auxiliary);
            if anchored {
                seen[id] = true;
                queue.push_back(id);
            }
        }
        while let Some(u) = queue.pop_front() {
            for &(_, v) in &adj[u] {
                if !seen[v] {
                    seen[v] = true;
                    queue.push_back(v);
                }
            }
        }
        for id in 0..n {
            if !seen[id] && !adj[id].is_empty() {
                let f = &self.ir.frames[id];
                let d = diag(
                    &codes::FRAME_NOT_CONNECTED,
                    f.span,
                    format!("frame `{}` is not connected to the world", f.name),
                )
                .with_help("relate it (or a frame it is related to) to the world, an effector or an object");
                self.emit(d);
            }
        }
    }

    fn find_cycles(&mut self) {
        let n = self.ir.frames.len();
        let edges = self.ir.graph.edges.clone();
        let mut parent: Vec<usize> = (0..n).collect();
        fn find(p: &mut [usize], x: usize) -> usize {
            let mut x = x;
            while p[x] != x {
                p[x] = p[p[x]];
                x = p[x];
            }
            x
        }
        let mut tree: Vec<Vec<(usize, FrameId)>> = vec![Vec::new(); n];
        let mut chords = Vec::new();
        for (i, e) in edges.iter().enumerate() {
            let (a, b) = (find(&mut parent, e.source), find(&mut parent, e.target));
            if a == b {
                chords.push(i);
            } else {
                parent[a] = b;
                tree[e.source].push((i, e.target));
                tree[e.target].push((i, e.source));
            }
        }
        let world = self
            .ir
            .frames
            .iter()
            .position(|f| f.role == FrameRole::World);
        let mut cycles = Vec::new();
        for &c in &chords {
            let e = &edges[c];
            // Path in the forest from e.target to e.source.
            let Some(path) = tree_path(&tree, e.target, e.source) else {
                continue;
            };
            // frames: target … source, then the chord closes source -> target.
            let mut frames = vec![e.target];
            let mut cedges = Vec::new();
            for (edge, v) in &path {
                cedges.push(*edge);
                frames.push(*v);
            }
            cedges.push(c);
            // Rotate to start at the world (or the smallest frame).
            let start = world
                .and_then(|w| frames.iter().position(|&f| f == w))
                .unwrap_or_else(|| {
                    frames
                        .iter()
                        .enumerate()
                        .min_by_key(|(_, f)| **f)
                        .map_or(0, |(i, _)| i)
                });
            frames.rotate_left(start);
            cedges.rotate_left(start);
            cycles.push(Cycle {
                frames,
                edges: cedges,
            });
        }
        for (k, cycle) in cycles.iter().enumerate() {
            let names: Vec<&str> = cycle
                .frames
                .iter()
                .map(|&f| self.ir.frames[f].name.as_str())
                .collect();
            let mut order = names.join(" → ");
            order.push_str(" → ");
            order.push_str(names[0]);
            let via: Vec<String> = cycle
                .edges
                .iter()
                .map(|&e| self.edge_label(&edges[e]))
                .collect();
            // Primary span: the first relation of the cycle.
            let rel_spans: Vec<_> = cycle
                .edges
                .iter()
                .filter_map(|&e| match edges[e].kind {
                    EdgeKind::Relation(r) => Some(self.relation_name_spans[r]),
                    _ => None,
                })
                .collect();
            let span = rel_spans
                .first()
                .copied()
                .unwrap_or(self.ir.frames[cycle.frames[0]].span);
            let mut d = diag(
                &codes::CLOSED_CHAIN,
                span,
                format!("closed chain {}: {order}", k + 1),
            )
            .with_note(format!("edges: {}", via.join(", ")));
            for s in rel_spans.iter().skip(1) {
                d = d.with_label(*s, "part of this chain");
            }
            self.emit(d);
        }
        self.ir.graph.cycles = cycles;
    }

    /// A label for an edge (relation name, `arm of Puma_1`, `Tisch.Tischkante`).
    pub(crate) fn edge_label(&self, e: &GraphEdge) -> String {
        edge_label(&self.ir, e)
    }

    /// CP3010: cycles of fixed transforms must close.
    pub(crate) fn check_fixed_cycles(&mut self) {
        let n = self.ir.frames.len();
        // Fixed edges with their target_from_source.
        let mut fixed: Vec<(usize, FrameId, FrameId, Isometry3<f64>)> = Vec::new();
        for (i, e) in self.ir.graph.edges.iter().enumerate() {
            let t = match &e.kind {
                EdgeKind::Relation(r) => self.ir.relations[*r]
                    .constraints
                    .fixed
                    .as_ref()
                    .and_then(|p| p.target_from_source),
                EdgeKind::NamedFrame { transform, .. } => *transform,
                EdgeKind::Arm { .. } => None,
            };
            if let Some(t) = t {
                fixed.push((i, e.source, e.target, t));
            }
        }
        // root_from_frame for each frame reached by fixed edges.
        let mut pose: Vec<Option<Isometry3<f64>>> = vec![None; n];
        let mut used = vec![false; fixed.len()];
        for root in 0..n {
            if pose[root].is_some() || !fixed.iter().any(|f| f.1 == root || f.2 == root) {
                continue;
            }
            pose[root] = Some(Isometry3::identity());
            let mut queue = VecDeque::from([root]);
            while let Some(u) = queue.pop_front() {
                for (k, &(_, s, t, t_from_s)) in fixed.iter().enumerate() {
                    if used[k] {
                        continue;
                    }
                    let Some(pu) = pose[u] else {
                        continue;
                    };
                    if s == u && pose[t].is_none() {
                        // root_from_t = root_from_s * (t_from_s)^-1
                        pose[t] = Some(pu * t_from_s.inverse());
                        used[k] = true;
                        queue.push_back(t);
                    } else if t == u && pose[s].is_none() {
                        pose[s] = Some(pu * t_from_s);
                        used[k] = true;
                        queue.push_back(s);
                    }
                }
            }
        }
        for (k, &(edge, s, t, t_from_s)) in fixed.iter().enumerate() {
            if used[k] {
                continue;
            }
            let (Some(ps), Some(pt)) = (pose[s], pose[t]) else {
                continue;
            };
            // Must hold: root_from_s = root_from_t * t_from_s.
            let residual = pt * t_from_s * ps.inverse();
            let dt = residual.translation.vector.norm();
            let dr = residual.rotation.angle();
            if dt > CLOSE_TOL_M || dr > CLOSE_TOL_RAD {
                let e = self.ir.graph.edges[edge].clone();
                let span = match e.kind {
                    EdgeKind::Relation(r) => self.ir.relations[r]
                        .constraints
                        .fixed
                        .as_ref()
                        .map_or(self.ir.relations[r].span, |p| p.span),
                    _ => self.ir.frames[s].span,
                };
                let d = diag(
                    &codes::FIXED_CYCLE_NOT_CLOSED,
                    span,
                    format!(
                        "the fixed transforms around `{}` do not close: {:.3} mm, {:.4}° apart",
                        self.edge_label(&e),
                        dt * 1000.0,
                        dr.to_degrees()
                    ),
                )
                .with_note(format!(
                    "`{}` and `{}` are also connected by other fixed transforms; around the cycle they must multiply to the identity (tolerance 0.01 mm, 0.001°)",
                    self.ir.frames[s].name, self.ir.frames[t].name
                ));
                self.emit(d);
            }
        }
        self.check_two_definitions();
    }
}

/// A label for an edge of `ir`'s graph.
pub fn edge_label(ir: &crate::ir::TaskIr, e: &GraphEdge) -> String {
    match &e.kind {
        EdgeKind::Relation(r) => ir.relations[*r].name.clone(),
        EdgeKind::Arm { manipulator } => format!("arm of {manipulator}"),
        EdgeKind::NamedFrame { object, .. } => format!(
            "{}.{}",
            object.as_deref().unwrap_or("?"),
            ir.frames[e.source].name
        ),
    }
}

/// The path from `from` to `to` in a forest, as (edge, next frame) steps.
pub(crate) fn tree_path(
    tree: &[Vec<(usize, FrameId)>],
    from: FrameId,
    to: FrameId,
) -> Option<Vec<(usize, FrameId)>> {
    let n = tree.len();
    let mut prev: Vec<Option<(usize, FrameId)>> = vec![None; n];
    let mut seen = vec![false; n];
    seen[from] = true;
    let mut queue = VecDeque::from([from]);
    while let Some(u) = queue.pop_front() {
        if u == to {
            break;
        }
        for &(e, v) in &tree[u] {
            if !seen[v] {
                seen[v] = true;
                prev[v] = Some((e, u));
                queue.push_back(v);
            }
        }
    }
    if !seen[to] {
        return None;
    }
    let mut path = Vec::new();
    let mut v = to;
    while v != from {
        let (e, u) = prev[v]?;
        path.push((e, v));
        v = u;
    }
    path.reverse();
    Some(path)
}
