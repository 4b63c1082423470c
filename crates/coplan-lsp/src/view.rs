//! The custom request `coplan/view`: the 3D page of `coplanc view` for an
//! open document, so that an editor can show it in a webview. An open
//! document has no build, so the page is the task page (the cell at START
//! with START and GOAL).

use std::path::PathBuf;
use std::sync::Arc;

use serde::{Deserialize, Serialize};
use tower_lsp::jsonrpc::{Error, ErrorCode, Result};
use tower_lsp::lsp_types as lsp;

use crate::{Backend, lock, not_open, search_path};

/// The custom request `coplan/view`.
pub const VIEW_METHOD: &str = "coplan/view";

/// Parameters of `coplan/view`.
#[derive(Debug, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ViewParams {
    /// The document.
    pub text_document: lsp::TextDocumentIdentifier,
}

/// The result of `coplan/view`.
#[derive(Debug, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct ViewResult {
    /// The self-contained HTML page (what `coplanc view FILE` writes).
    pub html: String,
    /// The document version the page is of.
    pub version: i32,
}

fn no_page(message: String) -> Error {
    Error {
        code: ErrorCode::InvalidParams,
        message: message.into(),
        data: None,
    }
}

impl Backend {
    /// `coplan/view`.
    pub async fn view(&self, params: ViewParams) -> Result<ViewResult> {
        let uri = params.text_document.uri;
        let (text, path, version) = {
            let docs = lock(&self.state.docs);
            let d = docs.get(&uri).ok_or_else(|| not_open(&uri))?;
            (d.text.clone(), d.path.clone(), d.version)
        };
        let html = task_page(text, path).await?;
        Ok(ViewResult { html, version })
    }
}

/// The task page, made on a thread of its own: the analysis walks the
/// document's tree as deep as the document nests.
async fn task_page(text: Arc<String>, path: Option<PathBuf>) -> Result<String> {
    let (done, result) = tokio::sync::oneshot::channel();
    let work = move || {
        let search = search_path(path.as_deref());
        let page = coplan_view::task_page(&text, path.as_deref(), &search);
        // The receiver is gone when the request was cancelled.
        let _ = done.send(page.map_err(|e| e.to_string()));
    };
    std::thread::Builder::new()
        .name("coplan-view".into())
        .stack_size(coplan_ide::THREAD_STACK)
        .spawn(work)
        .map_err(|e| no_page(format!("no page: {e}")))?;
    match result.await {
        Ok(Ok(html)) => Ok(html),
        Ok(Err(why)) => Err(no_page(format!("no page: {why}"))),
        Err(_) => Err(Error::internal_error()),
    }
}
