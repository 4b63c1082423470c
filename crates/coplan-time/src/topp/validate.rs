//! The checks of the time scaling's input: samples, joint limits, task
//! constraints and options, each problem a [`TimeScalingError`].

use crate::{
    Arm, ArmLimits, PathSample, Quantity, ScalingOptions, TaskConstraints, TimeScalingError,
};

fn check_finite(index: usize, what: &'static str, v: &[f64]) -> Result<(), TimeScalingError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(TimeScalingError::NonFiniteSample { index, what })
    }
}

fn positive(quantity: Quantity, value: f64) -> Result<(), TimeScalingError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(TimeScalingError::InvalidConstraint { quantity, value })
    }
}

/// Every problem of the input that would make the scaling meaningless, first one first.
pub(super) fn validate(
    path: &[PathSample],
    limits: &[ArmLimits; 2],
    tc: &TaskConstraints,
    options: &ScalingOptions,
) -> Result<(), TimeScalingError> {
    if path.len() < 2 {
        return Err(TimeScalingError::TooFewSamples { count: path.len() });
    }
    let (first, last) = (path[0].s, path[path.len() - 1].s);
    if first != 0.0 || last != 1.0 {
        return Err(TimeScalingError::FormalTimeRange { first, last });
    }
    for (a, arm) in limits.iter().enumerate() {
        for (j, l) in arm.joints.iter().enumerate() {
            for (quantity, value) in [
                (Quantity::JointVelocity, l.velocity_rad_s),
                (Quantity::JointAcceleration, l.acceleration_rad_s2),
            ] {
                if !(value.is_finite() && value > 0.0) {
                    return Err(TimeScalingError::InvalidJointLimit {
                        arm: Arm::from_index(a),
                        joint: j,
                        quantity,
                        value,
                    });
                }
            }
        }
    }
    for (i, sample) in path.iter().enumerate() {
        check_finite(i, "formal time", &[sample.s])?;
        if i > 0 && sample.s <= path[i - 1].s {
            return Err(TimeScalingError::NonMonotoneFormalTime {
                index: i,
                previous: path[i - 1].s,
                s: sample.s,
            });
        }
        for (a, q) in [&sample.q1_rad, &sample.q2_rad].into_iter().enumerate() {
            if q.len() != limits[a].joints.len() {
                return Err(TimeScalingError::JointCountMismatch {
                    arm: Arm::from_index(a),
                    index: i,
                    expected: limits[a].joints.len(),
                    found: q.len(),
                });
            }
            check_finite(i, "joint position", q)?;
        }
        if let Some(f) = &sample.frame {
            check_finite(i, "frame position", &f.position_m)?;
            check_finite(i, "frame orientation", &f.orientation_wxyz)?;
            let norm = f.orientation_wxyz.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm < 1e-9 {
                return Err(TimeScalingError::InvalidOrientation { index: i, norm });
            }
        }
    }
    if let Some(v) = tc.max_speed_m_s {
        positive(Quantity::Speed, v)?;
    }
    if let Some(v) = tc.min_speed_m_s {
        positive(Quantity::MinSpeed, v)?;
    }
    if let Some(v) = tc.max_acceleration_m_s2 {
        positive(Quantity::Acceleration, v)?;
    }
    for d in &tc.dof_speed {
        positive(Quantity::DofSpeed(d.dof), d.max)?;
    }
    for d in &tc.dof_acceleration {
        positive(Quantity::DofAcceleration(d.dof), d.max)?;
    }
    let dur = tc.duration;
    for v in [dur.min_s, dur.max_s, dur.exact_s].into_iter().flatten() {
        if !(v.is_finite() && v >= 0.0) {
            return Err(TimeScalingError::InvalidConstraint {
                quantity: Quantity::Duration,
                value: v,
            });
        }
    }
    let contradict = match (dur.min_s, dur.max_s, dur.exact_s) {
        (Some(lo), Some(hi), _) if lo > hi => true,
        (Some(lo), _, Some(e)) if e < lo => true,
        (_, Some(hi), Some(e)) if e > hi => true,
        _ => false,
    };
    if contradict {
        return Err(TimeScalingError::DurationBoundsContradict {
            min_s: dur.min_s,
            max_s: dur.max_s,
            exact_s: dur.exact_s,
        });
    }
    positive(Quantity::Rate, options.rate_hz)?;
    if tc.needs_frame() {
        let quantity = if tc.max_speed_m_s.is_some() {
            Quantity::Speed
        } else if tc.min_speed_m_s.is_some() {
            Quantity::MinSpeed
        } else if tc.max_acceleration_m_s2.is_some() {
            Quantity::Acceleration
        } else if let Some(d) = tc.dof_speed.first() {
            Quantity::DofSpeed(d.dof)
        } else {
            Quantity::DofAcceleration(tc.dof_acceleration[0].dof)
        };
        if let Some(index) = path.iter().position(|p| p.frame.is_none()) {
            return Err(TimeScalingError::MissingFramePose { index, quantity });
        }
    }
    Ok(())
}
