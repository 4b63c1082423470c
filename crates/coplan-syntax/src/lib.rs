//! The coplan front end: parse a task file with tree-sitter-coplan, lower the
//! concrete tree into the typed [`ast`], report syntax diagnostics (`CP0xxx`),
//! and format (`coplanc fmt`).
//!
//! ```
//! let parse = coplan_syntax::parse("TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\nRELATIONS:\n");
//! assert!(parse.diagnostics.is_empty());
//! assert_eq!(parse.ast.name.unwrap().text, "T");
//! ```
//!
//! Parsing never fails and never panics: a broken file gives a partial tree and
//! diagnostics. It is fast enough to run on every keystroke (see
//! `docs/benchmarks.md`).

pub mod ast;
pub mod builtins;
pub mod codes;
mod errors;
pub mod format;
mod incremental;
mod lower;
pub mod suggest;

use std::cell::RefCell;

use coplan_diagnostics::{Diagnostic, LineIndex};

pub use incremental::{input_edit, reparse};
pub use tree_sitter;

/// The result of parsing one file.
#[derive(Debug)]
pub struct Parse {
    /// The typed tree (partial where the text did not parse).
    pub ast: ast::Task,
    /// Syntax diagnostics, in source order.
    pub diagnostics: Vec<Diagnostic>,
    /// The concrete tree (for the formatter, highlighting and the language server).
    pub tree: tree_sitter::Tree,
}

impl Parse {
    /// True when the file has syntax errors.
    pub fn has_errors(&self) -> bool {
        coplan_diagnostics::has_errors(&self.diagnostics)
    }
}

/// The tree-sitter language of coplan.
pub fn language() -> tree_sitter::Language {
    tree_sitter_coplan::LANGUAGE.into()
}

thread_local! {
    static PARSER: RefCell<Option<tree_sitter::Parser>> = const { RefCell::new(None) };
}

/// Parses a task file.
pub fn parse(text: &str) -> Parse {
    parse_with_old_tree(text, None)
}

/// Parses a task file, reusing an edited old tree (incremental parsing for editors).
pub fn parse_with_old_tree(text: &str, old_tree: Option<&tree_sitter::Tree>) -> Parse {
    let tree = PARSER.with(|cell| {
        let mut slot = cell.borrow_mut();
        let parser = slot.get_or_insert_with(|| {
            let mut parser = tree_sitter::Parser::new();
            // The grammar is compiled in; its ABI is checked by the tests.
            let _ = parser.set_language(&language());
            parser
        });
        parser.parse(text, old_tree)
    });
    // tree-sitter only returns no tree after a timeout or a cancellation flag,
    // and coplan sets neither: this is an internal invariant, not user input.
    let tree = tree.expect("tree-sitter parses without timeout or cancellation");
    lower_tree(text, tree)
}

fn lower_tree(text: &str, tree: tree_sitter::Tree) -> Parse {
    let root = tree.root_node();
    let mut diagnostics = Vec::new();
    if root.has_error() {
        let index = LineIndex::new(text);
        let language = language();
        let mut collector = errors::ErrorCollector::new(text, &index, &language);
        collector.collect(root);
        diagnostics = collector.diagnostics;
    }
    let (ast, lowered) = {
        let mut lowerer = lower::Lowerer::new(text, root);
        let ast = lowerer.task(root);
        (ast, lowerer.diagnostics)
    };
    // Structural findings are only reported where the text parsed: otherwise
    // they repeat the syntax error in other words. Too deep nesting is
    // reported in any case: that part of the file was not read.
    if diagnostics.is_empty() {
        diagnostics = lowered;
    } else {
        let keep: Vec<Diagnostic> = lowered
            .into_iter()
            .filter(|d| {
                d.code == codes::SECTION_OUT_OF_ORDER.code
                    || d.code == codes::DUPLICATE_SECTION.code
                    || d.code == codes::NESTING_TOO_DEEP.code
            })
            .collect();
        diagnostics.extend(keep);
    }
    diagnostics.sort_by_key(|d| (d.span.start, d.span.end));
    Parse {
        ast,
        diagnostics,
        tree,
    }
}

/// The typed AST as pretty-printed JSON (for `coplanc parse --ast` and tests).
pub fn ast_json(ast: &ast::Task) -> String {
    serde_json::to_string_pretty(ast).unwrap_or_default()
}
