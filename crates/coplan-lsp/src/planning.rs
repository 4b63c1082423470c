//! Planning a document: on save (when `planOnSave` is on) and on the
//! command `coplan.planNow`. A run plans the newest version in a blocking
//! task, reports `$/progress` when the client supports it (without waiting
//! for the client longer than [`PROGRESS_CREATE_TIMEOUT`]), sends
//! `coplan/planStatus` when it starts and ends, and publishes the outcome
//! with the document's diagnostics, then asks the client to refresh its code
//! lenses. A change of the document cancels the run; a cancelled or stale
//! outcome is never published.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use coplan_driver::diagnostics::Diagnostic;
use coplan_driver::plan::{self, PlanOptions, PlanOutcome};
use serde::{Deserialize, Serialize};
use tower_lsp::lsp_types::{self as lsp, notification, request};

use crate::{Backend, lock, search_path};

/// How long a run waits for the client to accept its progress token before
/// it plans without progress reports.
const PROGRESS_CREATE_TIMEOUT: Duration = Duration::from_secs(5);

/// Where a plan stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PlanState {
    /// Running.
    Planning,
    /// Finished with an outcome.
    Done,
    /// Stopped because the document changed.
    Cancelled,
}

/// The outcome of one plan of one version.
#[derive(Clone, Debug)]
pub struct PlanRecord {
    pub version: i32,
    pub diagnostics: Vec<Diagnostic>,
    pub summary: String,
    /// True: a path was found; false: the planner failed; `None`: the task
    /// was not planned (errors, outside the planner's class) or cancelled.
    pub ok: Option<bool>,
    /// The kinematic state a found path starts in (for inlay hints).
    pub start_state: Option<String>,
}

/// The params of `coplan/planStatus`, and the result of the commands
/// `coplan.planNow` and `coplan.showPlan`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanStatusParams {
    pub uri: lsp::Url,
    pub version: i32,
    pub state: PlanState,
    pub ok: Option<bool>,
    pub summary: String,
}

/// The server's notification `coplan/planStatus`.
#[derive(Debug)]
pub enum PlanStatus {}

impl notification::Notification for PlanStatus {
    type Params = PlanStatusParams;
    const METHOD: &'static str = "coplan/planStatus";
}

impl PlanRecord {
    fn from_outcome(version: i32, outcome: &PlanOutcome) -> PlanRecord {
        PlanRecord {
            version,
            diagnostics: outcome.diagnostics(),
            summary: outcome.summary(),
            ok: match outcome {
                PlanOutcome::Planned(_) => Some(true),
                PlanOutcome::Failed { .. } => Some(false),
                _ => None,
            },
            start_state: match outcome {
                PlanOutcome::Planned(r) => r.kinematic_states.first().cloned(),
                _ => None,
            },
        }
    }

    /// The record as a status of `uri`.
    pub fn status(&self, uri: &lsp::Url) -> PlanStatusParams {
        PlanStatusParams {
            uri: uri.clone(),
            version: self.version,
            state: PlanState::Done,
            ok: self.ok,
            summary: self.summary.clone(),
        }
    }
}

impl Backend {
    /// Plans the newest version of `uri` in the background and returns the
    /// status it ended with (`None`: the document is not open). With
    /// `on_save`, only when `planOnSave` is on.
    pub(crate) async fn start_plan(
        &self,
        uri: lsp::Url,
        on_save: bool,
    ) -> Option<tokio::task::JoinHandle<PlanStatusParams>> {
        let config = lock(&self.state.config).clone();
        if on_save && !config.plan_on_save {
            return None;
        }
        let cancel = Arc::new(AtomicBool::new(false));
        let (version, text, path) = {
            let mut docs = lock(&self.state.docs);
            let d = docs.get_mut(&uri)?;
            if let Some(old) = d.plan_cancel.replace(cancel.clone()) {
                old.store(true, Ordering::SeqCst);
            }
            (d.version, d.text.clone(), d.path.clone())
        };
        let this = self.clone();
        Some(tokio::spawn(async move {
            this.send_status(PlanStatusParams {
                uri: uri.clone(),
                version,
                state: PlanState::Planning,
                ok: None,
                summary: "planning".into(),
            })
            .await;
            let options = PlanOptions {
                time_budget: config.plan_time_budget,
                seed: config.plan_seed,
                // As `coplanc plan` plans: the search on every core.
                threads: coplan_driver::parallel::all_cores(),
                ..PlanOptions::default()
            };
            let flag = cancel.clone();
            let run = tokio::task::spawn_blocking(move || {
                plan::plan_source_in_project(
                    &text,
                    path.as_deref(),
                    &search_path(path.as_deref()),
                    &options,
                    &flag,
                )
            });
            let token = this.begin_progress(&uri).await;
            let outcome = run.await.unwrap_or(PlanOutcome::Cancelled);
            let cancelled =
                cancel.load(Ordering::SeqCst) || matches!(outcome, PlanOutcome::Cancelled);
            let record = PlanRecord::from_outcome(version, &outcome);
            let mut status = record.status(&uri);
            if cancelled {
                status.state = PlanState::Cancelled;
                status.ok = None;
                status.summary = "planning cancelled: the document changed".into();
            }
            this.end_progress(token, status.summary.clone()).await;
            this.send_status(status.clone()).await;
            if cancelled || !this.is_current(&uri, version) {
                return status;
            }
            {
                let mut docs = lock(&this.state.docs);
                let Some(d) = docs.get_mut(&uri) else {
                    return status;
                };
                d.plan = Some(record);
            }
            if this.document(&uri).await.is_some() {
                this.publish(&uri, version).await;
                this.refresh_pulled_diagnostics().await;
            }
            if this.state.code_lens_refresh.load(Ordering::SeqCst) {
                let _ = this.client.code_lens_refresh().await;
            }
            status
        }))
    }

    /// The last plan of the newest version of `uri`.
    pub(crate) fn last_plan(&self, uri: &lsp::Url) -> Option<PlanStatusParams> {
        let docs = lock(&self.state.docs);
        let d = docs.get(uri)?;
        d.plan
            .as_ref()
            .filter(|p| p.version == d.version)
            .map(|p| p.status(uri))
    }

    async fn send_status(&self, status: PlanStatusParams) {
        self.client.send_notification::<PlanStatus>(status).await;
    }

    async fn begin_progress(&self, uri: &lsp::Url) -> Option<lsp::NumberOrString> {
        if !self.state.progress_supported.load(Ordering::SeqCst) {
            return None;
        }
        let n = self.state.next_token.fetch_add(1, Ordering::SeqCst);
        let token = lsp::NumberOrString::String(format!("coplan/plan/{n}"));
        let created = tokio::time::timeout(
            PROGRESS_CREATE_TIMEOUT,
            self.client.send_request::<request::WorkDoneProgressCreate>(
                lsp::WorkDoneProgressCreateParams {
                    token: token.clone(),
                },
            ),
        )
        .await;
        if !matches!(created, Ok(Ok(()))) {
            return None;
        }
        let name = uri
            .to_file_path()
            .ok()
            .and_then(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
            .unwrap_or_else(|| "task".into());
        self.client
            .send_notification::<notification::Progress>(lsp::ProgressParams {
                token: token.clone(),
                value: lsp::ProgressParamsValue::WorkDone(lsp::WorkDoneProgress::Begin(
                    lsp::WorkDoneProgressBegin {
                        title: format!("Planning {name}"),
                        cancellable: Some(false),
                        message: None,
                        percentage: None,
                    },
                )),
            })
            .await;
        Some(token)
    }

    async fn end_progress(&self, token: Option<lsp::NumberOrString>, message: String) {
        let Some(token) = token else { return };
        self.client
            .send_notification::<notification::Progress>(lsp::ProgressParams {
                token,
                value: lsp::ProgressParamsValue::WorkDone(lsp::WorkDoneProgress::End(
                    lsp::WorkDoneProgressEnd {
                        message: Some(message),
                    },
                )),
            })
            .await;
    }
}
