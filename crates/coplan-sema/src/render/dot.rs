//! Graphviz DOT.

use std::fmt::Write as _;

use super::{chain_colour, chain_names, edge_chains, is_implicit, title};
use crate::graph::edge_label;
use crate::ir::{FrameKind, TaskIr};

fn quote(s: &str) -> String {
    format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
}

/// The graph as DOT (`dot -Tsvg`). Arrow heads point at the reference frame.
pub fn dot(ir: &TaskIr) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "digraph {} {{", quote(&title(ir)));
    let _ = writeln!(out, "  rankdir=BT;");
    let _ = writeln!(out, "  node [fontname=\"Helvetica\", shape=box];");
    let _ = writeln!(out, "  edge [fontname=\"Helvetica\", fontsize=10];");
    for f in &ir.frames {
        let style = match f.kind {
            FrameKind::Effector => "style=\"rounded,bold\", penwidth=3",
            FrameKind::Object => "style=rounded, penwidth=1",
            FrameKind::Auxiliary => "penwidth=1",
        };
        let _ = writeln!(out, "  {} [{style}];", quote(&f.name));
    }
    let chains = edge_chains(ir);
    for (i, e) in ir.graph.edges.iter().enumerate() {
        let mut attrs = vec![format!("label={}", quote(&edge_label(ir, e)))];
        if is_implicit(&e.kind) {
            attrs.push("style=dashed".into());
        }
        if !chains[i].is_empty() {
            let colours: Vec<&str> = chains[i].iter().map(|&k| chain_colour(k)).collect();
            attrs.push(format!("color={}", quote(&colours.join(":"))));
            attrs.push("penwidth=2".into());
        }
        let _ = writeln!(
            out,
            "  {} -> {} [{}];",
            quote(&ir.frames[e.source].name),
            quote(&ir.frames[e.target].name),
            attrs.join(", ")
        );
    }
    for (k, c) in ir.graph.cycles.iter().enumerate() {
        let names = chain_names(ir, c);
        let _ = writeln!(
            out,
            "  // closed chain {} ({}): {}",
            k + 1,
            chain_colour(k),
            names.join(" -> ")
        );
    }
    out.push_str("}\n");
    out
}
