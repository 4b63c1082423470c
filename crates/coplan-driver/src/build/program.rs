//! Program assembly: the controller program from the timed samples, the
//! task's compliance settings, monitors and conditions, the phases of the
//! motion (`phases`), the result record, the planning figures, the cell's
//! obstacles and the object.

use coplan_codegen as cg;
use coplan_diagnostics::Span;
use coplan_sema::ir::{Overall, TaskIr};
use coplan_world::{Geometry, KinematicState, Pose};

use super::object::object_geometry;
use super::path::JointPath;
use super::phases::{Motion, phases, task_frame_mount};
use super::record::planning_record;
use super::result::result_record;
use super::timing::Timed;
use super::{Arms, BuildOptions};
use crate::bridge::PlanningTask;

/// Everything the program is assembled from.
pub(crate) struct ProgramInput<'a> {
    /// The task.
    pub task: &'a PlanningTask,
    /// Its IR.
    pub ir: &'a TaskIr,
    /// Its text (the conditions are printed as written).
    pub text: &'a str,
    /// The output stem, the task's name when it has none.
    pub stem: &'a str,
    /// The build options.
    pub options: &'a BuildOptions,
    /// Both robots of the task.
    pub arms: &'a Arms<'a>,
    /// Their kinematic states along the path.
    pub states: [KinematicState; 2],
    /// The planner's figures.
    pub stats: &'a coplan_plan::PlanStats,
    /// Configurations of the planned path.
    pub path_configs: usize,
    /// The intermediate goal spaces the planned path passes through.
    pub goal_spaces: &'a [coplan_plan::PassedGoalSpace],
    /// The joint path.
    pub path: &'a JointPath,
    /// The timed motion.
    pub timed: &'a Timed,
}

/// The controller program.
pub(crate) fn assemble(input: ProgramInput<'_>, samples: Vec<cg::Sample>) -> cg::ControllerProgram {
    let ProgramInput {
        task,
        ir,
        text,
        stem,
        options,
        arms,
        path,
        timed,
        ..
    } = input;
    let world_from_tcp_end = [0, 1].map(|i| {
        let q = samples.last().and_then(|s| s.positions_rad.get(i));
        arms[i].world_from_tcp(q.map_or(&[][..], Vec::as_slice))
    });
    // START as the task gives it (verify checks the first sample against it).
    let start_pose = match (&task.trajectory, &ir.plannability) {
        (Some(motion), _) => motion.at(0.0),
        (None, coplan_sema::ir::Plannability::Plannable(spec)) => spec.world_from_object_start,
        _ => path
            .points
            .first()
            .map(|p| p.pose)
            .unwrap_or_else(|| task.problem.start.isometry()),
    };
    let end_pose = path.points.last().map_or(start_pose, |p| p.pose);
    let formal = if timed.sample_formal.is_empty() {
        path.formal_times()
    } else {
        timed.sample_formal.clone()
    };
    let duration = samples.last().map_or(0.0, |s| s.time_s);
    let samples_len = samples.len();
    let times: Vec<f64> = samples.iter().map(|s| s.time_s).collect();
    let motion = if input.task.trajectory.is_some() {
        Motion::Followed
    } else {
        Motion::Planned
    };
    let robot_names: Vec<String> = (0..2).map(|i| arms[i].name.clone()).collect();
    cg::ControllerProgram {
        task: ir.name.clone().unwrap_or_else(|| stem.to_string()),
        task_sha256: crate::verify::task_sha256(text),
        robots: robots(arms, input.states, &timed.scaling.limits),
        trajectory: cg::Trajectory {
            rate_hz: options.rate_hz,
            samples,
        },
        compliance: compliance(ir, &robot_names),
        monitors: monitors(ir, text),
        conditions: conditions(ir),
        phases: phases(ir, &times, motion),
        result: result_record(ir, task, &end_pose, &world_from_tcp_end),
        statistics: statistics(
            options.seed,
            input.stats,
            duration,
            timed.fastest_s,
            timed.certification,
            input.path_configs,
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
        planning: Some(planning_record(
            &task.problem.space,
            input.goal_spaces,
            &formal,
            samples_len,
        )),
        objects: vec![object_geometry(task, &start_pose, &formal)],
        clearance: None,
    }
}

/// Both robots as the program sets them up.
fn robots(
    arms: &Arms<'_>,
    states: [KinematicState; 2],
    limits: &[coplan_time::ArmLimits; 2],
) -> Vec<cg::RobotSetup> {
    (0..2)
        .map(|i| {
            let r = arms[i];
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
                    .take(r.robot.dof())
                    .zip(&r.limits)
                    .zip(&limits[i].joints)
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
        .collect()
}

/// A pose as the program's `(TX, TY, TZ, RX, RY, RZ)`.
pub fn cg_pose(p: &Pose) -> cg::Pose {
    let [x, y, z, rx, ry, rz] = coplan_values::dofs_from_pose(p);
    cg::Pose {
        translation_m: [clean(x), clean(y), clean(z)],
        rpy_rad: [clean(rx), clean(ry), clean(rz)],
    }
}

/// `-0` as `0` (stable output).
fn clean(x: f64) -> f64 {
    if x == 0.0 { 0.0 } else { x }
}

/// A solid of the cell as the program's shape.
pub(crate) fn shape(s: &coplan_world::Solid) -> cg::Shape {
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

/// The compliance settings of every relation with set-points or `TRACK`,
/// each with where its task frame sits on one of `robots`' tools.
fn compliance(ir: &TaskIr, robots: &[String]) -> Vec<cg::Compliance> {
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
                        dof: p.dof,
                        op: p.op,
                        value: p.value_si?,
                    })
                })
                .collect(),
            track: r.constraints.track.iter().map(|t| t.dof).collect(),
            mount: task_frame_mount(ir, r.source, robots),
        })
        .collect()
}

/// A condition as written in the task, on one line.
fn source_line(text: &str, span: Span) -> Option<String> {
    let s = text.get(span.start..span.end)?;
    let line = s.split_whitespace().collect::<Vec<_>>().join(" ");
    (!line.is_empty()).then_some(line)
}

/// The single termination conditions, watched during the move.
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

/// An overall termination condition on one line.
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

/// An operand of [`overall`], in parentheses when it is a chain.
fn paren(ir: &TaskIr, o: &Overall) -> String {
    match o {
        Overall::And(..) | Overall::Or(..) => format!("({})", overall(ir, o)),
        _ => overall(ir, o),
    }
}

/// The overall termination conditions other than `OK`.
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

/// The planning figures of the program.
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
