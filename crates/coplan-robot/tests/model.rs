//! Loading URDFs (shipped and broken), link poses, radii of action.

mod common;

use coplan_robot::{Geometry, JointVector, Pose, Robot, RobotError};
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use proptest::strategy::ValueTree;

use common::{puma, puma_path, puma_text};

#[test]
fn shipped_urdf_loads() {
    let robot = puma();
    assert_eq!(robot.name(), "puma560");
    assert_eq!(robot.dof(), 6);
    let joints: Vec<&str> = robot.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(
        joints,
        [
            "joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6"
        ]
    );
    let links: Vec<&str> = robot.links().iter().map(|l| l.name.as_str()).collect();
    assert_eq!(
        links,
        [
            "base_link",
            "link_1",
            "link_2",
            "link_3",
            "link_4",
            "link_5",
            "link_6",
            "flange"
        ]
    );
    // several convex primitives on the big links
    for (name, at_least) in [
        ("base_link", 2),
        ("link_1", 2),
        ("link_2", 3),
        ("link_3", 2),
    ] {
        let link = &robot.links()[robot.link_index(name).unwrap()];
        assert!(link.collision.len() >= at_least, "{name}");
    }
    for j in robot.joints() {
        assert!(j.limits.lower_rad < j.limits.upper_rad);
        assert!(j.limits.velocity_rad_s > 0.0 && j.limits.effort > 0.0);
        assert!(j.limits.acceleration_rad_s2.is_none());
    }
}

#[test]
fn acceleration_limits_side_file() {
    let mut robot = puma();
    let text = std::fs::read_to_string(puma_path().with_file_name("limits.toml")).unwrap();
    robot.apply_limits_toml(&text).unwrap();
    let from_file: Vec<_> = robot
        .joints()
        .iter()
        .map(|j| j.limits.acceleration_rad_s2)
        .collect();
    assert_eq!(from_file[1], Some(40f64.to_radians()));
    assert!(from_file.iter().all(|a| a.is_some()));
    assert!(matches!(
        robot.apply_limits_toml("[joints.elbow]\nacceleration_rad_s2 = 1.0"),
        Err(RobotError::UnknownJoint { joint }) if joint == "elbow"
    ));
    assert!(matches!(
        robot.apply_limits_toml("[joints.joint_1]\nacceleration_rad_s2 = \"fast\""),
        Err(RobotError::LimitsFile { .. })
    ));
    assert!(matches!(
        robot.apply_limits_toml("[joints"),
        Err(RobotError::LimitsFile { .. })
    ));
    // the side file lists one acceleration per joint, in joint order
    let values: Vec<f64> = text
        .lines()
        .filter_map(|l| l.strip_prefix("acceleration_rad_s2 = "))
        .map(|v| v.trim().parse().unwrap())
        .collect();
    robot.set_acceleration_limits(&values).unwrap();
    assert_eq!(
        robot.joints()[0].limits.acceleration_rad_s2,
        Some(45f64.to_radians())
    );
    assert!(matches!(
        robot.set_acceleration_limits(&[1.0]),
        Err(RobotError::AccelerationLimitCount {
            expected: 6,
            got: 1
        })
    ));
    let err = robot
        .set_acceleration_limits(&[1.0, 1.0, -1.0, 1.0, 1.0, 1.0])
        .unwrap_err();
    assert!(
        matches!(&err, RobotError::InvalidAccelerationLimit { joint, .. } if joint == "joint_3")
    );
}

#[test]
fn link_poses_follow_forward_and_do_not_allocate() {
    let robot = puma();
    let q = [0.1, 0.7, -1.9, 0.4, 0.8, -0.3];
    let mut out = Vec::with_capacity(robot.links().len());
    let ptr = out.as_ptr();
    robot.link_poses(&q, &mut out);
    robot.link_poses(&q, &mut out);
    assert_eq!(out.as_ptr(), ptr);
    assert_eq!(out.len(), robot.links().len());
    let flange = out[robot.link_index("flange").unwrap()];
    let (dp, dr) = common::pose_diff(&flange, &robot.forward(&q));
    assert!(dp < 1e-15 && dr < 1e-12);
    assert_eq!(out[0], Pose::identity());
}

fn err(text: &str) -> RobotError {
    Robot::from_urdf_str(text).unwrap_err()
}

#[test]
fn missing_joint_limits_name_the_joint() {
    let text = puma_text().replace(
        r#"<limit lower="-0.7853981633974483" upper="3.9269908169872414" velocity="1.6580627893946132" effort="186.4"/>"#,
        "",
    );
    let e = err(&text);
    assert!(
        matches!(&e, RobotError::MissingJointLimits { joint } if joint == "joint_2"),
        "{e}"
    );
    assert!(e.to_string().contains("`joint_2`"));
}

#[test]
fn inverted_joint_limits_name_the_joint() {
    let text = puma_text().replace(
        r#"lower="-1.7453292519943295" upper="1.7453292519943295""#,
        r#"lower="1.7453292519943295" upper="-1.7453292519943295""#,
    );
    let e = err(&text);
    assert!(
        matches!(&e, RobotError::InvalidJointLimits { joint, .. } if joint == "joint_5"),
        "{e}"
    );
}

#[test]
fn unknown_link_names_joint_and_link() {
    let text = puma_text().replace(r#"<parent link="link_3"/>"#, r#"<parent link="link_x"/>"#);
    let e = err(&text);
    assert!(
        matches!(&e, RobotError::UnknownLink { joint, role: "parent", link } if joint == "joint_4" && link == "link_x"),
        "{e}"
    );
    assert!(e.to_string().contains("`link_x`") && e.to_string().contains("`joint_4`"));
}

#[test]
fn movable_side_branch_is_not_a_serial_chain() {
    let text = puma_text().replace(
        "</robot>",
        r#"<link name="camera"/>
           <joint name="pan" type="revolute">
             <parent link="link_3"/><child link="camera"/>
             <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/>
           </joint></robot>"#,
    );
    let e = err(&text);
    assert!(
        matches!(&e, RobotError::NonSerialChain { joint, link, .. } if joint == "pan" && link == "camera"),
        "{e}"
    );
}

#[test]
fn rigid_side_branch_is_part_of_the_model() {
    let text = puma_text().replace(
        "</robot>",
        r#"<link name="camera"><collision><geometry><sphere radius="0.03"/></geometry></collision></link>
           <joint name="camera_mount" type="fixed">
             <parent link="link_3"/><child link="camera"/><origin xyz="0 0.2 0.25"/>
           </joint></robot>"#,
    );
    let robot = Robot::from_urdf_str(&text).unwrap();
    let i = robot.link_index("camera").unwrap();
    assert_eq!(i, robot.links().len() - 1);
    assert_eq!(robot.link_joint_count(i), 3);
    let mut poses = Vec::new();
    robot.link_poses(&[0.0; 6], &mut poses);
    let link3 = poses[robot.link_index("link_3").unwrap()];
    let expected = link3 * Point3::new(0.0, 0.2, 0.25);
    assert!((poses[i].translation.vector - expected.coords).norm() < 1e-12);
}

#[test]
fn two_parents_and_two_tips_are_rejected() {
    let text = puma_text().replace(
        "</robot>",
        r#"<joint name="extra" type="fixed"><parent link="base_link"/><child link="link_4"/></joint></robot>"#,
    );
    assert!(matches!(err(&text), RobotError::MultipleParents { link, .. } if link == "link_4"));
    let text = puma_text()
        .replace(r#"<link name="flange"/>"#, r#"<link name="tip_a"/><link name="tip_b"/>"#)
        .replace(
            r#"<child link="flange"/>"#,
            r#"<child link="tip_a"/>"#,
        )
        .replace(
            "</robot>",
            r#"<joint name="b" type="fixed"><parent link="link_6"/><child link="tip_b"/></joint></robot>"#,
        );
    let e = err(&text);
    assert!(
        matches!(&e, RobotError::AmbiguousTip { leaves } if leaves.len() == 2),
        "{e}"
    );
}

#[test]
fn other_broken_urdfs() {
    // not XML
    assert!(matches!(err("<robot"), RobotError::Parse { .. }));
    // duplicate link
    let text = puma_text().replace(
        r#"<link name="flange"/>"#,
        r#"<link name="flange"/><link name="flange"/>"#,
    );
    assert!(matches!(err(&text), RobotError::DuplicateLink { link } if link == "flange"));
    // zero axis
    let text = puma_text().replacen(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 0 0"/>"#, 1);
    assert!(matches!(err(&text), RobotError::InvalidAxis { joint, .. } if joint == "joint_1"));
    // negative box
    let text = puma_text().replacen(
        r#"<box size="0.36 0.36 0.03"/></geometry>
    </collision>"#,
        r#"<box size="0.36 -0.36 0.03"/></geometry>
    </collision>"#,
        1,
    );
    assert!(matches!(err(&text), RobotError::InvalidGeometry { link, .. } if link == "base_link"));
    // floating joint
    let text = puma_text().replacen(
        r#"<joint name="joint_1" type="revolute">"#,
        r#"<joint name="joint_1" type="floating">"#,
        1,
    );
    assert!(
        matches!(err(&text), RobotError::UnsupportedJointType { joint, .. } if joint == "joint_1")
    );
    // cycle: two roots-free links
    let text = r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
        <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
        <joint name="j2" type="fixed"><parent link="c"/><child link="c"/></joint></robot>"#;
    assert!(matches!(err(text), RobotError::Disconnected { link, .. } if link == "c"));
    // no movable joint
    let text = r#"<robot name="r"><link name="a"/><link name="b"/>
        <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint></robot>"#;
    assert!(matches!(err(text), RobotError::NoMovableJoints { .. }));
    // file errors carry the path
    let dir = std::env::temp_dir().join("coplan-robot-test-broken.urdf");
    std::fs::write(&dir, "<robot name=\"x\"></robot>").unwrap();
    let e = Robot::from_urdf_file(&dir).unwrap_err();
    assert!(
        e.to_string().contains("coplan-robot-test-broken.urdf"),
        "{e}"
    );
    let _ = std::fs::remove_file(&dir);
    let e = Robot::from_urdf_file(std::path::Path::new("/nonexistent/x.urdf")).unwrap_err();
    assert!(matches!(e, RobotError::Io { .. }));
}

/// Points on the surfaces of every collision shape and of the tool ball, in
/// the base frame.
fn sample_points(robot: &Robot, q: &JointVector, tool: f64) -> Vec<(usize, Vector3<f64>)> {
    let mut poses = Vec::new();
    robot.link_poses(q, &mut poses);
    let mut pts = Vec::new();
    for (li, link) in robot.links().iter().enumerate() {
        let mut local = vec![Point3::origin()];
        for shape in &link.collision {
            let mut s = Vec::new();
            match &shape.geometry {
                Geometry::Box { half_extents_m: h } => {
                    for i in 0..8 {
                        let sx = if i & 1 == 0 { -1.0 } else { 1.0 };
                        let sy = if i & 2 == 0 { -1.0 } else { 1.0 };
                        let sz = if i & 4 == 0 { -1.0 } else { 1.0 };
                        s.push(Point3::new(sx * h.x, sy * h.y, sz * h.z));
                    }
                }
                Geometry::Cylinder { radius_m, length_m } => {
                    for k in 0..16 {
                        let a = k as f64 * std::f64::consts::TAU / 16.0;
                        for z in [-0.5, 0.5] {
                            s.push(Point3::new(
                                radius_m * a.cos(),
                                radius_m * a.sin(),
                                z * length_m,
                            ));
                        }
                    }
                }
                Geometry::Sphere { radius_m } => {
                    for d in [Vector3::x(), Vector3::y(), Vector3::z()] {
                        s.push(Point3::from(d * *radius_m));
                        s.push(Point3::from(-d * *radius_m));
                    }
                }
                Geometry::Mesh { .. } => {}
            }
            local.extend(s.into_iter().map(|p| shape.link_from_shape * p));
        }
        if link.name == "flange" {
            for d in [Vector3::x(), Vector3::y(), Vector3::z()] {
                local.push(Point3::from(d * tool));
                local.push(Point3::from(-d * tool));
            }
        }
        pts.extend(local.into_iter().map(|p| (li, (poses[li] * p).coords)));
    }
    pts
}

fn joint_vector() -> impl Strategy<Value = JointVector> {
    let robot = puma();
    let r: Vec<(f64, f64)> = robot
        .joints()
        .iter()
        .map(|j| (j.limits.lower_rad, j.limits.upper_rad))
        .collect();
    (
        r[0].0..r[0].1,
        r[1].0..r[1].1,
        r[2].0..r[2].1,
        r[3].0..r[3].1,
        r[4].0..r[4].1,
        r[5].0..r[5].1,
    )
        .prop_map(|(a, b, c, d, e, f)| [a, b, c, d, e, f])
}

#[test]
fn radii_of_action_bound_point_motion() {
    let robot = puma();
    let tool = 0.15;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = joint_vector();
    let max = robot.max_radii_of_action(tool);
    for _ in 0..200 {
        let q = strategy.new_tree(&mut runner).unwrap().current();
        let radii = robot.radii_of_action(&q, tool);
        let before = sample_points(&robot, &q, tool);
        for i in 0..6 {
            assert!(
                radii[i] > 0.0 && radii[i] <= max[i] + 1e-12,
                "joint {i}: {radii:?} vs {max:?}"
            );
            for delta in [1e-4, -1e-3, 0.05] {
                let mut q2 = q;
                q2[i] += delta;
                let after = sample_points(&robot, &q2, tool);
                let moved = before
                    .iter()
                    .zip(&after)
                    .map(|(a, b)| (a.1 - b.1).norm())
                    .fold(0.0, f64::max);
                assert!(
                    moved <= radii[i] * delta.abs() * (1.0 + 1e-9) + 1e-15,
                    "joint {i} moved {moved} > {} * {delta}",
                    radii[i]
                );
            }
        }
        // the thesis's sum formula with the configuration-independent radii, big steps
        let step = strategy.new_tree(&mut runner).unwrap().current();
        let mut q2 = q;
        let mut bound = 0.0;
        for i in 0..6 {
            let d = 0.3 * (step[i] - q[i]);
            q2[i] += d;
            bound += max[i] * d.abs();
        }
        let after = sample_points(&robot, &q2, tool);
        for (a, b) in before.iter().zip(&after) {
            assert!((a.1 - b.1).norm() <= bound * (1.0 + 1e-9));
        }
    }
    // prismatic-free arm: the tool extent adds to every radius
    let r0 = robot.radii_of_action(&[0.0; 6], 0.0);
    let r1 = robot.radii_of_action(&[0.0; 6], 0.5);
    assert!(r1.iter().zip(&r0).all(|(a, b)| a >= b));
}
