//! `coplanc check` time (`cargo bench -p coplan-driver --bench check`).
//!
//! `check/<file>`: [`coplan_driver::check_source_at`] on each task of
//! `tasks/`, the whole of what `coplanc check FILE` does past reading the
//! file: parse, cell lookup and load, semantics, and for a task inside the
//! planner's class the planning problem, the two-arm scene and the
//! planner's START/GOAL validation (inverse kinematics, limits and
//! collisions in every composite kinematic state). Target: under 10 ms per
//! task. Results go into the "coplan-driver: check" section of
//! `docs/benchmarks.md`.

use std::hint::black_box;
use std::path::PathBuf;

use coplan_driver::world::CellSearchPath;
use criterion::{Criterion, criterion_group, criterion_main};

fn tasks() -> Vec<(String, PathBuf, String)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tasks");
    let mut tasks: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "coplan"))
        .map(|p| {
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            let text = std::fs::read_to_string(&p).unwrap();
            (name, p, text)
        })
        .collect();
    tasks.sort();
    tasks
}

fn bench(c: &mut Criterion) {
    let search = CellSearchPath::new();
    let mut group = c.benchmark_group("check");
    for (name, path, text) in &tasks() {
        group.bench_function(name.as_str(), |b| {
            b.iter(|| coplan_driver::check_source_at(black_box(text), Some(path), &search))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
