//! `coplan-lsp`: the coplan language server (tower-lsp over stdio).
//!
//! Every handler converts LSP types, calls the IDE layer or the driver
//! ([`coplan_ide`], [`coplan_driver::plan`]) and converts back; the
//! server itself only keeps documents, schedules work and talks the protocol:
//!
//! - **Versions.** tower-lsp runs handlers concurrently and can reorder
//!   notifications (tower-lsp#284). The server uses incremental sync, keeps the
//!   newest version of every document and ignores older ones; analysis runs
//!   after a debounce, in a blocking task, and its result is published only
//!   while its version is still the newest one, under a per-document gate so
//!   that two publications never overtake each other.
//! - **One analysis per version**, shared by the check and every request
//!   of that version (`documents.rs`).
//! - **Planning** on save and on `coplan.planNow` (`planning.rs`); the
//!   commands of code lenses and editors (`commands.rs`).
//! - **Cells change under open tasks**: the server watches `*.toml` and
//!   `*.urdf` files and re-checks every open task when one changes.
//!
//! `docs/lsp.md` lists every capability and setting.

mod commands;
mod config;
mod convert;
mod documents;
mod frames;
mod framing;
mod graph;
mod methods;
mod planning;
mod view;

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

use coplan_driver::world::CellSearchPath;
use coplan_ide::{self as ide, Document};
use tower_lsp::jsonrpc::{Error, ErrorCode, Result};
use tower_lsp::lsp_types as lsp;
use tower_lsp::{Client, LanguageServer, LspService, Server};

use documents::DocState;

pub use config::Config;
use convert::Encoding;
pub use graph::{GRAPH_METHOD, GraphParams, GraphResult};
pub use view::{VIEW_METHOD, ViewParams, ViewResult};

#[derive(Debug, Default)]
struct State {
    docs: Mutex<HashMap<lsp::Url, DocState>>,
    config: Mutex<Config>,
    encoding: Mutex<Option<Encoding>>,
    progress_supported: AtomicBool,
    /// The client refreshes code lenses on `workspace/codeLens/refresh`.
    code_lens_refresh: AtomicBool,
    /// The client shows documents on `window/showDocument`.
    show_document: AtomicBool,
    /// The client takes a dynamic registration of watched files.
    watch_registration: AtomicBool,
    /// The client asked for `$/logTrace` (`trace` other than `off`).
    trace: AtomicBool,
    next_token: AtomicU64,
    /// The workspace folders of `initialize`, searched by `workspace/symbol`.
    workspace_roots: Mutex<Vec<PathBuf>>,
    methods: methods::MethodState,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// The language server.
#[derive(Debug, Clone)]
pub struct Backend {
    client: Client,
    state: Arc<State>,
}

fn not_open(uri: &lsp::Url) -> Error {
    Error {
        code: ErrorCode::InvalidParams,
        message: format!("document `{uri}` is not open").into(),
        data: None,
    }
}

impl Backend {
    /// A server talking to `client`.
    pub fn new(client: Client) -> Backend {
        Backend {
            client,
            state: Arc::new(State::default()),
        }
    }

    fn encoding(&self) -> Encoding {
        lock(&self.state.encoding).unwrap_or(Encoding::Utf16)
    }

    /// The analysed newest version of `uri` (`None`: not open). The first
    /// caller of a version analyses it; the others wait for that analysis.
    async fn document(&self, uri: &lsp::Url) -> Option<Arc<Document>> {
        let (analysis, source, version) = {
            let docs = lock(&self.state.docs);
            let d = docs.get(uri)?;
            (d.analysis.clone(), d.source(), d.version)
        };
        analysis
            .get_or_try_init(|| async {
                let started = std::time::Instant::now();
                let doc = analyse(source).await.ok_or(())?;
                if let Some(d) = lock(&self.state.docs).get_mut(uri) {
                    d.analysed(version, &doc);
                }
                self.trace(format!(
                    "analysed {uri} v{version} in {} ms",
                    started.elapsed().as_millis()
                ))
                .await;
                Ok::<_, ()>(doc)
            })
            .await
            .ok()
            .cloned()
    }

    /// Sends `$/logTrace` when the client asked for a trace.
    async fn trace(&self, message: String) {
        if self.state.trace.load(Ordering::SeqCst) {
            self.client
                .send_notification::<lsp::notification::LogTrace>(lsp::LogTraceParams {
                    message,
                    verbose: None,
                })
                .await;
        }
    }

    /// `$/setTrace`.
    async fn set_trace(&self, params: lsp::SetTraceParams) {
        let on = params.value != lsp::TraceValue::Off;
        self.state.trace.store(on, Ordering::SeqCst);
    }

    fn is_open(&self, uri: &lsp::Url) -> bool {
        lock(&self.state.docs).contains_key(uri)
    }

    /// Analyses `version` of `uri` after `delay` and publishes its
    /// diagnostics if it is still the newest version.
    fn schedule_check(&self, uri: lsp::Url, version: i32, delay: std::time::Duration) {
        let this = self.clone();
        tokio::spawn(async move {
            if !delay.is_zero() {
                tokio::time::sleep(delay).await;
            }
            if !this.is_current(&uri, version) {
                return;
            }
            if this.document(&uri).await.is_some() {
                this.publish(&uri, version).await;
            }
        });
    }

    fn is_current(&self, uri: &lsp::Url, version: i32) -> bool {
        lock(&self.state.docs)
            .get(uri)
            .is_some_and(|d| d.version == version)
    }

    /// Publishes the check (and plan) diagnostics of `version`, unless a
    /// newer version exists or a newer one was published already.
    async fn publish(&self, uri: &lsp::Url, version: i32) {
        if self.state.methods.pull.enabled() {
            return; // the client pulls (`methods/pull.rs`)
        }
        let Some(gate) = lock(&self.state.docs).get(uri).map(|d| d.gate.clone()) else {
            return;
        };
        let mut last = gate.lock().await;
        let diagnostics = {
            let docs = lock(&self.state.docs);
            let Some(d) = docs.get(uri) else { return };
            let Some(doc) = d.analysis.get() else { return };
            if d.version != version || last.is_some_and(|l| l > version) {
                return;
            }
            methods::pull::diagnostics_of(d, doc, self.encoding(), uri)
        };
        self.client
            .publish_diagnostics(uri.clone(), diagnostics, Some(version))
            .await;
        *last = Some(version);
    }

    /// Re-checks the open documents that the changed cell, URDF or
    /// `coplan.toml` files may concern (`methods::pull::affected_by`).
    fn recheck(&self, changes: &[lsp::FileEvent]) {
        let open: Vec<(lsp::Url, i32)> = {
            let mut docs = lock(&self.state.docs);
            let affected = methods::pull::affected_by(&docs, changes);
            docs.iter_mut()
                .filter(|(uri, _)| affected.contains(*uri))
                .map(|(uri, d)| {
                    d.invalidate();
                    (uri.clone(), d.version)
                })
                .collect()
        };
        for (uri, version) in open {
            self.schedule_check(uri, version, std::time::Duration::ZERO);
        }
    }

    /// Registers the watcher of cells, URDFs and `coplan.toml` files.
    async fn register_watchers(&self) {
        let watchers = ["**/*.toml", "**/*.urdf"]
            .into_iter()
            .map(|glob| lsp::FileSystemWatcher {
                glob_pattern: lsp::GlobPattern::String(glob.into()),
                kind: None,
            })
            .collect();
        let options = lsp::DidChangeWatchedFilesRegistrationOptions { watchers };
        let registration = lsp::Registration {
            id: "coplan/watchCells".into(),
            method: "workspace/didChangeWatchedFiles".into(),
            register_options: serde_json::to_value(options).ok(),
        };
        if let Err(e) = self.client.register_capability(vec![registration]).await {
            self.client
                .log_message(
                    lsp::MessageType::WARNING,
                    format!("could not watch cell files ({e}); open tasks are re-checked on their next change only"),
                )
                .await;
        }
    }

    /// Says that a message was not valid UTF-8 (see the framing guard).
    async fn invalid_utf8(&self, params: serde_json::Value) {
        let method = params
            .get("method")
            .and_then(serde_json::Value::as_str)
            .unwrap_or("a message");
        self.client
            .show_message(
                lsp::MessageType::WARNING,
                format!("coplan: {method} was not valid UTF-8; each invalid byte sequence was replaced by U+FFFD"),
            )
            .await;
    }

    /// Answers a message that was not JSON (see the framing guard).
    async fn parse_error(&self) -> Result<()> {
        Err(Error::parse_error())
    }

    /// Answers a message that was JSON but no JSON-RPC message.
    async fn invalid_request(&self) -> Result<()> {
        Err(Error::invalid_request())
    }
}

/// The same cell search path as the CLI: `coplan.toml` files from the
/// document's directory upwards, then the shipped cells. A broken
/// `coplan.toml` leaves only the shipped cells; the task's ENVIRONMENT then
/// gets its diagnostic like any unknown cell.
fn search_path(path: Option<&std::path::Path>) -> CellSearchPath {
    coplan_driver::cell_search_path(path, &[]).unwrap_or_else(|_| CellSearchPath::new())
}

/// Analyses a text on a thread of its own with a known stack
/// ([`ide::THREAD_STACK`]), whatever runtime runs the server.
async fn analyse(source: documents::Source) -> Option<Arc<Document>> {
    let (done, result) = tokio::sync::oneshot::channel();
    let work = move || {
        let doc = source.analyse(&search_path(source.path.as_deref()));
        // The receiver is gone when the request was cancelled.
        let _ = done.send(Arc::new(doc));
    };
    std::thread::Builder::new()
        .name("coplan-analysis".into())
        .stack_size(ide::THREAD_STACK)
        .spawn(work)
        .ok()?;
    // A panic in the analysis drops the sender: no document.
    result.await.ok()
}

fn capabilities(encoding: Encoding, pull: bool) -> lsp::ServerCapabilities {
    lsp::ServerCapabilities {
        position_encoding: Some(match encoding {
            Encoding::Utf8 => lsp::PositionEncodingKind::UTF8,
            Encoding::Utf16 => lsp::PositionEncodingKind::UTF16,
        }),
        text_document_sync: Some(lsp::TextDocumentSyncCapability::Options(
            lsp::TextDocumentSyncOptions {
                open_close: Some(true),
                change: Some(lsp::TextDocumentSyncKind::INCREMENTAL),
                will_save: None,
                will_save_wait_until: None,
                save: Some(lsp::TextDocumentSyncSaveOptions::SaveOptions(
                    lsp::SaveOptions {
                        include_text: Some(false),
                    },
                )),
            },
        )),
        hover_provider: Some(lsp::HoverProviderCapability::Simple(true)),
        definition_provider: Some(lsp::OneOf::Left(true)),
        references_provider: Some(lsp::OneOf::Left(true)),
        rename_provider: Some(lsp::OneOf::Right(lsp::RenameOptions {
            prepare_provider: Some(true),
            work_done_progress_options: Default::default(),
        })),
        completion_provider: Some(lsp::CompletionOptions {
            trigger_characters: Some(vec!["(".into(), ".".into(), ":".into()]),
            ..Default::default()
        }),
        document_symbol_provider: Some(lsp::OneOf::Left(true)),
        folding_range_provider: Some(lsp::FoldingRangeProviderCapability::Simple(true)),
        semantic_tokens_provider: Some(
            lsp::SemanticTokensServerCapabilities::SemanticTokensOptions(
                lsp::SemanticTokensOptions {
                    legend: lsp::SemanticTokensLegend {
                        token_types: convert::TOKEN_TYPES.to_vec(),
                        token_modifiers: convert::TOKEN_MODIFIERS.to_vec(),
                    },
                    full: Some(lsp::SemanticTokensFullOptions::Delta { delta: Some(true) }),
                    range: Some(true),
                    work_done_progress_options: Default::default(),
                },
            ),
        ),
        document_formatting_provider: Some(lsp::OneOf::Left(true)),
        document_range_formatting_provider: Some(lsp::OneOf::Left(true)),
        diagnostic_provider: pull.then(methods::pull::capability),
        code_action_provider: Some(lsp::CodeActionProviderCapability::Options(
            lsp::CodeActionOptions {
                code_action_kinds: Some(vec![lsp::CodeActionKind::QUICKFIX]),
                ..Default::default()
            },
        )),
        code_lens_provider: Some(lsp::CodeLensOptions {
            resolve_provider: Some(true),
        }),
        execute_command_provider: Some(lsp::ExecuteCommandOptions {
            commands: commands::COMMANDS.iter().map(|c| c.to_string()).collect(),
            work_done_progress_options: Default::default(),
        }),
        experimental: Some(
            serde_json::json!({ "coplanGraph": GRAPH_METHOD, "coplanView": VIEW_METHOD }),
        ),
        document_link_provider: Some(lsp::DocumentLinkOptions {
            resolve_provider: Some(false),
            work_done_progress_options: Default::default(),
        }),
        workspace_symbol_provider: Some(lsp::OneOf::Left(true)),
        document_highlight_provider: Some(lsp::OneOf::Left(true)),
        signature_help_provider: Some(methods::signature_help_options()),
        inlay_hint_provider: Some(lsp::OneOf::Left(true)),
        selection_range_provider: Some(lsp::SelectionRangeProviderCapability::Simple(true)),
        ..Default::default()
    }
}

#[tower_lsp::async_trait]
impl LanguageServer for Backend {
    async fn initialize(&self, params: lsp::InitializeParams) -> Result<lsp::InitializeResult> {
        let utf8 = params
            .capabilities
            .general
            .as_ref()
            .and_then(|g| g.position_encodings.as_ref())
            .is_some_and(|e| e.contains(&lsp::PositionEncodingKind::UTF8));
        let encoding = if utf8 {
            Encoding::Utf8
        } else {
            Encoding::Utf16
        };
        *lock(&self.state.encoding) = Some(encoding);
        let progress = params
            .capabilities
            .window
            .as_ref()
            .and_then(|w| w.work_done_progress)
            .unwrap_or(false);
        self.state
            .progress_supported
            .store(progress, Ordering::SeqCst);
        let trace = params.trace.is_some_and(|t| t != lsp::TraceValue::Off);
        self.state.trace.store(trace, Ordering::SeqCst);
        let caps = &params.capabilities;
        let workspace = caps.workspace.as_ref();
        let refresh = workspace
            .and_then(|w| w.code_lens.as_ref())
            .and_then(|c| c.refresh_support)
            .unwrap_or(false);
        self.state
            .code_lens_refresh
            .store(refresh, Ordering::SeqCst);
        let show = caps
            .window
            .as_ref()
            .and_then(|w| w.show_document.as_ref())
            .is_some_and(|s| s.support);
        self.state.show_document.store(show, Ordering::SeqCst);
        let watch = workspace
            .and_then(|w| w.did_change_watched_files.as_ref())
            .and_then(|c| c.dynamic_registration)
            .unwrap_or(false);
        self.state.watch_registration.store(watch, Ordering::SeqCst);
        self.state.methods.pull.configure(caps);
        if let Some(options) = &params.initialization_options {
            lock(&self.state.config).update(options);
        }
        *lock(&self.state.workspace_roots) = methods::symbols::workspace_roots(&params);
        Ok(lsp::InitializeResult {
            capabilities: capabilities(encoding, self.state.methods.pull.enabled()),
            server_info: Some(lsp::ServerInfo {
                name: "coplan-lsp".into(),
                version: Some(env!("CARGO_PKG_VERSION").into()),
            }),
        })
    }

    async fn initialized(&self, _: lsp::InitializedParams) {
        if self.state.watch_registration.load(Ordering::SeqCst) {
            self.register_watchers().await;
        }
    }

    async fn shutdown(&self) -> Result<()> {
        for d in lock(&self.state.docs).values() {
            if let Some(c) = &d.plan_cancel {
                c.store(true, Ordering::SeqCst);
            }
        }
        Ok(())
    }

    async fn did_open(&self, params: lsp::DidOpenTextDocumentParams) {
        let item = params.text_document;
        let path = item.uri.to_file_path().ok();
        let old = lock(&self.state.docs).insert(
            item.uri.clone(),
            DocState::new(item.version, item.text, path),
        );
        if let Some(c) = old.and_then(|d| d.plan_cancel) {
            c.store(true, Ordering::SeqCst);
        }
        self.schedule_check(item.uri, item.version, std::time::Duration::ZERO);
    }

    async fn did_change(&self, params: lsp::DidChangeTextDocumentParams) {
        let uri = params.text_document.uri;
        let version = params.text_document.version;
        let enc = self.encoding();
        {
            let mut docs = lock(&self.state.docs);
            let Some(d) = docs.get_mut(&uri) else { return };
            if version <= d.version {
                return; // reordered or repeated: an older version than we have
            }
            d.change(documents::apply_changes(
                &d.text,
                params.content_changes,
                enc,
            ));
            d.version = version;
            if let Some(c) = d.plan_cancel.take() {
                c.store(true, Ordering::SeqCst);
            }
        }
        let delay = lock(&self.state.config).debounce;
        self.schedule_check(uri, version, delay);
    }

    async fn did_save(&self, params: lsp::DidSaveTextDocumentParams) {
        // The run reports through diagnostics, progress and `coplan/planStatus`.
        let _ = self.start_plan(params.text_document.uri, true).await;
    }

    async fn did_close(&self, params: lsp::DidCloseTextDocumentParams) {
        let uri = params.text_document.uri;
        let removed = lock(&self.state.docs).remove(&uri);
        if let Some(d) = removed {
            if let Some(c) = d.plan_cancel {
                c.store(true, Ordering::SeqCst);
            }
            let _gate = d.gate.lock().await;
            if !self.state.methods.pull.enabled() {
                self.client.publish_diagnostics(uri, Vec::new(), None).await;
            }
        }
    }

    async fn did_change_configuration(&self, params: lsp::DidChangeConfigurationParams) {
        lock(&self.state.config).update(&params.settings);
    }

    async fn did_change_watched_files(&self, params: lsp::DidChangeWatchedFilesParams) {
        let changes: Vec<lsp::FileEvent> = params
            .changes
            .into_iter()
            .filter(|c| c.uri.path().ends_with(".toml") || c.uri.path().ends_with(".urdf"))
            .collect();
        if !changes.is_empty() {
            self.recheck(&changes);
            self.refresh_pulled_diagnostics().await;
        }
    }

    async fn execute_command(
        &self,
        params: lsp::ExecuteCommandParams,
    ) -> Result<Option<serde_json::Value>> {
        self.run_command(params).await
    }

    async fn hover(&self, params: lsp::HoverParams) -> Result<Option<lsp::Hover>> {
        let p = params.text_document_position_params;
        let Some(doc) = self.document(&p.text_document.uri).await else {
            return Ok(None);
        };
        let enc = self.encoding();
        let offset = convert::offset(&doc, enc, p.position);
        Ok(ide::hover(&doc, offset).map(|h| lsp::Hover {
            contents: lsp::HoverContents::Markup(lsp::MarkupContent {
                kind: lsp::MarkupKind::Markdown,
                value: h.markdown,
            }),
            range: Some(convert::range(&doc, enc, h.span)),
        }))
    }

    async fn goto_definition(
        &self,
        params: lsp::GotoDefinitionParams,
    ) -> Result<Option<lsp::GotoDefinitionResponse>> {
        self.definition(params).await
    }

    async fn document_link(
        &self,
        p: lsp::DocumentLinkParams,
    ) -> Result<Option<Vec<lsp::DocumentLink>>> {
        self.links(p).await
    }

    async fn symbol(
        &self,
        p: lsp::WorkspaceSymbolParams,
    ) -> Result<Option<Vec<lsp::SymbolInformation>>> {
        self.workspace_symbols(p).await
    }

    async fn document_highlight(
        &self,
        p: lsp::DocumentHighlightParams,
    ) -> Result<Option<Vec<lsp::DocumentHighlight>>> {
        self.highlights(p).await
    }

    async fn signature_help(
        &self,
        p: lsp::SignatureHelpParams,
    ) -> Result<Option<lsp::SignatureHelp>> {
        self.signature(p).await
    }

    async fn inlay_hint(&self, p: lsp::InlayHintParams) -> Result<Option<Vec<lsp::InlayHint>>> {
        self.inlays(p).await
    }

    async fn selection_range(
        &self,
        p: lsp::SelectionRangeParams,
    ) -> Result<Option<Vec<lsp::SelectionRange>>> {
        self.selections(p).await
    }

    async fn references(&self, params: lsp::ReferenceParams) -> Result<Option<Vec<lsp::Location>>> {
        let p = params.text_document_position;
        let uri = p.text_document.uri;
        let Some(doc) = self.document(&uri).await else {
            return Ok(None);
        };
        let enc = self.encoding();
        let offset = convert::offset(&doc, enc, p.position);
        let spans = ide::references(&doc, offset, params.context.include_declaration);
        Ok(Some(
            spans
                .into_iter()
                .map(|s| lsp::Location::new(uri.clone(), convert::range(&doc, enc, s)))
                .collect(),
        ))
    }

    async fn prepare_rename(
        &self,
        params: lsp::TextDocumentPositionParams,
    ) -> Result<Option<lsp::PrepareRenameResponse>> {
        let Some(doc) = self.document(&params.text_document.uri).await else {
            return Ok(None);
        };
        let enc = self.encoding();
        let offset = convert::offset(&doc, enc, params.position);
        Ok(ide::prepare_rename(&doc, offset)
            .map(|s| lsp::PrepareRenameResponse::Range(convert::range(&doc, enc, s))))
    }

    async fn rename(&self, params: lsp::RenameParams) -> Result<Option<lsp::WorkspaceEdit>> {
        let p = params.text_document_position;
        let uri = p.text_document.uri;
        let doc = self.document(&uri).await.ok_or_else(|| not_open(&uri))?;
        let enc = self.encoding();
        let offset = convert::offset(&doc, enc, p.position);
        let edits = ide::rename(&doc, offset, &params.new_name).map_err(|e| Error {
            code: ErrorCode::InvalidParams,
            message: e.to_string().into(),
            data: None,
        })?;
        let mut changes = HashMap::new();
        changes.insert(uri, convert::edits(&doc, enc, &edits));
        Ok(Some(lsp::WorkspaceEdit::new(changes)))
    }

    async fn completion(
        &self,
        params: lsp::CompletionParams,
    ) -> Result<Option<lsp::CompletionResponse>> {
        let p = params.text_document_position;
        let Some(doc) = self.document(&p.text_document.uri).await else {
            return Ok(None);
        };
        let enc = self.encoding();
        let offset = convert::offset(&doc, enc, p.position);
        let items = ide::completions(&doc, offset)
            .into_iter()
            .map(|c| lsp::CompletionItem {
                label: c.label,
                kind: Some(convert::completion_kind(c.kind)),
                detail: c.detail,
                ..Default::default()
            })
            .collect();
        Ok(Some(lsp::CompletionResponse::Array(items)))
    }

    async fn document_symbol(
        &self,
        params: lsp::DocumentSymbolParams,
    ) -> Result<Option<lsp::DocumentSymbolResponse>> {
        let Some(doc) = self.document(&params.text_document.uri).await else {
            return Ok(None);
        };
        let enc = self.encoding();
        let symbols = ide::document_symbols(&doc)
            .iter()
            .map(|s| convert::document_symbol(&doc, enc, s))
            .collect();
        Ok(Some(lsp::DocumentSymbolResponse::Nested(symbols)))
    }

    async fn folding_range(
        &self,
        params: lsp::FoldingRangeParams,
    ) -> Result<Option<Vec<lsp::FoldingRange>>> {
        let Some(doc) = self.document(&params.text_document.uri).await else {
            return Ok(None);
        };
        Ok(Some(
            ide::folding_ranges(&doc)
                .into_iter()
                .map(|f| lsp::FoldingRange {
                    start_line: f.start_line as u32,
                    start_character: None,
                    end_line: f.end_line as u32,
                    end_character: None,
                    kind: Some(match f.kind {
                        ide::FoldKind::Comment => lsp::FoldingRangeKind::Comment,
                        ide::FoldKind::Region => lsp::FoldingRangeKind::Region,
                    }),
                    collapsed_text: None,
                })
                .collect(),
        ))
    }

    async fn semantic_tokens_full(
        &self,
        params: lsp::SemanticTokensParams,
    ) -> Result<Option<lsp::SemanticTokensResult>> {
        self.tokens_full(params).await
    }

    async fn semantic_tokens_full_delta(
        &self,
        params: lsp::SemanticTokensDeltaParams,
    ) -> Result<Option<lsp::SemanticTokensFullDeltaResult>> {
        self.tokens_delta(params).await
    }

    async fn semantic_tokens_range(
        &self,
        params: lsp::SemanticTokensRangeParams,
    ) -> Result<Option<lsp::SemanticTokensRangeResult>> {
        self.tokens_range(params).await
    }

    async fn formatting(
        &self,
        params: lsp::DocumentFormattingParams,
    ) -> Result<Option<Vec<lsp::TextEdit>>> {
        self.format_document(params).await
    }

    async fn range_formatting(
        &self,
        params: lsp::DocumentRangeFormattingParams,
    ) -> Result<Option<Vec<lsp::TextEdit>>> {
        self.format_range(params).await
    }

    async fn diagnostic(
        &self,
        params: lsp::DocumentDiagnosticParams,
    ) -> Result<lsp::DocumentDiagnosticReportResult> {
        self.pull_document(params).await
    }

    async fn workspace_diagnostic(
        &self,
        params: lsp::WorkspaceDiagnosticParams,
    ) -> Result<lsp::WorkspaceDiagnosticReportResult> {
        self.pull_workspace(params).await
    }

    async fn code_action(
        &self,
        params: lsp::CodeActionParams,
    ) -> Result<Option<lsp::CodeActionResponse>> {
        let uri = params.text_document.uri;
        let Some(doc) = self.document(&uri).await else {
            return Ok(None);
        };
        let enc = self.encoding();
        let span = convert::span(&doc, enc, params.range);
        let actions = ide::code_actions(&doc, span)
            .into_iter()
            .map(|a| {
                let mut changes = HashMap::new();
                changes.insert(uri.clone(), convert::edits(&doc, enc, &a.edits));
                let diagnostics = a
                    .diagnostic
                    .and_then(|i| doc.diagnostics().get(i))
                    .map(|d| vec![convert::diagnostic(&doc, enc, &uri, d)]);
                lsp::CodeActionOrCommand::CodeAction(lsp::CodeAction {
                    title: a.title,
                    kind: Some(lsp::CodeActionKind::QUICKFIX),
                    diagnostics,
                    edit: Some(lsp::WorkspaceEdit::new(changes)),
                    command: None,
                    is_preferred: Some(a.preferred),
                    disabled: None,
                    data: None,
                })
            })
            .collect();
        Ok(Some(actions))
    }

    async fn code_lens(&self, params: lsp::CodeLensParams) -> Result<Option<Vec<lsp::CodeLens>>> {
        self.lenses(params).await
    }

    async fn code_lens_resolve(&self, lens: lsp::CodeLens) -> Result<lsp::CodeLens> {
        self.resolve_lens(lens).await
    }
}

/// How a session ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ending {
    /// `shutdown` came before `exit` (or the end of the input): exit code 0.
    AfterShutdown,
    /// `exit` or the end of the input without `shutdown`: exit code 1.
    WithoutShutdown,
}

impl Ending {
    /// The process exit code the protocol prescribes.
    pub fn exit_code(self) -> u8 {
        match self {
            Ending::AfterShutdown => 0,
            Ending::WithoutShutdown => 1,
        }
    }
}

/// Serves LSP on `input`/`output` until the client exits.
pub async fn serve<I, O>(input: I, output: O) -> Ending
where
    I: tokio::io::AsyncRead + Unpin + Send + 'static,
    O: tokio::io::AsyncWrite,
{
    let (service, socket) = LspService::build(Backend::new)
        .custom_method(GRAPH_METHOD, Backend::graph)
        .custom_method(VIEW_METHOD, Backend::view)
        .custom_method(framing::PARSE_ERROR, Backend::parse_error)
        .custom_method(framing::INVALID_REQUEST, Backend::invalid_request)
        .custom_method(framing::INVALID_UTF8, Backend::invalid_utf8)
        .custom_method("$/setTrace", Backend::set_trace)
        .finish();
    let (guarded, server_input) = tokio::io::duplex(1 << 16);
    let session = Arc::new(framing::Session::default());
    let guard = tokio::spawn(framing::guard(input, guarded, session.clone()));
    Server::new(server_input, output, socket)
        .serve(service)
        .await;
    guard.abort();
    if session.shutdown.load(Ordering::SeqCst) {
        Ending::AfterShutdown
    } else {
        Ending::WithoutShutdown
    }
}

/// Serves LSP over standard input and output (the `coplan-lsp` binary and
/// `coplanc lsp`).
pub fn run_stdio() -> std::io::Result<Ending> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        // Requests walk the documents' trees on the workers too.
        .thread_stack_size(ide::THREAD_STACK)
        .enable_all()
        .build()?;
    let ending = runtime.block_on(serve(tokio::io::stdin(), tokio::io::stdout()));
    // Reading stdin blocks a thread that would keep a normal shutdown waiting
    // for input that never comes; running plans notice their cancel flag.
    runtime.shutdown_background();
    Ok(ending)
}
