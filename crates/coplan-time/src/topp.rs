//! Reachability analysis (TOPP-RA), certification, `DURATION` and sampling.

mod validate;

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use crate::spline::Spline;
use crate::{
    Arm, ArmLimits, Limiting, PathSample, Quantity, ScalingOptions, TaskConstraints, TimeLaw,
    TimeScalingError, TimedSample, TimedTrajectory,
};
use validate::validate;

/// Cap on `x = ṡ²` where nothing limits it (a path segment on which nothing moves).
const X_MAX: f64 = 1e12;
/// Coefficients below this count as zero when eliminating `u`.
const COEFF_EPS: f64 = 1e-12;
/// Sides of the polygon inscribed in the origin-acceleration circle.
const POLYGON_SIDES: usize = 32;
/// Interior evaluation points per segment in the certification (fractions of the segment's time).
const CHECK_FRACTIONS: [f64; 7] = [0.0, 1.0 / 6.0, 2.0 / 6.0, 0.5, 4.0 / 6.0, 5.0 / 6.0, 1.0];

/// The interpolated path.
struct PathModel {
    arms: [Vec<Spline>; 2],
    frame: Option<FrameModel>,
}

struct FrameModel {
    position: [Spline; 3],
    /// Angular rate per unit of formal time, in the reference frame (rad).
    omega: [Spline; 3],
}

#[derive(Clone, Copy, Debug)]
enum Shape {
    /// `|g| ṡ ≤ lim`.
    Velocity { g: f64 },
    /// `|a s̈ + b ṡ²| ≤ lim`.
    Acceleration { a: f64, b: f64 },
    /// `‖a s̈ + b ṡ²‖ ≤ lim`.
    AccelerationNorm { a: Vector3<f64>, b: Vector3<f64> },
}

#[derive(Clone, Copy, Debug)]
struct Constraint {
    shape: Shape,
    lim: f64,
    limiting: Limiting,
}

impl Constraint {
    /// The factor by which time must be stretched for this constraint to hold
    /// (≤ 1 when it holds), at `ṡ`, `s̈`.
    fn ratio(&self, sdot: f64, sddot: f64) -> f64 {
        match self.shape {
            Shape::Velocity { g } => g.abs() * sdot / self.lim,
            Shape::Acceleration { a, b } => ((a * sddot + b * sdot * sdot).abs() / self.lim).sqrt(),
            Shape::AccelerationNorm { a, b } => {
                ((a * sddot + b * sdot * sdot).norm() / self.lim).sqrt()
            }
        }
    }
}

/// One linear row `alpha u + beta x ≤ gamma` of a stage.
#[derive(Clone, Copy, Debug)]
struct Row {
    alpha: f64,
    beta: f64,
    gamma: f64,
}

/// The linear rows and the `x` cap of one grid point.
#[derive(Clone, Debug)]
struct Stage {
    rows: Vec<Row>,
    x_max: f64,
}

fn joint(arm: usize, joint: usize, quantity: Quantity) -> Limiting {
    Limiting {
        quantity,
        arm: Some(Arm::from_index(arm)),
        joint: Some(joint),
    }
}

fn task(quantity: Quantity) -> Limiting {
    Limiting {
        quantity,
        arm: None,
        joint: None,
    }
}

fn constraints_at(
    model: &PathModel,
    limits: &[ArmLimits; 2],
    tc: &TaskConstraints,
    s: f64,
    out: &mut Vec<Constraint>,
) {
    out.clear();
    for (a, splines) in model.arms.iter().enumerate() {
        for (j, spline) in splines.iter().enumerate() {
            let (_, d1, d2) = spline.eval(s);
            let l = limits[a].joints[j];
            out.push(Constraint {
                shape: Shape::Velocity { g: d1 },
                lim: l.velocity_rad_s,
                limiting: joint(a, j, Quantity::JointVelocity),
            });
            out.push(Constraint {
                shape: Shape::Acceleration { a: d1, b: d2 },
                lim: l.acceleration_rad_s2,
                limiting: joint(a, j, Quantity::JointAcceleration),
            });
        }
    }
    let Some(frame) = &model.frame else { return };
    let mut p1 = Vector3::zeros();
    let mut p2 = Vector3::zeros();
    let mut w1 = Vector3::zeros();
    let mut w2 = Vector3::zeros();
    for k in 0..3 {
        let (_, d1, d2) = frame.position[k].eval(s);
        p1[k] = d1;
        p2[k] = d2;
        let (w, dw, _) = frame.omega[k].eval(s);
        w1[k] = w;
        w2[k] = dw;
    }
    if let Some(v) = tc.max_speed_m_s {
        out.push(Constraint {
            shape: Shape::Velocity { g: p1.norm() },
            lim: v,
            limiting: task(Quantity::Speed),
        });
    }
    if let Some(acc) = tc.max_acceleration_m_s2 {
        out.push(Constraint {
            shape: Shape::AccelerationNorm { a: p1, b: p2 },
            lim: acc,
            limiting: task(Quantity::Acceleration),
        });
    }
    for d in &tc.dof_speed {
        let g = if d.dof.is_rotational() {
            w1[d.dof.axis()]
        } else {
            p1[d.dof.axis()]
        };
        out.push(Constraint {
            shape: Shape::Velocity { g },
            lim: d.max,
            limiting: task(Quantity::DofSpeed(d.dof)),
        });
    }
    for d in &tc.dof_acceleration {
        let (a, b) = if d.dof.is_rotational() {
            (w1[d.dof.axis()], w2[d.dof.axis()])
        } else {
            (p1[d.dof.axis()], p2[d.dof.axis()])
        };
        out.push(Constraint {
            shape: Shape::Acceleration { a, b },
            lim: d.max,
            limiting: task(Quantity::DofAcceleration(d.dof)),
        });
    }
}

fn stage_of(constraints: &[Constraint]) -> Stage {
    let mut rows = Vec::with_capacity(constraints.len() * 2);
    let mut x_max = X_MAX;
    for c in constraints {
        match c.shape {
            Shape::Velocity { g } => {
                if g.abs() > 0.0 {
                    x_max = x_max.min(c.lim * c.lim / (g * g));
                }
            }
            Shape::Acceleration { a, b } => {
                rows.push(Row {
                    alpha: a,
                    beta: b,
                    gamma: c.lim,
                });
                rows.push(Row {
                    alpha: -a,
                    beta: -b,
                    gamma: c.lim,
                });
            }
            Shape::AccelerationNorm { a, b } => {
                // v = a u + b x lies in span{a, b}; inscribe a polygon in the
                // circle of radius lim within that plane.
                let (e1, e2) = if a.norm() > COEFF_EPS {
                    let e1 = a / a.norm();
                    let r = b - e1 * e1.dot(&b);
                    (
                        Some(e1),
                        (r.norm() > COEFF_EPS * b.norm().max(1.0)).then(|| r / r.norm()),
                    )
                } else if b.norm() > COEFF_EPS {
                    (Some(b / b.norm()), None)
                } else {
                    (None, None)
                };
                match (e1, e2) {
                    (Some(e1), Some(e2)) => {
                        let r_in = c.lim * (std::f64::consts::PI / POLYGON_SIDES as f64).cos();
                        for j in 0..POLYGON_SIDES {
                            let th = 2.0 * std::f64::consts::PI * j as f64 / POLYGON_SIDES as f64;
                            let d = e1 * th.cos() + e2 * th.sin();
                            rows.push(Row {
                                alpha: d.dot(&a),
                                beta: d.dot(&b),
                                gamma: r_in,
                            });
                        }
                    }
                    (Some(e1), None) => {
                        let (ea, eb) = (e1.dot(&a), e1.dot(&b));
                        rows.push(Row {
                            alpha: ea,
                            beta: eb,
                            gamma: c.lim,
                        });
                        rows.push(Row {
                            alpha: -ea,
                            beta: -eb,
                            gamma: c.lim,
                        });
                    }
                    _ => {}
                }
            }
        }
    }
    Stage { rows, x_max }
}

/// Bounds on `u` as affine functions of `x`: `u ≤ p + q x` (upper) or `u ≥ p + q x` (lower).
#[derive(Clone, Copy, Debug)]
struct Affine {
    p: f64,
    q: f64,
}

/// Splits rows (plus extra rows) into upper and lower bounds of `u` and an `x` interval.
fn split(
    rows: impl Iterator<Item = Row>,
    lo: &mut f64,
    hi: &mut f64,
    up: &mut Vec<Affine>,
    down: &mut Vec<Affine>,
) -> bool {
    up.clear();
    down.clear();
    for r in rows {
        if r.alpha > COEFF_EPS {
            up.push(Affine {
                p: r.gamma / r.alpha,
                q: -r.beta / r.alpha,
            });
        } else if r.alpha < -COEFF_EPS {
            down.push(Affine {
                p: r.gamma / r.alpha,
                q: -r.beta / r.alpha,
            });
        } else if r.beta > 0.0 {
            *hi = hi.min(r.gamma / r.beta);
        } else if r.beta < 0.0 {
            *lo = lo.max(r.gamma / r.beta);
        } else if r.gamma < 0.0 {
            return false;
        }
    }
    true
}

/// The interval of `x` for which some `u` satisfies all rows (Fourier–Motzkin).
fn project(
    rows: impl Iterator<Item = Row>,
    x_max: f64,
    up: &mut Vec<Affine>,
    down: &mut Vec<Affine>,
) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (0.0f64, x_max);
    if !split(rows, &mut lo, &mut hi, up, down) {
        return None;
    }
    for l in down.iter() {
        for u in up.iter() {
            // l.p + l.q x ≤ u.p + u.q x
            let c = l.q - u.q;
            let d = u.p - l.p;
            if c > 0.0 {
                hi = hi.min(d / c);
            } else if c < 0.0 {
                lo = lo.max(d / c);
            } else if d < 0.0 {
                return None;
            }
        }
    }
    let tol = 1e-9 * hi.abs().max(1e-12);
    if lo > hi + tol {
        None
    } else {
        Some((lo.min(hi).max(0.0), hi.max(0.0)))
    }
}

fn next_rows(delta: f64, lo: f64, hi: f64) -> [Row; 2] {
    [
        Row {
            alpha: 2.0 * delta,
            beta: 1.0,
            gamma: hi,
        },
        Row {
            alpha: -2.0 * delta,
            beta: -1.0,
            gamma: -lo,
        },
    ]
}

fn build_model(path: &[PathSample], tc: &TaskConstraints) -> PathModel {
    let knots: Vec<f64> = path.iter().map(|p| p.s).collect();
    let arm = |a: usize| -> Vec<Spline> {
        let dof = if a == 0 {
            path[0].q1_rad.len()
        } else {
            path[0].q2_rad.len()
        };
        (0..dof)
            .map(|j| {
                let v: Vec<f64> = path
                    .iter()
                    .map(|p| if a == 0 { p.q1_rad[j] } else { p.q2_rad[j] })
                    .collect();
                Spline::new(&knots, &v)
            })
            .collect()
    };
    let frame = tc.needs_frame().then(|| {
        let frames: Vec<_> = path.iter().filter_map(|p| p.frame).collect();
        let pos = |k: usize| {
            Spline::new(
                &knots,
                &frames.iter().map(|f| f.position_m[k]).collect::<Vec<_>>(),
            )
        };
        let rot: Vec<UnitQuaternion<f64>> = frames
            .iter()
            .map(|f| {
                let [w, x, y, z] = f.orientation_wxyz;
                UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z))
            })
            .collect();
        let n = rot.len();
        let omega: Vec<Vector3<f64>> = (0..n)
            .map(|i| {
                let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
                (rot[b] * rot[a].inverse()).scaled_axis() / (knots[b] - knots[a])
            })
            .collect();
        let om = |k: usize| Spline::new(&knots, &omega.iter().map(|w| w[k]).collect::<Vec<_>>());
        FrameModel {
            position: [pos(0), pos(1), pos(2)],
            omega: [om(0), om(1), om(2)],
        }
    });
    PathModel {
        arms: [arm(0), arm(1)],
        frame,
    }
}

fn grid_of(knots: &[f64], min_segments: usize) -> Vec<f64> {
    let intervals = knots.len() - 1;
    let per = min_segments.max(1).div_ceil(intervals).max(1);
    let mut grid = Vec::with_capacity(intervals * per + 1);
    for w in knots.windows(2) {
        for k in 0..per {
            grid.push(w[0] + (w[1] - w[0]) * k as f64 / per as f64);
        }
    }
    grid.push(1.0);
    grid
}

/// The collocated law on the grid: `x` per grid point, `u` per segment, cumulative unscaled time.
struct Law {
    grid: Vec<f64>,
    x: Vec<f64>,
    u: Vec<f64>,
    t: Vec<f64>,
}

impl Law {
    /// `(s, ṡ, s̈)` at unscaled time `tau`.
    fn state(&self, tau: f64) -> (f64, f64, f64) {
        let n = self.grid.len();
        let total = self.t[n - 1];
        if tau >= total {
            return (1.0, 0.0, self.u[n - 2]);
        }
        let tau = tau.max(0.0);
        let i = self
            .t
            .partition_point(|&t| t <= tau)
            .saturating_sub(1)
            .min(n - 2);
        let dt = tau - self.t[i];
        let v0 = self.x[i].sqrt();
        let u = self.u[i];
        let s = (self.grid[i] + v0 * dt + 0.5 * u * dt * dt).clamp(self.grid[i], self.grid[i + 1]);
        let sdot = (v0 + u * dt).max(0.0);
        (s, sdot, u)
    }
}

/// The rows of segment `i` in TOPP-RA's interpolation scheme: the
/// constraints of grid point `i` on `(u, x)` and those of grid point `i + 1`
/// on `(u, x + 2 Δs u)`, so that both ends of the segment hold.
fn stage_rows(stages: &[Stage], i: usize, delta: f64) -> impl Iterator<Item = Row> + '_ {
    let here = stages[i].rows.iter().copied();
    let there = stages[i + 1].rows.iter().map(move |r| Row {
        alpha: r.alpha + 2.0 * delta * r.beta,
        beta: r.beta,
        gamma: r.gamma,
    });
    here.chain(there)
}

fn reachability(
    model: &PathModel,
    limits: &[ArmLimits; 2],
    tc: &TaskConstraints,
    grid: Vec<f64>,
) -> Result<Law, TimeScalingError> {
    let n = grid.len();
    let mut buf = Vec::new();
    let stages: Vec<Stage> = grid
        .iter()
        .map(|&s| {
            constraints_at(model, limits, tc, s, &mut buf);
            stage_of(&buf)
        })
        .collect();
    let (mut up, mut down) = (Vec::new(), Vec::new());
    // Backward: controllable sets.
    let mut k = vec![(0.0, 0.0); n];
    for i in (0..n - 1).rev() {
        let delta = grid[i + 1] - grid[i];
        let (lo, hi) = k[i + 1];
        let extra = next_rows(delta, lo, hi);
        k[i] = project(
            stage_rows(&stages, i, delta).chain(extra),
            stages[i].x_max,
            &mut up,
            &mut down,
        )
        .ok_or(TimeScalingError::Unreachable { s: grid[i] })?;
    }
    if k[0].0 > 1e-12 {
        return Err(TimeScalingError::Unreachable { s: 0.0 });
    }
    // Forward: greedy.
    let mut x = vec![0.0; n];
    let mut u = vec![0.0; n - 1];
    for i in 0..n - 1 {
        let delta = grid[i + 1] - grid[i];
        let (lo, hi) = k[i + 1];
        let extra = next_rows(delta, lo, hi);
        let (mut xl, mut xh) = (0.0, f64::INFINITY);
        split(
            stage_rows(&stages, i, delta).chain(extra),
            &mut xl,
            &mut xh,
            &mut up,
            &mut down,
        );
        let xi = x[i];
        let u_hi = up
            .iter()
            .map(|a| a.p + a.q * xi)
            .fold(f64::INFINITY, f64::min);
        let u_lo = down
            .iter()
            .map(|a| a.p + a.q * xi)
            .fold(f64::NEG_INFINITY, f64::max);
        let mut ui = if u_hi.is_finite() {
            u_hi
        } else {
            (hi - xi) / (2.0 * delta)
        };
        if ui < u_lo {
            ui = u_lo.min((hi - xi) / (2.0 * delta));
        }
        let next = if i + 1 == n - 1 {
            0.0
        } else {
            (xi + 2.0 * delta * ui).clamp(lo, hi).max(0.0)
        };
        x[i + 1] = next;
        u[i] = (next - xi) / (2.0 * delta);
    }
    let mut t = vec![0.0; n];
    for i in 0..n - 1 {
        let den = x[i].sqrt() + x[i + 1].sqrt();
        if den <= 0.0 {
            return Err(TimeScalingError::Unreachable { s: grid[i] });
        }
        t[i + 1] = t[i] + 2.0 * (grid[i + 1] - grid[i]) / den;
    }
    Ok(Law { grid, x, u, t })
}

/// The largest stretch ratio over the given unscaled instants, and the
/// constraint with the largest ratio at each.
fn max_ratio(
    model: &PathModel,
    limits: &[ArmLimits; 2],
    tc: &TaskConstraints,
    states: impl Iterator<Item = (f64, f64, f64)>,
    buf: &mut Vec<Constraint>,
) -> f64 {
    let mut r = 0.0f64;
    for (s, sdot, sddot) in states {
        constraints_at(model, limits, tc, s, buf);
        for c in buf.iter() {
            r = r.max(c.ratio(sdot, sddot));
        }
    }
    r
}

fn sample_times(duration_s: f64, rate_hz: f64) -> Vec<f64> {
    let period = 1.0 / rate_hz;
    let n = (duration_s * rate_hz + 1e-9).floor() as usize;
    let mut times: Vec<f64> = (0..=n)
        .map(|k| k as f64 * period)
        .filter(|&t| t < duration_s - 1e-9)
        .collect();
    if times.is_empty() {
        times.push(0.0);
    }
    times.push(duration_s);
    times
}

/// The motion's samples: `stretch` maps unscaled to real time.
fn samples_of(
    model: &PathModel,
    law: &Law,
    stretch: f64,
    duration_s: f64,
    rate_hz: f64,
) -> Vec<TimedSample> {
    let times = sample_times(duration_s, rate_hz);
    let last = times.len() - 1;
    times
        .iter()
        .enumerate()
        .map(|(k, &time_s)| {
            let (s, sdot, sddot) = if k == last {
                (1.0, 0.0, law.u[law.u.len() - 1])
            } else if k == 0 {
                (0.0, 0.0, law.u[0])
            } else {
                law.state(time_s / stretch)
            };
            let (sdot, sddot) = (sdot / stretch, sddot / (stretch * stretch));
            let eval = |a: usize| {
                let mut q = Vec::new();
                let mut qd = Vec::new();
                let mut qdd = Vec::new();
                for sp in &model.arms[a] {
                    let (y, d1, d2) = sp.eval(s);
                    q.push(y);
                    qd.push(d1 * sdot);
                    qdd.push(d2 * sdot * sdot + d1 * sddot);
                }
                (q, qd, qdd)
            };
            let (q1, qd1, qdd1) = eval(0);
            let (q2, qd2, qdd2) = eval(1);
            TimedSample {
                time_s,
                s,
                sdot_per_s: sdot,
                q_rad: [q1, q2],
                qd_rad_s: [qd1, qd2],
                qdd_rad_s2: [qdd1, qdd2],
            }
        })
        .collect()
}

/// Which constraint is binding for the longest time on the law (for error messages).
fn limiting_of(
    model: &PathModel,
    limits: &[ArmLimits; 2],
    tc: &TaskConstraints,
    law: &Law,
) -> Limiting {
    let mut buf = Vec::new();
    let mut time_per: Vec<(Limiting, f64)> = Vec::new();
    for i in 0..law.grid.len() - 1 {
        constraints_at(model, limits, tc, law.grid[i], &mut buf);
        let (sdot, u) = (law.x[i].sqrt(), law.u[i]);
        let best = buf.iter().map(|c| (c.limiting, c.ratio(sdot, u))).fold(
            None::<(Limiting, f64)>,
            |acc, (l, r)| match acc {
                Some((_, br)) if br >= r => acc,
                _ => Some((l, r)),
            },
        );
        if let Some((l, _)) = best {
            let dt = law.t[i + 1] - law.t[i];
            match time_per.iter_mut().find(|(k, _)| *k == l) {
                Some(e) => e.1 += dt,
                None => time_per.push((l, dt)),
            }
        }
    }
    time_per
        .into_iter()
        .fold(None::<(Limiting, f64)>, |acc, (l, t)| match acc {
            Some((_, bt)) if bt >= t => acc,
            _ => Some((l, t)),
        })
        .map(|(l, _)| l)
        .unwrap_or(Limiting {
            quantity: Quantity::JointVelocity,
            arm: None,
            joint: None,
        })
}

/// The duration `DURATION` asks of a motion whose fastest is `fastest`, or
/// the requested duration it cannot meet.
fn duration_for(constraints: &TaskConstraints, fastest: f64) -> Result<f64, f64> {
    let dur = constraints.duration;
    if let Some(max) = dur.max_s {
        if fastest > max * (1.0 + 1e-12) {
            return Err(max);
        }
    }
    Ok(match (dur.exact_s, dur.min_s) {
        (Some(e), _) if fastest > e * (1.0 + 1e-12) => return Err(e),
        (Some(e), _) => e,
        (None, Some(m)) if m > fastest => m,
        _ => fastest,
    })
}

/// Refuses a motion of `duration_s` with more samples than `options.max_samples`.
fn within_sample_bound(duration_s: f64, options: &ScalingOptions) -> Result<(), TimeScalingError> {
    let samples = crate::sample_count(duration_s, options.rate_hz);
    match options.max_samples {
        Some(max) if samples > max as f64 => Err(TimeScalingError::TooManySamples {
            duration_s,
            rate_hz: options.rate_hz,
            samples,
            max,
        }),
        _ => Ok(()),
    }
}

/// Scales a two-arm path: the fastest synchronous time law under the joint
/// limits of both arms and the task's real-time constraints, stretched to
/// meet `DURATION`, sampled at `options.rate_hz`.
///
/// `path` holds the samples in formal time (first `s = 0`, last `s = 1`,
/// strictly increasing); `limits[0]`/`limits[1]` the joint limits of the
/// first and second arm, one entry per joint of the samples.
///
/// Never panics on bad input: every problem is a [`TimeScalingError`].
pub fn scale(
    path: &[PathSample],
    limits: &[ArmLimits; 2],
    constraints: &TaskConstraints,
    options: &ScalingOptions,
) -> Result<TimedTrajectory, TimeScalingError> {
    validate(path, limits, constraints, options)?;
    let model = build_model(path, constraints);
    let knots: Vec<f64> = path.iter().map(|p| p.s).collect();
    let law = reachability(
        &model,
        limits,
        constraints,
        grid_of(&knots, options.min_grid_segments),
    )?;
    let n = law.grid.len();
    let topp_duration = law.t[n - 1];

    // Certification: the continuous law between grid points.
    let mut buf = Vec::new();
    let checks = (0..n - 1).flat_map(|i| {
        let law = &law;
        CHECK_FRACTIONS.iter().map(move |f| {
            let dt = f * (law.t[i + 1] - law.t[i]);
            let v0 = law.x[i].sqrt();
            let s = (law.grid[i] + v0 * dt + 0.5 * law.u[i] * dt * dt)
                .clamp(law.grid[i], law.grid[i + 1]);
            (s, (v0 + law.u[i] * dt).max(0.0), law.u[i])
        })
    });
    let mut cert = max_ratio(&model, limits, constraints, checks, &mut buf).max(1.0);
    // Counted before the samples below are drawn; a DURATION the motion
    // cannot meet is the error to report first.
    if let Err(e) = within_sample_bound(topp_duration * cert, options) {
        let fastest = topp_duration * cert;
        return Err(match duration_for(constraints, fastest) {
            Err(requested_s) => TimeScalingError::DurationTooShort {
                requested_s,
                fastest_s: fastest,
                limiting: limiting_of(&model, limits, constraints, &law),
            },
            Ok(_) => e,
        });
    }
    // The samples themselves, at the final rate (a few refinements at most).
    let mut fastest = topp_duration * cert;
    for _ in 0..4 {
        let states = sample_times(fastest, options.rate_hz)
            .into_iter()
            .map(|t| law.state(t / cert))
            .map(|(s, sd, sdd)| (s, sd / cert, sdd / (cert * cert)));
        let r = max_ratio(&model, limits, constraints, states, &mut buf);
        if r <= 1.0 + 1e-9 {
            break;
        }
        cert *= r * (1.0 + 1e-12);
        fastest = topp_duration * cert;
    }

    let duration_s = duration_for(constraints, fastest).map_err(|requested_s| {
        TimeScalingError::DurationTooShort {
            requested_s,
            fastest_s: fastest,
            limiting: limiting_of(&model, limits, constraints, &law),
        }
    })?;
    let duration_stretch = if fastest > 0.0 {
        duration_s / fastest
    } else {
        1.0
    };
    let stretch = cert * duration_stretch;

    // Minimum speed between the ramps.
    if let (Some(vmin), Some(frame)) = (constraints.min_speed_m_s, &model.frame) {
        let speed: Vec<f64> = (0..n)
            .map(|i| {
                let d = Vector3::new(
                    frame.position[0].eval(law.grid[i]).1,
                    frame.position[1].eval(law.grid[i]).1,
                    frame.position[2].eval(law.grid[i]).1,
                );
                d.norm() * law.x[i].sqrt() / stretch
            })
            .collect();
        let reach = vmin * (1.0 - 1e-9);
        let first = speed.iter().position(|&v| v >= reach);
        let last = speed.iter().rposition(|&v| v >= reach);
        match (first, last) {
            (Some(a), Some(b)) => {
                if let Some(i) = (a..=b).find(|&i| speed[i] < vmin * (1.0 - 1e-6)) {
                    return Err(TimeScalingError::MinSpeedViolated {
                        s: law.grid[i],
                        speed_m_s: speed[i],
                        min_m_s: vmin,
                    });
                }
            }
            _ => {
                let (i, v) = speed
                    .iter()
                    .copied()
                    .enumerate()
                    .fold((0, 0.0), |acc, (i, v)| if v > acc.1 { (i, v) } else { acc });
                return Err(TimeScalingError::MinSpeedViolated {
                    s: law.grid[i],
                    speed_m_s: v,
                    min_m_s: vmin,
                });
            }
        }
    }

    within_sample_bound(duration_s, options)?;
    let samples = samples_of(&model, &law, stretch, duration_s, options.rate_hz);
    let time_law = TimeLaw {
        s: law.grid.clone(),
        time_s: law.t.iter().map(|t| t * stretch).collect(),
        sdot_per_s: law.x.iter().map(|x| x.sqrt() / stretch).collect(),
    };
    Ok(TimedTrajectory {
        fastest_duration_s: fastest,
        duration_s,
        duration_stretch,
        certification_stretch: cert,
        rate_hz: options.rate_hz,
        law: time_law,
        samples,
    })
}

#[cfg(test)]
mod tests;
