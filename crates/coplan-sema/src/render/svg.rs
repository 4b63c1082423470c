//! SVG with an own layered layout (no graphviz needed).
//!
//! Layers are the distance from the world frame in the undirected graph (the
//! world on top; frames of components without the world start at their
//! first frame); within a layer, frames are ordered by a few barycentre
//! sweeps. Edges are straight (parallel edges bent apart); every closed
//! chain is a coloured band under its edges, listed in a legend.

use std::collections::{HashMap, VecDeque};
use std::fmt::Write as _;

use super::{chain_colour, chain_names, edge_chains, is_implicit, title};
use crate::graph::edge_label;
use crate::ir::{FrameKind, FrameRole, GraphEdge, TaskIr};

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
    let all = neighbours(ir, |_| true);
    let layer = layer_of_each_frame(ir, &all);
    let layers = ordered_layers(&layer, &all);
    let placed = Placement::of(ir, &layers);
    let geometry = edge_geometry(ir, &layer, &placed);
    let mut out = String::new();
    write_header(&mut out, ir, &placed, &geometry);
    write_chain_bands(&mut out, ir, &geometry);
    write_edges(&mut out, ir, &geometry);
    write_edge_labels(&mut out, ir, &geometry);
    write_nodes(&mut out, ir, &placed.xy);
    write_legend(&mut out, ir, &placed);
    out.push_str("</svg>\n");
    out
}

/// For each frame, the frames it shares an edge with (edges that `keep`
/// selects, either direction).
fn neighbours(ir: &TaskIr, keep: impl Fn(&GraphEdge) -> bool) -> Vec<Vec<usize>> {
    let mut adj = vec![Vec::new(); ir.frames.len()];
    for e in ir.graph.edges.iter().filter(|e| keep(e)) {
        adj[e.source].push(e.target);
        adj[e.target].push(e.source);
    }
    adj
}

/// Gives every frame without a layer that `graph` reaches from the queue the
/// layer after its discoverer (breadth first).
fn spread_layers(graph: &[Vec<usize>], layer: &mut [usize], q: &mut VecDeque<usize>) {
    while let Some(u) = q.pop_front() {
        for &v in &graph[u] {
            if layer[v] == usize::MAX {
                layer[v] = layer[u] + 1;
                q.push_back(v);
            }
        }
    }
}

/// The layer of each frame: its distance from the world over the task's
/// relations first, so that the implicit arm edges do not flatten the
/// picture, then over every edge.
fn layer_of_each_frame(ir: &TaskIr, all: &[Vec<usize>]) -> Vec<usize> {
    let n = ir.frames.len();
    let explicit = neighbours(ir, |e| !is_implicit(&e.kind));
    let mut layer = vec![usize::MAX; n];
    let world = ir.frames.iter().position(|f| f.role == FrameRole::World);
    let mut roots: Vec<usize> = world.into_iter().collect();
    roots.extend(0..n);
    let has_world = world.is_some();
    for (i, &r) in roots.iter().enumerate() {
        if layer[r] == usize::MAX && (!explicit[r].is_empty() || i == 0) {
            // Components without the world hang below it.
            layer[r] = usize::from(has_world && i > 0);
            spread_layers(&explicit, &mut layer, &mut VecDeque::from([r]));
        }
    }
    let mut q: VecDeque<usize> = (0..n).filter(|&f| layer[f] != usize::MAX).collect();
    spread_layers(all, &mut layer, &mut q);
    for &r in &roots {
        if layer[r] == usize::MAX {
            layer[r] = 0;
            spread_layers(all, &mut layer, &mut VecDeque::from([r]));
        }
    }
    for l in layer.iter_mut() {
        if *l == usize::MAX {
            *l = 0;
        }
    }
    layer
}

/// The frames of each layer, ordered by a few barycentre sweeps.
fn ordered_layers(layer: &[usize], adj: &[Vec<usize>]) -> Vec<Vec<usize>> {
    let depth = layer.iter().copied().max().unwrap_or(0) + 1;
    let mut layers: Vec<Vec<usize>> = vec![Vec::new(); depth];
    for (f, &l) in layer.iter().enumerate() {
        layers[l].push(f);
    }
    let mut pos = vec![0.0f64; layer.len()];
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
            let barycentre = |f: usize| {
                let ns: Vec<f64> = adj[f]
                    .iter()
                    .filter(|&&v| layer[v] == neighbour_layer)
                    .map(|&v| pos[v])
                    .collect();
                if ns.is_empty() {
                    pos[f]
                } else {
                    ns.iter().sum::<f64>() / ns.len() as f64
                }
            };
            let mut keyed: Vec<(f64, usize)> =
                layers[l].iter().map(|&f| (barycentre(f), f)).collect();
            keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            layers[l] = keyed.into_iter().map(|(_, f)| f).collect();
            set_pos(&layers, &mut pos);
        }
    }
    layers
}

/// Where the frames and the legend go.
struct Placement {
    /// The centre of each frame's box.
    xy: Vec<(f64, f64)>,
    /// The width of the widest layer or of the legend.
    content_w: f64,
    width: f64,
    height: f64,
    legend_h: f64,
}

impl Placement {
    /// Each layer centred, one below the other, the legend under them.
    fn of(ir: &TaskIr, layers: &[Vec<usize>]) -> Placement {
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
        let mut xy = vec![(0.0, 0.0); ir.frames.len()];
        for (li, l) in layers.iter().enumerate() {
            let mut x = MARGIN + (content_w - widths[li]) / 2.0;
            let y = MARGIN + 30.0 + li as f64 * LAYER_GAP;
            for &f in l {
                let w = node_width(&ir.frames[f].name);
                xy[f] = (x + w / 2.0, y + NODE_H / 2.0);
                x += w + NODE_GAP;
            }
        }
        let depth = layers.len();
        let legend_h = 22.0 * ir.graph.cycles.len() as f64 + 30.0;
        Placement {
            xy,
            content_w,
            width: content_w + 2.0 * MARGIN,
            height: MARGIN + 30.0 + depth as f64 * LAYER_GAP - (LAYER_GAP - NODE_H)
                + legend_h
                + MARGIN,
            legend_h,
        }
    }
}

/// An edge as a quadratic curve: its two ends on the frame boxes and the control point.
type Curve = ((f64, f64), (f64, f64), (f64, f64));

/// The curve of each edge: straight, parallel edges (the same two frames,
/// either way) bent apart, edges that skip layers bent outwards around the
/// frames between.
fn edge_geometry(ir: &TaskIr, layer: &[usize], placed: &Placement) -> Vec<Curve> {
    let xy = &placed.xy;
    let pair = |e: &GraphEdge| (e.source.min(e.target), e.source.max(e.target));
    let mut parallel: HashMap<(usize, usize), usize> = HashMap::new();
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
    let mut geometry = Vec::new();
    for (i, e) in ir.graph.edges.iter().enumerate() {
        let same = parallel.get(&pair(e)).copied().unwrap_or(1);
        let k = rank[i] as f64;
        let bend = (k - (same as f64 - 1.0) / 2.0) * 50.0;
        let (a0, b0) = (xy[e.source], xy[e.target]);
        let (mx, my) = ((a0.0 + b0.0) / 2.0, (a0.1 + b0.1) / 2.0);
        let (dx, dy) = (b0.0 - a0.0, b0.1 - a0.1);
        let len = (dx * dx + dy * dy).sqrt().max(1.0);
        let (mut cx, mut cy) = (mx - dy / len * bend, my + dx / len * bend);
        let skipped = layer[e.source].abs_diff(layer[e.target]);
        if skipped > 1 || (is_implicit(&e.kind) && skipped == 0) {
            let centre = MARGIN + placed.content_w / 2.0;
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
    geometry
}

/// The `<svg>` element (its view box wide enough for the outward bends),
/// the arrow marker, the background and the title.
fn write_header(out: &mut String, ir: &TaskIr, placed: &Placement, geometry: &[Curve]) {
    let height = placed.height;
    let (mut min_x, mut max_x) = (0.0f64, placed.width);
    for (a, b, c) in geometry {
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
}

/// The closed chains as coloured bands under the edges (wider first).
fn write_chain_bands(out: &mut String, ir: &TaskIr, geometry: &[Curve]) {
    let chains = edge_chains(ir);
    for (&(a, b, c), ks) in geometry.iter().zip(&chains) {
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
}

/// The edges as arrows, the cell's implicit ones dashed.
fn write_edges(out: &mut String, ir: &TaskIr, geometry: &[Curve]) {
    for (e, &(a, b, c)) in ir.graph.edges.iter().zip(geometry) {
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
}

/// The edge labels at the curve midpoints.
fn write_edge_labels(out: &mut String, ir: &TaskIr, geometry: &[Curve]) {
    for (e, &(a, b, c)) in ir.graph.edges.iter().zip(geometry) {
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
}

/// The frames as boxes in the thesis's three styles.
fn write_nodes(out: &mut String, ir: &TaskIr, xy: &[(f64, f64)]) {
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
}

/// The key to the box styles and one line per closed chain.
fn write_legend(out: &mut String, ir: &TaskIr, placed: &Placement) {
    let mut ly = placed.height - MARGIN - placed.legend_h + 20.0;
    let _ = writeln!(
        out,
        "<text x=\"{MARGIN}\" y=\"{ly:.0}\" font-size=\"11\" fill=\"#555\">thick rounded: effector · thin rounded: object · rectangle: auxiliary · dashed: cell (arm, named frame)</text>"
    );
    for (k, c) in ir.graph.cycles.iter().enumerate() {
        ly += 22.0;
        let names = chain_names(ir, c);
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
