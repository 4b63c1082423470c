//! SVG plot per robot: joint positions, velocities and accelerations over
//! time, with the joint limits drawn as dashed lines. No external tools.

use askama::Template;

use crate::{CodegenError, ControllerProgram, render_error};

const WIDTH: f64 = 800.0;
const PANEL_HEIGHT: f64 = 260.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 150.0;
const TOP: f64 = 40.0;
const GAP: f64 = 60.0;
const COLOURS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2",
];

struct Series {
    joint: String,
    colour: &'static str,
    points: String,
}

struct Limit {
    joint: String,
    colour: &'static str,
    y: String,
    value: String,
}

struct Tick {
    y: String,
    label: String,
}

struct Panel {
    kind: &'static str,
    title: &'static str,
    top: String,
    bottom: String,
    height: String,
    series: Vec<Series>,
    limits: Vec<Limit>,
    ticks: Vec<Tick>,
}

struct LegendEntry {
    joint: String,
    colour: &'static str,
    y: String,
}

#[derive(Template)]
#[template(path = "svg/plot.svg")]
struct SvgView {
    robot: String,
    task: String,
    width: String,
    height: String,
    left: String,
    right: String,
    plot_width: String,
    legend_x: String,
    time_label: String,
    panels: Vec<Panel>,
    legend: Vec<LegendEntry>,
}

fn f2(x: f64) -> String {
    crate::fmt_decimals(x, 2)
}

/// One panel: the series `values[sample][joint]` and the limits per joint.
fn panel(
    (kind, title): (&'static str, &'static str),
    top: f64,
    times: &[f64],
    duration: f64,
    names: &[String],
    values: &[Vec<f64>],
    limits: &[(f64, f64)],
) -> Panel {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in values.iter().flatten() {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    for &(a, b) in limits {
        for x in [a, b] {
            if x.is_finite() {
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
    }
    if !lo.is_finite() || !hi.is_finite() {
        (lo, hi) = (-1.0, 1.0);
    }
    if hi - lo < 1e-9 {
        (lo, hi) = (lo - 1.0, hi + 1.0);
    }
    let pad = 0.05 * (hi - lo);
    let (lo, hi) = (lo - pad, hi + pad);
    let plot_w = WIDTH - LEFT - RIGHT;
    let x_of = |t: f64| {
        LEFT + if duration > 0.0 {
            t / duration * plot_w
        } else {
            0.0
        }
    };
    let y_of = |v: f64| top + (hi - v) / (hi - lo) * PANEL_HEIGHT;
    let series = names
        .iter()
        .enumerate()
        .map(|(j, name)| Series {
            joint: name.clone(),
            colour: COLOURS[j % COLOURS.len()],
            points: times
                .iter()
                .zip(values)
                .map(|(t, v)| format!("{},{}", f2(x_of(*t)), f2(y_of(v[j]))))
                .collect::<Vec<_>>()
                .join(" "),
        })
        .collect();
    let mut limit_lines = Vec::new();
    for (j, (name, &(a, b))) in names.iter().zip(limits).enumerate() {
        for x in [a, b] {
            if x.is_finite() {
                limit_lines.push(Limit {
                    joint: name.clone(),
                    colour: COLOURS[j % COLOURS.len()],
                    y: f2(y_of(x)),
                    value: crate::fmt_decimals(x, 3),
                });
            }
        }
    }
    let ticks = (0..=4)
        .map(|k| {
            let v = lo + (hi - lo) * k as f64 / 4.0;
            Tick {
                y: f2(y_of(v)),
                label: crate::fmt_decimals(v, 2),
            }
        })
        .collect();
    Panel {
        kind,
        title,
        top: f2(top),
        bottom: f2(top + PANEL_HEIGHT),
        height: f2(PANEL_HEIGHT),
        series,
        limits: limit_lines,
        ticks,
    }
}

/// The joint accelerations at the samples (rad/s²): central differences of
/// the velocities (one-sided at the ends), since the samples carry none.
fn accelerations(times: &[f64], velocities: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = velocities.len();
    (0..n)
        .map(|k| {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
            let dt = times[b] - times[a];
            velocities[k]
                .iter()
                .enumerate()
                .map(|(j, _)| {
                    if dt > 0.0 {
                        (velocities[b][j] - velocities[a][j]) / dt
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect()
}

/// `±limit`, or no limit when the robot has none (zero or not finite).
fn symmetric(limit: f64) -> (f64, f64) {
    if limit.is_finite() && limit > 0.0 {
        (-limit, limit)
    } else {
        (f64::NAN, f64::NAN)
    }
}

/// The plot of robot `robot` (index into [`ControllerProgram::robots`]): three
/// panels, joint positions (rad) with their lower and upper limits, joint
/// velocities (rad/s) with ± the velocity limit and joint accelerations
/// (rad/s², differences of the velocities) with ± the acceleration limit;
/// one `<polyline>` per joint and panel (`class="position"`/`"velocity"`/
/// `"acceleration"`, `data-joint`), one dashed `<line class="limit">` per
/// finite limit.
pub fn emit_svg(program: &ControllerProgram, robot: usize) -> Result<String, CodegenError> {
    program.validate()?;
    let r = program.robots.get(robot).ok_or(CodegenError::NoSuchRobot {
        index: robot,
        count: program.robots.len(),
    })?;
    let samples = &program.trajectory.samples;
    let times: Vec<f64> = samples.iter().map(|s| s.time_s).collect();
    let duration = times.last().copied().unwrap_or(0.0);
    let names: Vec<String> = r.joints.iter().map(|j| j.name.clone()).collect();
    let positions: Vec<Vec<f64>> = samples
        .iter()
        .map(|s| s.positions_rad[robot].clone())
        .collect();
    let velocities: Vec<Vec<f64>> = samples
        .iter()
        .map(|s| s.velocities_rad_s[robot].clone())
        .collect();
    let pos_limits: Vec<(f64, f64)> = r
        .joints
        .iter()
        .map(|j| (j.lower_rad, j.upper_rad))
        .collect();
    let vel_limits: Vec<(f64, f64)> = r
        .joints
        .iter()
        .map(|j| symmetric(j.velocity_rad_s))
        .collect();
    let accelerations = accelerations(&times, &velocities);
    let acc_limits: Vec<(f64, f64)> = r
        .joints
        .iter()
        .map(|j| symmetric(j.acceleration_rad_s2))
        .collect();
    let panels = vec![
        panel(
            ("position", "joint positions (rad)"),
            TOP,
            &times,
            duration,
            &names,
            &positions,
            &pos_limits,
        ),
        panel(
            ("velocity", "joint velocities (rad/s)"),
            TOP + PANEL_HEIGHT + GAP,
            &times,
            duration,
            &names,
            &velocities,
            &vel_limits,
        ),
        panel(
            ("acceleration", "joint accelerations (rad/s²)"),
            TOP + 2.0 * (PANEL_HEIGHT + GAP),
            &times,
            duration,
            &names,
            &accelerations,
            &acc_limits,
        ),
    ];
    let legend = names
        .iter()
        .enumerate()
        .map(|(j, n)| LegendEntry {
            joint: n.clone(),
            colour: COLOURS[j % COLOURS.len()],
            y: f2(TOP + 10.0 + 18.0 * j as f64),
        })
        .collect();
    let view = SvgView {
        robot: r.name.clone(),
        task: program.task.clone(),
        width: f2(WIDTH),
        height: f2(TOP + 3.0 * PANEL_HEIGHT + 2.0 * GAP + 40.0),
        left: f2(LEFT),
        right: f2(WIDTH - RIGHT),
        plot_width: f2(WIDTH - RIGHT - LEFT),
        legend_x: f2(WIDTH - RIGHT + 15.0),
        time_label: format!("time (s), 0 to {}", crate::fmt_decimals(duration, 3)),
        panels,
        legend,
    };
    view.render().map_err(render_error("SVG"))
}
