//! The broad phase changes no answer: on the five planning tasks of thesis
//! 6.8 the check with it gives the validity and the first reason of the
//! exact check ([`TwoArmScene::without_broad_phase`]), query after query on
//! one scratch each (the first collision depends on the pair that collided
//! in the query before), on random configurations, random joint vectors and
//! configurations within nanometres of a contact.

use std::sync::OnceLock;

use coplan_world::{JointVector, Pose, Reason, TwoArmScene, Validity};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

mod common;
use common::seed_tasks::{Configuration, TaskWorld, all_tasks};

/// Each task with its exact reference scene.
fn worlds() -> &'static [(TaskWorld, TwoArmScene)] {
    static WORLDS: OnceLock<Vec<(TaskWorld, TwoArmScene)>> = OnceLock::new();
    WORLDS.get_or_init(|| {
        all_tasks()
            .into_iter()
            .map(|tw| {
                let exact = tw.scene.clone().without_broad_phase();
                (tw, exact)
            })
            .collect()
    })
}

/// Random joint vectors inside the limits of both arms (±π where a joint has none).
fn random_joints(scene: &TwoArmScene, rng: &mut ChaCha8Rng) -> [JointVector; 2] {
    scene.robots().map(|robot| {
        let mut q = [0.0; 6];
        for (qi, joint) in q.iter_mut().zip(robot.joints()) {
            let lo = joint.limits.lower_rad.max(-std::f64::consts::PI);
            let hi = joint.limits.upper_rad.min(std::f64::consts::PI);
            *qi = rng.random_range(lo..=hi);
        }
        q
    })
}

fn lerp_joints(a: &[JointVector; 2], b: &[JointVector; 2], u: f64) -> [JointVector; 2] {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] + (b[i][j] - a[i][j]) * u))
}

/// The collision test alone on both scenes; panics when they differ.
fn same_collision(
    (tw, exact): &(TaskWorld, TwoArmScene),
    scratches: &mut [coplan_world::TwoArmScratch; 2],
    q: &[JointVector; 2],
    pose: &Pose,
) -> Option<Reason> {
    let e = exact.collision_only(&mut scratches[0], q, pose);
    let f = tw.scene.collision_only(&mut scratches[1], q, pose);
    assert_eq!(e, f, "{}: q {q:?} at {pose:?}", tw.task.name);
    f
}

/// The full check on both scenes; panics when they differ.
fn same_check(
    (tw, exact): &(TaskWorld, TwoArmScene),
    scratches: &mut [coplan_world::TwoArmScratch; 2],
    c: &Configuration,
) -> Validity {
    let e = exact.check_with_grasps(&mut scratches[0], c.states, &c.world_from_object, &c.grasps);
    let f =
        tw.scene
            .check_with_grasps(&mut scratches[1], c.states, &c.world_from_object, &c.grasps);
    assert_eq!(e, f, "{}: {c:?}", tw.task.name);
    f
}

fn collides(v: &Validity) -> bool {
    matches!(v, Validity::Invalid(Reason::Collision { .. }))
}

fn scratches(w: &(TaskWorld, TwoArmScene)) -> [coplan_world::TwoArmScratch; 2] {
    [w.1.scratch(), w.0.scene.scratch()]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// Sequences of random configurations (object pose, formal time, state).
    #[test]
    fn random_configurations(task in 0usize..5, seed in any::<u64>()) {
        let w = &worlds()[task];
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut s = scratches(w);
        for _ in 0..64 {
            let c = w.0.random_configuration(&mut rng);
            same_check(w, &mut s, &c);
        }
    }

    /// Sequences of random joint vectors of both arms, the object near START
    /// or GOAL: arms in every posture, most of them colliding somewhere.
    #[test]
    fn random_joint_vectors(task in 0usize..5, seed in any::<u64>()) {
        let w = &worlds()[task];
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut s = scratches(w);
        for _ in 0..64 {
            let q = random_joints(&w.0.scene, &mut rng);
            let pose = w.0.random_configuration(&mut rng).world_from_object;
            same_collision(w, &mut s, &q, &pose);
        }
    }

    /// Joint vectors on both sides of a contact: bisection between a free
    /// and a colliding posture down to a nanometre-scale step, then the
    /// postures around the boundary.
    #[test]
    fn near_contact_joint_vectors(task in 0usize..5, seed in any::<u64>()) {
        let w = &worlds()[task];
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut s = scratches(w);
        let pose = w.0.anchors()[0];
        for _ in 0..8 {
            let (a, b) = (random_joints(&w.0.scene, &mut rng), random_joints(&w.0.scene, &mut rng));
            let hit_a = same_collision(w, &mut s, &a, &pose).is_some();
            let hit_b = same_collision(w, &mut s, &b, &pose).is_some();
            if hit_a == hit_b {
                continue;
            }
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                let hit = same_collision(w, &mut s, &lerp_joints(&a, &b, mid), &pose).is_some();
                if hit == hit_a { lo = mid } else { hi = mid }
            }
            for u in [lo, hi, lo - 1e-9, hi + 1e-9, lo - 1e-6, hi + 1e-6] {
                same_collision(w, &mut s, &lerp_joints(&a, &b, u.clamp(0.0, 1.0)), &pose);
            }
        }
    }

    /// Object poses on both sides of a contact in one composite state.
    #[test]
    fn near_contact_configurations(task in 0usize..5, seed in any::<u64>()) {
        let w = &worlds()[task];
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut s = scratches(w);
        let mut valid = Vec::new();
        for _ in 0..400 {
            let c = w.0.random_configuration(&mut rng);
            if same_check(w, &mut s, &c).is_valid() {
                valid.push(c);
            }
        }
        for a in valid.iter().take(8) {
            let mut b = w.0.random_configuration(&mut rng);
            b.states = a.states;
            b.grasps = a.grasps;
            let hit_a = collides(&same_check(w, &mut s, a));
            let hit_b = collides(&same_check(w, &mut s, &b));
            if hit_a == hit_b {
                continue;
            }
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                let hit = collides(&same_check(w, &mut s, &TaskWorld::between(a, &b, mid)));
                if hit == hit_a { lo = mid } else { hi = mid }
            }
            for u in [lo, hi, lo - 1e-9, hi + 1e-9] {
                same_check(w, &mut s, &TaskWorld::between(a, &b, u.clamp(0.0, 1.0)));
            }
        }
    }
}
