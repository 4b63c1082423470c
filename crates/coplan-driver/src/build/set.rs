//! Values for the task's real variables (`--set`, the project's
//! `[variables]`), written into its text.

use coplan_diagnostics::{Diagnostic, Span};

use coplan_sema::ir::RealVariable;
use coplan_world::ProjectVariables;

use super::codes::{UNKNOWN_VARIABLE, UNSET_VARIABLE};
use super::values::{AssignedValue, resolve};

/// The task text with the `--set` values in place of the real variables'
/// uses, or the diagnostics for variables without a value and unknown names.
pub fn apply_set(
    text: &str,
    analysis: &crate::Analysis,
    set: &[(String, f64)],
) -> Result<Option<String>, Vec<Diagnostic>> {
    apply_values(text, analysis, set, None).map(|(t, _)| t)
}

/// [`apply_set`] with the project's `[variables]` (and the task's file stem
/// for its own table) for the variables `--set` leaves open; also returns
/// each value and where it came from.
pub fn apply_values(
    text: &str,
    analysis: &crate::Analysis,
    set: &[(String, f64)],
    project: Option<(&ProjectVariables, Option<&str>)>,
) -> Result<(Option<String>, Vec<AssignedValue>), Vec<Diagnostic>> {
    substitute(text, analysis, set, project).map(|(t, a)| (t.map(|(t, _)| t), a))
}

/// The substituted text with its edits (`None`: nothing to substitute) and
/// every value with where it came from.
pub(crate) type Substituted = (Option<(String, ValueEdits)>, Vec<AssignedValue>);

/// [`apply_values`], with the edits that map the new text's spans back to
/// the original's.
pub(crate) fn substitute(
    text: &str,
    analysis: &crate::Analysis,
    set: &[(String, f64)],
    project: Option<(&ProjectVariables, Option<&str>)>,
) -> Result<Substituted, Vec<Diagnostic>> {
    let Some(ir) = &analysis.ir else {
        return Ok((None, Vec::new()));
    };
    let mut errors: Vec<Diagnostic> = set
        .iter()
        .filter(|(name, _)| !ir.real_variables.iter().any(|v| &v.name == name))
        .map(|(name, _)| unknown_variable(analysis, name))
        .collect();
    let mut edits: Vec<(Span, String)> = Vec::new();
    let mut assigned = Vec::new();
    for v in &ir.real_variables {
        let span = v
            .uses
            .first()
            .copied()
            .unwrap_or_else(|| analysis.task_span());
        match resolve(v, set, project, span) {
            Some(Ok(value)) => {
                for u in &v.uses {
                    let n = value.number_at(v.dimension, text.get(u.end..).unwrap_or(""));
                    edits.push((*u, number_text(n)));
                }
                assigned.push(value);
            }
            Some(Err(d)) => errors.push(d),
            None => errors.push(unset_variable(v, span)),
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    if edits.is_empty() {
        return Ok((None, assigned));
    }
    edits.sort_by_key(|(s, _)| std::cmp::Reverse(s.start));
    let mut out = text.to_string();
    let mut applied = Vec::new();
    for (s, n) in edits {
        if s.start <= s.end && s.end <= out.len() {
            out.replace_range(s.start..s.end, &n);
            applied.push((s, n.len()));
        }
    }
    applied.reverse();
    Ok((Some((out, ValueEdits { edits: applied })), assigned))
}

/// The replacements that wrote values into a task text: each original span
/// with the length of its replacement, in text order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ValueEdits {
    edits: Vec<(Span, usize)>,
}

impl ValueEdits {
    /// The span in the original text of span `s` of the substituted text; a
    /// span inside a written value covers the variable it replaced.
    pub fn original(&self, s: Span) -> Span {
        Span {
            start: self.original_offset(s.start, false),
            end: self.original_offset(s.end, true),
        }
    }

    fn original_offset(&self, offset: usize, is_end: bool) -> usize {
        // `shift`: how much longer the substituted text is before this point.
        let mut shift: isize = 0;
        for &(span, len) in &self.edits {
            let start = (span.start as isize + shift) as usize;
            if offset < start || (offset == start && !is_end) {
                break;
            }
            if offset <= start + len {
                return if is_end && offset > start {
                    span.end
                } else {
                    span.start
                };
            }
            shift += len as isize - (span.end - span.start) as isize;
        }
        (offset as isize - shift).max(0) as usize
    }

    /// A diagnostic about the substituted text, moved onto the original.
    pub fn diagnostic(&self, mut d: Diagnostic) -> Diagnostic {
        d.span = self.original(d.span);
        for label in &mut d.labels {
            label.span = self.original(label.span);
        }
        for suggestion in &mut d.suggestions {
            suggestion.span = self.original(suggestion.span);
        }
        d
    }
}

/// A number as the task text writes it (a negative one in parentheses).
fn number_text(value: f64) -> String {
    if value < 0.0 {
        format!("(-{})", -value)
    } else {
        format!("{value}")
    }
}

fn unknown_variable(analysis: &crate::Analysis, name: &str) -> Diagnostic {
    let known: Vec<String> = analysis
        .ir
        .iter()
        .flat_map(|ir| &ir.real_variables)
        .map(|v| format!("`{}`", v.name))
        .collect();
    let d = Diagnostic::error(
        UNKNOWN_VARIABLE.code,
        analysis.task_span(),
        format!("`--set {name}=…` names no real variable of the task"),
    );
    if known.is_empty() {
        d.with_note("the task has no real variables")
    } else {
        d.with_note(format!("its real variables: {}", known.join(", ")))
    }
}

fn unset_variable(v: &RealVariable, span: Span) -> Diagnostic {
    let mut d = Diagnostic::error(
        UNSET_VARIABLE.code,
        span,
        format!("real variable `{}` has no value", v.name),
    )
    .with_help(format!(
        "pass `--set {0}=VALUE`, or give it once in the project's coplan.toml: `[variables]` `{0} = \"…\"`",
        v.name
    ));
    for u in v.uses.iter().skip(1) {
        d = d.with_label(*u, "also used here");
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edits() -> ValueEdits {
        // "a + vv + b" with `vv` (2..4 after "a + ") replaced by "12345".
        ValueEdits {
            edits: vec![(Span { start: 4, end: 6 }, 5)],
        }
    }

    #[test]
    fn offsets_before_inside_and_after_a_value_map_back() {
        let e = edits();
        assert_eq!(
            e.original(Span { start: 0, end: 1 }),
            Span { start: 0, end: 1 }
        );
        assert_eq!(
            e.original(Span { start: 4, end: 9 }),
            Span { start: 4, end: 6 }
        );
        assert_eq!(
            e.original(Span { start: 5, end: 6 }),
            Span { start: 4, end: 6 }
        );
        // "a + 12345 + b": `b` at 12..13 substituted, 9..10 originally.
        assert_eq!(
            e.original(Span { start: 12, end: 13 }),
            Span { start: 9, end: 10 }
        );
        assert_eq!(
            e.original(Span { start: 0, end: 13 }),
            Span { start: 0, end: 10 }
        );
    }

    #[test]
    fn a_shorter_value_shifts_later_spans_back() {
        let e = ValueEdits {
            edits: vec![
                (Span { start: 2, end: 10 }, 1),
                (Span { start: 13, end: 15 }, 3),
            ],
        };
        // original "x verylong y zz w": after both edits "x 7 y 123 w".
        assert_eq!(
            e.original(Span { start: 4, end: 5 }),
            Span { start: 11, end: 12 }
        );
        assert_eq!(
            e.original(Span { start: 6, end: 9 }),
            Span { start: 13, end: 15 }
        );
        assert_eq!(
            e.original(Span { start: 10, end: 11 }),
            Span { start: 16, end: 17 }
        );
    }
}
