//! The graph as JSON (for editors: the VS Code graph view).

use serde::Serialize;

use super::{chain_colour, is_implicit, title};
use crate::graph::edge_label;
use crate::ir::{EdgeKind, FrameKind, FrameRole, TaskIr};

/// The JSON document.
#[derive(Debug, Serialize)]
pub struct GraphJson {
    /// The task's name.
    pub task: String,
    /// The frames.
    pub nodes: Vec<NodeJson>,
    /// The edges (relations first, then the cell's implicit edges).
    pub edges: Vec<EdgeJson>,
    /// The closed chains.
    pub cycles: Vec<CycleJson>,
}

/// A frame.
#[derive(Debug, Serialize)]
pub struct NodeJson {
    /// Its name (unique).
    pub id: String,
    /// `effector`, `object`, `auxiliary`.
    pub kind: &'static str,
    /// `world`, `effector`, `object`, `named-frame`, `auxiliary`.
    pub role: &'static str,
    /// For a named frame: its object.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub object: Option<String>,
}

/// An edge: `source`'s pose in `target`'s coordinates.
#[derive(Debug, Serialize)]
pub struct EdgeJson {
    /// The label (relation name, `arm of Puma_1`, `Tisch.Tischkante`).
    pub label: String,
    /// Tail.
    pub source: String,
    /// Head (reference frame).
    pub target: String,
    /// `relation`, `arm`, `named-frame`.
    pub kind: &'static str,
    /// True for the cell's edges.
    pub implicit: bool,
    /// Indices of the closed chains it belongs to.
    pub cycles: Vec<usize>,
}

/// A closed chain.
#[derive(Debug, Serialize)]
pub struct CycleJson {
    /// The frames in order.
    pub frames: Vec<String>,
    /// The edge labels in order (`edges[i]` joins `frames[i]` and `frames[i+1]`).
    pub edges: Vec<String>,
    /// Its colour in the pictures.
    pub colour: &'static str,
}

/// The JSON document as a value.
pub fn json_value(ir: &TaskIr) -> GraphJson {
    let chains = super::edge_chains(ir);
    GraphJson {
        task: title(ir),
        nodes: ir
            .frames
            .iter()
            .map(|f| NodeJson {
                id: f.name.clone(),
                kind: match f.kind {
                    FrameKind::Effector => "effector",
                    FrameKind::Object => "object",
                    FrameKind::Auxiliary => "auxiliary",
                },
                role: match f.role {
                    FrameRole::World => "world",
                    FrameRole::Effector { .. } => "effector",
                    FrameRole::Object { .. } => "object",
                    FrameRole::NamedFrame { .. } => "named-frame",
                    FrameRole::Auxiliary => "auxiliary",
                },
                object: match &f.role {
                    FrameRole::NamedFrame { object, .. } => object.clone(),
                    _ => None,
                },
            })
            .collect(),
        edges: ir
            .graph
            .edges
            .iter()
            .enumerate()
            .map(|(i, e)| EdgeJson {
                label: edge_label(ir, e),
                source: ir.frames[e.source].name.clone(),
                target: ir.frames[e.target].name.clone(),
                kind: match e.kind {
                    EdgeKind::Relation(_) => "relation",
                    EdgeKind::Arm { .. } => "arm",
                    EdgeKind::NamedFrame { .. } => "named-frame",
                },
                implicit: is_implicit(&e.kind),
                cycles: chains[i].clone(),
            })
            .collect(),
        cycles: ir
            .graph
            .cycles
            .iter()
            .enumerate()
            .map(|(k, c)| CycleJson {
                frames: c
                    .frames
                    .iter()
                    .map(|&f| ir.frames[f].name.clone())
                    .collect(),
                edges: c
                    .edges
                    .iter()
                    .map(|&e| edge_label(ir, &ir.graph.edges[e]))
                    .collect(),
                colour: chain_colour(k),
            })
            .collect(),
    }
}

/// The JSON document, pretty-printed.
pub fn json(ir: &TaskIr) -> String {
    serde_json::to_string_pretty(&json_value(ir)).unwrap_or_default()
}
