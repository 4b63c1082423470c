//! Human-readable rendering in the style of rustc and ruff:
//!
//! ```text
//! tasks/x.coplan:14:5: error[CP2003]: `TORQUE` selects a torque, but `TX` is translational
//!    |
//! 14 |     TORQUE(TX) = 0 Nm AND
//!    |     ^^^^^^^^^^ torque on a translational degree of freedom
//!    |
//!    = help: use `FORCE(TX)` for a force along x
//! ```
//!
//! The header is `path:line:col:` first so that editors and `grep` can jump to it.

use std::fmt::Write as _;

use unicode_width::UnicodeWidthStr;

use super::Source;
use crate::{Diagnostic, LineIndex, Severity, Span};

/// Rendering options.
#[derive(Clone, Copy, Debug, Default)]
pub struct Options {
    /// Emit ANSI colours.
    pub color: bool,
}

struct Style {
    on: bool,
}

impl Style {
    fn paint(&self, code: &str, text: &str) -> String {
        if self.on {
            format!("\x1b[{code}m{text}\x1b[0m")
        } else {
            text.to_string()
        }
    }
    fn severity(&self, severity: Severity, text: &str) -> String {
        let code = match severity {
            Severity::Error => "1;31",
            Severity::Warning => "1;33",
            Severity::Info => "1;36",
        };
        self.paint(code, text)
    }
    fn gutter(&self, text: &str) -> String {
        self.paint("1;34", text)
    }
    fn bold(&self, text: &str) -> String {
        self.paint("1", text)
    }
}

/// Renders all diagnostics of one source, each followed by an empty line.
pub fn render_all(source: Source<'_>, diagnostics: &[Diagnostic], options: Options) -> String {
    let index = LineIndex::new(source.text);
    let mut out = String::new();
    for diagnostic in diagnostics {
        out.push_str(&render_with_index(source, &index, diagnostic, options));
        out.push('\n');
    }
    out
}

/// Renders one diagnostic.
pub fn render(source: Source<'_>, diagnostic: &Diagnostic, options: Options) -> String {
    render_with_index(source, &LineIndex::new(source.text), diagnostic, options)
}

/// One underline of a diagnostic: its line, span, message and whether it is the primary one.
#[derive(Clone, Copy)]
struct Annotation<'a> {
    line: usize,
    span: Span,
    message: &'a str,
    primary: bool,
}

/// What every part of one diagnostic's rendering needs.
struct Layout<'a> {
    text: &'a str,
    index: &'a LineIndex,
    style: Style,
    severity: Severity,
    /// Digits of the largest line number shown.
    width: usize,
    /// `width` spaces, the gutter of lines without a number.
    pad: String,
}

fn render_with_index(
    source: Source<'_>,
    index: &LineIndex,
    diagnostic: &Diagnostic,
    options: Options,
) -> String {
    let style = Style { on: options.color };
    let mut out = header(source, index, diagnostic, &style);
    let annotations = annotations_by_line(index, diagnostic);
    let mut lines: Vec<usize> = annotations.iter().map(|a| a.line).collect();
    lines.dedup();
    let width = lines.last().map_or(1, |l| (l + 1).to_string().len());
    let layout = Layout {
        text: source.text,
        index,
        style,
        severity: diagnostic.severity,
        width,
        pad: " ".repeat(width),
    };
    let _ = writeln!(out, "{} {}", layout.pad, layout.style.gutter("|"));
    let mut previous: Option<usize> = None;
    for &line in &lines {
        if previous.is_some_and(|prev| line > prev + 1) {
            let _ = writeln!(out, "{}", layout.style.gutter("..."));
        }
        previous = Some(line);
        let first = annotations.partition_point(|a| a.line < line);
        let count = annotations[first..].partition_point(|a| a.line == line);
        layout.write_line(&mut out, line, &annotations[first..first + count]);
    }
    layout.write_notes_and_help(&mut out, diagnostic);
    out
}

/// `path:line:col: error[CODE]: message`.
fn header(source: Source<'_>, index: &LineIndex, diagnostic: &Diagnostic, style: &Style) -> String {
    let start = index.line_col(source.text, diagnostic.span.start);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}:{}:{}: {}: {}",
        source.path,
        start.line + 1,
        start.column + 1,
        style.severity(
            diagnostic.severity,
            &format!("{}[{}]", diagnostic.severity.as_str(), diagnostic.code.code)
        ),
        style.bold(&diagnostic.message),
    );
    out
}

/// The primary annotation and the labels, sorted by line (stable: the
/// primary annotation stays first on its line, labels in source order).
fn annotations_by_line<'a>(index: &LineIndex, diagnostic: &'a Diagnostic) -> Vec<Annotation<'a>> {
    let annotation = |span: Span, message: &'a str, primary: bool| Annotation {
        line: 0,
        span,
        message,
        primary,
    };
    let mut annotations = vec![annotation(diagnostic.span, "", true)];
    let mut labels: Vec<_> = diagnostic.labels.iter().collect();
    labels.sort_by_key(|l| l.span.start);
    annotations.extend(
        labels
            .iter()
            .map(|l| annotation(l.span, l.message.as_str(), false)),
    );
    // The primary span's message is the first label at the same span, if any.
    if let Some(pos) = annotations
        .iter()
        .skip(1)
        .position(|a| a.span == diagnostic.span)
    {
        let label = annotations.remove(pos + 1);
        annotations[0].message = label.message;
    }
    for a in &mut annotations {
        a.line = index.line_of(a.span.start);
    }
    annotations.sort_by_key(|a| a.line);
    annotations
}

impl Layout<'_> {
    /// One source line and the underlines of its annotations.
    fn write_line(&self, out: &mut String, line: usize, on_line: &[Annotation<'_>]) {
        let (text, style, width) = (self.text, &self.style, self.width);
        let line_span = self.index.line_span(text, line);
        // A long line is shown as a window around its first annotation.
        let anchor = on_line.first().map_or(line_span.start, |a| a.span.start);
        let shown = window(text, line_span, anchor);
        let before = if shown.start > line_span.start {
            ELLIPSIS
        } else {
            ""
        };
        let after = if shown.end < line_span.end {
            ELLIPSIS
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "{} {before}{}{after}",
            style.gutter(&format!("{:>width$} |", line + 1)),
            text[shown.start..shown.end].replace('\t', "    ")
        );
        for a in on_line {
            self.write_underline(out, shown, before, a);
        }
    }

    /// `^^^ message` (primary) or `--- message` under the shown part of a line.
    fn write_underline(&self, out: &mut String, shown: Span, before: &str, a: &Annotation<'_>) {
        let (text, style) = (self.text, &self.style);
        let from = a.span.start.clamp(shown.start, shown.end);
        let to = a.span.end.clamp(from, shown.end);
        let lead = display_width(before) + display_width(&text[shown.start..from]);
        let marks = display_width(&text[from..to]).max(1);
        let mark = if a.primary { "^" } else { "-" };
        let underline = format!("{}{}", " ".repeat(lead), mark.repeat(marks));
        let message = if a.message.is_empty() {
            String::new()
        } else {
            format!(" {}", a.message)
        };
        let paint = |s: &str| {
            if a.primary {
                style.severity(self.severity, s)
            } else {
                style.gutter(s)
            }
        };
        let _ = writeln!(
            out,
            "{} {} {}{}",
            self.pad,
            style.gutter("|"),
            paint(&underline),
            paint(&message)
        );
    }

    /// The `= note:` and `= help:` lines after the snippet.
    fn write_notes_and_help(&self, out: &mut String, diagnostic: &Diagnostic) {
        let (style, pad, width) = (&self.style, &self.pad, self.width);
        if !diagnostic.help.is_empty()
            || !diagnostic.notes.is_empty()
            || !diagnostic.suggestions.is_empty()
        {
            let _ = writeln!(out, "{pad} {}", style.gutter("|"));
        }
        for (word, lines) in [("note", &diagnostic.notes), ("help", &diagnostic.help)] {
            for line in lines {
                let _ = writeln!(
                    out,
                    "{pad} {} {}",
                    style.gutter("="),
                    indent_continuation(&format!("{}: {line}", style.bold(word)), width)
                );
            }
        }
        // Suggestions are shown as help only where no help line says it already.
        for suggestion in diagnostic
            .suggestions
            .iter()
            .filter(|_| diagnostic.help.is_empty())
        {
            let _ = writeln!(
                out,
                "{pad} {} {}: {}",
                style.gutter("="),
                style.bold("help"),
                suggestion.message
            );
        }
    }
}

/// Source lines are shown up to this many characters; a longer line is cut
/// to a window of that size around its first annotation.
const MAX_LINE_CHARS: usize = 160;

/// Characters shown before the annotation that a window is cut around.
const WINDOW_CONTEXT: usize = 40;

/// Marks a line cut for its window.
const ELLIPSIS: &str = "…";

/// The part of the line `line` shown for an annotation at `anchor`: the
/// whole line when it is short, else [`MAX_LINE_CHARS`] characters starting
/// [`WINDOW_CONTEXT`] before the anchor (cost: the window, not the line).
fn window(text: &str, line: Span, anchor: usize) -> Span {
    let line_text = &text[line.start..line.end];
    if line_text.len() <= MAX_LINE_CHARS {
        return line;
    }
    let anchor = anchor.clamp(line.start, line.end);
    let mut start = anchor;
    for (i, _) in text[line.start..anchor]
        .char_indices()
        .rev()
        .take(WINDOW_CONTEXT)
    {
        start = line.start + i;
    }
    let end = text[start..line.end]
        .char_indices()
        .nth(MAX_LINE_CHARS)
        .map_or(line.end, |(i, _)| start + i);
    Span::new(start, end)
}

fn display_width(s: &str) -> usize {
    UnicodeWidthStr::width(s.replace('\t', "    ").as_str())
}

fn indent_continuation(text: &str, width: usize) -> String {
    text.replace('\n', &format!("\n{}   ", " ".repeat(width)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Code;

    const CODE: Code = Code {
        code: "CP9999",
        name: "test-code",
    };

    #[test]
    fn renders_header_snippet_labels_and_help() {
        let text = "TASK: T\nRELATIONS:\n  A : TORQUE(TX) = 0 Nm\n";
        let start = text.find("TORQUE").unwrap();
        let unit = text.find("Nm").unwrap();
        let d = Diagnostic::error(CODE, Span::new(start, start + 10), "torque on `TX`")
            .with_label(
                Span::new(start, start + 10),
                "a translational degree of freedom",
            )
            .with_label(Span::new(unit, unit + 2), "unit of a torque")
            .with_help("use `FORCE(TX)`");
        let out = render(
            Source {
                path: "t.coplan",
                text,
            },
            &d,
            Options::default(),
        );
        insta::assert_snapshot!(out, @r"
        t.coplan:3:7: error[CP9999]: torque on `TX`
          |
        3 |   A : TORQUE(TX) = 0 Nm
          |       ^^^^^^^^^^ a translational degree of freedom
          |                      -- unit of a torque
          |
          = help: use `FORCE(TX)`
        ");
    }

    #[test]
    fn long_lines_are_cut_to_a_window_around_the_annotation() {
        let text = format!("R : TZ = {0}x + {0}1\n", "1 + ".repeat(100_000));
        let at = text.find('x').unwrap();
        let d = Diagnostic::error(CODE, Span::new(at, at + 1), "here")
            .with_label(Span::new(4, 6), "far away");
        let out = render(
            Source {
                path: "p",
                text: &text,
            },
            &d,
            Options::default(),
        );
        assert!(out.len() < 1000, "{out}");
        assert!(out.starts_with("p:1:400010: error[CP9999]"), "{out}");
        let source_line = out.lines().find(|l| l.contains('x')).unwrap();
        assert!(source_line.starts_with("1 | …1 + 1 + "), "{out}");
        assert!(source_line.ends_with('…'), "{out}");
        let caret_line = out.lines().find(|l| l.contains('^')).unwrap();
        assert_eq!(
            caret_line.chars().position(|c| c == '^'),
            source_line.chars().position(|c| c == 'x')
        );
    }

    #[test]
    fn colours_only_when_asked() {
        let text = "x";
        let d = Diagnostic::warning(CODE, Span::new(0, 1), "m");
        let plain = render(Source { path: "p", text }, &d, Options { color: false });
        let coloured = render(Source { path: "p", text }, &d, Options { color: true });
        assert!(!plain.contains('\x1b'));
        assert!(coloured.contains("\x1b[1;33m"));
    }

    #[test]
    fn empty_span_at_end_of_file_gets_one_caret() {
        let text = "TASK: T\n";
        let d = Diagnostic::error(CODE, Span::empty(text.len()), "expected `ENVIRONMENT`");
        let out = render(Source { path: "p", text }, &d, Options::default());
        assert!(out.starts_with("p:2:1: error[CP9999]"), "{out}");
        assert!(out.contains("^"), "{out}");
    }

    #[test]
    fn wide_characters_are_underlined_by_display_width() {
        let text = "  Peilöffnungslage : x";
        let start = text.find('x').unwrap();
        let d = Diagnostic::error(CODE, Span::new(start, start + 1), "m");
        let out = render(Source { path: "p", text }, &d, Options::default());
        let caret_line = out.lines().find(|l| l.contains('^')).unwrap();
        let source_line = out.lines().find(|l| l.contains("Peil")).unwrap();
        assert_eq!(
            caret_line.find('^').unwrap(),
            source_line.chars().position(|c| c == 'x').unwrap()
        );
    }
}
