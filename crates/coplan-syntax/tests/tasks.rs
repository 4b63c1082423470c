//! Every shipped task parses cleanly, is in canonical layout, and formatting
//! keeps its meaning (the AST without spans is unchanged).

use std::path::{Path, PathBuf};

fn task_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tasks");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "coplan"))
        .collect();
    files.sort();
    assert!(
        files.len() >= 15,
        "expected the thesis's tasks in {}",
        dir.display()
    );
    files
}

mod support {
    include!("support.rs");
}
use support::ast_without_spans;

#[test]
fn tasks_parse_without_diagnostics() {
    for file in task_files() {
        let text = std::fs::read_to_string(&file).unwrap();
        let parse = coplan_syntax::parse(&text);
        assert!(
            parse.diagnostics.is_empty(),
            "{}: {:#?}",
            file.display(),
            parse.diagnostics
        );
        assert!(
            parse
                .ast
                .relations
                .as_ref()
                .is_some_and(|r| !r.items.is_empty()),
            "{}",
            file.display()
        );
    }
}

#[test]
fn formatting_is_idempotent_keeps_the_ast_and_tasks_are_formatted() {
    for file in task_files() {
        let text = std::fs::read_to_string(&file).unwrap();
        let once = coplan_syntax::format::format_text(&text).unwrap();
        let twice = coplan_syntax::format::format_text(&once).unwrap();
        assert_eq!(
            once,
            twice,
            "{}: formatting is not idempotent",
            file.display()
        );
        assert_eq!(
            ast_without_spans(&text),
            ast_without_spans(&once),
            "{}: formatting changed the AST",
            file.display()
        );
        assert_eq!(
            once,
            text,
            "{}: not in canonical layout (run `coplanc fmt`)",
            file.display()
        );
        let comments = |t: &str| t.lines().filter(|l| l.contains('#')).count();
        assert_eq!(
            comments(&text),
            comments(&once),
            "{}: comments lost",
            file.display()
        );
    }
}

#[test]
fn aliases_lower_to_the_same_ast() {
    let main = "TASK: T\nENVIRONMENT: E\nGRAPH:\n  R : A -> B\nRELATIONS:\n  R :\n    GOAL : (1, 2, 3, 4, 5, 6) AND\n    DIST(A.ORIGIN, B.ORIGIN) <= 3 AND\n    TX IN [1, 2] AND\n    (1, 0, 0)^T * (CROSS(a, b)) >= PI AND\n    SIN(t) <> 0\n";
    let alias = "TASK: T\nENVIRONMENT: E\nGRAPH:\n  R : A → B\nRELATIONS:\n  R :\n    ZIEL : (1, 2, 3, 4, 5, 6) AND\n    DISTANCE(A.ORIGIN, B.ORIGIN) ≤ 3 AND\n    TX ∈ [1, 2] AND\n    (1, 0, 0)ᵀ · (a × b) ≥ π AND\n    sin(t) ≠ 0\n";
    assert!(coplan_syntax::parse(alias).diagnostics.is_empty());
    assert_eq!(ast_without_spans(main), ast_without_spans(alias));
    assert_eq!(coplan_syntax::format::format_text(alias).unwrap(), main);
}
