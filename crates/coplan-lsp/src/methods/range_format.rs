//! `textDocument/formatting` and `textDocument/rangeFormatting`.
//!
//! Both start from the `coplanc fmt` layout of the whole file; a file with
//! syntax errors gets its well-formed sections formatted and its broken
//! ones left byte for byte ([`format_around_errors`]), and where even that
//! is impossible the request fails with a message the client shows.
//! Range formatting keeps only the changed lines that lie inside the range
//! (a line diff between the text and its layout), so an edit never
//! touches a line outside it.

use coplan_driver::diagnostics::Span;
use coplan_driver::syntax::format::format_around_errors;
use coplan_ide::{self as ide, Document};
use similar::{DiffTag, TextDiff};
use tower_lsp::jsonrpc::{Error, ErrorCode, Result};
use tower_lsp::lsp_types as lsp;

use crate::{Backend, convert};

/// The layout of the whole text, formatted around syntax errors where
/// there are some.
fn formatted(doc: &Document) -> std::result::Result<String, Error> {
    match coplan_driver::format_source(doc.text()) {
        Ok(text) => Ok(text),
        Err(_) => format_around_errors(doc.text())
            .map(|p| p.text)
            .map_err(|e| Error {
                code: ErrorCode::ServerError(-32803), // RequestFailed
                message: format!(
                    "{e}; no section could be formatted around them (fix the errors the diagnostics show)"
                )
                .into(),
                data: None,
            }),
    }
}

/// The byte offset of the start of every line, and of the end.
fn line_starts(text: &str) -> Vec<usize> {
    let mut out = vec![0];
    out.extend(
        text.match_indices('\n')
            .map(|(i, _)| i + 1)
            .filter(|&i| i < text.len()),
    );
    out.push(text.len());
    out.dedup();
    out
}

/// The edits that turn `old` into `new`, one per changed run of lines,
/// keeping only those whose old lines lie within `lines` (inclusive).
pub fn line_edits(
    old: &str,
    new: &str,
    lines: std::ops::RangeInclusive<usize>,
) -> Vec<ide::TextEdit> {
    let (old_starts, new_starts) = (line_starts(old), line_starts(new));
    let at = |starts: &[usize], line: usize| starts[line.min(starts.len() - 1)];
    TextDiff::from_lines(old, new)
        .ops()
        .iter()
        .filter(|op| op.tag() != DiffTag::Equal)
        .flat_map(|op| {
            let (o, n) = (op.old_range(), op.new_range());
            // A run of lines replaced by as many lines is one edit a line.
            if op.tag() == DiffTag::Replace && o.len() == n.len() {
                o.zip(n)
                    .map(|(o, n)| (o..o + 1, n..n + 1))
                    .collect::<Vec<_>>()
            } else {
                vec![(o, n)]
            }
        })
        .filter(|(o, _)| {
            let last = if o.is_empty() { o.start } else { o.end - 1 };
            lines.contains(&o.start) && lines.contains(&last)
        })
        .map(|(o, n)| ide::TextEdit {
            span: Span::new(at(&old_starts, o.start), at(&old_starts, o.end)),
            new_text: new[at(&new_starts, n.start)..at(&new_starts, n.end)].to_string(),
        })
        .collect()
}

impl Backend {
    /// `textDocument/formatting`: one edit for the whole file.
    pub(crate) async fn format_document(
        &self,
        params: lsp::DocumentFormattingParams,
    ) -> Result<Option<Vec<lsp::TextEdit>>> {
        let Some(doc) = self.document(&params.text_document.uri).await else {
            return Ok(None);
        };
        let new = formatted(&doc)?;
        if new == doc.text() {
            return Ok(Some(Vec::new()));
        }
        let edit = ide::TextEdit {
            span: Span::new(0, doc.text().len()),
            new_text: new,
        };
        Ok(Some(convert::edits(&doc, self.encoding(), &[edit])))
    }

    /// `textDocument/rangeFormatting`: the changed lines inside the range.
    pub(crate) async fn format_range(
        &self,
        params: lsp::DocumentRangeFormattingParams,
    ) -> Result<Option<Vec<lsp::TextEdit>>> {
        let Some(doc) = self.document(&params.text_document.uri).await else {
            return Ok(None);
        };
        let new = formatted(&doc)?;
        let enc = self.encoding();
        let span = convert::span(&doc, enc, params.range);
        let first = doc.line_index().line_col(doc.text(), span.start).line;
        let mut last = doc.line_index().line_col(doc.text(), span.end).line;
        // A range that ends at the start of a line does not take that line.
        if last > first && params.range.end.character == 0 {
            last -= 1;
        }
        let edits = line_edits(doc.text(), &new, first..=last);
        Ok(Some(convert::edits(&doc, enc, &edits)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn apply(old: &str, edits: &[ide::TextEdit]) -> String {
        let mut out = old.to_string();
        for e in edits.iter().rev() {
            out.replace_range(e.span.start..e.span.end, &e.new_text);
        }
        out
    }

    #[test]
    fn line_edits_inside_the_range_only() {
        let old = "a\nB\nc\nD\ne\n";
        let new = "a\nb\nc\nd\ne\n";
        assert_eq!(apply(old, &line_edits(old, new, 0..=4)), new);
        assert_eq!(apply(old, &line_edits(old, new, 0..=2)), "a\nb\nc\nD\ne\n");
        assert_eq!(apply(old, &line_edits(old, new, 3..=3)), "a\nB\nc\nd\ne\n");
        assert!(line_edits(old, new, 4..=4).is_empty());
        // No final newline, insertions and deletions.
        let (old, new) = ("x\ny", "x\n\ny\nz\n");
        assert_eq!(apply(old, &line_edits(old, new, 0..=9)), new);
    }
}
