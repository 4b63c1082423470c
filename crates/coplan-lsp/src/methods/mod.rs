//! The handlers of the newer protocol features, each in its own file:
//! pull diagnostics, semantic-token deltas and ranges, code-lens resolve
//! and range formatting. `lib.rs` delegates to them in one line each; what
//! they remember between requests is in [`MethodState`].

pub mod lenses;
pub mod pull;
pub mod range_format;
pub mod tokens;

use std::sync::atomic::{AtomicU64, Ordering};

/// What the handlers here remember between requests.
#[derive(Debug, Default)]
pub struct MethodState {
    pub pull: pull::PullState,
    pub tokens: tokens::TokenCache,
    next_id: AtomicU64,
}

impl MethodState {
    /// A fresh `resultId` (unique in the session).
    pub fn result_id(&self) -> String {
        (self.next_id.fetch_add(1, Ordering::SeqCst) + 1).to_string()
    }
}
