//! Code actions from the diagnostics' suggestions (did-you-mean, alias
//! normalisation, insertions) plus the structural fixes (a missing GRAPH
//! edge, a missing RELATIONS entry); code lenses.

use coplan_diagnostics::{Diagnostic, Span};

use super::{Document, TextEdit};

/// A quick fix.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CodeAction {
    /// What it does.
    pub title: String,
    /// The edits.
    pub edits: Vec<TextEdit>,
    /// The diagnostic it fixes (index into [`Document::diagnostics`]).
    pub diagnostic: Option<usize>,
    /// True when it is the obvious fix (a single suggestion).
    pub preferred: bool,
}

/// The quick fixes for the diagnostics that overlap `range`.
pub fn code_actions(doc: &Document, range: Span) -> Vec<CodeAction> {
    let mut out = Vec::new();
    for (i, d) in doc.diagnostics().iter().enumerate() {
        if d.span.start > range.end || range.start > d.span.end {
            continue;
        }
        let single = d.suggestions.len() == 1;
        for s in &d.suggestions {
            out.push(CodeAction {
                title: capitalise(&s.message),
                edits: vec![TextEdit {
                    span: s.span,
                    new_text: s.replacement.clone(),
                }],
                diagnostic: Some(i),
                preferred: single,
            });
        }
        if d.suggestions.is_empty() {
            if let Some(a) = structural_fix(doc, d) {
                out.push(CodeAction {
                    diagnostic: Some(i),
                    ..a
                });
            }
        }
    }
    out
}

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

fn structural_fix(doc: &Document, d: &Diagnostic) -> Option<CodeAction> {
    let task = &doc.analysis.parse.ast;
    let name = doc.text.get(d.span.start..d.span.end)?.to_string();
    match d.code.name {
        "relation-not-an-edge" => {
            let graph = task.graph.as_ref()?;
            let (source, target) = guess_edge(doc);
            let (at, indent) =
                after_last_line(doc, graph.items.last().map(item_span), graph.keyword_span);
            let edge = format!("{name} : {source} -> {target}");
            Some(CodeAction {
                title: format!("Add edge `{edge}` to GRAPH (check the frames)"),
                edits: vec![TextEdit {
                    span: Span::empty(at),
                    new_text: format!("\n{indent}{edge}"),
                }],
                diagnostic: None,
                preferred: true,
            })
        }
        "edge-not-described" => {
            let rels = task.relations.as_ref()?;
            let (at, indent) =
                after_last_line(doc, rels.items.last().map(|r| r.span), rels.keyword_span);
            Some(CodeAction {
                title: format!("Add an (unconstrained) description of `{name}` to RELATIONS"),
                edits: vec![TextEdit {
                    span: Span::empty(at),
                    new_text: format!("\n{indent}{name} :"),
                }],
                diagnostic: None,
                preferred: true,
            })
        }
        _ => None,
    }
}

fn item_span(item: &coplan_syntax::ast::GraphItem) -> Span {
    match item {
        coplan_syntax::ast::GraphItem::Frames(f) => f.span,
        coplan_syntax::ast::GraphItem::Edge(e) => e.span,
    }
}

/// The end of the line where `last` (or else `keyword`) ends, and the
/// indentation to use for a new entry.
fn after_last_line(doc: &Document, last: Option<Span>, keyword: Span) -> (usize, String) {
    let anchor = last.unwrap_or(keyword);
    let end = anchor.end.saturating_sub(1).max(anchor.start);
    let line = doc.line_index.line_of(end);
    let span = doc.line_index.line_span(&doc.text, line);
    let indent = match last {
        Some(l) => {
            let ls = doc
                .line_index
                .line_span(&doc.text, doc.line_index.line_of(l.start));
            doc.text[ls.start..ls.end]
                .chars()
                .take_while(|c| *c == ' ' || *c == '\t')
                .collect()
        }
        None => "  ".to_string(),
    };
    (span.end, indent)
}

/// A plausible edge for a relation the graph lacks: the first object (or
/// frame) in the world's coordinates.
fn guess_edge(doc: &Document) -> (String, String) {
    let ir = doc.analysis.ir.as_ref();
    let frames = ir.map(|ir| ir.frames.as_slice()).unwrap_or_default();
    let world = frames
        .iter()
        .find(|f| f.name == "Welt" || f.name == "World")
        .map_or("Welt".to_string(), |f| f.name.clone());
    let source = frames
        .iter()
        .find(|f| f.kind == coplan_syntax::ast::FrameKind::Object)
        .or_else(|| frames.iter().find(|f| f.name != world))
        .map_or("Frame".to_string(), |f| f.name.clone());
    (source, world)
}

/// The command a code lens runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LensCommand {
    /// Open the graph view (`coplan.showGraph` with the document's URI).
    ShowGraph,
}

/// A code lens.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CodeLens {
    /// The line it stands above.
    pub span: Span,
    /// Its text.
    pub title: String,
    /// What clicking it does.
    pub command: LensCommand,
}

/// The code lens above `GRAPH:`: the number of closed chains; it opens the graph view.
pub fn code_lenses(doc: &Document) -> Vec<CodeLens> {
    let Some(graph) = &doc.analysis.parse.ast.graph else {
        return Vec::new();
    };
    let title = match &doc.analysis.ir {
        Some(ir) => match ir.graph.cycles.len() {
            0 => "no closed chains — show graph".to_string(),
            1 => "1 closed chain — show graph".to_string(),
            n => format!("{n} closed chains — show graph"),
        },
        None => "graph unavailable (syntax errors)".to_string(),
    };
    vec![CodeLens {
        span: graph.keyword_span,
        title,
        command: LensCommand::ShowGraph,
    }]
}
