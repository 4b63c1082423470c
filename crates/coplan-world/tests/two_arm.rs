//! The two-arm validity check on a hand-made cell with PUMA-like test arms.

use std::path::PathBuf;

use coplan_world::{CellSearchPath, Pose, Reason, TwoArmScene, Validity, pose_from_language};

fn scene(d_schutz_m: f64) -> TwoArmScene {
    let fixtures = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let cell = CellSearchPath::new()
        .without_builtin()
        .with_dir(fixtures)
        .load("Testzelle")
        .unwrap();
    let block = cell.object("Block").unwrap();
    let grasps = [block.frames["Griff_1"], block.frames["Griff_2"]];
    TwoArmScene::new(&cell, "Block", ["Arm_1", "Arm_2"], grasps, d_schutz_m).unwrap()
}

fn valid_states(s: &TwoArmScene, world_from_object: &Pose) -> Vec<String> {
    let mut scratch = s.scratch();
    let mut out = Vec::new();
    s.check_all_states(&mut scratch, world_from_object, &mut out);
    out.iter()
        .filter(|(_, v)| v.is_valid())
        .map(|(k, _)| format!("{}×{}", k[0], k[1]))
        .collect()
}

#[test]
fn block_between_the_arms_is_valid_in_some_state() {
    let s = scene(0.01);
    let pose = pose_from_language(&[0.0, 0.0, 800.0, 0.0, 0.0, 0.0]);
    let valid = valid_states(&s, &pose);
    assert!(!valid.is_empty());
    // the solution reproduces the grasp: FK of each arm gives the TCP pose
    let mut scratch = s.scratch();
    let state = s
        .composite_states()
        .iter()
        .find(|k| s.check(&mut scratch, **k, &pose).is_valid())
        .copied()
        .unwrap();
    let Validity::Valid { q } = s.check(&mut scratch, state, &pose) else {
        unreachable!()
    };
    let cell = CellSearchPath::new()
        .without_builtin()
        .with_dir(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures"))
        .load("Testzelle")
        .unwrap();
    for (i, name) in ["Arm_1", "Arm_2"].iter().enumerate() {
        let r = cell.robot(name).unwrap();
        let world_from_tcp = r.world_from_base * r.robot.forward(&q[i]) * r.flange_from_tcp;
        let expected = s.world_from_tcp(i, &pose);
        assert!((world_from_tcp.translation.vector - expected.translation.vector).norm() < 1e-9);
        assert!(world_from_tcp.rotation.angle_to(&expected.rotation) < 1e-9);
    }
}

#[test]
fn out_of_reach_is_no_ik() {
    let s = scene(0.01);
    let pose = pose_from_language(&[0.0, 3000.0, 800.0, 0.0, 0.0, 0.0]);
    let mut scratch = s.scratch();
    for k in s.composite_states() {
        match s.check(&mut scratch, *k, &pose) {
            Validity::Invalid(Reason::NoIk { robot, .. }) => assert_eq!(&*robot, "Arm_1"),
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn block_in_the_table_names_the_table() {
    let s = scene(0.01);
    // block centre 60 mm above the table's top face (320 mm): 10 mm gap < d_schutz
    let pose = pose_from_language(&[0.0, 0.0, 320.0 + 50.0 + 5.0, 0.0, 0.0, 0.0]);
    let mut scratch = s.scratch();
    let mut saw_table = false;
    for k in s.composite_states() {
        if let Validity::Invalid(Reason::Collision { a, b }) = s.check(&mut scratch, *k, &pose) {
            if (&*a, &*b) == ("Tisch", "Block") || (&*b, &*a) == ("Tisch", "Block") {
                saw_table = true;
            }
        }
    }
    assert!(saw_table);
}

#[test]
fn guard_layer_turns_a_near_miss_into_a_collision() {
    // the block's side face (y = 50 mm) is 30 mm from the pillar (y = 130 - 50)
    let pose = pose_from_language(&[0.0, 0.0, 800.0, 0.0, 0.0, 0.0]);
    let thin = scene(0.01);
    let mut scratch = thin.scratch();
    let state = *thin
        .composite_states()
        .iter()
        .find(|k| thin.check(&mut scratch, **k, &pose).is_valid())
        .expect("with 10 mm the block passes the pillar");
    let thick = scene(0.04);
    let mut scratch = thick.scratch();
    match thick.check(&mut scratch, state, &pose) {
        Validity::Invalid(Reason::Collision { a, b }) => {
            let mut pair = [a.to_string(), b.to_string()];
            pair.sort();
            assert_eq!(pair, ["Block".to_owned(), "Saeule".to_owned()]);
        }
        other => panic!("{other:?}"),
    }
    // the clearance agrees: 30 mm between block and pillar
    let Validity::Valid { q } = thin.check(&mut thin.scratch(), state, &pose) else {
        unreachable!()
    };
    let c = thin.clearance(&mut thin.scratch(), &q, &pose).unwrap();
    assert!(c.distance_m <= 0.030 + 1e-9, "{c:?}");
}

#[test]
fn clearance_and_collision_only_place_the_links_themselves() {
    // Both take joint vectors: their answer must not depend on the link
    // poses a scratch kept from an earlier check.
    let s = scene(0.01);
    let pose = pose_from_language(&[0.0, 0.0, 800.0, 0.0, 0.0, 0.0]);
    let other = pose_from_language(&[100.0, -150.0, 900.0, 0.0, 0.0, 30.0]);
    let mut scratch = s.scratch();
    let state = s
        .composite_states()
        .iter()
        .find(|k| s.check(&mut scratch, **k, &pose).is_valid())
        .copied()
        .unwrap();
    let Validity::Valid { q } = s.check(&mut scratch, state, &pose) else {
        unreachable!()
    };
    let reference = s.clearance(&mut scratch, &q, &pose).unwrap();
    // a fresh scratch, and one that last saw another pose
    let mut stale = s.scratch();
    let _ = s.check(&mut stale, state, &other);
    for mut sc in [s.scratch(), stale] {
        let c = s.clearance(&mut sc, &q, &pose).unwrap();
        assert!(
            (c.distance_m - reference.distance_m).abs() < 1e-12,
            "{c:?} vs {reference:?}"
        );
        assert_eq!(s.collision_only(&mut sc, &q, &pose), None);
    }
}

/// Arm_1 carries the block, Arm_2 is idle at rest.
fn one_arm_scene() -> (coplan_world::Cell, TwoArmScene) {
    let cell = CellSearchPath::new()
        .without_builtin()
        .with_dir(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures"))
        .load("Testzelle")
        .unwrap();
    let block = cell.object("Block").unwrap();
    let rest = cell.robot("Arm_2").unwrap().rest_rad;
    let arms = coplan_world::SceneArms {
        robots: ["Arm_1", "Arm_2"],
        mounts: [coplan_world::Mount::Moving, coplan_world::Mount::Rest(rest)],
        poses: [block.frames["Griff_1"], Pose::identity()],
    };
    let scene = TwoArmScene::anchored(&cell, Some("Block"), arms, 0.01).unwrap();
    (cell, scene)
}

#[test]
fn an_idle_arm_holds_its_rest_joints_in_one_state() {
    let (cell, s) = one_arm_scene();
    let rest = cell.robot("Arm_2").unwrap().rest_rad;
    let arm2 = cell.robot("Arm_2").unwrap();
    let state = arm2.robot.kinematic_state(&rest);
    assert!(s.composite_states().iter().all(|k| k[1] == state));
    assert_eq!(
        s.composite_states().len(),
        cell.robot("Arm_1").unwrap().robot.kinematic_states().len()
    );
    let pose = pose_from_language(&[0.0, 0.0, 800.0, 0.0, 0.0, 0.0]);
    let mut scratch = s.scratch();
    let valid = s
        .composite_states()
        .iter()
        .find_map(|k| match s.check(&mut scratch, *k, &pose) {
            Validity::Valid { q } => Some(q),
            Validity::Invalid(_) => None,
        });
    if let Some(q) = valid {
        assert_eq!(q[1], rest);
    }
}

#[test]
fn an_idle_arm_at_rest_is_an_obstacle() {
    let (cell, s) = one_arm_scene();
    let arm2 = cell.robot("Arm_2").unwrap();
    let free = pose_from_language(&[0.0, 0.0, 800.0, 0.0, 0.0, 0.0]);
    let mut scratch = s.scratch();
    let q = s
        .composite_states()
        .iter()
        .find_map(|k| match s.check(&mut scratch, *k, &free) {
            Validity::Valid { q } => Some(q),
            Validity::Invalid(_) => None,
        })
        .expect("the block between the arms is free beside the idle arm");
    // The same joints with the block where the idle arm's tool is: the
    // idle arm is in the way (its tool may not touch the block).
    let tcp = arm2.world_from_tcp(&arm2.rest_rad).translation.vector;
    let at_tool = pose_from_language(&[tcp.x * 1e3, tcp.y * 1e3, tcp.z * 1e3, 0.0, 0.0, 90.0]);
    let reason = s
        .check_joints(&mut scratch, &q, &at_tool, s.anchor_poses())
        .expect("the block inside the idle arm is not free");
    let Reason::Collision { a, b } = &reason else {
        panic!("{reason}")
    };
    assert!(a.starts_with("Arm_2") || b.starts_with("Arm_2"), "{reason}");
}
