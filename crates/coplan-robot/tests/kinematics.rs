//! Forward and inverse kinematics of the shipped PUMA 560.

mod common;

use approx::assert_relative_eq;
use coplan_robot::{IkMethod, JointVector, KinematicState, Pose, Robot};
use nalgebra::{Matrix4, Vector3};
use proptest::prelude::*;
use proptest::strategy::ValueTree;

use common::{angle_diff, pose_diff, puma, regular};

/// Standard DH (Corke, Robotics Toolbox `Puma560`), written out independently
/// of the URDF: rows (d, a, alpha), theta = q. The last row adds the flange
/// offset d6 = 56.25 mm of the shipped URDF.
const DH: [(f64, f64, f64); 6] = [
    (0.672, 0.0, std::f64::consts::FRAC_PI_2),
    (0.0, 0.4318, 0.0),
    (0.15005, 0.0203, -std::f64::consts::FRAC_PI_2),
    (0.4318, 0.0, std::f64::consts::FRAC_PI_2),
    (0.0, 0.0, -std::f64::consts::FRAC_PI_2),
    (0.05625, 0.0, 0.0),
];

fn dh_forward(q: &JointVector) -> Matrix4<f64> {
    let mut t = Matrix4::identity();
    for (i, &(d, a, alpha)) in DH.iter().enumerate() {
        let (st, ct) = q[i].sin_cos();
        let (sa, ca) = alpha.sin_cos();
        #[rustfmt::skip]
        let link = Matrix4::new(
            ct, -st * ca, st * sa, a * ct,
            st, ct * ca, -ct * sa, a * st,
            0.0, sa, ca, d,
            0.0, 0.0, 0.0, 1.0,
        );
        t *= link;
    }
    t
}

fn joint_vector() -> impl Strategy<Value = JointVector> {
    let robot = puma();
    let ranges: Vec<(f64, f64)> = robot
        .joints()
        .iter()
        .map(|j| (j.limits.lower_rad, j.limits.upper_rad))
        .collect();
    (
        ranges[0].0..ranges[0].1,
        ranges[1].0..ranges[1].1,
        ranges[2].0..ranges[2].1,
        ranges[3].0..ranges[3].1,
        ranges[4].0..ranges[4].1,
        ranges[5].0..ranges[5].1,
    )
        .prop_map(|(a, b, c, d, e, f)| [a, b, c, d, e, f])
}

#[test]
fn zero_pose_is_the_l_pose() {
    let robot = puma();
    let f = robot.forward(&[0.0; 6]);
    assert_relative_eq!(
        f.translation.vector,
        Vector3::new(0.4318 + 0.0203, -0.15005, 0.672 + 0.4318 + 0.05625),
        epsilon = 1e-12
    );
    assert!(f.rotation.angle() < 1e-12);
    assert_eq!(robot.ik_method(), IkMethod::Analytic);
    assert_eq!(
        robot
            .kinematic_state(&[0.0, 0.3, -0.5, 0.0, 0.4, 0.0])
            .to_string(),
        "right/below/noflip"
    );
}

#[test]
fn states_are_the_seeds_triple() {
    let robot = puma();
    let names: Vec<String> = robot
        .kinematic_states()
        .iter()
        .map(|s| s.to_string())
        .collect();
    assert_eq!(
        names,
        [
            "right/above/noflip",
            "right/above/flip",
            "right/below/noflip",
            "right/below/flip",
            "left/above/noflip",
            "left/above/flip",
            "left/below/noflip",
            "left/below/flip"
        ]
    );
    for s in robot.kinematic_states() {
        assert_eq!(s.to_string().parse::<KinematicState>().unwrap(), *s);
        assert_eq!(KinematicState::from_index(s.index()), Some(*s));
    }
    assert!("right/above".parse::<KinematicState>().is_err());
    assert!("up/above/flip".parse::<KinematicState>().is_err());
}

/// Physical meaning of the labels on the shipped arm: elbow above means the
/// elbow is higher than the shoulder–wrist line for a forward reach; a left
/// arm reaches over its back with the offset on the other side.
#[test]
fn labels_match_the_physical_picture() {
    let robot = puma();
    let mut poses = Vec::new();
    // upper arm raised 69°, forearm pointing forward: elbow above the line
    let q = [0.0, 1.2, -2.4, 0.0, 0.5, 0.0];
    robot.link_poses(&q, &mut poses);
    let shoulder = poses[2].translation.vector;
    let elbow = poses[3].translation.vector;
    let wrist = poses[5].translation.vector;
    let t = (elbow.x - shoulder.x) / (wrist.x - shoulder.x);
    let line_z = shoulder.z + t * (wrist.z - shoulder.z);
    assert!(wrist.x > 0.0 && elbow.z > line_z);
    assert_eq!(robot.kinematic_state(&q).to_string(), "right/above/noflip");
    let s = robot.kinematic_state(&[0.0, 1.2, -2.4, 0.0, -0.5, 0.0]);
    assert_eq!(s.to_string(), "right/above/flip");
    // the L pose (forearm vertical) has its elbow below the shoulder–wrist line
    let q = [0.0, 0.3, -0.5, 0.0, 0.5, 0.0];
    robot.link_poses(&q, &mut poses);
    let (shoulder, elbow, wrist) = (
        poses[2].translation.vector,
        poses[3].translation.vector,
        poses[5].translation.vector,
    );
    let t = (elbow.x - shoulder.x) / (wrist.x - shoulder.x);
    assert!(elbow.z < shoulder.z + t * (wrist.z - shoulder.z));
    assert_eq!(robot.kinematic_state(&q).to_string(), "right/below/noflip");
    // turning joint 1 by π and mirroring the arm over the top gives a left arm
    // that reaches the same side
    let pose = robot.forward(&[0.0, 1.2, -2.4, 0.0, 0.5, 0.0]);
    let left = robot
        .inverse(&pose)
        .iter()
        .find(|(s, _, _)| s.to_string() == "left/above/noflip")
        .map(|(_, q, _)| q)
        .unwrap();
    robot.link_poses(&left, &mut poses);
    let reach_dir = nalgebra::Vector3::new(left[0].cos(), left[0].sin(), 0.0);
    assert!((poses[5].translation.vector - poses[0].translation.vector).dot(&reach_dir) < 0.0);
}

#[test]
fn forward_matches_independent_dh() {
    let robot = puma();
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = joint_vector();
    for _ in 0..500 {
        let q = strategy.new_tree(&mut runner).unwrap().current();
        let f = robot.forward(&q).to_homogeneous();
        let d = dh_forward(&q);
        assert!((f - d).abs().max() < 1e-12, "q = {q:?}\n{f}\n{d}");
    }
}

#[test]
fn jacobian_matches_finite_differences() {
    let robot = puma();
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = joint_vector();
    let h = 1e-6;
    for _ in 0..200 {
        let q = strategy.new_tree(&mut runner).unwrap().current();
        let j = robot.jacobian(&q);
        for k in 0..6 {
            let (mut qp, mut qm) = (q, q);
            qp[k] += h;
            qm[k] -= h;
            let (fp, fm) = (robot.forward(&qp), robot.forward(&qm));
            let lin = (fp.translation.vector - fm.translation.vector) / (2.0 * h);
            let ang = (fp.rotation * fm.rotation.inverse()).scaled_axis() / (2.0 * h);
            for r in 0..3 {
                assert!((j[(r, k)] - lin[r]).abs() < 1e-8, "lin q={q:?} col {k}");
                assert!((j[(r + 3, k)] - ang[r]).abs() < 1e-8, "ang q={q:?} col {k}");
            }
        }
    }
}

#[test]
fn analytic_and_geometric_state_functions_agree() {
    let robot = puma();
    let mut numeric = robot.clone();
    numeric.force_numeric_ik();
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = joint_vector();
    for _ in 0..2000 {
        let q = strategy.new_tree(&mut runner).unwrap().current();
        assert_eq!(
            robot.kinematic_state(&q),
            numeric.kinematic_state(&q),
            "q = {q:?}"
        );
    }
}

#[test]
fn unreachable_pose_has_no_solution() {
    let robot = puma();
    let far = Pose::translation(2.0, 0.0, 0.7);
    assert!(robot.inverse(&far).is_empty());
    assert!(
        robot
            .inverse_in_state(&far, KinematicState::default())
            .is_none()
    );
}

/// The reach shortfall is zero exactly where the inverse kinematics has a
/// solution, and grows with the distance for a pose moved straight out.
#[test]
fn reach_shortfall_is_zero_exactly_where_the_arm_reaches() {
    let robot = puma();
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut out = 0;
    for _ in 0..2000 {
        let p: [f64; 6] = std::array::from_fn(|i| {
            if i < 3 {
                2.4 * next() - 1.2
            } else {
                std::f64::consts::TAU * next()
            }
        });
        let pose = Pose::from_parts(
            nalgebra::Translation3::new(p[0], p[1], p[2]),
            nalgebra::UnitQuaternion::from_euler_angles(p[3], p[4], p[5]),
        );
        let shortfall = robot.reach_shortfall_m(&pose).unwrap();
        let reached = !robot.inverse(&pose).is_empty();
        if shortfall > 1e-9 {
            out += 1;
        }
        assert_eq!(shortfall <= 1e-9, reached, "{p:?}: shortfall {shortfall}");
    }
    assert!(out > 100, "{out} of 2000 out of reach");
    let far = Pose::translation(2.0, 0.0, 0.7);
    let farther = Pose::translation(2.5, 0.0, 0.7);
    let (a, b) = (
        robot.reach_shortfall_m(&far).unwrap(),
        robot.reach_shortfall_m(&farther).unwrap(),
    );
    assert!(a > 0.5 && (b - a - 0.5).abs() < 0.05, "{a} {b}");
}

#[test]
fn inverse_near_picks_the_nearest_turn() {
    let robot = puma();
    let q = [0.3, 0.4, -0.9, 2.5, 0.7, 3.5];
    let pose = robot.forward(&q);
    let s = robot.kinematic_state(&q);
    let near = robot.inverse_in_state_near(&pose, s, &q).unwrap();
    for k in 0..6 {
        assert!((near[k] - q[k]).abs() < 1e-9, "{near:?} vs {q:?}");
    }
    // joint 6 has ±266°: a reference one turn down gets the other representative
    let mut reference = q;
    reference[5] -= std::f64::consts::TAU;
    let other = robot.inverse_in_state_near(&pose, s, &reference).unwrap();
    assert!((other[5] - reference[5]).abs() < 1e-9);
}

fn check_ik(robot: &Robot, q: &JointVector) -> Result<(), TestCaseError> {
    let pose = robot.forward(q);
    let solutions = robot.inverse(&pose);
    prop_assert_eq!(solutions.len(), 8);
    for (state, sq, ok) in &solutions {
        let (dp, dr) = pose_diff(&robot.forward(&sq), &pose);
        prop_assert!(
            dp < 1e-9 && dr < 1e-9,
            "{} off by {} m {} rad",
            state,
            dp,
            dr
        );
        prop_assert_eq!(robot.kinematic_state(&sq), state);
        prop_assert_eq!(ok, robot.within_limits(&sq));
        let one = robot.solve_in_state(&pose, state).unwrap();
        prop_assert_eq!(one.q, sq);
        prop_assert_eq!(robot.inverse_in_state(&pose, state).is_some(), ok);
    }
    let state = robot.kinematic_state(q);
    let own = solutions.get(state);
    prop_assert!(own.is_some(), "state {} of q missing", state);
    let own = own.unwrap();
    prop_assert!(own.within_limits);
    for k in 0..6 {
        prop_assert!(
            angle_diff(own.q[k], q[k]) < 1e-7,
            "joint {}: {:?} vs {:?}",
            k,
            own.q,
            q
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// FK(IK(pose, state)) = pose for every state, labels stable, and the
    /// originating configuration is recovered in its own state.
    #[test]
    fn inverse_recovers_every_solution(q in joint_vector()) {
        let robot = puma();
        // labels are conventions at singular configurations: keep away from them
        prop_assume!(regular(&robot, &q, 1e-4));
        check_ik(&robot, &q)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    /// The numeric fallback finds the state of the originating configuration
    /// on the same arm and agrees with the closed form.
    #[test]
    fn numeric_fallback_agrees(q in joint_vector()) {
        let robot = puma();
        prop_assume!(regular(&robot, &q, 1e-3));
        let mut numeric = robot.clone();
        numeric.force_numeric_ik();
        prop_assert_eq!(numeric.ik_method(), IkMethod::Numeric);
        let pose = robot.forward(&q);
        let state = robot.kinematic_state(&q);
        let nq = numeric.inverse_in_state_near(&pose, state, &q);
        prop_assert!(nq.is_some());
        let nq = nq.unwrap();
        let (dp, dr) = pose_diff(&numeric.forward(&nq), &pose);
        prop_assert!(dp < 1e-9 && dr < 1e-9);
        prop_assert_eq!(numeric.kinematic_state(&nq), state);
    }
}

/// A chain without a closed form (joint 6 tilted) uses the numeric solver.
#[test]
fn tilted_wrist_uses_numeric_ik() {
    let text = common::puma_text().replace(
        r#"<origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>"#,
        r#"<origin xyz="0 0 0" rpy="-1.4 0 0"/>"#,
    );
    let robot = Robot::from_urdf_str(&text).unwrap();
    assert_eq!(robot.ik_method(), IkMethod::Numeric);
    assert_eq!(robot.kinematic_states().len(), 8);
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = joint_vector();
    let mut found = 0;
    for _ in 0..10 {
        let q = strategy.new_tree(&mut runner).unwrap().current();
        let pose = robot.forward(&q);
        let solutions = robot.inverse(&pose);
        assert!(!solutions.is_empty());
        for s in solutions.as_slice() {
            let (dp, dr) = pose_diff(&robot.forward(&s.q), &pose);
            assert!(dp < 1e-9 && dr < 1e-9);
            assert_eq!(robot.kinematic_state(&s.q), s.state);
        }
        found += solutions.len();
    }
    assert!(
        found >= 20,
        "numeric IK found only {found} solutions for 10 poses"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Every joint vector within the limits has its joints 3 and 5 inside the
    /// narrowed limits of its own state, and the narrowed intervals of the
    /// two elbow (wrist) terms meet only at the singular angle.
    #[test]
    fn a_state_keeps_joints_3_and_5_inside_its_narrowed_limits(q in joint_vector()) {
        let robot = puma();
        let lower: JointVector = std::array::from_fn(|i| robot.joints()[i].limits.lower_rad);
        let upper: JointVector = std::array::from_fn(|i| robot.joints()[i].limits.upper_rad);
        let state = robot.kinematic_state(&q);
        let (lo, hi) = robot.limits_in_state(state, &lower, &upper);
        for j in [2, 4] {
            prop_assert!(lo[j] - 1e-9 <= q[j] && q[j] <= hi[j] + 1e-9,
                "joint {} = {} outside {}..{} in {}", j + 1, q[j], lo[j], hi[j], state);
        }
        for j in [0, 1, 3, 5] {
            prop_assert_eq!((lo[j], hi[j]), (lower[j], upper[j]));
        }
    }
}

#[test]
fn narrowed_limits_split_at_the_wrist_and_elbow_singularities() {
    let robot = puma();
    let lower: JointVector = std::array::from_fn(|i| robot.joints()[i].limits.lower_rad);
    let upper: JointVector = std::array::from_fn(|i| robot.joints()[i].limits.upper_rad);
    let split = |j: usize, a: KinematicState, b: KinematicState| {
        let (la, ha) = robot.limits_in_state(a, &lower, &upper);
        let (lb, hb) = robot.limits_in_state(b, &lower, &upper);
        // The two halves cover the limits and touch at one angle.
        let (first, second) = if la[j] < lb[j] {
            ((la[j], ha[j]), (lb[j], hb[j]))
        } else {
            ((lb[j], hb[j]), (la[j], ha[j]))
        };
        assert_relative_eq!(first.0, lower[j], epsilon = 1e-12);
        assert_relative_eq!(second.1, upper[j], epsilon = 1e-12);
        assert!(
            (first.1 - second.0).abs() < 1e-6,
            "joint {}: {first:?} {second:?}",
            j + 1
        );
        first.1
    };
    let [s0, s1, s2] = [
        KinematicState::ALL[0],
        KinematicState::ALL[1],
        KinematicState::ALL[2],
    ];
    // Wrist: noflip/flip meet at q5 = 0.
    let q5 = split(4, s0, s1);
    assert!(q5.abs() < 1e-6, "wrist singularity at q5 = {q5}");
    // Elbow: above/below meet where the arm is straight.
    let q3 = split(2, s0, s2);
    // Independent check: the Jacobian is singular there and not 0.3 rad away
    // (q5 = 0.5 keeps the wrist regular).
    let sigma_min = |q3: f64| {
        let q = [0.3, -0.4, q3, 0.2, 0.5, 0.1];
        robot.jacobian(&q).singular_values().min()
    };
    assert!(
        sigma_min(q3) < 1e-6,
        "sigma_min at q3 = {q3}: {}",
        sigma_min(q3)
    );
    assert!(sigma_min(q3 + 0.3) > 1e-3 && sigma_min(q3 - 0.3) > 1e-3);
}
