//! IDE features over byte offsets: everything the language server shows.
//!
//! The language server converts LSP positions to byte offsets, calls one of
//! these functions with a [`Document`], and converts the answer back; none of
//! the logic of hover texts, navigation targets, completion, outlines,
//! semantic tokens, code actions, code lenses or the graph view lives in the
//! protocol layer. Nothing here knows `lsp_types`, and nothing panics on any
//! text or offset: offsets outside the text or inside a character are
//! clamped.
//!
//! A [`Document`] is one analysed version of a task text: the text, its
//! [`LineIndex`], the [`Analysis`] of `check` (syntax, then semantics against
//! the task's cell found through the CLI's search path) and the index of
//! every name occurrence that semantic analysis resolved
//! ([`coplan_sema::occurrences`]). Keywords, selectors, functions and units
//! come from the vocabulary table [`coplan_syntax::builtins`].

mod actions;
mod cell_file;
mod complete;
mod docs;
mod goto;
mod graph_view;
mod highlight;
mod hover;
mod inlay;
mod links;
mod navigate;
mod outline;
mod selection;
mod signature;
mod symbols;
mod tokens;
mod workspace;

use std::path::Path;

use coplan_diagnostics::{Diagnostic, LineIndex, Span};
use coplan_world::CellSearchPath;

use coplan_driver::Analysis;

pub use actions::{CodeAction, CodeLens, LensCommand, code_actions, code_lenses};
pub use cell_file::{CellFile, cell_file};
pub use complete::{CompletionItem, CompletionKind, completions};
pub use docs::{KeywordDoc, keyword_doc, selector_doc};
pub use goto::{Target, goto_definition};
pub use graph_view::{GraphView, graph_view};
pub use highlight::{Highlight, HighlightKind, document_highlights};
pub use hover::{Hover, hover};
pub use inlay::{InlayHint, InlayKind, inlay_hints};
pub use links::{DocumentLink, document_links};
pub use navigate::{RenameError, definition, prepare_rename, references, rename};
pub use outline::{
    DocumentSymbol, FoldKind, FoldingRange, SymbolKind, document_symbols, folding_ranges,
};
pub use selection::selection_ranges;
pub use signature::{Parameter, SignatureHelp, signature_help};
pub use symbols::{NameKind, Occurrence};
pub use tokens::{SemanticToken, TokenKind, TokenModifier, semantic_tokens};
pub use workspace::{
    SymbolFile, WorkspaceLimits, WorkspaceSymbol, document_workspace_symbols, matches_query,
    workspace_symbols,
};

/// The stack for a thread that analyses documents or answers requests on
/// them. Every tree walk is bounded by the parser's nesting limit
/// (`coplan_syntax::ast::MAX_NESTING`): at that bound the deepest phase
/// needs well under 1 MiB even in a debug build (see `docs/benchmarks.md`),
/// so 8 MiB (a main thread's default) leaves a wide margin where a 2 MiB
/// default (tokio's threads) would leave a narrow one.
pub const THREAD_STACK: usize = 8 << 20;

/// A replacement of `span` (byte offsets in the document's text) by `new_text`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TextEdit {
    /// What to replace.
    pub span: Span,
    /// The new text.
    pub new_text: String,
}

/// One analysed version of a task text.
#[derive(Debug)]
pub struct Document {
    text: String,
    line_index: LineIndex,
    analysis: Analysis,
    index: symbols::Index,
    tokens: Vec<tokens::Lexeme>,
    /// The cell search path the ENVIRONMENT was looked up in.
    search: CellSearchPath,
}

impl Document {
    /// Analyses `text`. `path` (when the document is a file) adds the task's
    /// directory and its `coplan.toml` to `search` for finding the
    /// ENVIRONMENT, exactly as `coplanc check` does.
    pub fn new(text: impl Into<String>, path: Option<&Path>, search: &CellSearchPath) -> Document {
        let text = text.into();
        let analysis = coplan_driver::check_source_at(&text, path, search);
        Document::of_analysis(text, analysis, cell_file::task_search_path(path, search))
    }

    /// Analyses `text`, the text of `previous` after `edits` (tree-sitter
    /// edits in the order they were applied): the previous tree is edited
    /// and reparsed instead of parsing from scratch; the result is the same
    /// as [`Document::new`]'s.
    pub fn reparsed(
        previous: &Document,
        edits: &[coplan_syntax::tree_sitter::InputEdit],
        text: impl Into<String>,
        path: Option<&Path>,
        search: &CellSearchPath,
    ) -> Document {
        let text = text.into();
        let parse = coplan_syntax::reparse(&previous.analysis.parse, edits, &text);
        let analysis = coplan_driver::check_parse_at(parse, path, search);
        Document::of_analysis(text, analysis, cell_file::task_search_path(path, search))
    }

    fn of_analysis(text: String, analysis: Analysis, search: CellSearchPath) -> Document {
        let line_index = LineIndex::new(&text);
        let index = symbols::Index::build(&analysis);
        let tokens = tokens::lex(&text, &analysis);
        Document {
            text,
            line_index,
            analysis,
            index,
            tokens,
            search,
        }
    }

    /// The text.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// Line and column lookup for the text.
    pub fn line_index(&self) -> &LineIndex {
        &self.line_index
    }

    /// The result of `check`.
    pub fn analysis(&self) -> &Analysis {
        &self.analysis
    }

    /// All diagnostics of every phase that ran, in source order.
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.analysis.diagnostics
    }

    /// Every name occurrence, in source order.
    pub fn occurrences(&self) -> &[Occurrence] {
        &self.index.occurrences
    }

    /// `offset` clamped into the text and back onto a character boundary.
    pub fn clamp(&self, offset: usize) -> usize {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        offset
    }
}

/// Formats the document with the `coplanc fmt` engine: one edit replacing
/// the whole text, none when it is already formatted; `Err` when the text
/// has syntax errors.
pub fn format(doc: &Document) -> Result<Vec<TextEdit>, coplan_syntax::format::FormatError> {
    let formatted = coplan_driver::format_source(&doc.text)?;
    if formatted == doc.text {
        return Ok(Vec::new());
    }
    Ok(vec![TextEdit {
        span: Span::new(0, doc.text.len()),
        new_text: formatted,
    }])
}

#[cfg(test)]
mod navigation_tests;
#[cfg(test)]
mod tests;
