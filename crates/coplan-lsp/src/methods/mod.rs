//! The language server's handlers beyond the core, each in its own file:
//! navigation and reading a task (document links, definition also into the
//! cell file, workspace symbols, document highlight, signature help, inlay
//! hints, selection ranges) and the newer protocol features (pull
//! diagnostics, semantic-token deltas and ranges, code-lens resolve, range
//! formatting). Each converts positions, calls its feature in
//! [`coplan_ide`] and converts the answer; `lib.rs` only delegates to them,
//! and what they remember between requests is in [`MethodState`].

mod definition;
mod highlight;
mod inlay;
pub mod lenses;
mod links;
pub mod pull;
pub mod range_format;
mod selection;
mod signature;
pub(crate) mod symbols;
pub mod tokens;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use coplan_driver::diagnostics::{LineIndex, Span};
use coplan_ide::CellFile;
use tower_lsp::jsonrpc::Result;
use tower_lsp::lsp_types as lsp;

use crate::convert::Encoding;

/// The answer of a request that may have nothing to say.
pub(crate) type Answer<T> = Result<Option<T>>;

/// The LSP position of `offset` in a text other than an open document's.
fn position_in(text: &str, index: &LineIndex, enc: Encoding, offset: usize) -> lsp::Position {
    let lc = index.line_col(text, offset);
    let character = match enc {
        Encoding::Utf16 => lc.column_utf16,
        Encoding::Utf8 => offset.min(text.len()) - index.line_start(lc.line),
    };
    lsp::Position::new(lc.line as u32, character as u32)
}

/// The LSP range of `span` in a text (indexed by `index`) other than an
/// open document's.
fn range_in(text: &str, index: &LineIndex, enc: Encoding, span: Span) -> lsp::Range {
    lsp::Range::new(
        position_in(text, index, enc, span.start),
        position_in(text, index, enc, span.end),
    )
}

/// The URI of a cell file. A cell shipped inside coplan has no file of its
/// own: its text is written once to `$TMPDIR/coplan-cells/<name>.toml`, so
/// that a client can open it (edits there change nothing).
fn cell_uri(cell: &CellFile) -> Option<lsp::Url> {
    let path = match &cell.path {
        Some(p) => absolute(p),
        None => shipped_copy(cell)?,
    };
    lsp::Url::from_file_path(path).ok()
}

fn absolute(path: &Path) -> PathBuf {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}

fn shipped_copy(cell: &CellFile) -> Option<PathBuf> {
    let dir = std::env::temp_dir().join("coplan-cells");
    std::fs::create_dir_all(&dir).ok()?;
    let path = dir.join(format!("{}.toml", cell.name));
    if std::fs::read_to_string(&path).ok().as_deref() != Some(cell.text.as_str()) {
        std::fs::write(&path, &cell.text).ok()?;
    }
    Some(path)
}

/// A location in a cell file.
fn cell_location(cell: &CellFile, enc: Encoding, span: Span) -> Option<lsp::Location> {
    Some(lsp::Location::new(
        cell_uri(cell)?,
        range_in(&cell.text, &LineIndex::new(&cell.text), enc, span),
    ))
}

/// Signature help opens at `(` and moves on at `,`.
pub(crate) fn signature_help_options() -> lsp::SignatureHelpOptions {
    lsp::SignatureHelpOptions {
        trigger_characters: Some(vec!["(".into(), ",".into()]),
        retrigger_characters: None,
        work_done_progress_options: Default::default(),
    }
}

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
