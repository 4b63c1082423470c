//! `coplanc check` time (`cargo bench -p coplan-driver --bench check`).
//!
//! `check/<file>`: [`coplan_driver::check_source_at`] on each task of
//! `tasks/`, the whole of what `coplanc check FILE` does past reading the
//! file: parse, cell lookup and load, semantics, and for a task inside the
//! planner's class the planning problem, the two-arm scene and the
//! planner's START/GOAL validation (inverse kinematics, limits and
//! collisions in every composite kinematic state). Target: under 10 ms per
//! task. `part/…` splits it: loading a cell, and for each plannable task
//! the planner's verdict (`verdict/`), its problem construction with the
//! collision scene (`problem/`) and its START/GOAL validation
//! (`endpoints/`). Results go into the "coplan-driver: check" section of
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
    // The parts: loading the cell, and the planner's verdict on a checked task.
    let mut group = c.benchmark_group("part");
    for cell in ["Zwei_Pumas", "Zwei_Pumas_mit_Tisch"] {
        group.bench_function(format!("load/{cell}"), |b| {
            b.iter(|| coplan_driver::bridge::load_cell(black_box(cell), None, &search).unwrap())
        });
    }
    for (name, path, text) in &tasks() {
        let a = coplan_driver::check_source_at(text, Some(path), &search);
        let ir = a.ir.unwrap();
        if !ir.plannability.is_plannable() {
            continue;
        }
        let cell =
            coplan_driver::bridge::load_cell(ir.environment.as_deref().unwrap(), None, &search)
                .unwrap();
        group.bench_function(format!("verdict/{name}"), |b| {
            b.iter(|| coplan_driver::bridge::planning_verdict(black_box(&ir), cell.clone()))
        });
        group.bench_function(format!("problem/{name}"), |b| {
            b.iter(|| coplan_driver::bridge::PlanningTask::new(black_box(&ir), cell.clone()))
        });
        let task = coplan_driver::bridge::PlanningTask::new(&ir, cell.clone()).unwrap();
        group.bench_function(format!("endpoints/{name}"), |b| {
            b.iter(|| black_box(&task).endpoint_diagnostics())
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
