//! Planning the synthetic 3-D slot problem (a bar turned through a slot in a
//! wall, 4 DOF + time and 6 DOF + time) with the thesis's strategy, and the
//! ablations.

#[path = "../tests/common/slot.rs"]
mod slot;

use std::hint::black_box;
use std::sync::atomic::AtomicBool;

use coplan_plan::*;
use criterion::{Criterion, criterion_group, criterion_main};
use slot::*;

fn options() -> PlannerOptions {
    PlannerOptions {
        local: LocalOptions {
            d_schutz_m: 0.02,
            ..LocalOptions::default()
        },
        termination: Termination::checks(5_000_000),
        ..PlannerOptions::default()
    }
}

fn bench(c: &mut Criterion) {
    let cancel = AtomicBool::new(false);
    let variants: [(&str, bool, PlannerOptions); 6] = [
        ("slot_4dof", false, options()),
        ("slot_6dof", true, options()),
        (
            "slot_4dof_goal_configurations",
            false,
            PlannerOptions {
                global: GlobalOptions {
                    goal_mode: GoalMode::Configurations,
                    ..options().global
                },
                ..options()
            },
        ),
        (
            "slot_4dof_fixed_weighting",
            false,
            PlannerOptions {
                local: LocalOptions {
                    weighting: Weighting::Fixed(1.0),
                    ..options().local
                },
                ..options()
            },
        ),
        (
            "slot_4dof_no_sliding",
            false,
            PlannerOptions {
                local: LocalOptions {
                    sliding: false,
                    ..options().local
                },
                ..options()
            },
        ),
        (
            "slot_4dof_no_post_processing",
            false,
            PlannerOptions {
                simplification: SimplificationOptions {
                    post_process: false,
                    ..options().simplification
                },
                ..options()
            },
        ),
    ];
    let mut group = c.benchmark_group("plan");
    group.sample_size(20);
    for (name, all_rotations, opts) in variants {
        let problem = slot_problem(all_rotations);
        let mut seed = 0u64;
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut world = SlotWorld::default();
                seed = seed.wrapping_add(1);
                let mut r = plan(&problem, &mut world, &opts, seed % 16, &cancel).unwrap();
                simplify(&problem, &mut world, &opts, seed % 16, &cancel, &mut r);
                black_box(r.stats.validity_checks)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
