//! Parse + lowering time (`cargo bench -p coplan-syntax --bench parse`).
//!
//! `large_task_10000_lines` is a generated task of 10 000 lines (target: under
//! 50 ms); `seed_tasks` parses every file in `tasks/`. Results go into
//! `docs/benchmarks.md`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};

mod generate;
use generate::generated_task;

fn bench(c: &mut Criterion) {
    let large = generated_task(10_000);
    assert!(large.lines().count() >= 10_000);
    assert!(coplan_syntax::parse(&large).diagnostics.is_empty());
    // Parse + lowering; the result is dropped outside the timed region
    // (freeing a 10 000-line tree and AST is not parsing, and an editor keeps
    // them). The second benchmark includes the deallocation.
    c.bench_function("large_task_10000_lines", |b| {
        b.iter_with_large_drop(|| coplan_syntax::parse(black_box(&large)))
    });
    c.bench_function("large_task_10000_lines_with_drop", |b| {
        b.iter(|| coplan_syntax::parse(black_box(&large)))
    });

    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tasks");
    let mut tasks: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "coplan"))
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect();
    tasks.sort();
    c.bench_function("seed_tasks_all", |b| {
        b.iter(|| {
            for t in &tasks {
                black_box(coplan_syntax::parse(black_box(t)));
            }
        })
    });
    let transport = tasks
        .iter()
        .find(|t| t.contains("TASK: Transport\n"))
        .cloned()
        .unwrap_or_default();
    c.bench_function("transport_parse_and_format", |b| {
        b.iter(|| coplan_syntax::format::format_text(black_box(&transport)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
