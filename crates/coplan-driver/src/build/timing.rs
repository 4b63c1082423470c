//! Time scaling: one time law for both arms along the joint path
//! (`coplan-time`), on a grid refined while the law needs a certification
//! stretch, sampled at the controller rate.

use coplan_codegen as cg;
use coplan_diagnostics::{Diagnostic, Span};
use coplan_time::{
    ArmLimits, FramePose, PathSample, ScalingOptions, ScalingProblem, TaskConstraints,
    TimeScalingError, TimedTrajectory, sample_count,
};
use coplan_world::Pose;

use super::codes::{GRID_TOO_LARGE, RATE_TOO_COARSE, SCALING_FAILED, TOO_MANY_SAMPLES};
use super::path::JointPath;

/// Grid segments of the time scaling per interval between path samples.
pub const GRID_PER_INTERVAL: usize = 4;
/// The grid is refined (doubled) while the certification stretch exceeds
/// this, up to [`GRID_PER_INTERVAL_MAX`] segments per interval.
pub const CERTIFICATION_TARGET: f64 = 1.005;
/// Finest grid of the time scaling, segments per path interval.
pub const GRID_PER_INTERVAL_MAX: usize = 16;

/// Most controller samples a program may have (400 s of motion at the
/// default 250 Hz); a longer program is refused before it is sampled.
pub const MAX_SAMPLES: usize = 100_000;
/// The lowest controller rate (Hz) a build samples at.
pub const MIN_RATE_HZ: f64 = 1.0;
/// Most grid segments of the time scaling: a coarser path is refused, and
/// the grid is not refined beyond it.
pub const MAX_GRID_SEGMENTS: usize = 2_000_000;

/// A rate below [`MIN_RATE_HZ`] (or not a number) as a diagnostic.
pub(crate) fn check_rate(rate_hz: f64, anchor: Span) -> Result<(), Vec<Diagnostic>> {
    if rate_hz >= MIN_RATE_HZ {
        return Ok(());
    }
    Err(vec![
        Diagnostic::error(
            RATE_TOO_COARSE.code,
            anchor,
            format!(
                "the controller rate {rate_hz} Hz is below the lowest rate a build samples at, {MIN_RATE_HZ} Hz"
            ),
        )
        .with_help(format!("pass `--rate` of at least {MIN_RATE_HZ} Hz")),
    ])
}

/// The timed motion.
pub(crate) struct Timed {
    /// The problem as solved (for `--export-scaling`).
    pub scaling: ScalingProblem,
    /// The controller samples.
    pub samples: Vec<cg::Sample>,
    /// The formal time of every controller sample (empty for a motion at rest).
    pub sample_formal: Vec<f64>,
    /// The fastest duration (s), before `DURATION` stretching.
    pub fastest_s: f64,
    /// The certification stretch of the law.
    pub certification: f64,
    /// Wall-clock time of the scaling (ms).
    pub scaling_ms: f64,
}

/// What the time scaling needs besides the path.
pub(crate) struct TimingInput<'a> {
    /// The problem's name.
    pub name: String,
    /// Both arms' joint rate limits.
    pub limits: [ArmLimits; 2],
    /// The task's real-time constraints.
    pub constraints: TaskConstraints,
    /// The controller rate (Hz).
    pub rate_hz: f64,
    /// Where a failure is reported.
    pub anchor: Span,
    /// Where a `DURATION` that cannot be met is reported.
    pub duration_span: Option<Span>,
    /// The joint path.
    pub path: &'a JointPath,
    /// Joints of each arm.
    pub dof: [usize; 2],
}

/// Scales the joint path in time; a path of one sample is one sample at rest.
pub(crate) fn scale(input: TimingInput<'_>) -> Result<Timed, Vec<Diagnostic>> {
    let path = input.path;
    let mut scaling = scaling_problem(&input);
    if path.len() < 2 {
        return Ok(at_rest(scaling, path, input.dof));
    }
    let started = std::time::Instant::now();
    check_grid(&scaling, input.anchor)?;
    let solved = solve_refining_grid(&mut scaling, path.len());
    let scaling_ms = started.elapsed().as_secs_f64() * 1000.0;
    let t = solved.map_err(|e| vec![scaling_failed(&e, &input)])?;
    let (cumulative, total) = path.arc_lengths();
    let mut sample_formal = Vec::with_capacity(t.samples.len());
    let samples = t
        .samples
        .iter()
        .map(|s| {
            // The formal time of each sample, for the grasp entries.
            sample_formal.push(path.config_at(s.s * total, &cumulative).1);
            cg::Sample {
                time_s: s.time_s,
                positions_rad: s.q_rad.to_vec(),
                velocities_rad_s: s.qd_rad_s.to_vec(),
            }
        })
        .collect();
    Ok(Timed {
        scaling,
        samples,
        sample_formal,
        fastest_s: t.fastest_duration_s,
        certification: t.certification_stretch,
        scaling_ms,
    })
}

/// A failed time scaling as a diagnostic: a program over [`MAX_SAMPLES`]
/// samples as such, a `DURATION` that cannot be met at its place (with the
/// samples the motion would need when they are over the bound).
fn scaling_failed(e: &TimeScalingError, input: &TimingInput<'_>) -> Diagnostic {
    let rate = input.rate_hz;
    match *e {
        TimeScalingError::TooManySamples {
            duration_s,
            samples,
            ..
        } => {
            return Diagnostic::error(
                TOO_MANY_SAMPLES.code,
                input.anchor,
                format!(
                    "the program would have {samples:.0} samples ({duration_s:.3} s at {rate} Hz), more than the bound of {MAX_SAMPLES}"
                ),
            )
            .with_help("relax the task's `SPEED`/`ACCELERATION` bounds or lower `--rate`");
        }
        TimeScalingError::DurationTooShort { fastest_s, .. }
            if sample_count(fastest_s, rate) > MAX_SAMPLES as f64 =>
        {
            return scaling_failed_at(e, input).with_note(format!(
                "{fastest_s:.3} s at {rate} Hz would be {:.0} samples; a build writes at most {MAX_SAMPLES}",
                sample_count(fastest_s, rate)
            ));
        }
        _ => {}
    }
    scaling_failed_at(e, input)
}

/// A failed time scaling as a diagnostic at the `DURATION` or the task.
fn scaling_failed_at(e: &TimeScalingError, input: &TimingInput<'_>) -> Diagnostic {
    let span = match e {
        TimeScalingError::DurationTooShort { .. }
        | TimeScalingError::DurationBoundsContradict { .. } => {
            input.duration_span.unwrap_or(input.anchor)
        }
        _ => input.anchor,
    };
    Diagnostic::error(
        SCALING_FAILED.code,
        span,
        format!("the path cannot be timed: {e}"),
    )
}

/// Refuses a path whose coarsest time-scaling grid exceeds [`MAX_GRID_SEGMENTS`].
pub(crate) fn check_grid(scaling: &ScalingProblem, anchor: Span) -> Result<(), Vec<Diagnostic>> {
    let segments = scaling.options.min_grid_segments;
    if segments <= MAX_GRID_SEGMENTS {
        return Ok(());
    }
    Err(vec![Diagnostic::error(
        GRID_TOO_LARGE.code,
        anchor,
        format!(
            "the path has {} samples: its time-scaling grid of {segments} segments exceeds the bound of {MAX_GRID_SEGMENTS}",
            scaling.path.len()
        ),
    )])
}

/// The scaling problem of the joint path at the coarsest grid.
fn scaling_problem(input: &TimingInput<'_>) -> ScalingProblem {
    let path = input.path;
    let (cumulative, total) = path.arc_lengths();
    let needs_frame = input.constraints.needs_frame();
    let samples: Vec<PathSample> = path
        .points
        .iter()
        .enumerate()
        .map(|(k, p)| PathSample {
            s: if k + 1 == path.len() {
                1.0
            } else if total > 0.0 {
                cumulative[k] / total
            } else {
                0.0
            },
            q1_rad: p.q[0].clone(),
            q2_rad: p.q[1].clone(),
            frame: needs_frame.then(|| frame_pose(&p.pose)),
        })
        .collect();
    ScalingProblem {
        name: input.name.clone(),
        path: samples,
        limits: input.limits.clone(),
        constraints: input.constraints.clone(),
        options: ScalingOptions {
            rate_hz: input.rate_hz,
            // Every sample interval split into at least GRID_PER_INTERVAL
            // segments: the collocation then needs (almost) no certification stretch.
            min_grid_segments: grid_segments(GRID_PER_INTERVAL, path.len()),
            max_samples: Some(MAX_SAMPLES),
        },
    }
}

/// Grid segments of a path of `samples` samples at `per_interval` segments per interval.
fn grid_segments(per_interval: usize, samples: usize) -> usize {
    coplan_time::DEFAULT_MIN_GRID_SEGMENTS.max(per_interval * samples.saturating_sub(1))
}

/// Solves `scaling`, doubling the grid while the certification stretch
/// exceeds [`CERTIFICATION_TARGET`] and a finer grid gives a faster law.
/// A stretch above the target is the collocation's error between grid
/// points (PLATTE's rim corners with four segments per interval); `scaling`
/// is left as solved.
fn solve_refining_grid(
    scaling: &mut ScalingProblem,
    samples: usize,
) -> Result<TimedTrajectory, TimeScalingError> {
    let mut grid = GRID_PER_INTERVAL;
    let mut solved = scaling.solve();
    while let Ok(t) = &solved {
        if t.certification_stretch <= CERTIFICATION_TARGET
            || grid >= GRID_PER_INTERVAL_MAX
            || grid_segments(grid * 2, samples) > MAX_GRID_SEGMENTS
        {
            break;
        }
        scaling.options.min_grid_segments = grid_segments(grid * 2, samples);
        let finer = scaling.solve();
        if finer
            .as_ref()
            .is_ok_and(|f| f.fastest_duration_s < t.fastest_duration_s)
        {
            solved = finer;
            grid *= 2;
        } else {
            scaling.options.min_grid_segments = grid_segments(grid, samples);
            break;
        }
    }
    solved
}

/// No motion: one sample at rest.
fn at_rest(scaling: ScalingProblem, path: &JointPath, dof: [usize; 2]) -> Timed {
    let q = path.points.first().map(|p| p.q.clone()).unwrap_or_default();
    let zero = [vec![0.0; dof[0]], vec![0.0; dof[1]]];
    Timed {
        scaling,
        samples: vec![cg::Sample {
            time_s: 0.0,
            positions_rad: q.to_vec(),
            velocities_rad_s: zero.to_vec(),
        }],
        sample_formal: Vec::new(),
        fastest_s: 0.0,
        certification: 1.0,
        scaling_ms: 0.0,
    }
}

/// The object pose as the time scaling takes it (for `SPEED`/`ACCELERATION`).
fn frame_pose(p: &Pose) -> FramePose {
    let q = p.rotation.into_inner();
    let t = p.translation.vector;
    FramePose {
        position_m: [t.x, t.y, t.z],
        orientation_wxyz: [q.w, q.i, q.j, q.k],
    }
}
