//! Criterion benchmark: time scaling of a 1000-sample two-arm path.

use std::hint::black_box;

use coplan_time::synthetic::{puma_like_limits, two_arm_wave};
use coplan_time::{ScalingOptions, TaskConstraints, scale};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let path = two_arm_wave(1000);
    let limits = [puma_like_limits(), puma_like_limits()];
    let joints_only = TaskConstraints::default();
    let with_task = TaskConstraints {
        max_speed_m_s: Some(0.5),
        max_acceleration_m_s2: Some(1.0),
        ..TaskConstraints::default()
    };
    let options = ScalingOptions::default();
    let mut group = c.benchmark_group("scale");
    group.sample_size(20);
    group.bench_function("two_arm_1000_joint_limits", |b| {
        b.iter(|| scale(black_box(&path), &limits, &joints_only, &options).unwrap())
    });
    group.bench_function("two_arm_1000_with_speed_and_acceleration", |b| {
        b.iter(|| scale(black_box(&path), &limits, &with_task, &options).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
