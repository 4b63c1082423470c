//! Criterion benchmarks: analytic IK per arm, FK and link poses.

use std::hint::black_box;
use std::path::PathBuf;

use coplan_robot::{JointVector, KinematicState, Robot};
use criterion::{Criterion, criterion_group, criterion_main};

fn puma() -> Robot {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots/puma560/puma560.urdf");
    Robot::from_urdf_file(&path).expect("shipped URDF loads")
}

/// A fixed spread of configurations inside the limits.
fn configurations(robot: &Robot, n: usize) -> Vec<JointVector> {
    (0..n)
        .map(|i| {
            let mut q = [0.0; 6];
            for (j, joint) in robot.joints().iter().enumerate() {
                let u = ((i * 7 + j * 13) % 97) as f64 / 97.0;
                q[j] =
                    joint.limits.lower_rad + u * (joint.limits.upper_rad - joint.limits.lower_rad);
            }
            q
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let robot = puma();
    let qs = configurations(&robot, 64);
    let poses: Vec<_> = qs.iter().map(|q| robot.forward(q)).collect();
    let states: Vec<KinematicState> = qs.iter().map(|q| robot.kinematic_state(q)).collect();

    let mut i = 0;
    c.bench_function("puma560/inverse_all_8", |b| {
        b.iter(|| {
            i = (i + 1) % poses.len();
            black_box(robot.inverse(black_box(&poses[i])))
        })
    });
    let mut i = 0;
    c.bench_function("puma560/inverse_in_state", |b| {
        b.iter(|| {
            i = (i + 1) % poses.len();
            black_box(robot.inverse_in_state(black_box(&poses[i]), states[i]))
        })
    });
    let mut i = 0;
    c.bench_function("puma560/forward", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            black_box(robot.forward(black_box(&qs[i])))
        })
    });
    let mut out = Vec::with_capacity(robot.links().len());
    let mut i = 0;
    c.bench_function("puma560/forward_and_link_poses", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            let f = robot.forward(black_box(&qs[i]));
            robot.link_poses(black_box(&qs[i]), &mut out);
            black_box((f, out.len()))
        })
    });
    let mut i = 0;
    c.bench_function("puma560/jacobian", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            black_box(robot.jacobian(black_box(&qs[i])))
        })
    });
    let mut i = 0;
    c.bench_function("puma560/radii_of_action", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            black_box(robot.radii_of_action(black_box(&qs[i]), 0.2))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
