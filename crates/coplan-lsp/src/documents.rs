//! The open documents: their newest text and version, the one analysis of
//! that version that every request shares, the last plan, and the edits of
//! `didChange`.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use coplan_driver::diagnostics::LineIndex;
use coplan_ide::Document;
use tokio::sync::OnceCell;
use tower_lsp::lsp_types as lsp;

use crate::convert::{self, Encoding};
use crate::planning::PlanRecord;

/// The analysis of one version, computed by the first request that needs
/// it; every other request of that version waits for the same result.
pub type SharedAnalysis = Arc<OnceCell<Arc<Document>>>;

/// One open document.
#[derive(Debug)]
pub struct DocState {
    pub version: i32,
    pub text: Arc<String>,
    pub path: Option<PathBuf>,
    /// The analysis of `version` (replaced on every change, and when a cell
    /// the analysis may have read changed).
    pub analysis: SharedAnalysis,
    /// The last plan of `version`.
    pub plan: Option<PlanRecord>,
    /// Set to cancel the running plan.
    pub plan_cancel: Option<Arc<AtomicBool>>,
    /// Serialises publications; holds the last version published.
    pub gate: Arc<tokio::sync::Mutex<Option<i32>>>,
}

impl DocState {
    /// A document as opened.
    pub fn new(version: i32, text: String, path: Option<PathBuf>) -> DocState {
        DocState {
            version,
            text: Arc::new(text),
            path,
            analysis: SharedAnalysis::default(),
            plan: None,
            plan_cancel: None,
            gate: Arc::default(),
        }
    }

    /// Forgets the analysis and the plan (the text or the world changed).
    pub fn invalidate(&mut self) {
        self.analysis = SharedAnalysis::default();
        self.plan = None;
    }
}

/// The text after the changes of one `didChange`: a change without a range
/// replaces the whole text, a ranged one (sent by clients that ignore the
/// full-sync capability) replaces its range. Positions outside the text
/// are clamped. Returns the text and whether any change was ranged.
pub fn apply_changes(
    text: &str,
    changes: Vec<lsp::TextDocumentContentChangeEvent>,
    enc: Encoding,
) -> (String, bool) {
    let mut text = text.to_string();
    let mut ranged = false;
    for change in changes {
        match change.range {
            None => text = change.text,
            Some(range) => {
                ranged = true;
                let index = LineIndex::new(&text);
                let start = convert::offset_in(&text, &index, enc, range.start);
                let end = convert::offset_in(&text, &index, enc, range.end).max(start);
                text.replace_range(start..end, &change.text);
            }
        }
    }
    (text, ranged)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn change(
        range: Option<((u32, u32), (u32, u32))>,
        text: &str,
    ) -> lsp::TextDocumentContentChangeEvent {
        lsp::TextDocumentContentChangeEvent {
            range: range.map(|((l0, c0), (l1, c1))| {
                lsp::Range::new(lsp::Position::new(l0, c0), lsp::Position::new(l1, c1))
            }),
            range_length: None,
            text: text.to_string(),
        }
    }

    #[test]
    fn ranged_changes_apply_in_order_and_full_ones_replace() {
        let (t, ranged) = apply_changes(
            "ab\ncd\n",
            vec![
                change(Some(((1, 0), (1, 1))), "X"),
                change(Some(((0, 2), (0, 2))), "!"),
            ],
            Encoding::Utf16,
        );
        assert_eq!(t, "ab!\nXd\n");
        assert!(ranged);
        let (t, ranged) = apply_changes("ab", vec![change(None, "new")], Encoding::Utf16);
        assert_eq!((t.as_str(), ranged), ("new", false));
    }

    #[test]
    fn ranged_changes_count_utf16_and_clamp() {
        // `°` is one UTF-16 unit and two bytes.
        let (t, _) = apply_changes(
            "90°x\n",
            vec![change(Some(((0, 3), (0, 4))), "y")],
            Encoding::Utf16,
        );
        assert_eq!(t, "90°y\n");
        let (t, _) = apply_changes(
            "ab",
            vec![change(Some(((7, 0), (9, 9))), "c")],
            Encoding::Utf8,
        );
        assert_eq!(t, "abc");
        // A UTF-8 column inside a character stays on its boundary.
        let (t, _) = apply_changes(
            "°",
            vec![change(Some(((0, 1), (0, 1))), "c")],
            Encoding::Utf8,
        );
        assert_eq!(t, "c°");
    }
}
