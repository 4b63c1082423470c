//! Conversions between the driver's byte offsets and LSP positions, and
//! between the driver's values and `lsp_types`.

use coplan_driver::diagnostics::{Diagnostic, LineIndex, Severity, Span};
use coplan_ide::{self as ide, Document};
use tower_lsp::lsp_types as lsp;

/// How the client counts columns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// UTF-16 code units (the LSP default).
    Utf16,
    /// Bytes (offered when the client supports it).
    Utf8,
}

/// A byte offset from an LSP position (clamped into the text).
pub fn offset(doc: &Document, enc: Encoding, pos: lsp::Position) -> usize {
    offset_in(doc.text(), doc.line_index(), enc, pos)
}

/// A byte offset of `text` (indexed by `index`) from an LSP position,
/// clamped into the text and onto a character boundary.
pub fn offset_in(text: &str, index: &LineIndex, enc: Encoding, pos: lsp::Position) -> usize {
    let line = pos.line as usize;
    if line >= index.line_count() {
        return text.len();
    }
    match enc {
        Encoding::Utf16 => index.offset_utf16(text, line, pos.character as usize),
        Encoding::Utf8 => {
            let span = index.line_span(text, line);
            let mut offset = (span.start + pos.character as usize).min(span.end);
            while !text.is_char_boundary(offset) {
                offset -= 1;
            }
            offset
        }
    }
}

/// The LSP position of a byte offset.
pub fn position(doc: &Document, enc: Encoding, offset: usize) -> lsp::Position {
    let lc = doc.line_index().line_col(doc.text(), offset);
    let character = match enc {
        Encoding::Utf16 => lc.column_utf16,
        Encoding::Utf8 => doc.clamp(offset) - doc.line_index().line_start(lc.line),
    };
    lsp::Position::new(lc.line as u32, character as u32)
}

/// The LSP range of a span.
pub fn range(doc: &Document, enc: Encoding, span: Span) -> lsp::Range {
    lsp::Range::new(position(doc, enc, span.start), position(doc, enc, span.end))
}

/// The span of an LSP range.
pub fn span(doc: &Document, enc: Encoding, range: lsp::Range) -> Span {
    Span::new(offset(doc, enc, range.start), offset(doc, enc, range.end))
}

/// A driver diagnostic as an LSP diagnostic: code, severity, message with
/// the `help:`/`note:` lines, secondary labels as related information.
pub fn diagnostic(
    doc: &Document,
    enc: Encoding,
    uri: &lsp::Url,
    d: &Diagnostic,
) -> lsp::Diagnostic {
    let mut message = d.message.clone();
    for h in &d.help {
        message.push_str("\nhelp: ");
        message.push_str(h);
    }
    for n in &d.notes {
        message.push_str("\nnote: ");
        message.push_str(n);
    }
    let related: Vec<lsp::DiagnosticRelatedInformation> = d
        .labels
        .iter()
        .map(|l| lsp::DiagnosticRelatedInformation {
            location: lsp::Location::new(uri.clone(), range(doc, enc, l.span)),
            message: l.message.clone(),
        })
        .collect();
    lsp::Diagnostic {
        range: range(doc, enc, d.span),
        severity: Some(match d.severity {
            Severity::Error => lsp::DiagnosticSeverity::ERROR,
            Severity::Warning => lsp::DiagnosticSeverity::WARNING,
            Severity::Info => lsp::DiagnosticSeverity::INFORMATION,
        }),
        code: Some(lsp::NumberOrString::String(d.code.code.to_string())),
        code_description: None,
        source: Some(format!("coplan {}", d.code.name)),
        message,
        related_information: (!related.is_empty()).then_some(related),
        tags: None,
        data: None,
    }
}

/// Driver text edits as LSP text edits.
pub fn edits(doc: &Document, enc: Encoding, edits: &[ide::TextEdit]) -> Vec<lsp::TextEdit> {
    edits
        .iter()
        .map(|e| lsp::TextEdit::new(range(doc, enc, e.span), e.new_text.clone()))
        .collect()
}

/// The semantic token types, in legend order.
pub const TOKEN_TYPES: &[lsp::SemanticTokenType] = &[
    lsp::SemanticTokenType::KEYWORD,
    lsp::SemanticTokenType::COMMENT,
    lsp::SemanticTokenType::NUMBER,
    lsp::SemanticTokenType::TYPE,
    lsp::SemanticTokenType::OPERATOR,
    lsp::SemanticTokenType::CLASS,
    lsp::SemanticTokenType::FUNCTION,
    lsp::SemanticTokenType::EVENT,
    lsp::SemanticTokenType::VARIABLE,
    lsp::SemanticTokenType::ENUM_MEMBER,
    lsp::SemanticTokenType::NAMESPACE,
];

/// The semantic token modifiers, in legend order.
pub const TOKEN_MODIFIERS: &[lsp::SemanticTokenModifier] = &[
    lsp::SemanticTokenModifier::DECLARATION,
    lsp::SemanticTokenModifier::DEFAULT_LIBRARY,
];

fn token_type(kind: ide::TokenKind) -> (u32, u32) {
    use ide::TokenKind as K;
    const LIB: u32 = 1 << 1;
    match kind {
        K::Keyword => (0, 0),
        K::Comment => (1, 0),
        K::Number => (2, 0),
        K::Unit => (3, LIB),
        K::Operator => (4, 0),
        K::Frame => (5, 0),
        K::Relation => (6, 0),
        K::Termination => (7, 0),
        K::Variable => (8, 0),
        K::Selector => (9, LIB),
        K::Function => (6, LIB),
        K::Time => (8, LIB),
        K::Module => (10, 0),
    }
}

/// The driver's tokens in LSP's relative encoding.
pub fn semantic_tokens(
    doc: &Document,
    enc: Encoding,
    tokens: &[ide::SemanticToken],
) -> Vec<lsp::SemanticToken> {
    let mut out = Vec::with_capacity(tokens.len());
    let (mut prev_line, mut prev_start) = (0u32, 0u32);
    for t in tokens {
        let start = position(doc, enc, t.span.start);
        let end = position(doc, enc, t.span.end);
        if end.line != start.line || end.character <= start.character {
            continue;
        }
        let (ty, mut mods) = token_type(t.kind);
        for m in &t.modifiers {
            mods |= match m {
                ide::TokenModifier::Declaration => 1,
                ide::TokenModifier::DefaultLibrary => 2,
            };
        }
        let delta_line = start.line - prev_line;
        let delta_start = if delta_line == 0 {
            start.character - prev_start
        } else {
            start.character
        };
        out.push(lsp::SemanticToken {
            delta_line,
            delta_start,
            length: end.character - start.character,
            token_type: ty,
            token_modifiers_bitset: mods,
        });
        prev_line = start.line;
        prev_start = start.character;
    }
    out
}

/// A completion kind.
pub fn completion_kind(kind: ide::CompletionKind) -> lsp::CompletionItemKind {
    use ide::CompletionKind as K;
    match kind {
        K::Keyword => lsp::CompletionItemKind::KEYWORD,
        K::Selector => lsp::CompletionItemKind::ENUM_MEMBER,
        K::Function => lsp::CompletionItemKind::FUNCTION,
        K::Frame => lsp::CompletionItemKind::CLASS,
        K::Relation => lsp::CompletionItemKind::INTERFACE,
        K::Termination => lsp::CompletionItemKind::EVENT,
        K::Variable => lsp::CompletionItemKind::VARIABLE,
        K::Unit => lsp::CompletionItemKind::UNIT,
    }
}

/// The LSP kind of an outline or workspace symbol.
pub fn symbol_kind(kind: ide::SymbolKind) -> lsp::SymbolKind {
    use ide::SymbolKind as K;
    match kind {
        K::Section => lsp::SymbolKind::NAMESPACE,
        K::Frame => lsp::SymbolKind::CLASS,
        K::Relation => lsp::SymbolKind::INTERFACE,
        K::Termination => lsp::SymbolKind::EVENT,
        K::Module => lsp::SymbolKind::MODULE,
    }
}

/// An outline entry.
#[allow(deprecated)] // `DocumentSymbol::deprecated` must be filled in.
pub fn document_symbol(
    doc: &Document,
    enc: Encoding,
    s: &ide::DocumentSymbol,
) -> lsp::DocumentSymbol {
    lsp::DocumentSymbol {
        name: if s.name.is_empty() {
            "?".into()
        } else {
            s.name.clone()
        },
        detail: s.detail.clone(),
        kind: symbol_kind(s.kind),
        tags: None,
        deprecated: None,
        range: range(doc, enc, s.span),
        selection_range: range(doc, enc, s.selection_span),
        children: Some(
            s.children
                .iter()
                .map(|c| document_symbol(doc, enc, c))
                .collect(),
        ),
    }
}
