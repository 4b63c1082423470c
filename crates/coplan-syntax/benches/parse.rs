//! Parse + lowering time (`cargo bench -p coplan-syntax --bench parse`).
//!
//! `large_task_10000_lines` is a generated task of 10 000 lines (target: under
//! 50 ms); `seed_tasks` parses every file in `tasks/`. Results go into
//! `docs/benchmarks.md`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};

/// A task of at least `lines` lines: a graph of auxiliary frames and, per
/// edge, a relation with START, a few value and range constraints, an
/// interpolation and a termination list.
pub fn generated_task(lines: usize) -> String {
    let relations = lines / 13 + 1;
    let mut out = String::from(
        "# generated for the parser benchmark\nTASK: Gross\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  EFFECTOR Puma_1, Puma_2\n  OBJECT   Platte\n",
    );
    for i in 0..relations {
        out.push_str(&format!("  R_{i} : F_{i} -> Platte\n"));
    }
    out.push_str("RELATIONS:\n");
    for i in 0..relations {
        out.push_str(&format!(
            "  R_{i} :\n    START : ({i}, -450.5, 100, 0, 0, 90) AND\n    TZ = 1027 + {i} * 2 AND\n    RX IN [-10, 10] AND\n    DIST(F_{i}.ORIGIN, Welt.XY_PLANE) > 20 cm AND\n    SPEED(TZ) <= v mm/s AND\n    LINEAR_INTERPOLATED :\n      (0, 10, 30, 0, 0, 0),\n      (60, 10, 30, 0, -90, 0)\n    END_INTERPOLATED\n    TERMINATION:\n      STOP_{i} : FORCE(TZ) < -F N\n"
        ));
    }
    out.push_str("TERMINATION_CONDITIONS:\n  FERTIG : STOP_0 OR (T = 1)\n");
    out
}

fn bench(c: &mut Criterion) {
    let large = generated_task(10_000);
    assert!(large.lines().count() >= 10_000);
    assert!(coplan_syntax::parse(&large).diagnostics.is_empty());
    c.bench_function("large_task_10000_lines", |b| {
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
