//! Document symbols (the outline) and folding ranges.

use coplan_diagnostics::Span;
use coplan_syntax::ast::{ConstraintKind, GraphItem};

use super::Document;

/// What an outline entry is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SymbolKind {
    /// A section (`GRAPH:`, `RELATIONS:` …).
    Section,
    /// A frame.
    Frame,
    /// A relation (GRAPH edge or RELATIONS entry).
    Relation,
    /// A single or overall termination condition.
    Termination,
    /// The task or the environment.
    Module,
}

/// One outline entry.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DocumentSymbol {
    /// The name.
    pub name: String,
    /// A short description (`Puma_1 -> Block`, `EFFECTOR`).
    pub detail: Option<String>,
    /// What it is.
    pub kind: SymbolKind,
    /// The whole entry.
    pub span: Span,
    /// The name inside it.
    pub selection_span: Span,
    /// Nested entries.
    pub children: Vec<DocumentSymbol>,
}

fn leaf(
    name: &str,
    detail: Option<String>,
    kind: SymbolKind,
    span: Span,
    sel: Span,
) -> DocumentSymbol {
    DocumentSymbol {
        name: name.to_string(),
        detail,
        kind,
        span: span.cover(sel),
        selection_span: sel,
        children: Vec::new(),
    }
}

/// The outline: the sections with their frames, edges, relations and
/// termination conditions.
pub fn document_symbols(doc: &Document) -> Vec<DocumentSymbol> {
    task_symbols(&doc.analysis.parse.ast)
}

/// The outline of a parsed task (also of files that are not open).
pub(crate) fn task_symbols(task: &coplan_syntax::ast::Task) -> Vec<DocumentSymbol> {
    let mut out = Vec::new();
    if let Some(n) = &task.name {
        out.push(leaf(
            &n.text,
            Some("TASK".into()),
            SymbolKind::Module,
            n.span,
            n.span,
        ));
    }
    if let Some(n) = &task.environment {
        out.push(leaf(
            &n.text,
            Some("ENVIRONMENT".into()),
            SymbolKind::Module,
            n.span,
            n.span,
        ));
    }
    if let Some(g) = &task.graph {
        let mut s = leaf("GRAPH", None, SymbolKind::Section, g.span, g.keyword_span);
        for item in &g.items {
            match item {
                GraphItem::Frames(d) => {
                    for n in &d.names {
                        s.children.push(leaf(
                            &n.text,
                            Some(d.kind.keyword().into()),
                            SymbolKind::Frame,
                            n.span,
                            n.span,
                        ));
                    }
                }
                GraphItem::Edge(e) => s.children.push(leaf(
                    &e.name.text,
                    Some(format!("{} -> {}", e.source.text, e.target.text)),
                    SymbolKind::Relation,
                    e.span,
                    e.name.span,
                )),
            }
        }
        out.push(s);
    }
    if let Some(rels) = &task.relations {
        let mut s = leaf(
            "RELATIONS",
            None,
            SymbolKind::Section,
            rels.span,
            rels.keyword_span,
        );
        for r in &rels.items {
            let mut e = leaf(
                &r.name.text,
                None,
                SymbolKind::Relation,
                r.span,
                r.name.span,
            );
            if let Some(t) = &r.termination {
                for item in &t.items {
                    e.children.push(leaf(
                        &item.name.text,
                        Some("TERMINATION".into()),
                        SymbolKind::Termination,
                        item.span,
                        item.name.span,
                    ));
                }
            }
            s.children.push(e);
        }
        out.push(s);
    }
    if let Some(g) = &task.global_constraint {
        out.push(leaf(
            "GLOBAL_CONSTRAINT",
            None,
            SymbolKind::Section,
            g.span,
            g.keyword_span,
        ));
    }
    if let Some(tc) = &task.termination_conditions {
        let mut s = leaf(
            "TERMINATION_CONDITIONS",
            None,
            SymbolKind::Section,
            tc.span,
            tc.keyword_span,
        );
        for item in &tc.items {
            s.children.push(leaf(
                &item.name.text,
                None,
                SymbolKind::Termination,
                item.span,
                item.name.span,
            ));
        }
        out.push(s);
    }
    out
}

/// What a fold is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FoldKind {
    /// A section, relation, interpolation block or termination list.
    Region,
    /// A block of comment lines.
    Comment,
}

/// A foldable range, by lines.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FoldingRange {
    /// First line (zero-based).
    pub start_line: usize,
    /// Last line (zero-based, inclusive).
    pub end_line: usize,
    /// What.
    pub kind: FoldKind,
}

/// The foldable ranges: sections, multi-line relations, interpolation
/// blocks, termination lists and runs of comment lines.
pub fn folding_ranges(doc: &Document) -> Vec<FoldingRange> {
    let task = &doc.analysis.parse.ast;
    let mut spans = Vec::new();
    if let Some(g) = &task.graph {
        spans.push(g.span);
    }
    if let Some(r) = &task.relations {
        spans.push(r.span);
        for item in &r.items {
            spans.push(item.span);
            if let Some(t) = &item.termination {
                spans.push(t.span);
            }
            if let Some(c) = &item.body {
                interpolations(c, &mut spans);
            }
        }
    }
    if let Some(g) = &task.global_constraint {
        spans.push(g.span);
    }
    if let Some(t) = &task.termination_conditions {
        spans.push(t.span);
    }
    let mut out = Vec::new();
    for span in spans {
        let start_line = doc.line_index.line_of(span.start);
        // A span ending just after a newline ends on the previous line.
        let end = span.end.saturating_sub(1).max(span.start);
        let end_line = doc.line_index.line_of(end);
        if end_line > start_line {
            out.push(FoldingRange {
                start_line,
                end_line,
                kind: FoldKind::Region,
            });
        }
    }
    // Comment blocks.
    let mut run: Option<(usize, usize)> = None;
    for line in 0..doc.line_index.line_count() {
        let span = doc.line_index.line_span(&doc.text, line);
        let is_comment = doc.text[span.start..span.end].trim_start().starts_with('#');
        run = match (run, is_comment) {
            (None, true) => Some((line, line)),
            (Some((s, _)), true) => Some((s, line)),
            (Some((s, e)), false) => {
                if e > s {
                    out.push(FoldingRange {
                        start_line: s,
                        end_line: e,
                        kind: FoldKind::Comment,
                    });
                }
                None
            }
            (None, false) => None,
        };
    }
    if let Some((s, e)) = run.filter(|(s, e)| e > s) {
        out.push(FoldingRange {
            start_line: s,
            end_line: e,
            kind: FoldKind::Comment,
        });
    }
    out.sort_by_key(|f| (f.start_line, std::cmp::Reverse(f.end_line)));
    out.dedup();
    out
}

fn interpolations(c: &coplan_syntax::ast::Constraint, out: &mut Vec<Span>) {
    match &c.kind {
        ConstraintKind::And(items) | ConstraintKind::Or(items) => {
            for x in items {
                interpolations(x, out);
            }
        }
        ConstraintKind::Not(a) | ConstraintKind::Paren(a) => interpolations(a, out),
        ConstraintKind::Interpolated(_) => out.push(c.span),
        _ => {}
    }
}
