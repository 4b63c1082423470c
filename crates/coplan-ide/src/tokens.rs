//! Semantic tokens: every leaf of the concrete tree, classified by the name
//! index where it is a name.

use coplan_diagnostics::Span;

use super::Document;
use super::symbols::{Index, NameKind};
use coplan_driver::Analysis;

/// What a token is (the language server maps these onto its legend).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum TokenKind {
    /// A section, constraint or operator keyword (`GRAPH`, `FIXED`, `AND`).
    Keyword,
    /// `# …`.
    Comment,
    /// A number.
    Number,
    /// A unit (`mm`, `deg/s`, `Nm`).
    Unit,
    /// `+ - * / · × = < > ->` and friends.
    Operator,
    /// A frame name.
    Frame,
    /// A relation name.
    Relation,
    /// A single or overall termination condition.
    Termination,
    /// A real variable.
    Variable,
    /// A DOF or component selector (`TZ`, `ORIGIN`, `Z_AXIS`).
    Selector,
    /// A built-in function or sensor (`DIST`, `FORCE`, `SIN`).
    Function,
    /// The formal time `t`.
    Time,
    /// The task's or the environment's name.
    Module,
}

/// A modifier of a token.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TokenModifier {
    /// The name is declared here.
    Declaration,
    /// A built-in of the language.
    DefaultLibrary,
}

/// One classified token.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SemanticToken {
    /// Where (never spans a line break).
    pub span: Span,
    /// What.
    pub kind: TokenKind,
    /// How.
    pub modifiers: Vec<TokenModifier>,
}

/// A leaf of the concrete tree.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Lexeme {
    pub(crate) span: Span,
    pub(crate) kind: TokenKind,
}

/// Collects the leaves of the tree in source order.
pub(crate) fn lex(text: &str, analysis: &Analysis) -> Vec<Lexeme> {
    let mut out = Vec::new();
    let mut cursor = analysis.parse.tree.walk();
    'walk: loop {
        let node = cursor.node();
        let leaf = node.child_count() == 0 || matches!(node.kind(), "comment" | "number" | "unit");
        if leaf {
            let span = Span::new(node.start_byte(), node.end_byte().min(text.len()));
            if !span.is_empty() && !node.is_missing() {
                if let Some(kind) =
                    classify_leaf(node.kind(), node.is_named(), text.get(span.start..span.end))
                {
                    out.push(Lexeme { span, kind });
                }
            }
        } else if cursor.goto_first_child() {
            continue;
        }
        loop {
            if cursor.goto_next_sibling() {
                continue 'walk;
            }
            if !cursor.goto_parent() {
                break 'walk;
            }
        }
    }
    out
}

fn classify_leaf(kind: &str, named: bool, text: Option<&str>) -> Option<TokenKind> {
    let text = text?;
    Some(match kind {
        "comment" => TokenKind::Comment,
        "number" => TokenKind::Number,
        "unit" => TokenKind::Unit,
        // Names: classified later from the index.
        "identifier" => TokenKind::Variable,
        _ if named => return None,
        _ => {
            let first = text.chars().next()?;
            if first.is_alphabetic() || first == '_' {
                TokenKind::Keyword
            } else if matches!(text, "(" | ")" | "[" | "]" | "," | ":" | ".") {
                return None;
            } else {
                TokenKind::Operator
            }
        }
    })
}

/// The semantic tokens of the document, in source order, split at line breaks.
pub fn semantic_tokens(doc: &Document) -> Vec<SemanticToken> {
    classify(&doc.text, &doc.tokens, &doc.index)
}

fn classify(text: &str, lexemes: &[Lexeme], index: &Index) -> Vec<SemanticToken> {
    let mut occurrences = index.occurrences.iter().peekable();
    let mut out = Vec::with_capacity(lexemes.len());
    for lx in lexemes {
        let mut kind = lx.kind;
        let mut modifiers = Vec::new();
        if kind == TokenKind::Variable {
            while occurrences
                .peek()
                .is_some_and(|o| o.span.start < lx.span.start)
            {
                occurrences.next();
            }
            let occ = occurrences.peek().filter(|o| o.span == lx.span);
            let Some(occ) = occ else {
                continue;
            };
            let name = occ.name.as_str();
            kind = match occ.kind {
                NameKind::Frame => TokenKind::Frame,
                NameKind::Relation => TokenKind::Relation,
                NameKind::SingleTermination | NameKind::OverallTermination => {
                    TokenKind::Termination
                }
                NameKind::Variable => TokenKind::Variable,
                NameKind::Selector if super::symbols::is_function(name) => TokenKind::Function,
                NameKind::Selector => TokenKind::Selector,
                NameKind::Time => TokenKind::Time,
                NameKind::Task | NameKind::Environment => TokenKind::Module,
            };
            if occ.is_definition && occ.kind.is_navigable() {
                modifiers.push(TokenModifier::Declaration);
            }
            if matches!(
                kind,
                TokenKind::Function | TokenKind::Selector | TokenKind::Time
            ) {
                modifiers.push(TokenModifier::DefaultLibrary);
            }
        }
        // Split multi-line leaves (none in practice) at line breaks.
        let slice = &text[lx.span.start..lx.span.end];
        let mut start = lx.span.start;
        for piece in slice.split('\n') {
            let end = start + piece.len();
            let piece_end = if piece.ends_with('\r') { end - 1 } else { end };
            if piece_end > start {
                out.push(SemanticToken {
                    span: Span::new(start, piece_end),
                    kind,
                    modifiers: modifiers.clone(),
                });
            }
            start = end + 1;
        }
    }
    out
}

/// The keyword lexeme under `offset`, if any.
pub(crate) fn keyword_at(doc: &Document, offset: usize) -> Option<Span> {
    lexeme_at(doc, offset, TokenKind::Keyword)
}

/// The name lexeme under `offset`, if any (also names that the index does
/// not hold, such as `CROSS`, which lowering turns into an operator).
pub(crate) fn name_at(doc: &Document, offset: usize) -> Option<Span> {
    lexeme_at(doc, offset, TokenKind::Variable)
}

fn lexeme_at(doc: &Document, offset: usize, kind: TokenKind) -> Option<Span> {
    doc.tokens
        .iter()
        .find(|lx| lx.kind == kind && lx.span.start <= offset && offset <= lx.span.end)
        .map(|lx| lx.span)
}
