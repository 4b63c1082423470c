//! Runs every file of `tasks/invalid/` through the checker and compares the
//! diagnostics with the file's annotations.
//!
//! A file is annotated with lines `# expect: CODE [CODE …] @ LINE` (1-based
//! line of the diagnostic's primary span). Every error and warning must be
//! annotated, and every annotation must be produced: a missing, misplaced or
//! extra error (or warning) fails the test. Information diagnostics (closed
//! chains, real variables, plannability) are compared only for the codes a
//! file annotates.

use coplan_driver::diagnostics::{LineIndex, Severity};
use coplan_driver::world::CellSearchPath;

mod corpus;

fn expectations(text: &str) -> Vec<(String, usize)> {
    let mut out = Vec::new();
    for line in text.lines() {
        let Some(rest) = line.trim().strip_prefix("# expect:") else {
            continue;
        };
        let Some((codes, at)) = rest.split_once('@') else {
            panic!("malformed annotation `{line}`");
        };
        let at: usize = at.trim().parse().expect("line number");
        for code in codes.split_whitespace() {
            out.push((code.to_string(), at));
        }
    }
    out.sort();
    out
}

#[test]
fn every_invalid_task_gives_exactly_its_annotated_diagnostics() {
    let files = corpus::invalid_files();
    assert!(files.len() >= 150, "only {} files", files.len());
    let search = CellSearchPath::new();
    let mut failures = Vec::new();
    let mut codes_seen = std::collections::BTreeSet::new();
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        let expected = expectations(&text);
        assert!(
            !expected.is_empty(),
            "{}: no `# expect:` line",
            path.display()
        );
        let annotated: Vec<&str> = expected.iter().map(|(c, _)| c.as_str()).collect();
        let analysis = coplan_driver::check_source_at(&text, Some(path), &search);
        let index = LineIndex::new(&text);
        let mut actual: Vec<(String, usize)> = analysis
            .diagnostics
            .iter()
            .filter(|d| d.severity != Severity::Info || annotated.contains(&d.code.code))
            .map(|d| {
                let line = index.line_col(&text, d.span.start).line + 1;
                (d.code.code.to_string(), line)
            })
            .collect();
        actual.sort();
        codes_seen.extend(expected.iter().map(|(c, _)| c.clone()));
        if actual != expected {
            let detail: Vec<String> = analysis
                .diagnostics
                .iter()
                .map(|d| {
                    let line = index.line_col(&text, d.span.start).line + 1;
                    format!(
                        "    {}:{line} {} {}",
                        d.severity.as_str(),
                        d.code.code,
                        d.message
                    )
                })
                .collect();
            failures.push(format!(
                "{}\n  expected {expected:?}\n  actual   {actual:?}\n{}",
                path.file_name().unwrap().to_string_lossy(),
                detail.join("\n")
            ));
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
    // Every code that `coplanc check` can report past the syntax has a file:
    // names, graph, types, consistency, the plannability verdict (the
    // structural one and the planner's: unsupported constraints, START and
    // GOAL) and the grips' contact with the object. The cell loader's code and the other planning, timing and
    // code-generation codes (reported by `plan` and `build`) are tested by
    // the planning and build tests instead.
    for c in coplan_driver::all_codes() {
        let code = c.code.code;
        let checked = ["CP1", "CP2", "CP3"].iter().any(|p| code.starts_with(p))
            || ["CP5001", "CP5002", "CP5003", "CP5005", "CP5030"].contains(&code);
        if !checked {
            continue;
        }
        assert!(
            codes_seen.contains(code),
            "no file in tasks/invalid exercises {code}"
        );
    }
}
