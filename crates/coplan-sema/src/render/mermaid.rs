//! Mermaid flowcharts (renders in GitHub markdown and VS Code).

use std::fmt::Write as _;

use super::{chain_colour, edge_chains, is_implicit};
use crate::graph::edge_label;
use crate::ir::{FrameKind, TaskIr};

fn label(s: &str) -> String {
    s.replace('"', "#quot;")
}

/// The graph as a mermaid `flowchart`.
pub fn mermaid(ir: &TaskIr) -> String {
    let mut out = String::from("flowchart BT\n");
    for (i, f) in ir.frames.iter().enumerate() {
        let name = label(&f.name);
        let shape = match f.kind {
            FrameKind::Effector | FrameKind::Object => format!("f{i}(\"{name}\")"),
            FrameKind::Auxiliary => format!("f{i}[\"{name}\"]"),
        };
        let _ = writeln!(out, "  {shape}");
    }
    let chains = edge_chains(ir);
    for e in &ir.graph.edges {
        let l = label(&edge_label(ir, e));
        let arrow = if is_implicit(&e.kind) {
            format!("-. \"{l}\" .->")
        } else {
            format!("-- \"{l}\" -->")
        };
        let _ = writeln!(out, "  f{} {arrow} f{}", e.source, e.target);
    }
    out.push_str("  classDef effector stroke-width:4px;\n");
    out.push_str("  classDef object stroke-width:1px;\n");
    out.push_str("  classDef auxiliary stroke-width:1px;\n");
    for kind in [FrameKind::Effector, FrameKind::Object, FrameKind::Auxiliary] {
        let ids: Vec<String> = ir
            .frames
            .iter()
            .enumerate()
            .filter(|(_, f)| f.kind == kind)
            .map(|(i, _)| format!("f{i}"))
            .collect();
        if !ids.is_empty() {
            let class = format!("{kind:?}").to_lowercase();
            let _ = writeln!(out, "  class {} {class}", ids.join(","));
        }
    }
    for (i, c) in chains.iter().enumerate() {
        if let Some(&k) = c.first() {
            let _ = writeln!(
                out,
                "  linkStyle {i} stroke:{},stroke-width:3px",
                chain_colour(k)
            );
        }
    }
    out
}
