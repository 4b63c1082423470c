//! Applies every machine-applicable suggestion of every diagnostic of
//! `tasks/invalid/` to the text, checks again, and asserts that the fix did
//! what it says: the diagnostic it fixes is gone (no diagnostic of that code
//! at that place) and no error appears that was not there before.
//!
//! The test runs over whatever files the directory holds.

use std::path::Path;

use coplan_driver::diagnostics::{Diagnostic, Severity, Suggestion};
use coplan_driver::world::CellSearchPath;

mod corpus;
use corpus::invalid_files;

/// Where the byte `offset` of the old text is after the edit (`None`: the
/// edit replaced it).
fn moved(offset: usize, edit: &Suggestion) -> Option<usize> {
    if offset <= edit.span.start {
        Some(offset)
    } else if offset >= edit.span.end {
        Some(offset + edit.replacement.len() - (edit.span.end - edit.span.start))
    } else {
        None
    }
}

fn apply(text: &str, edit: &Suggestion) -> String {
    format!(
        "{}{}{}",
        &text[..edit.span.start],
        edit.replacement,
        &text[edit.span.end..]
    )
}

/// What is wrong with applying `edit`, the fix of `fixed`, to `text`.
fn check_fix(
    path: &Path,
    text: &str,
    before: &[Diagnostic],
    fixed: &Diagnostic,
    edit: &Suggestion,
    search: &CellSearchPath,
) -> Vec<String> {
    let fixed_text = apply(text, edit);
    let after = coplan_driver::check_source_at(&fixed_text, Some(path), search).diagnostics;
    let what = format!(
        "{}: {} `{}` (\"{}\": `{}` → `{}`)",
        path.file_name().unwrap().to_string_lossy(),
        fixed.code.code,
        fixed.message,
        edit.message,
        &text[edit.span.start..edit.span.end],
        edit.replacement
    );
    let mut problems = Vec::new();
    let place = moved(fixed.span.start, edit).unwrap_or(edit.span.start);
    if after
        .iter()
        .any(|d| d.code == fixed.code && d.span.start == place)
    {
        problems.push(format!("{what}: the diagnostic is still there"));
    }
    let old_errors: Vec<(&str, Option<usize>)> = before
        .iter()
        .filter(|d| d.severity == Severity::Error)
        .map(|d| (d.code.code, moved(d.span.start, edit)))
        .collect();
    for d in after.iter().filter(|d| d.severity == Severity::Error) {
        if !old_errors.contains(&(d.code.code, Some(d.span.start))) {
            problems.push(format!(
                "{what}: new error {} `{}` at byte {}",
                d.code.code, d.message, d.span.start
            ));
        }
    }
    problems
}

#[test]
fn every_machine_applicable_suggestion_fixes_what_it_says() {
    let search = CellSearchPath::new();
    let mut problems = Vec::new();
    let mut applied = 0;
    for path in invalid_files() {
        let text = std::fs::read_to_string(&path).unwrap();
        let before = coplan_driver::check_source_at(&text, Some(&path), &search).diagnostics;
        for d in &before {
            for edit in &d.suggestions {
                applied += 1;
                problems.extend(check_fix(&path, &text, &before, d, edit, &search));
            }
        }
    }
    assert!(applied >= 10, "only {applied} suggestions in the corpus");
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}
