//! A mistake repeated all over a large generated file is reported at most
//! `MAX_PER_CODE` times per code, plus one diagnostic per code that counts
//! the rest (the language server publishes what `check` returns).

use coplan_driver::MAX_PER_CODE;
use coplan_driver::diagnostics::Severity;

/// A valid task with `n` more relations, each parallel to `Transport`.
fn parallel_edges(n: usize) -> String {
    let mut graph = String::new();
    let mut relations = String::new();
    for i in 0..n {
        graph.push_str(&format!("  Parallel_{i} : Glasplatte -> Welt\n"));
        relations.push_str(&format!("  Parallel_{i} :\n"));
    }
    format!(
        "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  EFFECTOR Puma_1, Puma_2\n  OBJECT   Glasplatte\n  FRAME    Welt\n  \
         Greifpunkt_1 : Puma_1 -> Glasplatte\n  Greifpunkt_2 : Puma_2 -> Glasplatte\n  Transport    : Glasplatte -> Welt\n{graph}\
         RELATIONS:\n  Greifpunkt_1 : FIXED : (-200, 0, 100, 0, 0, 0)\n  Greifpunkt_2 : FIXED : (200, 0, 100, 0, 0, 0)\n  \
         Transport :\n    START : (100, -450, 100, 0, 0, 0) AND\n    GOAL : (400, 800, 100, 0, 0, 0)\n{relations}"
    )
}

#[test]
fn a_repeated_mistake_is_reported_a_hundred_times_and_counted() {
    let n = 1000;
    let analysis = coplan_driver::check_source(&parallel_edges(n));
    let mut per_code = std::collections::BTreeMap::<&str, usize>::new();
    for d in &analysis.diagnostics {
        *per_code.entry(d.code.code).or_default() += 1;
    }
    for (code, count) in &per_code {
        assert!(*count <= MAX_PER_CODE + 1, "{code}: {count} diagnostics");
    }
    let duplicate: Vec<_> = analysis
        .diagnostics
        .iter()
        .filter(|d| d.code.code == "CP1102")
        .collect();
    assert_eq!(duplicate.len(), MAX_PER_CODE + 1, "{per_code:?}");
    let summary = duplicate
        .iter()
        .find(|d| d.message.contains("not shown"))
        .expect("a diagnostic that counts the rest");
    assert_eq!(
        summary.message,
        format!(
            "{} more diagnostics `CP1102 duplicate-edge` not shown",
            n - MAX_PER_CODE
        )
    );
    assert_eq!(summary.severity, Severity::Warning);
    assert!(
        analysis.diagnostics.len() < 10 * MAX_PER_CODE,
        "{} diagnostics",
        analysis.diagnostics.len()
    );
}

#[test]
fn a_small_file_keeps_every_diagnostic() {
    let analysis = coplan_driver::check_source(&parallel_edges(MAX_PER_CODE));
    let duplicate = analysis
        .diagnostics
        .iter()
        .filter(|d| d.code.code == "CP1102")
        .count();
    assert_eq!(duplicate, MAX_PER_CODE);
    assert!(
        analysis
            .diagnostics
            .iter()
            .all(|d| d.code.code != "CP1102" || !d.message.contains("not shown"))
    );
}
