//! The full two-arm validity check (both IKs, joint limits, every collision
//! pair) on the five planning tasks of thesis 6.8, today's exact check
//! (`TwoArmScene::without_broad_phase`) beside the check with the broad
//! phase, in the same run; and the collision test alone on TRANSPORT.
//!
//! `cargo bench -p coplan-world --bench validity`
//!
//! Per task three sets of configurations: START in its first valid
//! composite state (every pair tested, the worst case of a valid check),
//! a walk of small steps from there (successive checks of a planner's
//! motion), and random configurations around START/GOAL and in the sampling
//! box (most end at an IK, a limit or a first collision). After criterion's
//! figures a table gives the median time per check of the exact and the
//! fast check, measured in alternating rounds so that the load of the
//! machine falls on both alike.

use std::hint::black_box;
use std::time::{Duration, Instant};

use coplan_world::{Pose, TwoArmScene, TwoArmScratch, Validity, pose_from_language as p};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[path = "../tests/common/seed_tasks.rs"]
mod seed_tasks;

use seed_tasks::{Configuration, TaskWorld, all_tasks};

/// Configurations per set.
const SET: usize = 256;
/// Checks per round of the summary table, and its rounds per set and scene.
const ROUND: usize = 16;
const ROUNDS: usize = 2001;

struct Sets {
    name: &'static str,
    start: Vec<Configuration>,
    walk: Vec<Configuration>,
    random: Vec<Configuration>,
}

/// START in the first composite state where it is valid (grasps at t = 0).
fn valid_start(tw: &TaskWorld) -> Configuration {
    let mut scratch = tw.scene.scratch();
    let world_from_object = p(&tw.task.start);
    let grasps = tw.waypoints[0];
    let states = *tw
        .scene
        .composite_states()
        .iter()
        .find(|k| {
            tw.scene
                .check_with_grasps(&mut scratch, **k, &world_from_object, &grasps)
                .is_valid()
        })
        .expect("START valid in some state");
    Configuration {
        world_from_object,
        grasps,
        states,
    }
}

/// Steps of 5 mm and 0.5° in random directions from `from`, each from the last.
fn walk(from: &Configuration, rng: &mut ChaCha8Rng) -> Vec<Configuration> {
    let mut at = *from;
    (0..SET)
        .map(|_| {
            let unit = |rng: &mut ChaCha8Rng| {
                Vector3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                )
                .normalize()
            };
            let step = Translation3::from(unit(rng) * 0.005);
            let turn = UnitQuaternion::new(unit(rng) * 0.5f64.to_radians());
            let pose = at.world_from_object;
            at.world_from_object = Pose::from_parts(step * pose.translation, turn * pose.rotation);
            at
        })
        .collect()
}

fn sets(tw: &TaskWorld, seed: u64) -> Sets {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let start = valid_start(tw);
    Sets {
        name: tw.task.name,
        start: vec![start; SET],
        walk: walk(&start, &mut rng),
        random: (0..SET)
            .map(|_| tw.random_configuration(&mut rng))
            .collect(),
    }
}

/// Checks every configuration of `set` in order; the number of valid ones.
fn run(scene: &TwoArmScene, scratch: &mut TwoArmScratch, set: &[Configuration]) -> usize {
    set.iter()
        .filter(|c| {
            matches!(
                scene.check_with_grasps(
                    scratch,
                    black_box(c.states),
                    black_box(&c.world_from_object),
                    &c.grasps
                ),
                Validity::Valid { .. }
            )
        })
        .count()
}

/// Median nanoseconds per check of the exact and the fast scene over
/// alternating rounds of [`ROUND`] successive checks of `set`, cycling
/// through it. Rounds this short are seldom interrupted by other processes,
/// so the median shows the check, not the machine's load.
fn median_ns(exact: &TwoArmScene, fast: &TwoArmScene, set: &[Configuration]) -> (f64, f64) {
    let (mut se, mut sf) = (exact.scratch(), fast.scratch());
    let time = |scene: &TwoArmScene, scratch: &mut TwoArmScratch, chunk: &[Configuration]| {
        let t = Instant::now();
        black_box(run(scene, scratch, chunk));
        t.elapsed().as_secs_f64() * 1e9 / chunk.len() as f64
    };
    let (mut te, mut tf) = (Vec::new(), Vec::new());
    for chunk in set.chunks(ROUND).cycle().take(ROUNDS) {
        te.push(time(exact, &mut se, chunk));
        tf.push(time(fast, &mut sf, chunk));
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    (median(&mut te), median(&mut tf))
}

fn bench(c: &mut Criterion) {
    let tasks = all_tasks();
    let all: Vec<(Sets, TwoArmScene, &TwoArmScene)> = tasks
        .iter()
        .enumerate()
        .map(|(k, tw)| {
            let exact = tw.scene.clone().without_broad_phase();
            (sets(tw, k as u64), exact, &tw.scene)
        })
        .collect();
    for (s, exact, fast) in &all {
        let mut group = c.benchmark_group(format!("validity/{}", s.name));
        group.throughput(Throughput::Elements(SET as u64));
        for (what, set) in [
            ("start", &s.start),
            ("walk", &s.walk),
            ("random", &s.random),
        ] {
            for (variant, scene) in [("exact", exact), ("fast", *fast)] {
                let mut scratch = scene.scratch();
                group.bench_function(format!("{variant}_{what}"), |b| {
                    b.iter(|| run(scene, &mut scratch, set))
                });
            }
        }
        group.finish();
    }
    collision_only(c, &tasks[3]);
    summary(&all);
}

/// The collision test alone (the tools and links by forward kinematics) at
/// TRANSPORT's START, exact and fast.
fn collision_only(c: &mut Criterion, transport: &TaskWorld) {
    let start = valid_start(transport);
    let exact = transport.scene.clone().without_broad_phase();
    let mut scratch = transport.scene.scratch();
    let Validity::Valid { q } = transport.scene.check_with_grasps(
        &mut scratch,
        start.states,
        &start.world_from_object,
        &start.grasps,
    ) else {
        unreachable!()
    };
    for (variant, scene) in [("exact", &exact), ("fast", &transport.scene)] {
        let mut scratch = scene.scratch();
        c.bench_function(&format!("collision_only_transport_start/{variant}"), |b| {
            b.iter(|| {
                black_box(scene.collision_only(
                    &mut scratch,
                    black_box(&q),
                    black_box(&start.world_from_object),
                ))
            })
        });
    }
}

fn summary(all: &[(Sets, TwoArmScene, &TwoArmScene)]) {
    println!();
    println!(
        "validity check, median ns per check over {ROUNDS} alternating rounds of {ROUND} checks:"
    );
    println!(
        "{:<22} {:<7} {:>6} {:>9} {:>9} {:>6}",
        "task", "set", "valid", "exact", "fast", "ratio"
    );
    for (s, exact, fast) in all {
        for (what, set) in [
            ("start", &s.start),
            ("walk", &s.walk),
            ("random", &s.random),
        ] {
            let valid = run(fast, &mut fast.scratch(), set);
            let (e, f) = median_ns(exact, fast, set);
            println!(
                "{:<22} {:<7} {:>6} {:>9.0} {:>9.0} {:>6.2}",
                s.name,
                what,
                valid,
                e,
                f,
                e / f
            );
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30);
    targets = bench
}
criterion_main!(benches);
