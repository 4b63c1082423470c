//! Code lenses in two steps: `textDocument/codeLens` answers with the
//! places only (above `GRAPH:`, and at the object relation after a plan of
//! the newest version), each with `data` naming its document and kind;
//! `codeLens/resolve` adds the title and command (the number of closed
//! chains and `coplan.showGraph`, the plan's outcome and `coplan.showPlan`).

use coplan_ide as ide;
use serde::{Deserialize, Serialize};
use tower_lsp::jsonrpc::{Error, ErrorCode, Result};
use tower_lsp::lsp_types as lsp;

use crate::{Backend, commands, convert, lock};

/// Which lens a `data` field names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
enum LensKind {
    Graph,
    Plan,
}

/// The `data` of an unresolved lens.
#[derive(Debug, Serialize, Deserialize)]
struct LensData {
    uri: lsp::Url,
    kind: LensKind,
}

fn unresolved(range: lsp::Range, uri: &lsp::Url, kind: LensKind) -> lsp::CodeLens {
    lsp::CodeLens {
        range,
        command: None,
        data: serde_json::to_value(LensData {
            uri: uri.clone(),
            kind,
        })
        .ok(),
    }
}

impl Backend {
    /// The summary and the span of the last plan of the newest version of `uri`.
    fn current_plan(&self, uri: &lsp::Url) -> Option<(coplan_driver::diagnostics::Span, String)> {
        let docs = lock(&self.state.docs);
        let d = docs.get(uri)?;
        let plan = d.plan.as_ref().filter(|p| p.version == d.version)?;
        Some((plan.diagnostics.first()?.span, plan.summary.clone()))
    }

    /// `textDocument/codeLens`: the places, without commands.
    pub(crate) async fn lenses(
        &self,
        params: lsp::CodeLensParams,
    ) -> Result<Option<Vec<lsp::CodeLens>>> {
        let uri = params.text_document.uri;
        let Some(doc) = self.document(&uri).await else {
            return Ok(None);
        };
        let enc = self.encoding();
        let mut lenses: Vec<lsp::CodeLens> = ide::code_lenses(&doc)
            .into_iter()
            .map(|l| unresolved(convert::range(&doc, enc, l.span), &uri, LensKind::Graph))
            .collect();
        if let Some((span, _)) = self.current_plan(&uri) {
            lenses.push(unresolved(
                convert::range(&doc, enc, span),
                &uri,
                LensKind::Plan,
            ));
        }
        Ok(Some(lenses))
    }

    /// `codeLens/resolve`: the title and command of a lens from `lenses`.
    pub(crate) async fn resolve_lens(&self, mut lens: lsp::CodeLens) -> Result<lsp::CodeLens> {
        let data: LensData = lens
            .data
            .clone()
            .and_then(|d| serde_json::from_value(d).ok())
            .ok_or_else(|| invalid("the code lens has no coplan data"))?;
        let (title, command) = match data.kind {
            LensKind::Graph => {
                let doc = self
                    .document(&data.uri)
                    .await
                    .ok_or_else(|| invalid("the document is not open"))?;
                let lens = ide::code_lenses(&doc)
                    .into_iter()
                    .next()
                    .ok_or_else(|| invalid("the document has no GRAPH"))?;
                let command = match lens.command {
                    ide::LensCommand::ShowGraph => commands::SHOW_GRAPH,
                };
                (lens.title, command)
            }
            LensKind::Plan => {
                let (_, summary) = self
                    .current_plan(&data.uri)
                    .unwrap_or((Default::default(), "no plan of the newest version".into()));
                (summary, commands::SHOW_PLAN)
            }
        };
        lens.command = Some(lsp::Command {
            title,
            command: command.into(),
            arguments: Some(vec![serde_json::json!(data.uri.as_str())]),
        });
        Ok(lens)
    }
}

fn invalid(message: &str) -> Error {
    Error {
        code: ErrorCode::InvalidParams,
        message: message.to_string().into(),
        data: None,
    }
}
