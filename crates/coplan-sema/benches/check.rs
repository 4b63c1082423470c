//! Semantic analysis time (`cargo bench -p coplan-sema --bench check`).
//!
//! `analyze/<file>`: the semantic phase alone on the parsed AST of each file in
//! `tasks/` (target: under 10 ms per file); `parse_and_analyze_all`: parse and
//! analyse all 18 files. The environment catalogue is a small fixture (cell
//! loading is the world crate's and is not measured here). Results go into
//! the "coplan-sema" section of `docs/benchmarks.md`.

use std::hint::black_box;

use coplan_sema::{EnvObject, Environment, NamedFrame};
use criterion::{Criterion, criterion_group, criterion_main};

fn environment() -> Environment {
    let object = |name: &str, frames: &[&str]| EnvObject {
        name: name.into(),
        frames: frames
            .iter()
            .map(|f| NamedFrame {
                name: (*f).into(),
                object_from_frame: nalgebra::Isometry3::identity(),
            })
            .collect(),
        world_from_object: None,
    };
    Environment {
        name: "bench".into(),
        manipulators: vec!["Puma_1".into(), "Puma_2".into()],
        objects: [
            "Bolzen",
            "Passung",
            "Glasplatte",
            "Feder",
            "Peilstab",
            "Stange",
            "Platte",
            "Objekt",
            "Block",
            "Stab",
        ]
        .iter()
        .map(|n| object(n, &[]))
        .chain([object("Werkstück", &["Blickpunkt"])])
        .collect(),
        obstacles: vec![EnvObject {
            world_from_object: Some(nalgebra::Isometry3::identity()),
            ..object("Tisch", &["Tischkante"])
        }],
    }
}

fn bench(c: &mut Criterion) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tasks");
    let mut tasks: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "coplan"))
        .map(|p| {
            (
                p.file_stem().unwrap().to_string_lossy().into_owned(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    tasks.sort();
    let env = environment();
    let mut group = c.benchmark_group("analyze");
    for (name, text) in &tasks {
        let parse = coplan_syntax::parse(text);
        group.bench_function(name.as_str(), |b| {
            b.iter(|| coplan_sema::analyze(black_box(&parse.ast), Some(&env)))
        });
    }
    group.finish();
    c.bench_function("parse_and_analyze_all", |b| {
        b.iter(|| {
            for (_, t) in &tasks {
                let parse = coplan_syntax::parse(black_box(t));
                black_box(coplan_sema::analyze(&parse.ast, Some(&env)));
            }
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
