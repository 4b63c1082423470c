//! The open documents: their newest text and version, the one analysis of
//! that version that every request shares, the last plan, and the edits of
//! `didChange` (incremental sync: the edits since the last analysis are kept
//! as tree-sitter edits, and the next analysis reparses the previous tree
//! with them instead of parsing from scratch).

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use coplan_driver::diagnostics::LineIndex;
use coplan_driver::syntax::tree_sitter::InputEdit;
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
    /// The last analysis of the newest version at its time, whose tree the
    /// next analysis edits (`None`: the next one parses from scratch).
    pub base: Option<Arc<Document>>,
    /// The edits from `base`'s text to `text`, in the order applied.
    pub edits: Vec<InputEdit>,
}

/// What one analysis starts from.
pub struct Source {
    pub text: Arc<String>,
    pub path: Option<PathBuf>,
    /// The previous analysis and the edits since it.
    pub base: Option<(Arc<Document>, Vec<InputEdit>)>,
}

impl Source {
    /// Analyses the text, reparsing the base's tree when there is one.
    pub fn analyse(&self, search: &coplan_driver::world::CellSearchPath) -> Document {
        let path = self.path.as_deref();
        match &self.base {
            Some((base, edits)) => {
                Document::reparsed(base, edits, self.text.as_str(), path, search)
            }
            None => Document::new(self.text.as_str(), path, search),
        }
    }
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
            base: None,
            edits: Vec::new(),
        }
    }

    /// What the analysis of the newest version starts from.
    pub fn source(&self) -> Source {
        Source {
            text: self.text.clone(),
            path: self.path.clone(),
            base: self.base.clone().map(|b| (b, self.edits.clone())),
        }
    }

    /// Takes the changes of one `didChange` (the new version is set by the caller).
    pub fn change(&mut self, changed: Changed) {
        self.text = Arc::new(changed.text);
        if changed.replaced {
            self.base = None;
        }
        if self.base.is_some() {
            self.edits.extend(changed.edits);
        } else {
            self.edits.clear();
        }
        self.invalidate();
    }

    /// Remembers the analysis of `version` as the base of the next one when
    /// it is still the newest version.
    pub fn analysed(&mut self, version: i32, doc: &Arc<Document>) {
        if self.version == version {
            let old = self.base.replace(doc.clone());
            self.edits.clear();
            // Freeing a large tree and AST takes a while: not on the way to
            // the publication.
            if let Some(old) = old {
                std::thread::spawn(move || drop(old));
            }
        }
    }

    /// Forgets the analysis and the plan (the text or the world changed).
    pub fn invalidate(&mut self) {
        self.analysis = SharedAnalysis::default();
        self.plan = None;
    }
}

/// The text after the changes of one `didChange`.
pub struct Changed {
    pub text: String,
    /// Some change replaced the whole text (the edits are relative to it).
    pub replaced: bool,
    /// The ranged changes as tree-sitter edits, in order.
    pub edits: Vec<InputEdit>,
}

/// Applies the changes of one `didChange` in order: a change without a
/// range replaces the whole text, a ranged one replaces its range (in the
/// text after the changes before it). Positions outside the text are
/// clamped, an end before the start is taken as the start.
pub fn apply_changes(
    text: &str,
    changes: Vec<lsp::TextDocumentContentChangeEvent>,
    enc: Encoding,
) -> Changed {
    let mut out = Changed {
        text: text.to_string(),
        replaced: false,
        edits: Vec::new(),
    };
    for change in changes {
        match change.range {
            None => {
                out.text = change.text;
                out.replaced = true;
                out.edits.clear();
            }
            Some(range) => {
                let text = &mut out.text;
                let index = LineIndex::new(text);
                let start = convert::offset_in(text, &index, enc, range.start);
                let end = convert::offset_in(text, &index, enc, range.end).max(start);
                let edit = coplan_driver::syntax::input_edit(text, start, end, &change.text);
                out.edits.push(edit);
                text.replace_range(start..end, &change.text);
            }
        }
    }
    out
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
        let c = apply_changes(
            "ab\ncd\n",
            vec![
                change(Some(((1, 0), (1, 1))), "X"),
                change(Some(((0, 2), (0, 2))), "!"),
            ],
            Encoding::Utf16,
        );
        assert_eq!(c.text, "ab!\nXd\n");
        assert!(!c.replaced);
        assert_eq!(c.edits.len(), 2);
        assert_eq!((c.edits[1].start_byte, c.edits[1].new_end_byte), (2, 3));
        let c = apply_changes("ab", vec![change(None, "new")], Encoding::Utf16);
        assert_eq!((c.text.as_str(), c.replaced), ("new", true));
    }

    #[test]
    fn ranged_changes_count_utf16_and_clamp() {
        // `°` is one UTF-16 unit and two bytes.
        let t = apply_changes(
            "90°x\n",
            vec![change(Some(((0, 3), (0, 4))), "y")],
            Encoding::Utf16,
        );
        assert_eq!(t.text, "90°y\n");
        let t = apply_changes(
            "ab",
            vec![change(Some(((7, 0), (9, 9))), "c")],
            Encoding::Utf8,
        );
        assert_eq!(t.text, "abc");
        // A UTF-8 column inside a character stays on its boundary.
        let t = apply_changes(
            "°",
            vec![change(Some(((0, 1), (0, 1))), "c")],
            Encoding::Utf8,
        );
        assert_eq!(t.text, "c°");
    }
}
