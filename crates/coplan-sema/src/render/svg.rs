//! SVG with an own layered layout (no graphviz needed).
//!
//! Layers are the distance from the world frame in the undirected graph (the
//! world on top; frames of components without the world start at their
//! first frame); within a layer, frames are ordered by a few barycentre
//! sweeps. Edges are straight (parallel edges bent apart); every closed
//! chain is a coloured band under its edges, listed in a legend.

use std::collections::VecDeque;
use std::fmt::Write as _;

use super::{chain_colour, edge_chains, is_implicit, title};
use crate::graph::edge_label;
use crate::ir::{FrameKind, TaskIr};

const LAYER_GAP: f64 = 130.0;
const NODE_GAP: f64 = 60.0;
const NODE_H: f64 = 36.0;
const MARGIN: f64 = 40.0;
const CHAR_W: f64 = 7.6;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn node_width(name: &str) -> f64 {
    (name.chars().count() as f64 * CHAR_W + 28.0).max(70.0)
}

/// The graph as a standalone SVG document.
pub fn svg(ir: &TaskIr) -> String {
    let n = ir.frames.len();
    let mut adj = vec![Vec::new(); n];
    for e in &ir.graph.edges {
        adj[e.source].push(e.target);
        adj[e.target].push(e.source);
    }
    // Layers: distance from the world over the task's relations first, so
    // that the implicit arm edges do not flatten the picture.
    let mut explicit = vec![Vec::new(); n];
    for e in ir.graph.edges.iter().filter(|e| !is_implicit(&e.kind)) {
        explicit[e.source].push(e.target);
        explicit[e.target].push(e.source);
    }
    let mut layer = vec![usize::MAX; n];
    let mut roots: Vec<usize> = ir
        .frames
        .iter()
        .position(|f| f.role == crate::ir::FrameRole::World)
        .into_iter()
        .collect();
    roots.extend(0..n);
    let bfs = |graph: &Vec<Vec<usize>>, layer: &mut Vec<usize>, q: &mut VecDeque<usize>| {
        while let Some(u) = q.pop_front() {
            for &v in &graph[u] {
                if layer[v] == usize::MAX {
                    layer[v] = layer[u] + 1;
                    q.push_back(v);
                }
            }
        }
    };
    let has_world = ir
        .frames
        .iter()
        .any(|f| f.role == crate::ir::FrameRole::World);
    for (i, &r) in roots.iter().enumerate() {
        if layer[r] == usize::MAX && (!explicit[r].is_empty() || i == 0) {
            // Components without the world hang below it.
            layer[r] = usize::from(has_world && i > 0);
            bfs(&explicit, &mut layer, &mut VecDeque::from([r]));
        }
    }
    let mut q: VecDeque<usize> = (0..n).filter(|&f| layer[f] != usize::MAX).collect();
    bfs(&adj, &mut layer, &mut q);
    for &r in &roots {
        if layer[r] == usize::MAX {
            layer[r] = 0;
            bfs(&adj, &mut layer, &mut VecDeque::from([r]));
        }
    }
    for l in layer.iter_mut() {
        if *l == usize::MAX {
            *l = 0;
        }
    }
    let depth = layer.iter().copied().max().unwrap_or(0) + 1;
    let mut layers: Vec<Vec<usize>> = vec![Vec::new(); depth];
    for (f, &l) in layer.iter().enumerate() {
        layers[l].push(f);
    }
    // Barycentre sweeps.
    let mut pos = vec![0.0f64; n];
    let set_pos = |layers: &Vec<Vec<usize>>, pos: &mut Vec<f64>| {
        for l in layers {
            for (i, &f) in l.iter().enumerate() {
                pos[f] = i as f64;
            }
        }
    };
    set_pos(&layers, &mut pos);
    for sweep in 0..4 {
        let order: Vec<usize> = if sweep % 2 == 0 {
            (1..depth).collect()
        } else {
            (0..depth.saturating_sub(1)).rev().collect()
        };
        for l in order {
            let neighbour_layer = if sweep % 2 == 0 {
                l.wrapping_sub(1)
            } else {
                l + 1
            };
            let mut keyed: Vec<(f64, usize)> = layers[l]
                .iter()
                .map(|&f| {
                    let ns: Vec<f64> = adj[f]
                        .iter()
                        .filter(|&&v| layer[v] == neighbour_layer)
                        .map(|&v| pos[v])
                        .collect();
                    let b = if ns.is_empty() {
                        pos[f]
                    } else {
                        ns.iter().sum::<f64>() / ns.len() as f64
                    };
                    (b, f)
                })
                .collect();
            keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            layers[l] = keyed.into_iter().map(|(_, f)| f).collect();
            set_pos(&layers, &mut pos);
        }
    }
    // Coordinates: each layer centred.
    let widths: Vec<f64> = layers
        .iter()
        .map(|l| {
            l.iter()
                .map(|&f| node_width(&ir.frames[f].name))
                .sum::<f64>()
                + NODE_GAP * (l.len().saturating_sub(1)) as f64
        })
        .collect();
    let legend_w = ir
        .graph
        .cycles
        .iter()
        .map(|c| {
            let chars: usize = c
                .frames
                .iter()
                .map(|&f| ir.frames[f].name.chars().count() + 3)
                .sum();
            (chars + 30) as f64 * 7.2 + 2.0 * MARGIN
        })
        .fold(720.0, f64::max);
    let content_w = widths
        .iter()
        .copied()
        .fold(legend_w - 2.0 * MARGIN, f64::max);
    let mut xy = vec![(0.0, 0.0); n];
    for (li, l) in layers.iter().enumerate() {
        let mut x = MARGIN + (content_w - widths[li]) / 2.0;
        let y = MARGIN + 30.0 + li as f64 * LAYER_GAP;
        for &f in l {
            let w = node_width(&ir.frames[f].name);
            xy[f] = (x + w / 2.0, y + NODE_H / 2.0);
            x += w + NODE_GAP;
        }
    }
    let chains = edge_chains(ir);
    let legend_h = 22.0 * ir.graph.cycles.len() as f64 + 30.0;
    let width = content_w + 2.0 * MARGIN;
    let height =
        MARGIN + 30.0 + depth as f64 * LAYER_GAP - (LAYER_GAP - NODE_H) + legend_h + MARGIN;
    let mut out = String::new();
    // Edge geometry (with bends for parallel edges).
    let mut geometry = Vec::new();
    // Parallel edges (the same two frames, either way): each edge's rank
    // among them, and how many there are.
    let pair = |e: &crate::ir::GraphEdge| (e.source.min(e.target), e.source.max(e.target));
    let mut parallel: std::collections::HashMap<(usize, usize), usize> =
        std::collections::HashMap::new();
    let rank: Vec<usize> = ir
        .graph
        .edges
        .iter()
        .map(|e| {
            let count = parallel.entry(pair(e)).or_insert(0);
            *count += 1;
            *count - 1
        })
        .collect();
    for (i, e) in ir.graph.edges.iter().enumerate() {
        let same = parallel.get(&pair(e)).copied().unwrap_or(1);
        let k = rank[i] as f64;
        let bend = (k - (same as f64 - 1.0) / 2.0) * 50.0;
        let (a0, b0) = (xy[e.source], xy[e.target]);
        let (mx, my) = ((a0.0 + b0.0) / 2.0, (a0.1 + b0.1) / 2.0);
        let (dx, dy) = (b0.0 - a0.0, b0.1 - a0.1);
        let len = (dx * dx + dy * dy).sqrt().max(1.0);
        let (mut cx, mut cy) = (mx - dy / len * bend, my + dx / len * bend);
        // Edges that skip layers bend outwards, around the frames between.
        let skipped = layer[e.source].abs_diff(layer[e.target]);
        if skipped > 1 || (is_implicit(&e.kind) && skipped == 0) {
            let centre = MARGIN + content_w / 2.0;
            let out = 60.0 + 0.45 * dy.abs() + 40.0 * k;
            cx = if mx < centre - 1.0 {
                a0.0.min(b0.0) - out
            } else {
                a0.0.max(b0.0) + out
            };
            cy = my;
        }
        let a = clip(a0, (cx, cy), &ir.frames[e.source].name);
        let b = clip(b0, (cx, cy), &ir.frames[e.target].name);
        geometry.push((a, b, (cx, cy)));
    }
    let (mut min_x, mut max_x) = (0.0f64, width);
    for (a, b, c) in &geometry {
        let x = 0.5 * c.0 + 0.25 * (a.0 + b.0);
        min_x = min_x.min(x - 50.0);
        max_x = max_x.max(x + 50.0);
    }
    let view_w = max_x - min_x;
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{view_w:.0}\" height=\"{height:.0}\" viewBox=\"{min_x:.0} 0 {view_w:.0} {height:.0}\" font-family=\"Helvetica, Arial, sans-serif\">"
    );
    out.push_str("<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"10\" refY=\"5\" markerWidth=\"8\" markerHeight=\"8\" orient=\"auto-start-reverse\"><path d=\"M 0 0 L 10 5 L 0 10 z\" fill=\"#333\"/></marker></defs>\n");
    let _ = writeln!(
        out,
        "<rect x=\"{min_x:.0}\" width=\"{view_w:.0}\" height=\"100%\" fill=\"white\"/>"
    );
    let _ = writeln!(
        out,
        "<text x=\"{MARGIN}\" y=\"{:.0}\" font-size=\"16\" font-weight=\"bold\">{}</text>",
        MARGIN - 8.0,
        esc(&title(ir))
    );
    // Chain bands under the edges (wider first).
    for (i, _) in ir.graph.edges.iter().enumerate() {
        let (a, b, c) = geometry[i];
        let ks = &chains[i];
        for (j, &k) in ks.iter().enumerate().rev() {
            let w = 7.0 + 7.0 * j as f64;
            let _ = writeln!(
                out,
                "<path d=\"M {:.1} {:.1} Q {:.1} {:.1} {:.1} {:.1}\" fill=\"none\" stroke=\"{}\" stroke-opacity=\"0.45\" stroke-width=\"{w:.0}\" stroke-linecap=\"round\"/>",
                a.0,
                a.1,
                c.0,
                c.1,
                b.0,
                b.1,
                chain_colour(k)
            );
        }
    }
    for (i, e) in ir.graph.edges.iter().enumerate() {
        let (a, b, c) = geometry[i];
        let dash = if is_implicit(&e.kind) {
            " stroke-dasharray=\"6 4\""
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "<path d=\"M {:.1} {:.1} Q {:.1} {:.1} {:.1} {:.1}\" fill=\"none\" stroke=\"#333\" stroke-width=\"1.5\"{dash} marker-end=\"url(#arrow)\"/>",
            a.0, a.1, c.0, c.1, b.0, b.1
        );
    }
    // Labels at the curve midpoints.
    for (i, e) in ir.graph.edges.iter().enumerate() {
        let (a, b, c) = geometry[i];
        let (lx, ly) = (
            0.25 * a.0 + 0.5 * c.0 + 0.25 * b.0,
            0.25 * a.1 + 0.5 * c.1 + 0.25 * b.1,
        );
        let text = edge_label(ir, e);
        let w = text.chars().count() as f64 * 6.4 + 8.0;
        let style = if is_implicit(&e.kind) {
            " font-style=\"italic\" fill=\"#555\""
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{w:.1}\" height=\"16\" rx=\"3\" fill=\"white\" fill-opacity=\"0.9\"/><text x=\"{lx:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"middle\"{style}>{}</text>",
            lx - w / 2.0,
            ly - 11.0,
            ly + 1.0,
            esc(&text)
        );
    }
    // Nodes.
    for (f, frame) in ir.frames.iter().enumerate() {
        let w = node_width(&frame.name);
        let (x, y) = (xy[f].0 - w / 2.0, xy[f].1 - NODE_H / 2.0);
        let (rx, sw) = match frame.kind {
            FrameKind::Effector => (14.0, 3.5),
            FrameKind::Object => (14.0, 1.2),
            FrameKind::Auxiliary => (0.0, 1.2),
        };
        let _ = writeln!(
            out,
            "<rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"{w:.1}\" height=\"{NODE_H}\" rx=\"{rx}\" fill=\"#f8f8f8\" stroke=\"#222\" stroke-width=\"{sw}\"/><text x=\"{:.1}\" y=\"{:.1}\" font-size=\"13\" text-anchor=\"middle\">{}</text>",
            xy[f].0,
            xy[f].1 + 4.5,
            esc(&frame.name)
        );
    }
    // Legend.
    let mut ly = height - MARGIN - legend_h + 20.0;
    let _ = writeln!(
        out,
        "<text x=\"{MARGIN}\" y=\"{ly:.0}\" font-size=\"11\" fill=\"#555\">thick rounded: effector · thin rounded: object · rectangle: auxiliary · dashed: cell (arm, named frame)</text>"
    );
    for (k, c) in ir.graph.cycles.iter().enumerate() {
        ly += 22.0;
        let names: Vec<&str> = c
            .frames
            .iter()
            .map(|&f| ir.frames[f].name.as_str())
            .collect();
        let _ = writeln!(
            out,
            "<rect x=\"{MARGIN}\" y=\"{:.0}\" width=\"24\" height=\"10\" fill=\"{}\" fill-opacity=\"0.6\"/><text x=\"{:.0}\" y=\"{ly:.0}\" font-size=\"12\">closed chain {}: {} → {}</text>",
            ly - 9.0,
            chain_colour(k),
            MARGIN + 32.0,
            k + 1,
            esc(&names.join(" → ")),
            esc(names[0])
        );
    }
    out.push_str("</svg>\n");
    out
}

/// The point where the segment from the centre `a` towards `b` leaves the box of `name` at `a`.
fn clip(a: (f64, f64), b: (f64, f64), name: &str) -> (f64, f64) {
    let (hw, hh) = (node_width(name) / 2.0 + 2.0, NODE_H / 2.0 + 2.0);
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    if dx == 0.0 && dy == 0.0 {
        return a;
    }
    let tx = if dx != 0.0 {
        hw / dx.abs()
    } else {
        f64::INFINITY
    };
    let ty = if dy != 0.0 {
        hh / dy.abs()
    } else {
        f64::INFINITY
    };
    let t = tx.min(ty).min(1.0);
    (a.0 + dx * t, a.1 + dy * t)
}
