//! `--set`: values for the task's real variables, written into its text.

use coplan_diagnostics::{Diagnostic, Span};

use super::codes::{UNKNOWN_VARIABLE, UNSET_VARIABLE};

/// The task text with the `--set` values in place of the real variables'
/// uses, or the diagnostics for variables without a value and unknown names.
pub fn apply_set(
    text: &str,
    analysis: &crate::Analysis,
    set: &[(String, f64)],
) -> Result<Option<String>, Vec<Diagnostic>> {
    let Some(ir) = &analysis.ir else {
        return Ok(None);
    };
    let mut errors = Vec::new();
    for (name, _) in set {
        if !ir.real_variables.iter().any(|v| &v.name == name) {
            let known: Vec<String> = ir
                .real_variables
                .iter()
                .map(|v| format!("`{}`", v.name))
                .collect();
            let mut d = Diagnostic::error(
                UNKNOWN_VARIABLE.code,
                analysis.task_span(),
                format!("`--set {name}=…` names no real variable of the task"),
            );
            d = if known.is_empty() {
                d.with_note("the task has no real variables")
            } else {
                d.with_note(format!("its real variables: {}", known.join(", ")))
            };
            errors.push(d);
        }
    }
    let mut edits: Vec<(Span, String)> = Vec::new();
    for v in &ir.real_variables {
        match set.iter().rev().find(|(n, _)| *n == v.name) {
            Some((_, value)) => {
                let number = if *value < 0.0 {
                    format!("(-{})", -value)
                } else {
                    format!("{value}")
                };
                for u in &v.uses {
                    edits.push((*u, number.clone()));
                }
            }
            None => {
                let span = v
                    .uses
                    .first()
                    .copied()
                    .unwrap_or_else(|| analysis.task_span());
                let mut d = Diagnostic::error(
                    UNSET_VARIABLE.code,
                    span,
                    format!("real variable `{}` has no value", v.name),
                )
                .with_help(format!("pass `--set {}=VALUE`", v.name));
                for u in v.uses.iter().skip(1) {
                    d = d.with_label(*u, "also used here");
                }
                errors.push(d);
            }
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    if edits.is_empty() {
        return Ok(None);
    }
    edits.sort_by_key(|(s, _)| std::cmp::Reverse(s.start));
    let mut out = text.to_string();
    for (s, n) in edits {
        if s.start <= s.end && s.end <= out.len() {
            out.replace_range(s.start..s.end, &n);
        }
    }
    Ok(Some(out))
}
