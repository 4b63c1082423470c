//! One full two-arm validity check on the TRANSPORT cell (thesis 6.8.4): both
//! IKs, joint limits and every collision pair; and the collision test alone.
//!
//! `cargo bench -p coplan-world --bench validity`

use std::hint::black_box;

use coplan_world::{CellSearchPath, TwoArmScene, Validity, pose_from_language as p};
use criterion::{Criterion, criterion_group, criterion_main};

fn transport() -> TwoArmScene {
    let cell = CellSearchPath::new()
        .load("Zwei_Pumas_mit_Tisch")
        .expect("shipped cell");
    let grasps = [
        p(&[320.0, -5.0, 58.0, 174.0, 1.0, 22.0]),
        p(&[-255.0, 35.0, 60.0, 174.0, 1.0, 22.0]),
    ];
    TwoArmScene::new(
        &cell,
        "Block",
        ["Puma_1", "Puma_2"],
        grasps,
        cell.guard_layer_m,
    )
    .expect("scene")
}

fn bench(c: &mut Criterion) {
    let scene = transport();
    let start = p(&[94.0, -112.0, 1027.0, 0.0, 0.0, 0.0]);
    let mut scratch = scene.scratch();
    let state = *scene
        .composite_states()
        .iter()
        .find(|k| scene.check(&mut scratch, **k, &start).is_valid())
        .expect("START valid in some state");
    let Validity::Valid { q } = scene.check(&mut scratch, state, &start) else {
        unreachable!()
    };
    println!(
        "TRANSPORT START: state {} × {}, {} shape pairs",
        state[0],
        state[1],
        scene.collision_scene().pair_count()
    );

    c.bench_function("two_arm_check_transport_start_valid", |b| {
        b.iter(|| black_box(scene.check(&mut scratch, black_box(state), black_box(&start))))
    });
    c.bench_function("collision_only_transport_start", |b| {
        b.iter(|| black_box(scene.collision_only(&mut scratch, black_box(&q), black_box(&start))))
    });
    // a pose on the direct path inside the cube: rejected by a collision
    let in_cube = p(&[94.0, 150.0, 1027.0, 0.0, 0.0, 0.0]);
    c.bench_function("two_arm_check_transport_in_cube", |b| {
        b.iter(|| black_box(scene.check(&mut scratch, black_box(state), black_box(&in_cube))))
    });
    c.bench_function("two_arm_check_all_64_states_start", |b| {
        b.iter(|| black_box(scene.any_state_valid(&mut scratch, black_box(&start))))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
