//! The graph view: the pictures of `coplanc graph` for one document.

use coplan_sema::render;

use super::Document;
use super::hover::cycle_text;

/// The graph of a document in every form the editors show.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GraphView {
    /// The task's name.
    pub task: String,
    /// Graphviz DOT.
    pub dot: String,
    /// SVG, laid out without Graphviz.
    pub svg: String,
    /// The JSON document of `coplanc graph --format json` (nodes, edges, closed chains).
    pub json: String,
    /// The closed chains as `A → B → … → A`.
    pub cycles: Vec<String>,
}

/// The graph view; `None` when the document has syntax errors (there is no
/// checked graph).
pub fn graph_view(doc: &Document) -> Option<GraphView> {
    let ir = doc.analysis.ir.as_ref()?;
    Some(GraphView {
        task: ir.name.clone().unwrap_or_else(|| "task".into()),
        dot: render::dot(ir),
        svg: render::svg(ir),
        json: render::json(ir),
        cycles: ir
            .graph
            .cycles
            .iter()
            .map(|c| cycle_text(ir, &c.frames))
            .collect(),
    })
}
