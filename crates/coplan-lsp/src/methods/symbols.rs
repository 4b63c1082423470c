//! `workspace/symbol`: the tasks and cells of the workspace folders and the
//! open documents, matched against the query, at most
//! [`WorkspaceLimits::max_results`](coplan_ide::WorkspaceLimits) in all.

use std::path::PathBuf;

use coplan_driver::diagnostics::LineIndex;
use coplan_ide::{self as ide, WorkspaceLimits};
use tower_lsp::lsp_types as lsp;

use super::{Answer, absolute, range_in};
use crate::{Backend, convert, lock};

/// The workspace folders of `initialize` (`workspaceFolders`, else
/// `rootUri`, else `rootPath`) as directories.
pub(crate) fn workspace_roots(params: &lsp::InitializeParams) -> Vec<PathBuf> {
    if let Some(folders) = params.workspace_folders.as_ref().filter(|f| !f.is_empty()) {
        return folders
            .iter()
            .filter_map(|f| f.uri.to_file_path().ok())
            .collect();
    }
    #[allow(deprecated)] // `rootPath` is what the oldest clients send.
    let root = params
        .root_uri
        .as_ref()
        .and_then(|u| u.to_file_path().ok())
        .or_else(|| params.root_path.as_ref().map(PathBuf::from));
    root.into_iter().collect()
}

#[allow(deprecated)] // `SymbolInformation::deprecated` must be filled in.
fn information(
    s: ide::WorkspaceSymbol,
    uri: lsp::Url,
    range: lsp::Range,
) -> lsp::SymbolInformation {
    lsp::SymbolInformation {
        name: s.name,
        kind: convert::symbol_kind(s.kind),
        tags: None,
        deprecated: None,
        location: lsp::Location::new(uri, range),
        container_name: s.container,
    }
}

impl Backend {
    /// `workspace/symbol`.
    pub(crate) async fn workspace_symbols(
        &self,
        params: lsp::WorkspaceSymbolParams,
    ) -> Answer<Vec<lsp::SymbolInformation>> {
        let limits = WorkspaceLimits::default();
        let query = params.query;
        let enc = self.encoding();
        let open: Vec<lsp::Url> = lock(&self.state.docs).keys().cloned().collect();
        let mut out = Vec::new();
        let mut open_paths = Vec::new();
        for uri in open {
            let Some(doc) = self.document(&uri).await else {
                continue;
            };
            if let Ok(p) = uri.to_file_path() {
                open_paths.push(absolute(&p));
            }
            for s in ide::document_workspace_symbols(&doc, &query) {
                let range = convert::range(&doc, enc, s.span);
                out.push(information(s, uri.clone(), range));
            }
        }
        out.truncate(limits.max_results);
        let roots = lock(&self.state.workspace_roots).clone();
        let left = WorkspaceLimits {
            max_results: limits.max_results - out.len(),
            ..limits
        };
        let files = tokio::task::spawn_blocking(move || {
            let is_open = |p: &std::path::Path| open_paths.contains(&absolute(p));
            ide::workspace_symbols(&roots, &is_open, &query, left)
        })
        .await
        .unwrap_or_default();
        for f in files {
            let Ok(uri) = lsp::Url::from_file_path(absolute(&f.path)) else {
                continue;
            };
            let index = LineIndex::new(&f.text);
            for s in f.symbols {
                let range = range_in(&f.text, &index, enc, s.span);
                out.push(information(s, uri.clone(), range));
            }
        }
        Ok(Some(out))
    }
}
