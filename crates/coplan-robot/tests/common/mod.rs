//! Shared helpers of the coplan-robot integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

use coplan_robot::{JointVector, Pose, Robot};

/// Path of the shipped PUMA 560 URDF.
pub fn puma_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots/puma560/puma560.urdf")
}

/// The shipped PUMA 560.
pub fn puma() -> Robot {
    Robot::from_urdf_file(&puma_path()).expect("shipped URDF loads")
}

/// The shipped URDF's text.
pub fn puma_text() -> String {
    std::fs::read_to_string(puma_path()).expect("shipped URDF readable")
}

/// Position and rotation-angle difference of two poses.
pub fn pose_diff(a: &Pose, b: &Pose) -> (f64, f64) {
    let dp = (a.translation.vector - b.translation.vector).norm();
    let dr = a.rotation.angle_to(&b.rotation);
    (dp, dr)
}

/// Angle difference modulo 2π, in [0, π].
pub fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

/// Whether `q` is away from the PUMA's singularities by the given margins.
pub fn regular(robot: &Robot, q: &JointVector, margin: f64) -> bool {
    // wrist: sin q5; elbow: distance of the elbow from straight;
    // shoulder: wrist centre distance from the joint-1 axis beyond the offset.
    let wrist = q[4].sin().abs() > margin;
    let j = robot.jacobian(q);
    let det = j.determinant().abs();
    wrist && det > margin
}
