//! Building a task: check → plan → time-scale → controller program → emit.
//!
//! [`build_source`] runs the whole pipeline on one task text:
//!
//! 1. real variables get their values from `--set` (the number replaces
//!    every use in the text, so it takes the unit the language gives the
//!    place: mm for lengths, degrees for angles); a variable without a value
//!    is an error (`CP7001`) that names it;
//! 2. the task is checked and prepared ([`crate::bridge::prepare`]) and
//!    planned by `coplan-plan` with a fixed seed and a budget of world
//!    queries (runs are reproducible; the wall-clock budget only guards);
//! 3. every configuration of the path is solved in the path's composite
//!    kinematic state ([`coplan_world::TwoArmScene::check_with_grasps`] with
//!    the grasps at the configuration's formal time), which gives the joint
//!    vectors of both arms; the path parameter is the cumulative joint-space
//!    distance;
//! 4. `coplan-time` scales it: one monotone law for both arms under both
//!    robots' joint velocity and acceleration limits and the task's
//!    `SPEED`/`ACCELERATION` (of the object in the world) and `DURATION`;
//! 5. the [`coplan_codegen::ControllerProgram`] gets the samples, compliance settings from the
//!    force/torque set-points and `TRACK` DOF (in the relation's source
//!    frame), monitors from the single termination conditions, the overall
//!    conditions, the result record (the object relation first), planning
//!    statistics, the cell's obstacles and the object with its grasps;
//! 6. the requested formats are emitted in memory. [`write_all`] writes a
//!    set of files all-or-nothing.
//!
//! Nothing here reads a clock into the output: the same inputs and seed give
//! the same bytes.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use coplan_codegen as cg;
use coplan_diagnostics::{Code, CodeInfo, Diagnostic, Severity, Span};
use coplan_plan::{PlanStatus, Termination};
use coplan_sema::ir::{CompareOp, FrameRole, Overall, RealTimeKind, SetPointKind, TaskIr};
use coplan_time::{
    ArmLimits, DurationConstraint, FramePose, JointRateLimit, PathSample, ScalingOptions,
    ScalingProblem, TaskConstraints, TimeScalingError,
};
use coplan_world::{CellSearchPath, Geometry, Pose, Validity};

use crate::bridge::{self, PlanningTask};

/// A real variable has no value.
pub const UNSET_VARIABLE: CodeInfo = CodeInfo {
    code: Code {
        code: "CP7001",
        name: "real-variable-without-value",
    },
    severity: Severity::Error,
    summary: "A real variable of the task has no value, so no program can be generated.",
    why: "A controller program is a list of numbers: every free parameter of the task must be fixed before planning. `coplanc build --set NAME=VALUE` gives a value; the number takes the unit the language gives its place (mm for lengths, degrees for angles, N for forces).",
    example: "Startposition : START : (67, -356, h, 86, -157, 1)   # h has no value",
    fix: "Pass `--set h=1062` (one `--set` per variable), or write the number into the task.",
};

/// `--set` names something that is not a real variable of the task.
pub const UNKNOWN_VARIABLE: CodeInfo = CodeInfo {
    code: Code {
        code: "CP7002",
        name: "unknown-set-variable",
    },
    severity: Severity::Error,
    summary: "`--set` gives a value to a name that is not a real variable of the task.",
    why: "A value for a name the task does not use is most likely a typing error; building anyway would silently ignore it.",
    example: "coplanc build tasks/stange.coplan --set hight=1062",
    fix: "Spell the variable as the task does, or drop the `--set`.",
};

/// An output file cannot be written.
pub const OUTPUT_NOT_WRITABLE: CodeInfo = CodeInfo {
    code: Code {
        code: "CP7003",
        name: "output-not-writable",
    },
    severity: Severity::Error,
    summary: "An output file of `coplanc build` cannot be written; no output file was changed.",
    why: "All outputs of a build are written to temporary files first and renamed only when every one of them was written, so a failure leaves no partial or mixed set of programs behind.",
    example: "coplanc build tasks/stange.coplan -o /proc/no-such-dir",
    fix: "Choose an output directory (`-o DIR`) that can be created and written.",
};

/// The program could not be emitted.
pub const PROGRAM_NOT_EMITTED: CodeInfo = CodeInfo {
    code: Code {
        code: "CP7004",
        name: "program-not-emitted",
    },
    severity: Severity::Error,
    summary: "The controller program could not be emitted (a name is not an identifier, a number is not finite).",
    why: "The emitters check the program before printing it so that every output parses back; names of the task, its robots, joints, relations and conditions must be identifiers of the output grammar.",
    example: "TASK: Transport   # with a robot joint named `joint-1` in its URDF",
    fix: "Rename what the message names (in the task, the cell or the URDF).",
};

/// The time scaling failed.
pub const SCALING_FAILED: CodeInfo = CodeInfo {
    code: Code {
        code: "CP6001",
        name: "time-scaling-failed",
    },
    severity: Severity::Error,
    summary: "The planned path cannot be timed under the joint limits and the task's real-time constraints.",
    why: "Time scaling (seed 4.3, `skal`) gives both arms one time law, as fast as the joint velocity and acceleration limits and `SPEED`, `ACCELERATION` and `DURATION` allow. It fails when the constraints contradict each other (a `DURATION` shorter than the fastest motion, a minimum `SPEED` the path cannot keep).",
    example: "Transport : START : (94, -112, 1027, 0, 0, 0) AND GOAL : (94, 900, 1027, 0, 0, 0) AND DURATION <= 0.1 s",
    fix: "Relax the constraint the message names; the note gives the fastest duration and what limits it.",
};

/// A joint limit the time scaling needs is missing.
pub const MISSING_LIMIT: CodeInfo = CodeInfo {
    code: Code {
        code: "CP6002",
        name: "missing-acceleration-limit",
    },
    severity: Severity::Error,
    summary: "A joint of a robot has no acceleration limit, which the time scaling needs.",
    why: "URDF before 1.2 has no place for acceleration limits; a cell gives them with `limits = { acceleration_deg_s2 = [...] }` on the robot.",
    example: "[[robot]]\nname = \"Puma_1\"\nurdf = \"puma560\"   # no limits.acceleration_deg_s2",
    fix: "Add `limits = { acceleration_deg_s2 = [...] }` to the robot in the cell (docs/cells.md).",
};

/// A real-time constraint the time scaling cannot take.
pub const UNSUPPORTED_REAL_TIME: CodeInfo = CodeInfo {
    code: Code {
        code: "CP6003",
        name: "unsupported-real-time-constraint",
    },
    severity: Severity::Error,
    summary: "A real-time constraint is on a relation or in a form the time scaling does not take.",
    why: "`SPEED` and `ACCELERATION` bound the motion of the planned object in the world (the object–world relation); minimum speeds per DOF and `<>` have no time-optimal meaning. `DURATION` may stand on any relation: it bounds the whole motion.",
    example: "Greifpunkt_1 : FIXED : (320, -5, 58, 174, 1, 22) AND SPEED <= 100 mm/s",
    fix: "Put `SPEED`/`ACCELERATION` on the object–world relation, with `<=`, `<` (or `>=`, `=` without a DOF).",
};

/// The codes of `coplanc build`.
pub const CODES: &[CodeInfo] = &[
    SCALING_FAILED,
    MISSING_LIMIT,
    UNSUPPORTED_REAL_TIME,
    UNSET_VARIABLE,
    UNKNOWN_VARIABLE,
    OUTPUT_NOT_WRITABLE,
    PROGRAM_NOT_EMITTED,
];

/// How to build.
#[derive(Clone, Debug, PartialEq)]
pub struct BuildOptions {
    /// The planner's seed.
    pub seed: u64,
    /// Controller rate (Hz).
    pub rate_hz: f64,
    /// Wall-clock guard of the planner (a run that hits it fails).
    pub time_budget: Duration,
    /// Budget of world queries of the planner (deterministic).
    pub max_checks: u64,
    /// Values of real variables, in the language's units.
    pub set: Vec<(String, f64)>,
    /// The formats to emit.
    pub formats: Vec<cg::Format>,
    /// CSV columns in degrees.
    pub degrees: bool,
    /// An SVG plot per robot.
    pub plot: bool,
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions {
            seed: 0,
            rate_hz: coplan_time::DEFAULT_RATE_HZ,
            time_budget: Duration::from_secs(60),
            max_checks: 200_000_000,
            set: Vec::new(),
            formats: cg::Format::ALL.to_vec(),
            degrees: false,
            plot: false,
        }
    }
}

/// One emitted file (name only; the caller picks the directory).
#[derive(Clone, Debug, PartialEq)]
pub struct OutputFile {
    /// File name, e.g. `transport.rail`, `transport.Puma_1.svg`.
    pub name: String,
    /// Its contents.
    pub contents: String,
}

/// A successful build.
#[derive(Clone, Debug)]
pub struct Built {
    /// The program.
    pub program: cg::ControllerProgram,
    /// The emitted files, in format order, then the plots.
    pub files: Vec<OutputFile>,
    /// The scaling problem (for `--export-scaling`).
    pub scaling: ScalingProblem,
    /// The scaled motion's fastest duration (s), before `DURATION` stretching.
    pub fastest_duration_s: f64,
    /// The duration (s).
    pub duration_s: f64,
    /// Certification stretch of the time law.
    pub certification_stretch: f64,
    /// `Puma_1 left/above/flip × Puma_2 …`.
    pub kinematic_state: String,
    /// Wall-clock planning time (s); not part of any program file.
    pub planning_time_s: f64,
    /// Wall-clock time of the time scaling (ms); not part of any program file.
    pub scaling_ms: f64,
    /// Path configurations of the planner.
    pub path_configs: usize,
}

/// A failed build: the diagnostics, against `text` (the task with the
/// `--set` values filled in).
#[derive(Clone, Debug)]
pub struct BuildFailure {
    /// The text the spans refer to.
    pub text: String,
    /// The diagnostics (errors first).
    pub diagnostics: Vec<Diagnostic>,
}

fn first_span(analysis: &crate::Analysis) -> Span {
    analysis
        .parse
        .ast
        .name
        .as_ref()
        .map_or(Span::empty(0), |n| n.span)
}

/// The task text with the `--set` values in place of the real variables'
/// uses, or the diagnostics for variables without a value and unknown names.
pub fn apply_set(
    text: &str,
    analysis: &crate::Analysis,
    set: &[(String, f64)],
) -> Result<Option<String>, Vec<Diagnostic>> {
    let Some(ir) = &analysis.ir else {
        return Ok(None);
    };
    let mut errors = Vec::new();
    for (name, _) in set {
        if !ir.real_variables.iter().any(|v| &v.name == name) {
            let known: Vec<String> = ir
                .real_variables
                .iter()
                .map(|v| format!("`{}`", v.name))
                .collect();
            let mut d = Diagnostic::error(
                UNKNOWN_VARIABLE.code,
                first_span(analysis),
                format!("`--set {name}=…` names no real variable of the task"),
            );
            d = if known.is_empty() {
                d.with_note("the task has no real variables")
            } else {
                d.with_note(format!("its real variables: {}", known.join(", ")))
            };
            errors.push(d);
        }
    }
    let mut edits: Vec<(Span, String)> = Vec::new();
    for v in &ir.real_variables {
        match set.iter().rev().find(|(n, _)| *n == v.name) {
            Some((_, value)) => {
                let number = if *value < 0.0 {
                    format!("(-{})", -value)
                } else {
                    format!("{value}")
                };
                for u in &v.uses {
                    edits.push((*u, number.clone()));
                }
            }
            None => {
                let span = v
                    .uses
                    .first()
                    .copied()
                    .unwrap_or_else(|| first_span(analysis));
                let mut d = Diagnostic::error(
                    UNSET_VARIABLE.code,
                    span,
                    format!("real variable `{}` has no value", v.name),
                )
                .with_help(format!("pass `--set {}=VALUE`", v.name));
                for u in v.uses.iter().skip(1) {
                    d = d.with_label(*u, "also used here");
                }
                errors.push(d);
            }
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    if edits.is_empty() {
        return Ok(None);
    }
    edits.sort_by_key(|(s, _)| std::cmp::Reverse(s.start));
    let mut out = text.to_string();
    for (s, n) in edits {
        if s.start <= s.end && s.end <= out.len() {
            out.replace_range(s.start..s.end, &n);
        }
    }
    Ok(Some(out))
}

fn errors_of(analysis: &crate::Analysis) -> Vec<Diagnostic> {
    analysis
        .diagnostics
        .iter()
        .filter(|d| d.severity == Severity::Error)
        .cloned()
        .collect()
}

/// The stem output files are named after (`tasks/transport.coplan` → `transport`).
pub fn output_stem(task_path: Option<&Path>, ir: Option<&TaskIr>) -> String {
    task_path
        .and_then(|p| p.file_stem())
        .map(|s| s.to_string_lossy().into_owned())
        .or_else(|| ir.and_then(|i| i.name.clone()))
        .unwrap_or_else(|| "task".into())
}

/// Builds one task text (see the module documentation).
pub fn build_source(
    text: &str,
    task_path: Option<&Path>,
    search: &CellSearchPath,
    options: &BuildOptions,
    cancel: &AtomicBool,
) -> Result<Built, BuildFailure> {
    let fail = |text: &str, diagnostics: Vec<Diagnostic>| BuildFailure {
        text: text.to_string(),
        diagnostics,
    };
    let analysis = crate::check_source_at(text, task_path, search);
    let errors = errors_of(&analysis);
    if !errors.is_empty() {
        return Err(fail(text, errors));
    }
    let (text, analysis) = match apply_set(text, &analysis, &options.set) {
        Err(d) => return Err(fail(text, d)),
        Ok(None) => (text.to_string(), analysis),
        Ok(Some(t)) => {
            let a = crate::check_source_at(&t, task_path, search);
            (t, a)
        }
    };
    let errors = errors_of(&analysis);
    if !errors.is_empty() {
        return Err(fail(&text, errors));
    }
    let task = bridge::prepare(&analysis, task_path, search).map_err(|d| fail(&text, d))?;
    let Some(ir) = analysis.ir.as_ref() else {
        return Err(fail(&text, analysis.diagnostics.clone()));
    };
    let anchor = crate::plan::anchor(ir).unwrap_or_else(|| first_span(&analysis));
    let stem = output_stem(task_path, Some(ir));
    build_task(&task, ir, &text, &stem, options, cancel, anchor).map_err(|d| fail(&text, d))
}

/// Plans, scales and emits a prepared task.
pub fn build_task(
    task: &PlanningTask,
    ir: &TaskIr,
    text: &str,
    stem: &str,
    options: &BuildOptions,
    cancel: &AtomicBool,
    anchor: Span,
) -> Result<Built, Vec<Diagnostic>> {
    let mut planner = task.default_options();
    planner.termination = Termination {
        max_time: Some(options.time_budget),
        max_checks: Some(options.max_checks),
        ..Termination::time(options.time_budget)
    };
    let result = task.plan(&planner, options.seed, cancel).map_err(|e| {
        vec![Diagnostic::error(
            bridge::codes::SETUP_ERROR.code,
            anchor,
            format!("the planner refuses the problem: {e}"),
        )]
    })?;
    let path = match (&result.status, &result.path) {
        (PlanStatus::Solved, Some(p)) => p.clone(),
        (status, _) => {
            let mut d =
                task.failure_diagnostics(status, Some(options.time_budget.as_secs_f64() * 1000.0));
            if d.is_empty() {
                d.push(Diagnostic::error(
                    bridge::codes::SETUP_ERROR.code,
                    anchor,
                    "planning did not finish (cancelled)",
                ));
            }
            return Err(d);
        }
    };
    let states = task.kinematic_states(path.state).ok_or_else(|| {
        vec![Diagnostic::error(
            bridge::codes::SETUP_ERROR.code,
            anchor,
            "the planner returned an unknown kinematic state",
        )]
    })?;
    let cells: Vec<&coplan_world::CellRobot> = task
        .robots
        .iter()
        .filter_map(|n| task.cell.robot(n))
        .collect();
    if cells.len() != 2 {
        return Err(vec![Diagnostic::error(
            bridge::codes::SETUP_ERROR.code,
            anchor,
            "the task's robots are not in the cell",
        )]);
    }
    let dof = [cells[0].robot.dof(), cells[1].robot.dof()];

    // 3. Joint vectors along the (smoothed) path.
    let mut scratch = task.scene.scratch();
    let configs = densify(
        &smooth_path(task, states, &path.configs, SMOOTHING_ITERATIONS),
        DENSIFY,
    );
    let mut joints: Vec<[Vec<f64>; 2]> = Vec::new();
    let mut poses: Vec<Pose> = Vec::new();
    let mut formal: Vec<f64> = Vec::new();
    for (k, c) in configs.iter().enumerate() {
        let world_from_object = c.isometry();
        let grasps = [task.grasps[0].at(c.t), task.grasps[1].at(c.t)];
        let q = match task.scene.check_with_grasps(
            &mut scratch,
            states,
            &world_from_object,
            &grasps,
        ) {
            Validity::Valid { q } => q,
            Validity::Invalid(reason) => {
                return Err(vec![Diagnostic::error(
                    SCALING_FAILED.code,
                    anchor,
                    format!(
                        "configuration {k} of the planned path is not valid in its kinematic state: {reason}"
                    ),
                )]);
            }
        };
        let mut q = [q[0][..dof[0]].to_vec(), q[1][..dof[1]].to_vec()];
        if let Some(last) = joints.last() {
            // The inverse kinematics answers angles modulo 2π: every revolute
            // joint continues where it was (no 2π jumps); the whole motion is
            // moved by whole turns into the limits below.
            for arm in 0..2 {
                for (j, v) in q[arm].iter_mut().enumerate() {
                    let revolute = cells[arm]
                        .robot
                        .joints()
                        .get(j)
                        .is_some_and(|jt| jt.kind != coplan_world::JointKind::Prismatic);
                    if revolute {
                        *v = bridge::walk::continuous_angle(last[arm][j], *v);
                    }
                }
            }
            let d = distance(last, &q);
            if d < 1e-12 {
                continue;
            }
        }
        joints.push(q);
        poses.push(world_from_object);
        formal.push(c.t);
    }
    refine_onto_chain(task, &cells, states, &mut joints, &mut poses, &mut formal);
    // A joint wider than a full turn may start at either of two angles: the
    // turn that keeps its whole motion inside the limits (the planner's turn
    // window guarantees one, the walk checked it).
    for arm in 0..2 {
        for (j, l) in cells[arm].limits.iter().enumerate().take(dof[arm]) {
            let (min, max) = joints
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
                    (a.min(s[arm][j]), b.max(s[arm][j]))
                });
            let Some(turn) = bridge::walk::turn_into_limits(min, max, l.lower_rad, l.upper_rad)
            else {
                return Err(vec![Diagnostic::error(
                    SCALING_FAILED.code,
                    anchor,
                    format!(
                        "joint {} of `{}` turns through {:.1}° along the planned path, more than its limits allow",
                        j + 1,
                        cells[arm].name,
                        (max - min).to_degrees()
                    ),
                )]);
            };
            let shift = turn as f64 * std::f64::consts::TAU;
            if shift != 0.0 {
                joints.iter_mut().for_each(|s| s[arm][j] += shift);
            }
        }
    }

    refine_spline_onto_chain(task, &cells, states, &mut joints, &mut poses, &mut formal);

    // Limits.
    let mut limits: [ArmLimits; 2] = Default::default();
    for arm in 0..2 {
        for (j, l) in cells[arm].limits.iter().take(dof[arm]).enumerate() {
            let Some(a) = l.acceleration_rad_s2 else {
                return Err(vec![
                    Diagnostic::error(
                        MISSING_LIMIT.code,
                        anchor,
                        format!(
                            "joint {} of `{}` has no acceleration limit",
                            j + 1,
                            cells[arm].name
                        ),
                    )
                    .with_help(format!(
                        "add `limits = {{ acceleration_deg_s2 = [...] }}` to `{}` in the cell `{}`",
                        cells[arm].name, task.cell.name
                    )),
                ]);
            };
            limits[arm].joints.push(JointRateLimit {
                velocity_rad_s: l.velocity_rad_s,
                acceleration_rad_s2: a,
            });
        }
    }
    let (constraints, duration_span) = real_time_constraints(ir, anchor)?;

    // 4. Time scaling.
    let (cumulative, total) = arc_lengths(&joints);
    let needs_frame = constraints.needs_frame();
    let samples: Vec<PathSample> = joints
        .iter()
        .enumerate()
        .map(|(k, q)| PathSample {
            s: if k + 1 == joints.len() {
                1.0
            } else if total > 0.0 {
                cumulative[k] / total
            } else {
                0.0
            },
            q1_rad: q[0].clone(),
            q2_rad: q[1].clone(),
            frame: needs_frame.then(|| frame_pose(&poses[k])),
        })
        .collect();
    let mut scaling = ScalingProblem {
        name: ir.name.clone().unwrap_or_else(|| stem.to_string()),
        path: samples,
        limits,
        constraints,
        options: ScalingOptions {
            rate_hz: options.rate_hz,
            // Every sample interval split into at least GRID_PER_INTERVAL
            // segments: the collocation then needs (almost) no certification stretch.
            min_grid_segments: coplan_time::DEFAULT_MIN_GRID_SEGMENTS
                .max(GRID_PER_INTERVAL * joints.len().saturating_sub(1)),
        },
    };
    let mut scaling_ms = 0.0;
    let mut sample_formal: Vec<f64> = Vec::new();
    let (timed, fastest, certification) = if joints.len() < 2 {
        // No motion: one sample at rest.
        let q = joints.first().cloned().unwrap_or_default();
        let zero = [vec![0.0; dof[0]], vec![0.0; dof[1]]];
        (
            vec![cg::Sample {
                time_s: 0.0,
                positions_rad: q.to_vec(),
                velocities_rad_s: zero.to_vec(),
            }],
            0.0,
            1.0,
        )
    } else {
        let started = std::time::Instant::now();
        // A certification stretch above CERTIFICATION_TARGET is the
        // collocation's error between grid points (PLATTE: 1.024 at the rim's
        // corners with four segments per interval): the grid is doubled, up
        // to GRID_PER_INTERVAL_MAX segments per interval.
        let segments = |grid: usize| {
            coplan_time::DEFAULT_MIN_GRID_SEGMENTS.max(grid * joints.len().saturating_sub(1))
        };
        let mut grid = GRID_PER_INTERVAL;
        let mut solved = scaling.solve();
        while let Ok(t) = &solved {
            if t.certification_stretch <= CERTIFICATION_TARGET || grid >= GRID_PER_INTERVAL_MAX {
                break;
            }
            scaling.options.min_grid_segments = segments(grid * 2);
            let finer = scaling.solve();
            if finer
                .as_ref()
                .is_ok_and(|f| f.fastest_duration_s < t.fastest_duration_s)
            {
                solved = finer;
                grid *= 2;
            } else {
                // The problem as solved (for --export-scaling).
                scaling.options.min_grid_segments = segments(grid);
                break;
            }
        }
        scaling_ms = started.elapsed().as_secs_f64() * 1000.0;
        let t = solved.map_err(|e| {
            let span = match e {
                TimeScalingError::DurationTooShort { .. }
                | TimeScalingError::DurationBoundsContradict { .. } => {
                    duration_span.unwrap_or(anchor)
                }
                _ => anchor,
            };
            vec![Diagnostic::error(
                SCALING_FAILED.code,
                span,
                format!("the path cannot be timed: {e}"),
            )]
        })?;
        let samples = t
            .samples
            .iter()
            .map(|s| {
                // The formal time of each sample, for the grasp entries.
                sample_formal.push(config_at(s.s * total, &cumulative, &poses, &formal).1);
                cg::Sample {
                    time_s: s.time_s,
                    positions_rad: s.q_rad.to_vec(),
                    velocities_rad_s: s.qd_rad_s.to_vec(),
                }
            })
            .collect();
        (samples, t.fastest_duration_s, t.certification_stretch)
    };
    let duration = timed.last().map_or(0.0, |s| s.time_s);

    // 5. The program.
    let final_q: [JointVectorLike; 2] = {
        let last = timed
            .last()
            .map(|s| s.positions_rad.clone())
            .unwrap_or_default();
        [pad(last.first()), pad(last.get(1))]
    };
    let world_from_tcp_end = [0, 1].map(|i| {
        cells[i].world_from_base * cells[i].robot.forward(&final_q[i]) * cells[i].flange_from_tcp
    });
    let robots: Vec<cg::RobotSetup> = (0..2)
        .map(|i| {
            let r = cells[i];
            cg::RobotSetup {
                name: r.name.clone(),
                urdf_path: r.urdf_file.clone(),
                world_from_base: cg_pose(&r.world_from_base),
                flange_from_tool: cg_pose(&r.flange_from_tcp),
                kinematic_state: states[i].to_string(),
                joints: r
                    .robot
                    .joints()
                    .iter()
                    .take(dof[i])
                    .zip(&r.limits)
                    .zip(&scaling.limits[i].joints)
                    .map(|((j, l), rate)| cg::JointSetup {
                        name: j.name.clone(),
                        lower_rad: l.lower_rad,
                        upper_rad: l.upper_rad,
                        velocity_rad_s: rate.velocity_rad_s,
                        acceleration_rad_s2: rate.acceleration_rad_s2,
                    })
                    .collect(),
            }
        })
        .collect();
    // START as the task gives it (verify checks the first sample against it).
    let start_pose = match &ir.plannability {
        coplan_sema::ir::Plannability::Plannable(spec) => spec.world_from_object_start,
        _ => poses
            .first()
            .copied()
            .unwrap_or_else(|| task.problem.start.isometry()),
    };
    let end_pose = poses.last().copied().unwrap_or(start_pose);
    let program = cg::ControllerProgram {
        task: ir.name.clone().unwrap_or_else(|| stem.to_string()),
        task_sha256: crate::verify::task_sha256(text),
        robots,
        trajectory: cg::Trajectory {
            rate_hz: options.rate_hz,
            samples: timed,
        },
        compliance: compliance(ir),
        monitors: monitors(ir, text),
        conditions: conditions(ir),
        result: result_record(ir, task, &end_pose, &world_from_tcp_end),
        statistics: statistics(
            options.seed,
            &result.stats,
            duration,
            fastest,
            certification,
            path.configs.len(),
        ),
        obstacles: task
            .cell
            .obstacles
            .iter()
            .map(|o| cg::Obstacle {
                name: o.name.clone(),
                world_from_obstacle: cg_pose(&o.world_from_obstacle),
                shapes: o.solids.iter().map(shape).collect(),
            })
            .collect(),
        objects: vec![object_geometry(
            task,
            &start_pose,
            if sample_formal.is_empty() {
                &formal
            } else {
                &sample_formal
            },
        )],
    };
    let files = emit(&program, stem, options).map_err(|e| {
        vec![Diagnostic::error(
            PROGRAM_NOT_EMITTED.code,
            anchor,
            format!("the program cannot be emitted: {e}"),
        )]
    })?;
    Ok(Built {
        program,
        files,
        scaling,
        fastest_duration_s: fastest,
        duration_s: duration,
        certification_stretch: certification,
        kinematic_state: task.state_name(path.state),
        planning_time_s: result.stats.planning_time_s,
        scaling_ms,
        path_configs: path.configs.len(),
    })
}

/// Grid segments of the time scaling per interval between path samples.
pub const GRID_PER_INTERVAL: usize = 4;
/// The grid is refined (doubled) while the certification stretch exceeds
/// this, up to [`GRID_PER_INTERVAL_MAX`] segments per interval.
pub const CERTIFICATION_TARGET: f64 = 1.005;
/// Finest grid of the time scaling, segments per path interval.
pub const GRID_PER_INTERVAL_MAX: usize = 16;

/// Iterations of the path smoothing before time scaling.
pub const SMOOTHING_ITERATIONS: usize = 60;

/// Laplacian smoothing of the planner's path (positions, orientations as
/// sign-aligned quaternions, formal time) with fixed ends: each iteration
/// moves every inner configuration halfway to the mean of its neighbours and
/// keeps the move only where the configuration stays free in the path's
/// kinematic states (guard layer included). The planner's paths are chains
/// of short gradient steps with small kinks; a controller would have to
/// slow down at every kink, and a spline through the kinks leaves the closed
/// chain. Smoothing rounds them within the guard layer.
fn smooth_path(
    task: &PlanningTask,
    states: [coplan_world::KinematicState; 2],
    configs: &[coplan_plan::Config],
    iterations: usize,
) -> Vec<coplan_plan::Config> {
    let n = configs.len();
    if n < 3 {
        return configs.to_vec();
    }
    let mut scratch = task.scene.scratch();
    let mut poses: Vec<Pose> = configs.iter().map(|c| c.isometry()).collect();
    let mut times: Vec<f64> = configs.iter().map(|c| c.t).collect();
    for _ in 0..iterations {
        let old = poses.clone();
        let old_t = times.clone();
        for i in 1..n - 1 {
            let (a, b, c) = (&old[i - 1], &old[i], &old[i + 1]);
            let p =
                (a.translation.vector + c.translation.vector) * 0.25 + b.translation.vector * 0.5;
            let qb = b.rotation.into_inner();
            let align = |q: nalgebra::Quaternion<f64>| if q.dot(&qb) < 0.0 { -q } else { q };
            let q = align(a.rotation.into_inner()) * 0.25
                + qb * 0.5
                + align(c.rotation.into_inner()) * 0.25;
            let Some(rot) = nalgebra::UnitQuaternion::try_new(q, 1e-12) else {
                continue;
            };
            let t = (old_t[i - 1] + old_t[i + 1]) * 0.25 + old_t[i] * 0.5;
            let candidate = Pose::from_parts(nalgebra::Translation3::from(p), rot);
            let grasps = [task.grasps[0].at(t), task.grasps[1].at(t)];
            if task
                .scene
                .check_with_grasps(&mut scratch, states, &candidate, &grasps)
                .is_valid()
            {
                poses[i] = candidate;
                times[i] = t;
            }
        }
    }
    poses
        .iter()
        .zip(&times)
        .enumerate()
        .map(|(i, (p, t))| {
            if i == 0 || i + 1 == n {
                configs[i]
            } else {
                coplan_plan::Config::from_isometry(p, *t)
            }
        })
        .collect()
}

/// The object pose and formal time at arc length `at` of the joint path
/// (`cumulative[k]` at sample `k`): poses interpolated linearly in position
/// and by slerp in rotation, like the planner's steps.
fn config_at(at: f64, cumulative: &[f64], poses: &[Pose], formal: &[f64]) -> (Pose, f64) {
    let n = poses.len().min(cumulative.len()).min(formal.len());
    if n == 0 {
        return (Pose::identity(), 0.0);
    }
    let k = cumulative[..n]
        .partition_point(|c| *c <= at)
        .clamp(1, n.max(2) - 1);
    if n == 1 {
        return (poses[0], formal[0]);
    }
    let (c0, c1) = (cumulative[k - 1], cumulative[k]);
    let f = if c1 > c0 {
        ((at - c0) / (c1 - c0)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (a, b) = (&poses[k - 1], &poses[k]);
    let pose = pose_between(a, b, f);
    (pose, formal[k - 1] + (formal[k] - formal[k - 1]) * f)
}

/// The pose at fraction `f` of the way from `a` to `b`: the position
/// linearly, the rotation by slerp (as the planner steps).
fn pose_between(a: &Pose, b: &Pose, f: f64) -> Pose {
    Pose::from_parts(
        nalgebra::Translation3::from(a.translation.vector.lerp(&b.translation.vector, f)),
        a.rotation.slerp(&b.rotation, f),
    )
}

/// Both arms' joint vectors halfway between `a` and `b`, joint by joint.
fn joints_midpoint(a: &[Vec<f64>; 2], b: &[Vec<f64>; 2]) -> [Vec<f64>; 2] {
    [0, 1].map(|arm| {
        a[arm]
            .iter()
            .zip(&b[arm])
            .map(|(x, y)| 0.5 * (x + y))
            .collect()
    })
}

/// The tool pose of `robot` at joint vector `q` (its first six joints).
fn world_from_tcp(robot: &coplan_world::CellRobot, q: &[f64]) -> Pose {
    let mut padded = [0.0; 6];
    for (p, v) in padded.iter_mut().zip(q) {
        *p = *v;
    }
    robot.world_from_base * robot.robot.forward(&padded) * robot.flange_from_tcp
}

/// Where joint-space interpolation between two neighbouring path samples
/// would leave the closed chain by more than this (m, and the same in rad
/// times 1 m), the interval is halved: the verifier allows 0.1 mm and
/// 0.01°, the spline through the samples stays well inside a tenth of it.
const CHAIN_REFINE_TOLERANCE: f64 = 1e-5;
/// At most this many halvings of one interval.
const CHAIN_REFINE_DEPTH: usize = 8;

/// Inserts path samples where the arms, moved linearly in joint space from
/// one sample to the next, would leave the closed chain (both arms' tool
/// poses at the midpoint against the grasps at the interpolated object pose
/// and formal time) by more than [`CHAIN_REFINE_TOLERANCE`]. A path that
/// turns the object fast about an axis far from the wrists (PLATTE) bends
/// sharply in joint space; the time scaling's spline through too few samples
/// cut those bends by 0.1 mm. The inserted samples lie on the planned steps,
/// which the guard layer keeps free (seed 6.6.1).
fn refine_onto_chain(
    task: &PlanningTask,
    cells: &[&coplan_world::CellRobot],
    states: [coplan_world::KinematicState; 2],
    joints: &mut Vec<[Vec<f64>; 2]>,
    poses: &mut Vec<Pose>,
    formal: &mut Vec<f64>,
) {
    let solve = |pose: &Pose, t: f64, near: &[Vec<f64>; 2]| {
        solve_on_chain(task, cells, states, pose, t, near)
    };
    let chain_error =
        |pose: &Pose, t: f64, q: &[Vec<f64>; 2]| chain_error_m(task, cells, pose, t, q);
    let (mut j_out, mut p_out, mut t_out) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..joints.len() {
        if k > 0 {
            // Depth-first halving of the interval (k − 1, k).
            let mut stack = vec![(
                (joints[k - 1].clone(), poses[k - 1], formal[k - 1]),
                (joints[k].clone(), poses[k], formal[k]),
                0usize,
            )];
            while let Some(((ja, pa, ta), (jb, pb, tb), depth)) = stack.pop() {
                let pm = pose_between(&pa, &pb, 0.5);
                let tm = 0.5 * (ta + tb);
                let linear = joints_midpoint(&ja, &jb);
                let refine = depth < CHAIN_REFINE_DEPTH
                    && chain_error(&pm, tm, &linear) > CHAIN_REFINE_TOLERANCE;
                match refine.then(|| solve(&pm, tm, &linear)).flatten() {
                    Some(jm) => {
                        // Second half below the first: the first is done first.
                        stack.push(((jm.clone(), pm, tm), (jb, pb, tb), depth + 1));
                        stack.push(((ja, pa, ta), (jm, pm, tm), depth + 1));
                    }
                    // A leaf: its end is the next sample (the last leaf
                    // ends at sample k).
                    None => {
                        j_out.push(jb);
                        p_out.push(pb);
                        t_out.push(tb);
                    }
                }
            }
        } else {
            j_out.push(joints[0].clone());
            p_out.push(poses[0]);
            t_out.push(formal[0]);
        }
    }
    *joints = j_out;
    *poses = p_out;
    *formal = t_out;
}

/// Both arms' joint vectors that hold the object at `pose` with the grasps
/// at formal time `t`, each revolute joint at the turn nearest to `near`.
fn solve_on_chain(
    task: &PlanningTask,
    cells: &[&coplan_world::CellRobot],
    states: [coplan_world::KinematicState; 2],
    pose: &Pose,
    t: f64,
    near: &[Vec<f64>; 2],
) -> Option<[Vec<f64>; 2]> {
    let mut out = near.clone();
    for arm in 0..2 {
        let r = cells[arm];
        let base_from_flange = r.world_from_base.inverse()
            * pose
            * task.grasps[arm].at(t)
            * r.flange_from_tcp.inverse();
        let sol = r.robot.solve_in_state(&base_from_flange, states[arm])?;
        for (j, v) in out[arm].iter_mut().enumerate() {
            let revolute = r
                .robot
                .joints()
                .get(j)
                .is_some_and(|jt| jt.kind != coplan_world::JointKind::Prismatic);
            *v = if revolute {
                bridge::walk::continuous_angle(*v, sol.q[j])
            } else {
                sol.q[j]
            };
        }
    }
    Some(out)
}

/// How far joint vectors `q` leave the closed chain at `pose` and formal
/// time `t`: the larger over both arms of the tool's position error (m) and
/// angle error (rad).
fn chain_error_m(
    task: &PlanningTask,
    cells: &[&coplan_world::CellRobot],
    pose: &Pose,
    t: f64,
    q: &[Vec<f64>; 2],
) -> f64 {
    (0..2)
        .map(|arm| {
            let reached = world_from_tcp(cells[arm], &q[arm]);
            let wanted = pose * task.grasps[arm].at(t);
            (reached.translation.vector - wanted.translation.vector)
                .norm()
                .max(reached.rotation.angle_to(&wanted.rotation))
        })
        .fold(0.0, f64::max)
}

/// How far the second arm's tool is from its grasp of the object held by
/// the first (the object pose from the first arm's forward kinematics, the
/// grasps at formal time `t`): the closed chain itself, whatever object pose
/// both arms reached (m, or rad at 1 m), as `coplanc verify` measures it.
fn relative_chain_error_m(
    task: &PlanningTask,
    cells: &[&coplan_world::CellRobot],
    t: f64,
    q: &[Vec<f64>; 2],
) -> f64 {
    let tcp = |arm: usize| world_from_tcp(cells[arm], &q[arm]);
    let object = tcp(0) * task.grasps[0].at(t).inverse();
    let wanted = object * task.grasps[1].at(t);
    let reached = tcp(1);
    (reached.translation.vector - wanted.translation.vector)
        .norm()
        .max(reached.rotation.angle_to(&wanted.rotation))
}

/// Rounds of [`refine_spline_onto_chain`] at most.
const SPLINE_REFINE_ROUNDS: usize = 8;

/// Inserts path samples where the time scaling's joint spline
/// ([`coplan_time::JointSplines`], the curve the timed samples lie on) would
/// leave the closed chain ([`relative_chain_error_m`]) by more than
/// [`CHAIN_REFINE_TOLERANCE`] or a joint limit, tested at the quarter points
/// of every interval: such an interval
/// gets its midpoint on the chain, and the splines are rebuilt. A spline
/// through a kink of the joint path (PLATTE's rim corners, where the tool
/// stops translating and starts turning) swings out on both sides of it;
/// the swing shrinks with the spacing there.
fn refine_spline_onto_chain(
    task: &PlanningTask,
    cells: &[&coplan_world::CellRobot],
    states: [coplan_world::KinematicState; 2],
    joints: &mut Vec<[Vec<f64>; 2]>,
    poses: &mut Vec<Pose>,
    formal: &mut Vec<f64>,
) {
    for _ in 0..SPLINE_REFINE_ROUNDS {
        let (cumulative, total) = arc_lengths(joints);
        if joints.len() < 2 || total <= 0.0 {
            return;
        }
        let samples: Vec<PathSample> = joints
            .iter()
            .zip(&cumulative)
            .map(|(q, c)| PathSample {
                s: c / total,
                q1_rad: q[0].clone(),
                q2_rad: q[1].clone(),
                frame: None,
            })
            .collect();
        let Some(splines) = coplan_time::JointSplines::new(&samples) else {
            return;
        };
        let beyond = |q: &[Vec<f64>; 2]| {
            (0..2).any(|arm| {
                q[arm]
                    .iter()
                    .zip(&cells[arm].limits)
                    .any(|(v, l)| *v < l.lower_rad - 1e-12 || *v > l.upper_rad + 1e-12)
            })
        };
        let bad: Vec<usize> = (0..joints.len() - 1)
            .filter(|&k| {
                [0.25, 0.5, 0.75].iter().any(|f| {
                    let s = samples[k].s + f * (samples[k + 1].s - samples[k].s);
                    let q = splines.at(s);
                    let (_, t) = config_at(s * total, &cumulative, poses, formal);
                    beyond(&q)
                        || relative_chain_error_m(task, cells, t, &q) > CHAIN_REFINE_TOLERANCE
                })
            })
            .collect();
        if bad.is_empty() {
            return;
        }
        // Midpoints of the bad intervals, from the last so indices hold.
        let mut inserted = false;
        for &k in bad.iter().rev() {
            let (pa, pb) = (poses[k], poses[k + 1]);
            let pm = pose_between(&pa, &pb, 0.5);
            let tm = 0.5 * (formal[k] + formal[k + 1]);
            let near = joints_midpoint(&joints[k], &joints[k + 1]);
            let Some(jm) = solve_on_chain(task, cells, states, &pm, tm, &near) else {
                continue;
            };
            if distance(&jm, &joints[k]) < 1e-9 || distance(&jm, &joints[k + 1]) < 1e-9 {
                continue;
            }
            joints.insert(k + 1, jm);
            poses.insert(k + 1, pm);
            formal.insert(k + 1, tm);
            inserted = true;
        }
        if !inserted {
            return;
        }
    }
}

/// Cumulative joint-space arc length at every sample, and the total.
fn arc_lengths(joints: &[[Vec<f64>; 2]]) -> (Vec<f64>, f64) {
    let mut cumulative = vec![0.0];
    for w in joints.windows(2) {
        let last = *cumulative.last().unwrap_or(&0.0);
        cumulative.push(last + distance(&w[0], &w[1]));
    }
    let total = *cumulative.last().unwrap_or(&0.0);
    (cumulative, total)
}

/// Each interval of the smoothed path is split into this many (the joint
/// samples of the time scaling): a cubic spline through the joint vectors of
/// both arms then stays on the closed chain within a few µm even where the
/// path still bends sharply (the error falls with the square of the spacing).
pub const DENSIFY: usize = 1;

fn densify(configs: &[coplan_plan::Config], parts: usize) -> Vec<coplan_plan::Config> {
    let mut out = Vec::with_capacity(configs.len() * parts);
    for w in configs.windows(2) {
        out.push(w[0]);
        let (a, b) = (w[0].isometry(), w[1].isometry());
        for k in 1..parts {
            let l = k as f64 / parts as f64;
            let p = pose_between(&a, &b, l);
            out.push(coplan_plan::Config::from_isometry(
                &p,
                w[0].t + (w[1].t - w[0].t) * l,
            ));
        }
    }
    if let Some(last) = configs.last() {
        out.push(*last);
    }
    out
}

type JointVectorLike = [f64; 6];

fn pad(q: Option<&Vec<f64>>) -> JointVectorLike {
    let mut out = [0.0; 6];
    if let Some(q) = q {
        for (o, v) in out.iter_mut().zip(q) {
            *o = *v;
        }
    }
    out
}

fn distance(a: &[Vec<f64>; 2], b: &[Vec<f64>; 2]) -> f64 {
    let mut s = 0.0;
    for arm in 0..2 {
        for (x, y) in a[arm].iter().zip(&b[arm]) {
            s += (x - y) * (x - y);
        }
    }
    s.sqrt()
}

fn frame_pose(p: &Pose) -> FramePose {
    let q = p.rotation.into_inner();
    let t = p.translation.vector;
    FramePose {
        position_m: [t.x, t.y, t.z],
        orientation_wxyz: [q.w, q.i, q.j, q.k],
    }
}

/// A pose as the program's `(TX, TY, TZ, RX, RY, RZ)`.
pub fn cg_pose(p: &Pose) -> cg::Pose {
    let t = p.translation.vector;
    let (rx, ry, rz) = p.rotation.euler_angles();
    cg::Pose {
        translation_m: [clean(t.x), clean(t.y), clean(t.z)],
        rpy_rad: [clean(rx), clean(ry), clean(rz)],
    }
}

/// `-0` as `0` (stable output).
fn clean(x: f64) -> f64 {
    if x == 0.0 { 0.0 } else { x }
}

fn shape(s: &coplan_world::Solid) -> cg::Shape {
    cg::Shape {
        body_from_shape: cg_pose(&s.body_from_shape),
        geometry: match &s.geometry {
            Geometry::Box { half_extents_m } => cg::Geometry::Box {
                half_extents_m: [half_extents_m.x, half_extents_m.y, half_extents_m.z],
            },
            Geometry::Sphere { radius_m } => cg::Geometry::Sphere {
                radius_m: *radius_m,
            },
            Geometry::Cylinder { radius_m, length_m } => cg::Geometry::Cylinder {
                radius_m: *radius_m,
                half_length_m: length_m / 2.0,
            },
            Geometry::ConvexMesh { source, .. } => cg::Geometry::Mesh {
                path: source.clone(),
                scale: [1.0; 3],
            },
            #[allow(unreachable_patterns)]
            _ => cg::Geometry::Sphere { radius_m: 0.0 },
        },
    }
}

fn real_time_constraints(
    ir: &TaskIr,
    anchor: Span,
) -> Result<(TaskConstraints, Option<Span>), Vec<Diagnostic>> {
    let object_relation = match &ir.plannability {
        coplan_sema::ir::Plannability::Plannable(spec) => Some(spec.object_relation),
        _ => None,
    };
    let mut c = TaskConstraints::default();
    let mut d = DurationConstraint::default();
    let mut duration_span = None;
    let mut errors = Vec::new();
    let min = |a: Option<f64>, b: f64| Some(a.map_or(b, |a| a.min(b)));
    let max = |a: Option<f64>, b: f64| Some(a.map_or(b, |a| a.max(b)));
    for (rid, r) in ir.relations.iter().enumerate() {
        for rt in &r.constraints.real_time {
            let Some(v) = rt.value_si else {
                errors.push(Diagnostic::error(
                    UNSUPPORTED_REAL_TIME.code,
                    rt.span,
                    "the bound of this real-time constraint is not a constant",
                ));
                continue;
            };
            let upper = matches!(rt.op, CompareOp::Le | CompareOp::Lt);
            let lower = matches!(rt.op, CompareOp::Ge | CompareOp::Gt);
            let exact = matches!(rt.op, CompareOp::Eq);
            let unsupported = |what: &str| {
                Diagnostic::error(UNSUPPORTED_REAL_TIME.code, rt.span, what.to_string())
                    .with_label(anchor, "the object–world relation")
            };
            match rt.kind {
                RealTimeKind::Duration => {
                    duration_span = Some(rt.span);
                    if upper {
                        d.max_s = min(d.max_s, v);
                    } else if lower {
                        d.min_s = max(d.min_s, v);
                    } else if exact {
                        d.exact_s = Some(v);
                    } else {
                        errors.push(unsupported("`DURATION <>` has no time-optimal meaning"));
                    }
                }
                RealTimeKind::Speed | RealTimeKind::Acceleration => {
                    if Some(rid) != object_relation {
                        errors.push(unsupported(
                            "`SPEED` and `ACCELERATION` are taken only on the object–world relation",
                        ));
                        continue;
                    }
                    let speed = rt.kind == RealTimeKind::Speed;
                    match rt.dof {
                        None => {
                            if speed && (upper || exact) {
                                c.max_speed_m_s = min(c.max_speed_m_s, v);
                            }
                            if speed && (lower || exact) {
                                c.min_speed_m_s = max(c.min_speed_m_s, v);
                            }
                            if !speed && upper {
                                c.max_acceleration_m_s2 = min(c.max_acceleration_m_s2, v);
                            }
                            if (!upper && !lower && !exact) || (!speed && !upper) {
                                errors.push(unsupported(
                                    "only upper bounds of `ACCELERATION` and `<=`, `>=`, `=` of `SPEED` are taken",
                                ));
                            }
                        }
                        Some(dof) => {
                            if !upper {
                                errors.push(unsupported(
                                    "a per-DOF `SPEED`/`ACCELERATION` takes only an upper bound",
                                ));
                                continue;
                            }
                            let limit = coplan_time::DofLimit {
                                dof: time_dof(dof),
                                max: v,
                            };
                            if speed {
                                c.dof_speed.push(limit);
                            } else {
                                c.dof_acceleration.push(limit);
                            }
                        }
                    }
                }
            }
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    c.duration = d;
    Ok((c, duration_span))
}

fn time_dof(d: coplan_sema::ir::Dof) -> coplan_time::Dof {
    use coplan_sema::ir::Dof as S;
    match d {
        S::Tx => coplan_time::Dof::Tx,
        S::Ty => coplan_time::Dof::Ty,
        S::Tz => coplan_time::Dof::Tz,
        S::Rx => coplan_time::Dof::Rx,
        S::Ry => coplan_time::Dof::Ry,
        S::Rz => coplan_time::Dof::Rz,
    }
}

fn cg_dof(d: coplan_sema::ir::Dof) -> cg::Dof {
    use coplan_sema::ir::Dof as S;
    match d {
        S::Tx => cg::Dof::Tx,
        S::Ty => cg::Dof::Ty,
        S::Tz => cg::Dof::Tz,
        S::Rx => cg::Dof::Rx,
        S::Ry => cg::Dof::Ry,
        S::Rz => cg::Dof::Rz,
    }
}

fn cg_op(op: CompareOp) -> cg::CompareOp {
    match op {
        CompareOp::Eq => cg::CompareOp::Eq,
        CompareOp::Ne => cg::CompareOp::Ne,
        CompareOp::Lt => cg::CompareOp::Lt,
        CompareOp::Le => cg::CompareOp::Le,
        CompareOp::Gt => cg::CompareOp::Gt,
        CompareOp::Ge => cg::CompareOp::Ge,
    }
}

fn compliance(ir: &TaskIr) -> Vec<cg::Compliance> {
    ir.relations
        .iter()
        .filter(|r| !r.constraints.set_points.is_empty() || !r.constraints.track.is_empty())
        .map(|r| cg::Compliance {
            relation: r.name.clone(),
            task_frame: ir.frames[r.source].name.clone(),
            set_points: r
                .constraints
                .set_points
                .iter()
                .filter_map(|p| {
                    Some(cg::SetPoint {
                        dof: cg_dof(p.dof),
                        op: cg_op(p.op),
                        value: p.value_si?,
                    })
                })
                .collect(),
            track: r.constraints.track.iter().map(|t| cg_dof(t.dof)).collect(),
        })
        .collect()
}

/// A condition as written in the task, on one line.
fn source_line(text: &str, span: Span) -> Option<String> {
    let s = text.get(span.start..span.end)?;
    let line = s.split_whitespace().collect::<Vec<_>>().join(" ");
    (!line.is_empty()).then_some(line)
}

fn monitors(ir: &TaskIr, text: &str) -> Vec<cg::Monitor> {
    ir.single_terminations
        .iter()
        .map(|s| cg::Monitor {
            name: s.name.clone(),
            relation: ir
                .relations
                .get(s.relation)
                .map_or_else(|| "?".into(), |r| r.name.clone()),
            condition: s
                .condition
                .as_ref()
                .and_then(|c| source_line(text, c.span))
                .unwrap_or_else(|| "TRUE".into()),
        })
        .collect()
}

fn overall(ir: &TaskIr, o: &Overall) -> String {
    match o {
        Overall::End => "T = 1".into(),
        Overall::Single(i) => ir
            .single_terminations
            .get(*i)
            .map_or_else(|| "?".into(), |s| s.name.clone()),
        Overall::Not(x) => format!("NOT {}", paren(ir, x)),
        Overall::And(..) | Overall::Or(..) => {
            // A chain is a balanced tree of one operator: written flat,
            // `A OR B OR C`, with the operands of the other in parentheses.
            let and = matches!(o, Overall::And(..));
            let mut operands = Vec::new();
            let mut stack = vec![o];
            while let Some(x) = stack.pop() {
                match x {
                    Overall::And(a, b) if and => stack.extend([&**b, &**a]),
                    Overall::Or(a, b) if !and => stack.extend([&**b, &**a]),
                    _ => operands.push(paren(ir, x)),
                }
            }
            operands.join(if and { " AND " } else { " OR " })
        }
        Overall::Invalid => "?".into(),
    }
}

fn paren(ir: &TaskIr, o: &Overall) -> String {
    match o {
        Overall::And(..) | Overall::Or(..) => format!("({})", overall(ir, o)),
        _ => overall(ir, o),
    }
}

fn conditions(ir: &TaskIr) -> Vec<cg::OverallCondition> {
    ir.overall_terminations
        .iter()
        .filter(|o| o.result != "OK")
        .map(|o| cg::OverallCondition {
            name: o.result.clone(),
            expression: overall(ir, &o.condition),
        })
        .collect()
}

/// The final transform of every relation (the object relation first: its
/// GOAL as the task gives it, else the pose reached), and the final sensor
/// values (the `=` set-points).
fn result_record(
    ir: &TaskIr,
    task: &PlanningTask,
    world_from_object_end: &Pose,
    world_from_tcp_end: &[Pose; 2],
) -> cg::ResultRecord {
    let (object_relation, inverted, goal) = match &ir.plannability {
        coplan_sema::ir::Plannability::Plannable(spec) => (
            Some(spec.object_relation),
            spec.object_relation_inverted,
            spec.world_from_object_goal,
        ),
        _ => (None, false, None),
    };
    // Frame poses at the end.
    let mut world_from: BTreeMap<usize, Pose> = BTreeMap::new();
    for (id, f) in ir.frames.iter().enumerate() {
        match &f.role {
            FrameRole::World => {
                world_from.insert(id, Pose::identity());
            }
            FrameRole::Effector { manipulator } => {
                if let Some(i) = task.robots.iter().position(|r| r == manipulator) {
                    world_from.insert(id, world_from_tcp_end[i]);
                }
            }
            FrameRole::Object { cell_object } if *cell_object == task.object => {
                world_from.insert(id, *world_from_object_end);
            }
            FrameRole::NamedFrame {
                object,
                object_from_frame,
                world_from_frame,
            } => {
                if let Some(w) = world_from_frame {
                    world_from.insert(id, *w);
                } else if let (Some(o), Some(f)) = (object, object_from_frame) {
                    if *o == task.object {
                        world_from.insert(id, world_from_object_end * f);
                    }
                }
            }
            _ => {}
        }
    }
    // Auxiliary frames through constant relations.
    for _ in 0..ir.relations.len() {
        let mut changed = false;
        for r in &ir.relations {
            let Some(t) = r
                .constraints
                .fixed
                .as_ref()
                .and_then(|f| f.target_from_source)
            else {
                continue;
            };
            match (
                world_from.get(&r.source).copied(),
                world_from.get(&r.target).copied(),
            ) {
                (None, Some(wt)) => {
                    world_from.insert(r.source, wt * t);
                    changed = true;
                }
                (Some(ws), None) => {
                    world_from.insert(r.target, ws * t.inverse());
                    changed = true;
                }
                _ => {}
            }
        }
        if !changed {
            break;
        }
    }
    let mut relations = Vec::new();
    for (id, r) in ir.relations.iter().enumerate() {
        let pose = if Some(id) == object_relation {
            let w = goal.unwrap_or(*world_from_object_end);
            if inverted { w.inverse() } else { w }
        } else {
            match (world_from.get(&r.source), world_from.get(&r.target)) {
                (Some(s), Some(t)) => t.inverse() * s,
                _ => match r
                    .constraints
                    .fixed
                    .as_ref()
                    .and_then(|f| f.target_from_source)
                {
                    Some(p) => p,
                    None => continue,
                },
            }
        };
        let entry = cg::RelationTransform {
            relation: r.name.clone(),
            pose: cg_pose(&pose),
        };
        if Some(id) == object_relation {
            relations.insert(0, entry);
        } else {
            relations.push(entry);
        }
    }
    let mut sensors = Vec::new();
    for r in &ir.relations {
        for p in &r.constraints.set_points {
            if p.op != CompareOp::Eq {
                continue;
            }
            let Some(v) = p.value_si else { continue };
            let (kind, unit) = match p.kind {
                SetPointKind::Force => ("FORCE", "N"),
                SetPointKind::Torque => ("TORQUE", "Nm"),
            };
            sensors.push(cg::SensorValue {
                name: format!("{}_{kind}_{}", r.name, p.dof.as_str()),
                value: v,
                unit: unit.into(),
            });
        }
    }
    cg::ResultRecord {
        condition: "OK".into(),
        relations,
        sensors,
    }
}

fn statistics(
    seed: u64,
    s: &coplan_plan::PlanStats,
    duration: f64,
    fastest: f64,
    certification: f64,
    configs: usize,
) -> cg::PlanningStatistics {
    let e = |name: &str, value: f64, unit: &str| cg::Statistic {
        name: name.into(),
        value,
        unit: unit.into(),
    };
    cg::PlanningStatistics {
        seed,
        entries: vec![
            e("duration", duration, "s"),
            e("fastest_duration", fastest, "s"),
            e("certification_stretch", certification, "1"),
            e("path_configurations", configs as f64, "1"),
            e("path_length", s.path_length_m, "m"),
            e("raw_path_length", s.raw_path_length_m, "m"),
            e(
                "intermediate_goal_spaces",
                s.intermediate_goal_spaces as f64,
                "1",
            ),
            e("nodes", s.nodes as f64, "1"),
            e("validity_checks", s.validity_checks as f64, "1"),
            e("motion_checks", s.motion_checks as f64, "1"),
            e("local_plans", s.local_plans as f64, "1"),
            e("sliding_steps", s.sliding_steps as f64, "1"),
            e("component_slides", s.component_slides as f64, "1"),
            e("continued_slides", s.continued_slides as f64, "1"),
        ],
    }
}

/// The object with its shapes, frames and grasps. A grasp that changes with
/// the formal time (an interpolated effector relation) is written as one
/// entry per distinct pose along the path, in path order.
fn object_geometry(
    task: &PlanningTask,
    world_from_object: &Pose,
    formal: &[f64],
) -> cg::ObjectGeometry {
    let object = task.cell.object(&task.object);
    let mut grasps = Vec::new();
    for (i, robot) in task.robots.iter().enumerate() {
        let times: Vec<f64> = if formal.is_empty() {
            vec![0.0]
        } else {
            formal.to_vec()
        };
        let poses: Vec<Pose> = times
            .iter()
            .map(|t| task.grasps[i].at(*t).inverse())
            .collect();
        for k in simplify(&poses) {
            grasps.push(cg::Grasp {
                robot: robot.clone(),
                tool_from_object: cg_pose(&poses[k]),
            });
        }
    }
    cg::ObjectGeometry {
        name: task.object.clone(),
        world_from_object: cg_pose(world_from_object),
        shapes: object.map_or_else(Vec::new, |o| o.solids.iter().map(shape).collect()),
        frames: object.map_or_else(Vec::new, |o| {
            o.frames
                .iter()
                .map(|(n, p)| cg::NamedFrame {
                    name: n.clone(),
                    object_from_frame: cg_pose(p),
                })
                .collect()
        }),
        grasps,
    }
}

/// The entries of a pose sequence that a polyline (translation lerp,
/// rotation slerp) needs to pass every entry within 1 µm and 1 µrad: a
/// fixed grasp keeps one entry, a linear one its two ends and its corners.
fn simplify(poses: &[Pose]) -> Vec<usize> {
    let same = |a: &Pose, b: &Pose| {
        (a.translation.vector - b.translation.vector).norm() < 1e-6
            && a.rotation.angle_to(&b.rotation) < 1e-6
    };
    if poses.is_empty() {
        return Vec::new();
    }
    if poses.iter().all(|p| same(p, &poses[0])) {
        return vec![0];
    }
    let near_segment = |a: &Pose, b: &Pose, p: &Pose| {
        // The best parameter from the translation, else from the rotation.
        let d = b.translation.vector - a.translation.vector;
        let l = if d.norm_squared() > 1e-18 {
            (p.translation.vector - a.translation.vector).dot(&d) / d.norm_squared()
        } else {
            let total = a.rotation.angle_to(&b.rotation);
            if total > 1e-12 {
                a.rotation.angle_to(&p.rotation) / total
            } else {
                0.0
            }
        };
        let l = l.clamp(0.0, 1.0);
        let q = pose_between(a, b, l);
        same(&q, p)
    };
    let mut keep = vec![0];
    let mut anchor = 0;
    let mut j = 1;
    while j < poses.len() {
        // Extend the segment from the anchor as far as every entry stays on it.
        let ok = (anchor + 1..j).all(|m| near_segment(&poses[anchor], &poses[j], &poses[m]));
        if ok {
            j += 1;
        } else {
            keep.push(j - 1);
            anchor = j - 1;
        }
    }
    if *keep.last().unwrap_or(&0) != poses.len() - 1 {
        keep.push(poses.len() - 1);
    }
    keep
}

/// Emits the requested formats (and plots) of a program.
pub fn emit(
    program: &cg::ControllerProgram,
    stem: &str,
    options: &BuildOptions,
) -> Result<Vec<OutputFile>, cg::CodegenError> {
    let csv = cg::CsvOptions {
        angle_unit: if options.degrees {
            cg::AngleUnit::Degrees
        } else {
            cg::AngleUnit::Radians
        },
    };
    let mut files = Vec::new();
    for f in cg::Format::ALL {
        if options.formats.contains(&f) {
            files.push(OutputFile {
                name: format!("{stem}.{}", f.extension()),
                contents: f.emit(program, &csv)?,
            });
        }
    }
    if options.plot {
        for (i, r) in program.robots.iter().enumerate() {
            files.push(OutputFile {
                name: format!("{stem}.{}.svg", r.name),
                contents: cg::emit_svg(program, i)?,
            });
        }
    }
    Ok(files)
}

/// Why [`write_all`] failed: the file and the error.
#[derive(Debug, thiserror::Error)]
#[error("{}: {source}", path.display())]
pub struct WriteError {
    /// The file (or directory) that could not be written.
    pub path: PathBuf,
    /// The error.
    #[source]
    pub source: std::io::Error,
}

/// Writes every file all-or-nothing: each to a temporary next to its
/// destination first; only when all are written (and synced) are they
/// renamed into place. On a failure the temporaries are removed and no
/// destination has changed.
pub fn write_all(files: &[(PathBuf, &[u8])]) -> Result<(), WriteError> {
    use std::io::Write as _;
    let mut temps: Vec<PathBuf> = Vec::new();
    let cleanup = |temps: &[PathBuf]| {
        for t in temps {
            let _ = std::fs::remove_file(t);
        }
    };
    for (path, bytes) in files {
        let dir = path
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        if let Err(source) = std::fs::create_dir_all(dir) {
            cleanup(&temps);
            return Err(WriteError {
                path: dir.to_path_buf(),
                source,
            });
        }
        let name = path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let temp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
        let written = std::fs::File::create(&temp).and_then(|mut f| {
            f.write_all(bytes)?;
            f.sync_all()
        });
        if let Err(source) = written {
            let _ = std::fs::remove_file(&temp);
            cleanup(&temps);
            return Err(WriteError {
                path: path.clone(),
                source,
            });
        }
        temps.push(temp);
    }
    for (k, ((path, _), temp)) in files.iter().zip(&temps).enumerate() {
        if let Err(source) = std::fs::rename(temp, path) {
            cleanup(&temps[k..]);
            return Err(WriteError {
                path: path.clone(),
                source,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;

/// The default controller rate (Hz), for front ends.
pub const fn default_rate_hz() -> f64 {
    coplan_time::DEFAULT_RATE_HZ
}

pub use coplan_codegen::Format;
