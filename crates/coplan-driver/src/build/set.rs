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
    for (s, n) in edits {
        if s.start <= s.end && s.end <= out.len() {
            out.replace_range(s.start..s.end, &n);
        }
    }
    Ok((Some(out), assigned))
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
