//! Time-scaling tests: limits at every sample, rest at both ends, monotone and
//! continuous time, DURATION, analytic optima, task constraints, errors,
//! determinism.

use coplan_time::synthetic::{
    puma_like_limits, straight_single_joint, two_arm_wave, waypoints_path,
};
use coplan_time::{
    Arm, ArmLimits, Dof, DofLimit, DurationConstraint, FramePose, JointRateLimit, PathSample,
    Quantity, ScalingOptions, TaskConstraints, TimeScalingError, TimedTrajectory, scale,
};

const REL: f64 = 1e-6;

fn one_joint(v: f64, a: f64) -> ArmLimits {
    ArmLimits {
        joints: vec![JointRateLimit {
            velocity_rad_s: v,
            acceleration_rad_s2: a,
        }],
    }
}

/// Positions, velocities (analytic and by differences), accelerations within
/// limits; rest at both ends; strictly increasing time; continuity.
fn check_trajectory(tr: &TimedTrajectory, limits: &[ArmLimits; 2]) {
    let samples = &tr.samples;
    assert!(samples.len() >= 2);
    assert_eq!(samples[0].time_s, 0.0);
    assert_eq!(samples.last().unwrap().time_s, tr.duration_s);
    assert_eq!(samples[0].s, 0.0);
    assert_eq!(samples.last().unwrap().s, 1.0);
    for arm in 0..2 {
        assert!(
            samples[0].qd_rad_s[arm].iter().all(|v| *v == 0.0),
            "start at rest"
        );
        assert!(
            samples.last().unwrap().qd_rad_s[arm]
                .iter()
                .all(|v| *v == 0.0),
            "end at rest"
        );
    }
    let period = 1.0 / tr.rate_hz;
    for (k, w) in samples.windows(2).enumerate() {
        let dt = w[1].time_s - w[0].time_s;
        assert!(dt > 0.0, "time increases at sample {k}");
        assert!(dt <= period * (1.0 + 1e-9), "sample spacing at {k}: {dt}");
        assert!(w[1].s >= w[0].s, "formal time is monotone at {k}");
    }
    for (arm, arm_limits) in limits.iter().enumerate() {
        for (j, l) in arm_limits.joints.iter().enumerate() {
            let (v, a) = (
                l.velocity_rad_s * (1.0 + REL),
                l.acceleration_rad_s2 * (1.0 + REL),
            );
            for (k, smp) in samples.iter().enumerate() {
                assert!(
                    smp.qd_rad_s[arm][j].abs() <= v,
                    "velocity of arm {arm} joint {j} at sample {k}: {}",
                    smp.qd_rad_s[arm][j]
                );
                assert!(
                    smp.qdd_rad_s2[arm][j].abs() <= a,
                    "acceleration of arm {arm} joint {j} at sample {k}: {}",
                    smp.qdd_rad_s2[arm][j]
                );
            }
            for (k, w) in samples.windows(2).enumerate() {
                let dt = w[1].time_s - w[0].time_s;
                // Continuity: positions move no faster than the velocity limit,
                // velocities change no faster than the acceleration limit.
                let dq = (w[1].q_rad[arm][j] - w[0].q_rad[arm][j]).abs();
                assert!(
                    dq <= v * dt * (1.0 + 1e-6) + 1e-12,
                    "position jump of arm {arm} joint {j} at {k}"
                );
                let dqd = (w[1].qd_rad_s[arm][j] - w[0].qd_rad_s[arm][j]).abs();
                assert!(
                    dqd <= a * dt * (1.0 + 1e-6) + 1e-12,
                    "velocity jump of arm {arm} joint {j} at {k}: {dqd} in {dt}"
                );
            }
        }
    }
}

fn trapezoid_s(length: f64, v: f64, a: f64) -> f64 {
    if length >= v * v / a {
        length / v + v / a
    } else {
        2.0 * (length / a).sqrt()
    }
}

#[test]
fn trapezoid_profile_duration() {
    let limits = [one_joint(1.0, 2.0), one_joint(1.0, 2.0)];
    for n in [2, 5, 101] {
        let path = straight_single_joint(2.0, n);
        let tr = scale(
            &path,
            &limits,
            &TaskConstraints::default(),
            &ScalingOptions::default(),
        )
        .unwrap();
        let expected = trapezoid_s(2.0, 1.0, 2.0);
        assert!(
            (tr.duration_s - expected).abs() / expected < 0.005,
            "{n} samples: {} vs {expected}",
            tr.duration_s
        );
        check_trajectory(&tr, &limits);
        // Cruise at the velocity limit in the middle.
        let mid = &tr.samples[tr.samples.len() / 2];
        assert!((mid.qd_rad_s[0][0] - 1.0).abs() < 1e-6);
    }
}

#[test]
fn triangle_profile_duration() {
    let limits = [one_joint(1.0, 2.0), one_joint(1.0, 2.0)];
    let path = straight_single_joint(0.2, 11);
    let tr = scale(
        &path,
        &limits,
        &TaskConstraints::default(),
        &ScalingOptions::default(),
    )
    .unwrap();
    let expected = trapezoid_s(0.2, 1.0, 2.0);
    assert!(
        (tr.duration_s - expected).abs() / expected < 0.005,
        "{} vs {expected}",
        tr.duration_s
    );
    check_trajectory(&tr, &limits);
}

#[test]
fn negative_direction_and_slower_arm_limits_the_pair() {
    // Arm 2 moves the same joint distance backwards with lower limits: it sets the pace.
    let path: Vec<PathSample> = coplan_time::synthetic::uniform_s(21)
        .into_iter()
        .map(|s| PathSample {
            s,
            q1_rad: vec![1.5 * s],
            q2_rad: vec![-1.5 * s],
            frame: None,
        })
        .collect();
    let limits = [one_joint(2.0, 4.0), one_joint(0.5, 1.0)];
    let tr = scale(
        &path,
        &limits,
        &TaskConstraints::default(),
        &ScalingOptions::default(),
    )
    .unwrap();
    let expected = trapezoid_s(1.5, 0.5, 1.0);
    assert!((tr.duration_s - expected).abs() / expected < 0.005);
    check_trajectory(&tr, &limits);
}

#[test]
fn two_arm_paths_respect_all_limits() {
    let limits = [puma_like_limits(), puma_like_limits()];
    for path in [two_arm_wave(50), two_arm_wave(1000), waypoints_path()] {
        let tr = scale(
            &path,
            &limits,
            &TaskConstraints::default(),
            &ScalingOptions::default(),
        )
        .unwrap();
        check_trajectory(&tr, &limits);
        assert!(
            tr.certification_stretch < 1.01,
            "certification stretch {}",
            tr.certification_stretch
        );
        // The law is monotone and continuous on the grid.
        assert!(tr.law.time_s.windows(2).all(|w| w[1] > w[0]));
        assert_eq!(tr.law.sdot_per_s[0], 0.0);
        assert_eq!(*tr.law.sdot_per_s.last().unwrap(), 0.0);
    }
}

#[test]
fn exact_duration_is_met_exactly() {
    let limits = [puma_like_limits(), puma_like_limits()];
    let path = two_arm_wave(200);
    let fastest = scale(
        &path,
        &limits,
        &TaskConstraints::default(),
        &ScalingOptions::default(),
    )
    .unwrap();
    let exact = (fastest.duration_s * 1.7 * 1000.0).round() / 1000.0 + 0.0013;
    let tc = TaskConstraints {
        duration: DurationConstraint {
            exact_s: Some(exact),
            ..Default::default()
        },
        ..Default::default()
    };
    let tr = scale(&path, &limits, &tc, &ScalingOptions::default()).unwrap();
    assert_eq!(tr.duration_s, exact);
    assert_eq!(tr.samples.last().unwrap().time_s, exact);
    assert!((tr.duration_stretch - exact / fastest.duration_s).abs() < 1e-12);
    check_trajectory(&tr, &limits);
    // The thesis's "after exactly 20 s".
    let tc = TaskConstraints {
        duration: DurationConstraint {
            exact_s: Some(20.0),
            ..Default::default()
        },
        ..Default::default()
    };
    let tr = scale(&path, &limits, &tc, &ScalingOptions::default()).unwrap();
    assert_eq!(tr.samples.last().unwrap().time_s, 20.0);
    assert_eq!(tr.samples.len(), 20 * 250 + 1);
    check_trajectory(&tr, &limits);
}

#[test]
fn duration_bounds() {
    let limits = [one_joint(1.0, 2.0), one_joint(1.0, 2.0)];
    let path = straight_single_joint(2.0, 3);
    let fastest = scale(
        &path,
        &limits,
        &TaskConstraints::default(),
        &ScalingOptions::default(),
    )
    .unwrap()
    .duration_s;
    // A minimum above the fastest stretches to it.
    let tc = TaskConstraints {
        duration: DurationConstraint {
            min_s: Some(4.0),
            ..Default::default()
        },
        ..Default::default()
    };
    assert_eq!(
        scale(&path, &limits, &tc, &ScalingOptions::default())
            .unwrap()
            .duration_s,
        4.0
    );
    // A minimum below it changes nothing; a maximum above it neither.
    let tc = TaskConstraints {
        duration: DurationConstraint {
            min_s: Some(1.0),
            max_s: Some(10.0),
            exact_s: None,
        },
        ..Default::default()
    };
    assert_eq!(
        scale(&path, &limits, &tc, &ScalingOptions::default())
            .unwrap()
            .duration_s,
        fastest
    );
    // A maximum below it is an error with the numbers and the limiting joint.
    let tc = TaskConstraints {
        duration: DurationConstraint {
            max_s: Some(1.0),
            ..Default::default()
        },
        ..Default::default()
    };
    match scale(&path, &limits, &tc, &ScalingOptions::default()) {
        Err(TimeScalingError::DurationTooShort {
            requested_s,
            fastest_s,
            limiting,
        }) => {
            assert_eq!(requested_s, 1.0);
            assert!((fastest_s - 2.5).abs() < 0.0125);
            assert_eq!(limiting.arm, Some(Arm::First));
            assert_eq!(limiting.joint, Some(0));
            assert_eq!(limiting.quantity, Quantity::JointVelocity);
        }
        other => panic!("{other:?}"),
    }
    let tc = TaskConstraints {
        duration: DurationConstraint {
            exact_s: Some(2.0),
            ..Default::default()
        },
        ..Default::default()
    };
    let err = scale(&path, &limits, &tc, &ScalingOptions::default()).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("DURATION 2 s is shorter than the fastest motion the limits allow, 2.5"),
        "{err}"
    );
    let tc = TaskConstraints {
        duration: DurationConstraint {
            min_s: Some(5.0),
            max_s: Some(4.0),
            exact_s: None,
        },
        ..Default::default()
    };
    assert!(matches!(
        scale(&path, &limits, &tc, &ScalingOptions::default()),
        Err(TimeScalingError::DurationBoundsContradict { .. })
    ));
}

/// Arm 1 joint moves 2 rad while the frame's origin moves 1 m along x and turns 1 rad about z.
fn straight_with_frame(n: usize) -> Vec<PathSample> {
    coplan_time::synthetic::uniform_s(n)
        .into_iter()
        .map(|s| PathSample {
            s,
            q1_rad: vec![2.0 * s],
            q2_rad: vec![0.0],
            frame: Some(FramePose {
                position_m: [s, 0.0, 0.0],
                orientation_wxyz: [(s / 2.0).cos(), 0.0, 0.0, (s / 2.0).sin()],
            }),
        })
        .collect()
}

#[test]
fn speed_and_acceleration_of_the_origin() {
    let limits = [one_joint(10.0, 20.0), one_joint(10.0, 20.0)];
    let path = straight_with_frame(11);
    // Origin: 1 m at ≤ 0.25 m/s and ≤ 0.5 m/s² → trapezoid 1/0.25 + 0.25/0.5 = 4.5 s.
    let tc = TaskConstraints {
        max_speed_m_s: Some(0.25),
        max_acceleration_m_s2: Some(0.5),
        ..Default::default()
    };
    let tr = scale(&path, &limits, &tc, &ScalingOptions::default()).unwrap();
    let expected = trapezoid_s(1.0, 0.25, 0.5);
    assert!(
        (tr.duration_s - expected).abs() / expected < 0.005,
        "{} vs {expected}",
        tr.duration_s
    );
    for smp in &tr.samples {
        // speed = ṡ · 1 m
        assert!(smp.sdot_per_s <= 0.25 * (1.0 + REL));
    }
    // Per DOF: RZ turns 1 rad at ≤ 0.2 rad/s, ≤ 1 rad/s² → 1/0.2 + 0.2 = 5.2 s.
    let tc = TaskConstraints {
        dof_speed: vec![
            DofLimit {
                dof: Dof::Rz,
                max: 0.2,
            },
            DofLimit {
                dof: Dof::Tx,
                max: 1.0,
            },
        ],
        dof_acceleration: vec![DofLimit {
            dof: Dof::Rz,
            max: 1.0,
        }],
        ..Default::default()
    };
    let tr = scale(&path, &limits, &tc, &ScalingOptions::default()).unwrap();
    let expected = trapezoid_s(1.0, 0.2, 1.0);
    assert!(
        (tr.duration_s - expected).abs() / expected < 0.005,
        "{} vs {expected}",
        tr.duration_s
    );
    // TX acceleration bound with a curved origin path: holds at every sample.
    check_trajectory(&tr, &limits);
}

#[test]
fn minimum_speed() {
    let limits = [one_joint(10.0, 20.0), one_joint(10.0, 20.0)];
    let path = straight_with_frame(11);
    let tc = TaskConstraints {
        max_speed_m_s: Some(0.25),
        min_speed_m_s: Some(0.2),
        ..Default::default()
    };
    assert!(scale(&path, &limits, &tc, &ScalingOptions::default()).is_ok());
    // Stretching to 10 s keeps the cruise speed below 0.2 m/s.
    let tc = TaskConstraints {
        max_speed_m_s: Some(0.25),
        min_speed_m_s: Some(0.2),
        duration: DurationConstraint {
            exact_s: Some(10.0),
            ..Default::default()
        },
        ..Default::default()
    };
    assert!(
        matches!(scale(&path, &limits, &tc, &ScalingOptions::default()), Err(TimeScalingError::MinSpeedViolated { min_m_s, .. }) if min_m_s == 0.2)
    );
}

#[test]
fn rate_and_sample_count() {
    let limits = [one_joint(1.0, 2.0), one_joint(1.0, 2.0)];
    let path = straight_single_joint(2.0, 3);
    let options = ScalingOptions {
        rate_hz: 100.0,
        ..Default::default()
    };
    let tc = TaskConstraints {
        duration: DurationConstraint {
            exact_s: Some(3.005),
            ..Default::default()
        },
        ..Default::default()
    };
    let tr = scale(&path, &limits, &tc, &options).unwrap();
    assert_eq!(tr.samples.len(), 302);
    assert!((tr.samples[300].time_s - 3.0).abs() < 1e-12);
    assert_eq!(tr.samples[301].time_s, 3.005);
    assert_eq!(coplan_time::sample_count(3.005, 100.0), 302.0);
}

#[test]
fn a_motion_over_the_sample_bound_is_refused_before_it_is_sampled() {
    let limits = [one_joint(1.0, 2.0), one_joint(1.0, 2.0)];
    let path = straight_single_joint(2.0, 3);
    let bounded = |max| ScalingOptions {
        rate_hz: 100.0,
        max_samples: Some(max),
        ..Default::default()
    };
    let long = TaskConstraints {
        duration: DurationConstraint {
            exact_s: Some(3.005),
            ..Default::default()
        },
        ..Default::default()
    };
    // 302 samples: within a bound of 302, refused by one of 301.
    assert_eq!(
        scale(&path, &limits, &long, &bounded(302))
            .unwrap()
            .samples
            .len(),
        302
    );
    assert!(matches!(
        scale(&path, &limits, &long, &bounded(301)),
        Err(TimeScalingError::TooManySamples { max: 301, samples, .. }) if samples == 302.0
    ));
    // A DURATION the motion cannot meet is reported first, whatever the count.
    let short = TaskConstraints {
        duration: DurationConstraint {
            max_s: Some(0.01),
            ..Default::default()
        },
        ..Default::default()
    };
    assert!(matches!(
        scale(&path, &limits, &short, &bounded(2)),
        Err(TimeScalingError::DurationTooShort { .. })
    ));
}

#[test]
fn deterministic() {
    let limits = [puma_like_limits(), puma_like_limits()];
    let path = two_arm_wave(300);
    let tc = TaskConstraints {
        max_speed_m_s: Some(0.4),
        ..Default::default()
    };
    let a = scale(&path, &limits, &tc, &ScalingOptions::default()).unwrap();
    let b = scale(&path, &limits, &tc, &ScalingOptions::default()).unwrap();
    assert_eq!(
        serde_json::to_string(&a).unwrap(),
        serde_json::to_string(&b).unwrap()
    );
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let limits = [one_joint(1.0, 2.0), one_joint(1.0, 2.0)];
    let good = straight_single_joint(1.0, 5);
    let tc = TaskConstraints::default();
    let o = ScalingOptions::default();
    assert!(matches!(
        scale(&good[..1], &limits, &tc, &o),
        Err(TimeScalingError::TooFewSamples { count: 1 })
    ));
    assert!(matches!(
        scale(&good[1..], &limits, &tc, &o),
        Err(TimeScalingError::FormalTimeRange { .. })
    ));
    let mut p = good.clone();
    p[2].s = p[1].s;
    assert!(matches!(
        scale(&p, &limits, &tc, &o),
        Err(TimeScalingError::NonMonotoneFormalTime { index: 2, .. })
    ));
    let mut p = good.clone();
    p[3].q2_rad.push(0.0);
    assert!(matches!(
        scale(&p, &limits, &tc, &o),
        Err(TimeScalingError::JointCountMismatch {
            arm: Arm::Second,
            index: 3,
            expected: 1,
            found: 2
        })
    ));
    let mut p = good.clone();
    p[1].q1_rad[0] = f64::NAN;
    assert!(matches!(
        scale(&p, &limits, &tc, &o),
        Err(TimeScalingError::NonFiniteSample { index: 1, .. })
    ));
    let bad = [one_joint(1.0, 2.0), one_joint(0.0, 2.0)];
    assert!(matches!(
        scale(&good, &bad, &tc, &o),
        Err(TimeScalingError::InvalidJointLimit {
            arm: Arm::Second,
            joint: 0,
            quantity: Quantity::JointVelocity,
            ..
        })
    ));
    let speed = TaskConstraints {
        max_speed_m_s: Some(1.0),
        ..Default::default()
    };
    assert!(matches!(
        scale(&good, &limits, &speed, &o),
        Err(TimeScalingError::MissingFramePose {
            index: 0,
            quantity: Quantity::Speed
        })
    ));
    let neg = TaskConstraints {
        max_speed_m_s: Some(-1.0),
        ..Default::default()
    };
    assert!(matches!(
        scale(&good, &limits, &neg, &o),
        Err(TimeScalingError::InvalidConstraint { .. })
    ));
    let rate = ScalingOptions {
        rate_hz: 0.0,
        ..Default::default()
    };
    assert!(matches!(
        scale(&good, &limits, &tc, &rate),
        Err(TimeScalingError::InvalidConstraint {
            quantity: Quantity::Rate,
            ..
        })
    ));
    let mut p = straight_with_frame(5);
    p[2].frame.as_mut().unwrap().orientation_wxyz = [0.0; 4];
    assert!(matches!(
        scale(&p, &limits, &speed, &o),
        Err(TimeScalingError::InvalidOrientation { index: 2, .. })
    ));
    // Grid of zero segments is treated as one.
    let tiny = ScalingOptions {
        min_grid_segments: 0,
        ..Default::default()
    };
    assert!(scale(&good, &limits, &tc, &tiny).is_ok());
}

#[test]
fn stationary_path_with_duration() {
    let limits = [one_joint(1.0, 2.0), one_joint(1.0, 2.0)];
    let path: Vec<PathSample> = coplan_time::synthetic::uniform_s(4)
        .into_iter()
        .map(|s| PathSample {
            s,
            q1_rad: vec![0.5],
            q2_rad: vec![0.1],
            frame: None,
        })
        .collect();
    let tr = scale(
        &path,
        &limits,
        &TaskConstraints::default(),
        &ScalingOptions::default(),
    )
    .unwrap();
    assert!(tr.duration_s < 1e-3);
    let tc = TaskConstraints {
        duration: DurationConstraint {
            exact_s: Some(1.0),
            ..Default::default()
        },
        ..Default::default()
    };
    let tr = scale(&path, &limits, &tc, &ScalingOptions::default()).unwrap();
    assert_eq!(tr.duration_s, 1.0);
    check_trajectory(&tr, &limits);
}
