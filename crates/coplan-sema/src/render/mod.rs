//! Pictures of the task graph: DOT, mermaid, JSON and SVG (`coplanc graph`).
//!
//! Nodes keep the thesis's three styles (effector: thick rounded box, object:
//! thin rounded box, auxiliary frame: rectangle); edges are labelled with the
//! relation's name and point at the reference frame; the implicit edges of
//! the cell (arms, named frames) are dashed; every closed chain has its own
//! colour.

mod dot;
mod json;
mod mermaid;
mod svg;

pub use dot::dot;
pub use json::{GraphJson, json, json_value};
pub use mermaid::mermaid;
pub use svg::svg;

use crate::ir::{Cycle, EdgeKind, TaskIr};

/// The colours of the closed chains, in order (colour-blind friendly).
pub const CHAIN_COLOURS: &[&str] = &[
    "#d62728", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

/// The colour of chain `k`.
pub fn chain_colour(k: usize) -> &'static str {
    CHAIN_COLOURS[k % CHAIN_COLOURS.len()]
}

/// For each edge, the chains it belongs to.
pub(crate) fn edge_chains(ir: &TaskIr) -> Vec<Vec<usize>> {
    let mut out = vec![Vec::new(); ir.graph.edges.len()];
    for (k, c) in ir.graph.cycles.iter().enumerate() {
        for &e in &c.edges {
            out[e].push(k);
        }
    }
    out
}

/// The names of the frames of a closed chain, in its order.
pub(crate) fn chain_names<'a>(ir: &'a TaskIr, chain: &Cycle) -> Vec<&'a str> {
    chain
        .frames
        .iter()
        .map(|&f| ir.frames[f].name.as_str())
        .collect()
}

pub(crate) fn is_implicit(kind: &EdgeKind) -> bool {
    !matches!(kind, EdgeKind::Relation(_))
}

pub(crate) fn title(ir: &TaskIr) -> String {
    ir.name.clone().unwrap_or_else(|| "task".into())
}
