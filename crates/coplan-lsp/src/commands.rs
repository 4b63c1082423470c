//! `workspace/executeCommand`: the commands of the code lenses and of the
//! editor integrations, each with the document's URI as its one argument.
//!
//! Editors with a coplan extension handle `coplan.showGraph` and
//! `coplan.showPlan` themselves (a graph view, a status item); any other
//! client runs them here: the graph is returned and, when the client can
//! show documents, written as SVG to the temporary directory and shown; the
//! plan outcome is returned and shown as a message.

use serde_json::Value;
use tower_lsp::jsonrpc::{Error, ErrorCode, Result};
use tower_lsp::lsp_types as lsp;

use crate::{Backend, GraphParams, not_open};

/// Opens the relation graph of the document.
pub const SHOW_GRAPH: &str = "coplan.showGraph";
/// Shows the last planning outcome of the document.
pub const SHOW_PLAN: &str = "coplan.showPlan";
/// Plans the document now and answers with the outcome.
pub const PLAN_NOW: &str = "coplan.planNow";

/// Every command the server executes.
pub const COMMANDS: &[&str] = &[SHOW_GRAPH, SHOW_PLAN, PLAN_NOW];

fn invalid(message: String) -> Error {
    Error {
        code: ErrorCode::InvalidParams,
        message: message.into(),
        data: None,
    }
}

/// The document URI a command names: a string, or `{ "uri": … }`.
fn uri_argument(command: &str, arguments: &[Value]) -> Result<lsp::Url> {
    let arg = arguments.first();
    let text = arg
        .and_then(Value::as_str)
        .or_else(|| arg.and_then(|a| a.get("uri")).and_then(Value::as_str))
        .ok_or_else(|| {
            invalid(format!(
                "`{command}` takes the document's URI as its argument"
            ))
        })?;
    lsp::Url::parse(text).map_err(|e| invalid(format!("`{text}` is not a URI: {e}")))
}

impl Backend {
    /// Runs one command.
    pub(crate) async fn run_command(
        &self,
        params: lsp::ExecuteCommandParams,
    ) -> Result<Option<Value>> {
        let command = params.command.as_str();
        if !COMMANDS.contains(&command) {
            return Err(invalid(format!(
                "unknown command `{command}`; the server runs {}",
                COMMANDS.join(", ")
            )));
        }
        let uri = uri_argument(command, &params.arguments)?;
        match command {
            SHOW_GRAPH => self.show_graph(uri).await,
            SHOW_PLAN => self.show_plan(uri).await,
            _ => self.plan_now(uri).await,
        }
    }

    async fn show_graph(&self, uri: lsp::Url) -> Result<Option<Value>> {
        let graph = self
            .graph(GraphParams {
                text_document: lsp::TextDocumentIdentifier { uri },
            })
            .await?;
        if self
            .state
            .show_document
            .load(std::sync::atomic::Ordering::SeqCst)
        {
            self.show_svg(&graph.task, &graph.svg).await;
        }
        Ok(Some(serde_json::to_value(graph).unwrap_or(Value::Null)))
    }

    /// Writes the graph's SVG to the temporary directory and asks the
    /// client to show it; a failure is logged, the command still answers.
    async fn show_svg(&self, task: &str, svg: &str) {
        let dir = std::env::temp_dir().join("coplan-graph");
        let safe: String = task
            .chars()
            .map(|c| {
                if c.is_alphanumeric() || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        let path = dir.join(format!("{safe}.svg"));
        let written = std::fs::create_dir_all(&dir).and_then(|()| std::fs::write(&path, svg));
        let shown = match (written, lsp::Url::from_file_path(&path)) {
            (Ok(()), Ok(uri)) => self
                .client
                .show_document(lsp::ShowDocumentParams {
                    uri,
                    external: Some(true),
                    take_focus: Some(true),
                    selection: None,
                })
                .await
                .map_err(|e| e.to_string()),
            (Err(e), _) => Err(format!("could not write {}: {e}", path.display())),
            (_, Err(())) => Err(format!("{} is no file URI", path.display())),
        };
        if let Err(e) = shown {
            self.client
                .log_message(lsp::MessageType::WARNING, format!("coplan.showGraph: {e}"))
                .await;
        }
    }

    async fn show_plan(&self, uri: lsp::Url) -> Result<Option<Value>> {
        if !self.is_open(&uri) {
            return Err(not_open(&uri));
        }
        let status = self.last_plan(&uri);
        let message = status.as_ref().map_or_else(
            || "not planned yet: save the task or run `coplan.planNow`".to_string(),
            |s| s.summary.clone(),
        );
        self.client
            .show_message(lsp::MessageType::INFO, message)
            .await;
        Ok(status.map(|s| serde_json::to_value(s).unwrap_or(Value::Null)))
    }

    async fn plan_now(&self, uri: lsp::Url) -> Result<Option<Value>> {
        let run = self
            .start_plan(uri.clone(), false)
            .await
            .ok_or_else(|| not_open(&uri))?;
        let status = run.await.map_err(|e| Error {
            code: ErrorCode::InternalError,
            message: format!("planning stopped: {e}").into(),
            data: None,
        })?;
        Ok(Some(serde_json::to_value(status).unwrap_or(Value::Null)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_uri_argument_is_a_string_or_an_object() {
        let u = uri_argument("x", &[Value::from("file:///a.coplan")]).unwrap();
        assert_eq!(u.as_str(), "file:///a.coplan");
        let u = uri_argument("x", &[serde_json::json!({"uri": "file:///b.coplan"})]).unwrap();
        assert_eq!(u.as_str(), "file:///b.coplan");
        assert!(uri_argument("x", &[]).is_err());
        assert!(uri_argument("x", &[Value::from("not a uri")]).is_err());
    }
}
