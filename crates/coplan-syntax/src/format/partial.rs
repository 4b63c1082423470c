//! Formatting a file with syntax errors (the editor's formatting): the
//! sections without an error get the canonical layout, the sections with
//! one are left byte for byte. A section is the text from a line that
//! starts with a section keyword (`TASK:`, `GRAPH:`, …) to the next such
//! line; the text before the first one (comments) counts as a section too.

use coplan_diagnostics::{Severity, Span};

use super::{FormatError, format_text};

/// The section keywords that start a line of a section's head.
const SECTION_KEYWORDS: &[&str] = &[
    "TASK",
    "ENVIRONMENT",
    "GRAPH",
    "RELATIONS",
    "GLOBAL_CONSTRAINT",
    "TERMINATION_CONDITIONS",
];

/// The result of [`format_around_errors`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Partial {
    /// The whole new text.
    pub text: String,
    /// The sections left as they were (spans in the original text).
    pub left_alone: Vec<Span>,
}

/// The keyword of a line that starts a section.
fn section_keyword(line: &str) -> Option<&'static str> {
    SECTION_KEYWORDS.iter().copied().find(|k| {
        line.strip_prefix(k)
            .is_some_and(|rest| rest.trim_start().starts_with(':'))
    })
}

/// The sections of `text`: spans and keywords (`None` for the text before
/// the first section).
fn sections(text: &str) -> Vec<(Span, Option<&'static str>)> {
    let mut out: Vec<(Span, Option<&'static str>)> = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        match section_keyword(line) {
            Some(k) => out.push((Span::new(offset, offset + line.len()), Some(k))),
            None => match out.last_mut() {
                Some(last) => last.0.end = offset + line.len(),
                None => out.push((Span::new(offset, offset + line.len()), None)),
            },
        }
        offset += line.len();
    }
    out
}

/// An empty section of the kind `keyword` that parses.
fn placeholder(keyword: &str) -> String {
    match keyword {
        "TASK" | "ENVIRONMENT" => format!("{keyword}: Broken\n"),
        _ => format!("{keyword}:\n"),
    }
}

/// Formats the sections of `text` that have no syntax error and leaves the
/// others as they are. `Err` when no section can be formatted, or when the
/// well-formed sections do not form a well-formed file on their own (their
/// layout would then depend on the broken text).
pub fn format_around_errors(text: &str) -> Result<Partial, FormatError> {
    let parse = crate::parse(text);
    let errors: Vec<Span> = parse
        .diagnostics
        .iter()
        .filter(|d| d.severity == Severity::Error)
        .map(|d| d.span)
        .collect();
    let refuse = FormatError::SyntaxErrors {
        count: errors.len().max(1),
    };
    let parts = sections(text);
    let broken = |s: Span| {
        errors.iter().any(|e| {
            (e.start < s.end && e.end > s.start)
                || (e.is_empty() && e.start == s.end && s.end == text.len())
        })
    };
    let good = parts.iter().filter(|(s, _)| !broken(*s)).count();
    if good == 0 || good == parts.len() {
        return Err(refuse);
    }
    // A broken section is replaced by an empty one, so that the file keeps
    // its structure (every section in its place) while it is formatted.
    let mut well_formed = String::new();
    for (s, keyword) in &parts {
        match keyword {
            Some(k) if broken(*s) => well_formed.push_str(&placeholder(k)),
            None if broken(*s) => {}
            _ => well_formed.push_str(&text[s.start..s.end]),
        }
        if !well_formed.is_empty() && !well_formed.ends_with('\n') {
            well_formed.push('\n');
        }
    }
    let formatted = format_text(&well_formed).map_err(|_| refuse.clone())?;
    let mut formatted_parts = sections(&formatted).into_iter();
    let mut out = String::new();
    let mut left_alone = Vec::new();
    for (s, keyword) in parts {
        // The formatted text has a prefix only when the original has a good one.
        let next = match keyword {
            None if broken(s) => None,
            _ => formatted_parts.next(),
        };
        if broken(s) {
            left_alone.push(s);
            out.push_str(&text[s.start..s.end]);
            if keyword.is_some() && next.is_none_or(|(_, k)| k != keyword) {
                return Err(refuse);
            }
            continue;
        }
        match next {
            Some((f, k)) if k == keyword => out.push_str(&formatted[f.start..f.end]),
            _ => return Err(refuse),
        }
    }
    Ok(Partial {
        text: out,
        left_alone,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_broken_section_stays_byte_for_byte_and_the_others_are_formatted() {
        let text = "TASK:   T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  EFFECTOR   Puma_1\n  R : Puma_1 -> ((\nRELATIONS:\n    R :   FIXED:(0,0,0,0,0,0)\n";
        let p = format_around_errors(text).unwrap();
        assert!(
            p.text.contains("  EFFECTOR   Puma_1\n  R : Puma_1 -> ((\n"),
            "{}",
            p.text
        );
        assert!(p.text.starts_with("TASK: T\n"), "{}", p.text);
        assert!(!p.text.contains("R :   FIXED"), "{}", p.text);
        assert_eq!(p.left_alone.len(), 1);
    }

    #[test]
    fn a_file_without_errors_or_without_any_good_section_is_refused() {
        assert!(format_around_errors("TASK: T\n").is_err());
        assert!(format_around_errors("TASK: ((\n").is_err());
    }
}
