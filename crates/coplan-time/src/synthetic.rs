//! Synthetic two-arm paths with known properties, for tests, the benchmark
//! and the toppra comparison (`examples/export_path.rs`,
//! `tests/toppra_compare.py`).

use crate::{ArmLimits, FramePose, JointRateLimit, PathSample};

/// Limits in the range of a PUMA 560 (rad/s, rad/s²), for six joints.
pub fn puma_like_limits() -> ArmLimits {
    let v = [2.0, 1.8, 2.5, 4.0, 3.5, 4.5];
    let a = [4.0, 3.5, 5.0, 8.0, 7.0, 9.0];
    ArmLimits {
        joints: v
            .iter()
            .zip(a)
            .map(|(&velocity_rad_s, acceleration_rad_s2)| JointRateLimit {
                velocity_rad_s,
                acceleration_rad_s2,
            })
            .collect(),
    }
}

/// Uniformly spaced formal times, `n ≥ 2`.
pub fn uniform_s(n: usize) -> Vec<f64> {
    let n = n.max(2);
    (0..n).map(|i| i as f64 / (n - 1) as f64).collect()
}

/// Arm 1: one joint moving `length_rad` in a straight line; arm 2: one joint at rest.
pub fn straight_single_joint(length_rad: f64, n: usize) -> Vec<PathSample> {
    uniform_s(n)
        .into_iter()
        .map(|s| PathSample {
            s,
            q1_rad: vec![length_rad * s],
            q2_rad: vec![0.3],
            frame: None,
        })
        .collect()
}

/// Two six-joint arms on smooth, curved, mutually related joint paths (the
/// second arm roughly mirrors the first, as in a closed chain), with a moving
/// frame whose origin travels about 0.8 m on an arc and turns 90° about z.
pub fn two_arm_wave(n: usize) -> Vec<PathSample> {
    use std::f64::consts::PI;
    uniform_s(n)
        .into_iter()
        .map(|s| {
            let base = [0.0, -0.4, 0.6, 0.0, 0.5, 0.0];
            let amp = [1.2, 0.5, 0.7, 1.5, 0.8, 2.0];
            let q1: Vec<f64> = (0..6)
                .map(|j| {
                    base[j]
                        + amp[j] * (s * PI * (1.0 + 0.3 * j as f64)).sin() * (1.0 - 0.5 * s)
                        + 0.2 * s * j as f64
                })
                .collect();
            let q2: Vec<f64> = (0..6)
                .map(|j| -q1[j] * 0.9 + 0.1 * (2.0 * PI * s + j as f64).cos())
                .collect();
            let angle = 0.5 * PI * s;
            let frame = FramePose {
                position_m: [0.6 * s, 0.25 * (PI * s).sin(), 0.1 * s * s],
                orientation_wxyz: [(angle / 2.0).cos(), 0.0, 0.0, (angle / 2.0).sin()],
            };
            PathSample {
                s,
                q1_rad: q1,
                q2_rad: q2,
                frame: Some(frame),
            }
        })
        .collect()
}

/// A path through a few waypoints (a coarse planner-like path): piecewise
/// smooth joint motion of both arms, with non-uniform sample spacing.
pub fn waypoints_path() -> Vec<PathSample> {
    let s = [0.0, 0.12, 0.3, 0.45, 0.7, 0.85, 1.0];
    let w1 = [
        [0.0, -0.5, 0.8, 0.0, 0.3, 0.0],
        [0.2, -0.4, 0.7, 0.3, 0.4, 0.5],
        [0.5, -0.2, 0.5, 0.6, 0.2, 1.0],
        [0.8, -0.1, 0.4, 0.4, 0.1, 1.2],
        [1.0, 0.1, 0.2, 0.0, 0.3, 0.8],
        [1.1, 0.2, 0.3, -0.2, 0.5, 0.4],
        [1.2, 0.2, 0.4, -0.3, 0.6, 0.3],
    ];
    s.iter()
        .zip(w1)
        .map(|(&s, q)| PathSample {
            s,
            q1_rad: q.to_vec(),
            q2_rad: q
                .iter()
                .enumerate()
                .map(|(j, v)| -v + 0.05 * j as f64)
                .collect(),
            frame: None,
        })
        .collect()
}
