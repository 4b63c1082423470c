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

fn render_with_index(
    source: Source<'_>,
    index: &LineIndex,
    diagnostic: &Diagnostic,
    options: Options,
) -> String {
    let style = Style { on: options.color };
    let text = source.text;
    let start = index.line_col(text, diagnostic.span.start);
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

    // Primary annotation first, then labels in source order.
    let mut annotations: Vec<(Span, &str, bool)> = vec![(diagnostic.span, "", true)];
    let mut labels: Vec<_> = diagnostic.labels.iter().collect();
    labels.sort_by_key(|l| l.span.start);
    annotations.extend(labels.iter().map(|l| (l.span, l.message.as_str(), false)));
    // The primary span's message is the first label at the same span, if any.
    if let Some(pos) = annotations
        .iter()
        .skip(1)
        .position(|a| a.0 == diagnostic.span)
    {
        let label = annotations.remove(pos + 1);
        annotations[0].1 = label.1;
    }

    let mut lines: Vec<usize> = annotations
        .iter()
        .map(|a| index.line_of(a.0.start))
        .collect();
    lines.sort_unstable();
    lines.dedup();
    let width = lines.last().map_or(1, |l| (l + 1).to_string().len());
    let pad = " ".repeat(width);
    let _ = writeln!(out, "{pad} {}", style.gutter("|"));
    let mut previous: Option<usize> = None;
    for &line in &lines {
        if let Some(prev) = previous {
            if line > prev + 1 {
                let _ = writeln!(out, "{}", style.gutter("..."));
            }
        }
        previous = Some(line);
        let line_span = index.line_span(text, line);
        let line_text = &text[line_span.start..line_span.end];
        let _ = writeln!(
            out,
            "{} {}",
            style.gutter(&format!("{:>width$} |", line + 1)),
            line_text.replace('\t', "    ")
        );
        for &(span, message, primary) in annotations
            .iter()
            .filter(|a| index.line_of(a.0.start) == line)
        {
            let from = span.start.clamp(line_span.start, line_span.end);
            let to = span.end.clamp(from, line_span.end);
            let lead = display_width(&text[line_span.start..from]);
            let mut marks = display_width(&text[from..to]);
            if marks == 0 {
                marks = 1;
            }
            let mark = if primary { "^" } else { "-" };
            let underline = format!("{}{}", " ".repeat(lead), mark.repeat(marks));
            let painted = if primary {
                style.severity(diagnostic.severity, &underline)
            } else {
                style.gutter(&underline)
            };
            let message = if message.is_empty() {
                String::new()
            } else {
                format!(" {message}")
            };
            let painted_message = if primary {
                style.severity(diagnostic.severity, &message)
            } else {
                style.gutter(&message)
            };
            let _ = writeln!(
                out,
                "{pad} {} {painted}{painted_message}",
                style.gutter("|")
            );
        }
    }
    if !diagnostic.help.is_empty()
        || !diagnostic.notes.is_empty()
        || !diagnostic.suggestions.is_empty()
    {
        let _ = writeln!(out, "{pad} {}", style.gutter("|"));
    }
    for note in &diagnostic.notes {
        let _ = writeln!(
            out,
            "{pad} {} {}",
            style.gutter("="),
            indent_continuation(&format!("{}: {note}", style.bold("note")), width)
        );
    }
    for help in &diagnostic.help {
        let _ = writeln!(
            out,
            "{pad} {} {}",
            style.gutter("="),
            indent_continuation(&format!("{}: {help}", style.bold("help")), width)
        );
    }
    // Suggestions are shown as help only where no help line says it already.
    for suggestion in diagnostic
        .suggestions
        .iter()
        .filter(|_| diagnostic.help.is_empty())
    {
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
    out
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
