//! JSON rendering: one object per file, stable field names (see `docs/diagnostics.md`).
//!
//! ```json
//! {"path": "t.coplan", "diagnostics": [{"code": "CP0001", "name": "syntax-error",
//!   "severity": "error", "message": "…", "span": {"start": 3, "end": 7},
//!   "range": {"start": {"line": 1, "column": 4}, "end": {"line": 1, "column": 8}},
//!   "labels": [...], "help": [...], "notes": [...], "suggestions": [...]}]}
//! ```
//! Lines and columns are one-based, columns count Unicode scalar values.

use serde::Serialize;

use super::Source;
use crate::{Diagnostic, LineIndex, Span};

#[derive(Debug, Serialize)]
struct Position {
    line: usize,
    column: usize,
}

#[derive(Debug, Serialize)]
struct Range {
    start: Position,
    end: Position,
}

#[derive(Debug, Serialize)]
struct JsonLabel<'a> {
    span: Span,
    range: Range,
    message: &'a str,
}

#[derive(Debug, Serialize)]
struct JsonSuggestion<'a> {
    message: &'a str,
    span: Span,
    range: Range,
    replacement: &'a str,
}

#[derive(Debug, Serialize)]
struct JsonDiagnostic<'a> {
    code: &'a str,
    name: &'a str,
    severity: &'a str,
    message: &'a str,
    span: Span,
    range: Range,
    labels: Vec<JsonLabel<'a>>,
    help: &'a [String],
    notes: &'a [String],
    suggestions: Vec<JsonSuggestion<'a>>,
}

/// The JSON form of one file's diagnostics.
#[derive(Debug, Serialize)]
pub struct FileReport<'a> {
    path: &'a str,
    /// Why the file could not be checked (it could not be read).
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<&'a str>,
    diagnostics: Vec<JsonDiagnostic<'a>>,
}

fn range(index: &LineIndex, text: &str, span: Span) -> Range {
    let s = index.line_col(text, span.start);
    let e = index.line_col(text, span.end);
    Range {
        start: Position {
            line: s.line + 1,
            column: s.column + 1,
        },
        end: Position {
            line: e.line + 1,
            column: e.column + 1,
        },
    }
}

/// Builds the serialisable report of one file.
pub fn file_report<'a>(source: Source<'a>, diagnostics: &'a [Diagnostic]) -> FileReport<'a> {
    let index = LineIndex::new(source.text);
    let text = source.text;
    FileReport {
        path: source.path,
        error: None,
        diagnostics: diagnostics
            .iter()
            .map(|d| JsonDiagnostic {
                code: d.code.code,
                name: d.code.name,
                severity: d.severity.as_str(),
                message: &d.message,
                span: d.span,
                range: range(&index, text, d.span),
                labels: d
                    .labels
                    .iter()
                    .map(|l| JsonLabel {
                        span: l.span,
                        range: range(&index, text, l.span),
                        message: &l.message,
                    })
                    .collect(),
                help: &d.help,
                notes: &d.notes,
                suggestions: d
                    .suggestions
                    .iter()
                    .map(|s| JsonSuggestion {
                        message: &s.message,
                        span: s.span,
                        range: range(&index, text, s.span),
                        replacement: &s.replacement,
                    })
                    .collect(),
            })
            .collect(),
    }
}

/// Renders the diagnostics of several files as one pretty-printed JSON document
/// `{"files": [...], "summary": {"errors": n, "warnings": n, "infos": n}}`.
pub fn render_files(files: &[(Source<'_>, &[Diagnostic])]) -> String {
    render_files_and_failures(files, &[])
}

/// [`render_files`] with the files that could not be read, each an entry
/// `{"path": …, "error": …, "diagnostics": []}` after the checked ones and
/// counted in `summary.unreadable`.
pub fn render_files_and_failures(
    files: &[(Source<'_>, &[Diagnostic])],
    failures: &[(&str, &str)],
) -> String {
    #[derive(Debug, Serialize)]
    struct Summary {
        errors: usize,
        warnings: usize,
        infos: usize,
        unreadable: usize,
    }
    #[derive(Debug, Serialize)]
    struct Document<'a> {
        files: Vec<FileReport<'a>>,
        summary: Summary,
    }
    let count = |sev| {
        files
            .iter()
            .flat_map(|(_, d)| d.iter())
            .filter(|d| d.severity == sev)
            .count()
    };
    let unreadable = failures.iter().map(|(path, error)| FileReport {
        path,
        error: Some(error),
        diagnostics: Vec::new(),
    });
    let doc = Document {
        files: files
            .iter()
            .map(|(s, d)| file_report(*s, d))
            .chain(unreadable)
            .collect(),
        summary: Summary {
            errors: count(crate::Severity::Error),
            warnings: count(crate::Severity::Warning),
            infos: count(crate::Severity::Info),
            unreadable: failures.len(),
        },
    };
    serde_json::to_string_pretty(&doc).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Code;

    #[test]
    fn json_has_codes_ranges_and_summary() {
        let text = "ab\ncd";
        let d = Diagnostic::error(
            Code {
                code: "CP0001",
                name: "x",
            },
            Span::new(3, 5),
            "m",
        )
        .with_suggestion("replace", Span::new(3, 4), "C");
        let out = render_files(&[(Source { path: "f", text }, std::slice::from_ref(&d))]);
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["files"][0]["diagnostics"][0]["code"], "CP0001");
        assert_eq!(v["files"][0]["diagnostics"][0]["range"]["start"]["line"], 2);
        assert_eq!(v["files"][0]["diagnostics"][0]["range"]["end"]["column"], 3);
        assert_eq!(
            v["files"][0]["diagnostics"][0]["suggestions"][0]["replacement"],
            "C"
        );
        assert_eq!(v["summary"]["errors"], 1);
    }
}
