//! Unit tests of the two-arm planning world.

use super::*;
use crate::CellSearchPath;
use std::path::PathBuf;

fn testzelle_world_parts() -> (Cell, [Pose; 2]) {
    let fixtures = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let cell = CellSearchPath::new()
        .without_builtin()
        .with_dir(fixtures)
        .load("Testzelle")
        .unwrap();
    let block = cell.object("Block").unwrap();
    let grasps = [block.frames["Griff_1"], block.frames["Griff_2"]];
    (cell, grasps)
}

/// [`RadiiOfAction::LinkPoses`] bounds the displacement of every point
/// within a link's radius between the step's ends, and never exceeds
/// the thesis's configuration-independent bound; a windowed joint that
/// moves by more than half a turn falls back to that bound.
#[test]
fn link_pose_bound_covers_the_links_and_stays_below_the_radii_bound() {
    let (cell, grasps) = testzelle_world_parts();
    let scene = TwoArmScene::new(&cell, "Block", ["Arm_1", "Arm_2"], grasps, 0.01).unwrap();
    let fixed = [PoseCurve::Fixed(grasps[0]), PoseCurve::Fixed(grasps[1])];
    let mut links = TwoArmWorld::new(&scene, &cell, fixed.clone()).unwrap();
    let mut maximal = TwoArmWorld::new(&scene, &cell, fixed)
        .unwrap()
        .with_radii(RadiiOfAction::Maximal);
    assert_eq!(links.radii, RadiiOfAction::LinkPoses);
    let robot = links.arms[0].robot.clone();
    let radii = links.arms[0].link_radii_m.clone();
    let dirs = [
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];
    let mut smaller = 0;
    for s in 0..40 {
        let f = s as f64;
        let ja: JointVector = std::array::from_fn(|i| (0.37 * f + 0.9 * i as f64).sin());
        let jb: JointVector = std::array::from_fn(|i| {
            ja[i] + 0.02 * (1.3 * f + 2.1 * i as f64).cos() * (1 + s % 3) as f64
        });
        let bound = links.arm_displacement_m(0, &ja, &jb);
        let seed = maximal.arm_displacement_m(0, &ja, &jb);
        assert!(bound <= seed + 1e-12, "{bound} > {seed}");
        if bound < 0.8 * seed {
            smaller += 1;
        }
        let (mut pa, mut pb) = (Vec::new(), Vec::new());
        robot.link_poses(&ja, &mut pa);
        robot.link_poses(&jb, &mut pb);
        for (k, (a, b)) in pa.iter().zip(&pb).enumerate() {
            for d in dirs {
                let p = Point3::from(nalgebra::Vector3::from(d) * radii[k]);
                let moved = (b * p - a * p).norm();
                assert!(moved <= bound + 1e-12, "link {k}: {moved} > {bound}");
            }
        }
    }
    assert!(
        smaller > 30,
        "the link bound is tighter in {smaller} of 40 steps"
    );
    let lo = -PI + 0.1;
    let mut window = [None; 6];
    window[5] = Some((lo, lo + TAU));
    let ja = [0.0, 0.0, 0.0, 0.0, 0.0, PI + 0.05];
    let jb = [0.0, 0.0, 0.0, 0.0, 0.0, -PI + 0.15];
    let turned = links.arm_step_m(0, &ja, &jb, &window);
    assert!((turned - maximal.arm_step_m(0, &ja, &jb, &window)).abs() < 1e-12);
}

/// The caches (inverse kinematics and link poses of measured steps,
/// reused by the check of a step's end, and the scene's remembered
/// separating directions) never change an answer: a walk from the block
/// between the arms down into the table, each step, the steps from
/// three back and from the start (whose poses age in the cache) measured
/// and every end checked by one world, answers as a fresh
/// world does each time (bit for bit for the steps; valid or not, and
/// why unless both collide, for the checks).
#[test]
fn cached_measures_and_checks_answer_as_a_fresh_world() {
    let (cell, grasps) = testzelle_world_parts();
    let scene = TwoArmScene::new(&cell, "Block", ["Arm_1", "Arm_2"], grasps, 0.01).unwrap();
    let fixed = [PoseCurve::Fixed(grasps[0]), PoseCurve::Fixed(grasps[1])];
    let fresh = || TwoArmWorld::new(&scene, &cell, fixed.clone()).unwrap();
    let mut reused = fresh();
    let walk: Vec<Config> = (0..60)
        .map(|s| {
            let f = s as f64;
            Config::new(
                [
                    0.01 * (0.3 * f).sin(),
                    0.01 * (0.2 * f).cos() - 0.01,
                    0.8 - 0.011 * f,
                    0.02 * (0.25 * f).sin(),
                    0.0,
                    0.02 * (0.15 * f).sin(),
                ],
                0.0,
            )
        })
        .collect();
    let k = reused
        .state_indices()
        .into_iter()
        .find(|k| matches!(fresh().check(&walk[0], *k), Validity::Valid { .. }))
        .expect("the block between the arms is valid in some state");
    let (mut valid, mut invalid) = (0, 0);
    for i in 1..walk.len() {
        for from in [i - 1, i.saturating_sub(3), 0] {
            let d = reused.max_displacement_m(&walk[from], &walk[i], k);
            let expected = fresh().max_displacement_m(&walk[from], &walk[i], k);
            assert_eq!(d.to_bits(), expected.to_bits(), "step {from} -> {i}");
        }
        let got = reused.is_valid(&walk[i], k);
        match (got, fresh().check(&walk[i], k)) {
            (PlanValidity::Valid, Validity::Valid { .. }) => valid += 1,
            (PlanValidity::Invalid(a), Validity::Invalid(b)) => {
                // Which colliding pair is named first depends on the
                // pair that collided last (tested first).
                if !matches!(
                    (&a, &b),
                    (Reason::Collision { .. }, Reason::Collision { .. })
                ) {
                    assert_eq!(a, b, "configuration {i}");
                }
                invalid += 1;
            }
            (a, b) => panic!("configuration {i}: {a:?} against {b:?}"),
        }
    }
    assert!(
        valid > 10 && invalid > 10,
        "{valid} valid, {invalid} invalid"
    );
    // Steps from one joint vector to ever new ones: its cached poses
    // become the oldest while it is still used.
    let ja = [0.1, -0.4, 0.3, 0.2, 0.5, -0.1];
    for s in 0..8 {
        let jb = ja.map(|v| v + 0.01 * (s + 1) as f64);
        let d = reused.arm_displacement_m(0, &ja, &jb);
        let expected = fresh().arm_displacement_m(0, &ja, &jb);
        assert_eq!(d.to_bits(), expected.to_bits(), "step {s}");
    }
}

/// A joint with a turn window is measured without the modulo 2π: two
/// joint vectors 0.1 rad apart on the circle but on either side of the
/// window's edge are a (2π − 0.1) rad step, while the plain measure
/// calls them 0.1 rad apart; and angles are moved into the window.
#[test]
fn a_turn_window_edge_is_a_full_turn_for_s2() {
    let (cell, grasps) = testzelle_world_parts();
    let scene = TwoArmScene::new(&cell, "Block", ["Arm_1", "Arm_2"], grasps, 0.01).unwrap();
    let mut world = TwoArmWorld::new(
        &scene,
        &cell,
        [PoseCurve::Fixed(grasps[0]), PoseCurve::Fixed(grasps[1])],
    )
    .unwrap()
    .with_radii(RadiiOfAction::Maximal);
    let lo = -PI + 0.1;
    let mut window = [[None; 6]; 2];
    window[0][5] = Some((lo, lo + TAU));
    world.planning.iter_mut().for_each(|p| p.windows = window);

    let ja = [0.0, 0.0, 0.0, 0.0, 0.0, PI + 0.05];
    let jb = [0.0, 0.0, 0.0, 0.0, 0.0, -PI + 0.15];
    let plain = world.arm_displacement_m(0, &ja, &jb);
    let windowed = world.arm_step_m(0, &ja, &jb, &window[0]);
    let l6 = world.arms[0].radii_m[5];
    assert!((plain - l6 * 0.1).abs() < 1e-9, "{plain} vs {}", l6 * 0.1);
    assert!((windowed - l6 * (TAU - 0.1)).abs() < 1e-9, "{windowed}");

    let mut j = [[0.0, 0.0, 0.0, 0.0, 0.0, 3.0 * PI + 0.05], [0.0; 6]];
    world.place_in_windows(KinematicStateIndex(0), &mut j);
    assert!((j[0][5] - (PI + 0.05)).abs() < 1e-12, "{}", j[0][5]);
    assert_eq!(j[1], [0.0; 6]);
}
