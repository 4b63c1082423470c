//! The custom request `coplan/graph`: the relation graph of an open
//! document in the forms of `coplanc graph` (DOT, SVG, JSON) with its
//! closed chains.

use coplan_ide as ide;
use serde::{Deserialize, Serialize};
use tower_lsp::jsonrpc::{Error, ErrorCode, Result};
use tower_lsp::lsp_types as lsp;

use crate::{Backend, lock, not_open};

/// The custom request `coplan/graph`.
pub const GRAPH_METHOD: &str = "coplan/graph";

/// Parameters of `coplan/graph`.
#[derive(Debug, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct GraphParams {
    /// The document.
    pub text_document: lsp::TextDocumentIdentifier,
}

/// The result of `coplan/graph`: the forms of `coplanc graph` with the cycles.
#[derive(Debug, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct GraphResult {
    /// The task's name.
    pub task: String,
    /// Graphviz DOT.
    pub dot: String,
    /// SVG.
    pub svg: String,
    /// Nodes, edges and closed chains (the JSON of `coplanc graph --format json`).
    pub json: serde_json::Value,
    /// The closed chains as `A → B → … → A`.
    pub cycles: Vec<String>,
    /// The document version the graph is of.
    pub version: i32,
}

impl Backend {
    /// `coplan/graph`.
    pub async fn graph(&self, params: GraphParams) -> Result<GraphResult> {
        let uri = params.text_document.uri;
        let doc = self.document(&uri).await.ok_or_else(|| not_open(&uri))?;
        let version = lock(&self.state.docs).get(&uri).map_or(0, |d| d.version);
        let view = ide::graph_view(&doc).ok_or_else(|| Error {
            code: ErrorCode::InvalidParams,
            message: "the document has syntax errors: no graph".into(),
            data: None,
        })?;
        Ok(GraphResult {
            task: view.task,
            dot: view.dot,
            svg: view.svg,
            json: serde_json::from_str(&view.json).unwrap_or(serde_json::Value::Null),
            cycles: view.cycles,
            version,
        })
    }
}
