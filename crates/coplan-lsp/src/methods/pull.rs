//! Pull diagnostics: `textDocument/diagnostic` and `workspace/diagnostic`.
//!
//! A client that announces `textDocument.diagnostic` and
//! `workspace.diagnostics.refreshSupport` pulls: the server then never
//! pushes `publishDiagnostics` (one source of diagnostics, not two), and
//! asks for a new pull with `workspace/diagnostic/refresh` where the client
//! cannot know that diagnostics changed: after a plan, and after a cell file
//! changed. The server announces `diagnosticProvider` only to such a
//! client; one without refresh support (Neovim 0.11 pulls but has no handler
//! for the refresh) is not offered pulls and gets pushed diagnostics as
//! before. A report is
//! `unchanged` when the client's `previousResultId` is the id of the last
//! report of that document and the analysis and diagnostics are still the
//! same ones; every other pull gets a full report with a new id.

use std::collections::{HashMap, HashSet};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use coplan_ide::Document;
use tower_lsp::jsonrpc::Result;
use tower_lsp::lsp_types as lsp;

use crate::documents::DocState;
use crate::{Backend, convert, lock};

/// The pull mode of the session and the last report of every document.
#[derive(Debug, Default)]
pub struct PullState {
    /// The client pulls diagnostics (nothing is pushed).
    enabled: AtomicBool,
    reports: Mutex<HashMap<lsp::Url, Report>>,
}

/// The last full report sent for a document.
#[derive(Debug)]
struct Report {
    id: String,
    /// The analysis it was made from (kept, so that identity means "same").
    doc: Arc<Document>,
    items: Vec<lsp::Diagnostic>,
}

impl PullState {
    /// Reads the client's capabilities: pull mode needs pull support and
    /// `workspace/diagnostic/refresh`, without which a plan's outcome or a
    /// cell change could not reach the client.
    pub fn configure(&self, caps: &lsp::ClientCapabilities) {
        let pull = caps
            .text_document
            .as_ref()
            .is_some_and(|t| t.diagnostic.is_some());
        let refresh = caps
            .workspace
            .as_ref()
            .and_then(|w| w.diagnostic.as_ref())
            .and_then(|d| d.refresh_support)
            .unwrap_or(false);
        self.enabled.store(pull && refresh, Ordering::SeqCst);
    }

    /// True when the client pulls: the server must not push.
    pub fn enabled(&self) -> bool {
        self.enabled.load(Ordering::SeqCst)
    }
}

/// The `diagnosticProvider` capability: tasks depend on cell files, and
/// every open task is reported by `workspace/diagnostic`.
pub fn capability() -> lsp::DiagnosticServerCapabilities {
    lsp::DiagnosticServerCapabilities::Options(lsp::DiagnosticOptions {
        identifier: Some("coplan".into()),
        inter_file_dependencies: true,
        workspace_diagnostics: true,
        work_done_progress_options: Default::default(),
    })
}

/// The check diagnostics of `doc` (the newest version of `d`) and those of
/// the plan of that version, as LSP diagnostics.
pub fn diagnostics_of(
    d: &DocState,
    doc: &Document,
    enc: convert::Encoding,
    uri: &lsp::Url,
) -> Vec<lsp::Diagnostic> {
    let mut out: Vec<lsp::Diagnostic> = doc
        .diagnostics()
        .iter()
        .map(|x| convert::diagnostic(doc, enc, uri, x))
        .collect();
    if let Some(plan) = d.plan.as_ref().filter(|p| p.version == d.version) {
        out.extend(
            plan.diagnostics
                .iter()
                .map(|x| convert::diagnostic(doc, enc, uri, x)),
        );
    }
    out
}

/// The open documents whose analysis a change of `changes` may alter: for
/// a cell file (`<Name>.toml`) that is some open task's ENVIRONMENT, the
/// tasks of that cell; for any other file (`coplan.toml`, a URDF, a robot
/// file a cell refers to) every open task.
pub fn affected_by(
    docs: &HashMap<lsp::Url, DocState>,
    changes: &[lsp::FileEvent],
) -> HashSet<lsp::Url> {
    let environments: HashMap<&lsp::Url, Option<String>> =
        docs.iter().map(|(uri, d)| (uri, environment(d))).collect();
    let mut out = HashSet::new();
    for change in changes {
        let path = change.uri.path();
        let stem = path
            .rsplit('/')
            .next()
            .and_then(|f| f.strip_suffix(".toml"));
        let is_cell = stem.is_some_and(|s| environments.values().any(|e| e.as_deref() == Some(s)));
        for (uri, env) in &environments {
            // A task whose ENVIRONMENT is not known yet is rechecked in any case.
            if !is_cell || env.is_none() || env.as_deref() == stem {
                out.insert((*uri).clone());
            }
        }
    }
    out
}

/// The ENVIRONMENT name of the last analysis of `d`.
fn environment(d: &DocState) -> Option<String> {
    let doc = d.analysis.get().or(d.base.as_ref())?;
    Some(doc.analysis().parse.ast.environment.as_ref()?.text.clone())
}

impl Backend {
    /// Asks a pulling client to pull again (diagnostics changed without an
    /// edit of the client's), without waiting for its answer.
    pub(crate) async fn refresh_pulled_diagnostics(&self) {
        if self.state.methods.pull.enabled() {
            let client = self.client.clone();
            tokio::spawn(async move {
                let _ = client.workspace_diagnostic_refresh().await;
            });
        }
    }

    /// The report of `uri` against `previous`: `Ok(id)` when unchanged,
    /// `Err((id, items))` for a full report; `None` when not open.
    async fn report(
        &self,
        uri: &lsp::Url,
        previous: Option<&str>,
    ) -> Option<std::result::Result<String, (String, Vec<lsp::Diagnostic>)>> {
        let doc = self.document(uri).await?;
        let enc = self.encoding();
        let items = {
            let docs = lock(&self.state.docs);
            diagnostics_of(docs.get(uri)?, &doc, enc, uri)
        };
        let methods = &self.state.methods;
        let mut reports = lock(&methods.pull.reports);
        if let Some(last) = reports.get(uri) {
            if previous == Some(last.id.as_str())
                && Arc::ptr_eq(&last.doc, &doc)
                && last.items == items
            {
                return Some(Ok(last.id.clone()));
            }
        }
        let id = methods.result_id();
        let report = Report {
            id: id.clone(),
            doc,
            items: items.clone(),
        };
        reports.insert(uri.clone(), report);
        Some(Err((id, items)))
    }

    /// `textDocument/diagnostic`.
    pub(crate) async fn pull_document(
        &self,
        params: lsp::DocumentDiagnosticParams,
    ) -> Result<lsp::DocumentDiagnosticReportResult> {
        let uri = params.text_document.uri;
        let report = match self
            .report(&uri, params.previous_result_id.as_deref())
            .await
        {
            Some(Ok(id)) => lsp::DocumentDiagnosticReport::Unchanged(
                lsp::RelatedUnchangedDocumentDiagnosticReport {
                    related_documents: None,
                    unchanged_document_diagnostic_report: lsp::UnchangedDocumentDiagnosticReport {
                        result_id: id,
                    },
                },
            ),
            Some(Err((id, items))) => full(Some(id), items),
            None => full(None, Vec::new()),
        };
        Ok(lsp::DocumentDiagnosticReportResult::Report(report))
    }

    /// `workspace/diagnostic`: a report of every open task.
    pub(crate) async fn pull_workspace(
        &self,
        params: lsp::WorkspaceDiagnosticParams,
    ) -> Result<lsp::WorkspaceDiagnosticReportResult> {
        let previous: HashMap<lsp::Url, String> = params
            .previous_result_ids
            .into_iter()
            .map(|p| (p.uri, p.value))
            .collect();
        let open: Vec<lsp::Url> = lock(&self.state.docs).keys().cloned().collect();
        let mut items = Vec::new();
        for uri in open {
            let version = lock(&self.state.docs)
                .get(&uri)
                .map(|d| i64::from(d.version));
            let report = match self
                .report(&uri, previous.get(&uri).map(String::as_str))
                .await
            {
                Some(Ok(id)) => lsp::WorkspaceDocumentDiagnosticReport::Unchanged(
                    lsp::WorkspaceUnchangedDocumentDiagnosticReport {
                        uri,
                        version,
                        unchanged_document_diagnostic_report:
                            lsp::UnchangedDocumentDiagnosticReport { result_id: id },
                    },
                ),
                Some(Err((id, diagnostics))) => lsp::WorkspaceDocumentDiagnosticReport::Full(
                    lsp::WorkspaceFullDocumentDiagnosticReport {
                        uri,
                        version,
                        full_document_diagnostic_report: lsp::FullDocumentDiagnosticReport {
                            result_id: Some(id),
                            items: diagnostics,
                        },
                    },
                ),
                None => continue,
            };
            items.push(report);
        }
        Ok(lsp::WorkspaceDiagnosticReportResult::Report(
            lsp::WorkspaceDiagnosticReport { items },
        ))
    }
}

fn full(result_id: Option<String>, items: Vec<lsp::Diagnostic>) -> lsp::DocumentDiagnosticReport {
    lsp::DocumentDiagnosticReport::Full(lsp::RelatedFullDocumentDiagnosticReport {
        related_documents: None,
        full_document_diagnostic_report: lsp::FullDocumentDiagnosticReport { result_id, items },
    })
}
