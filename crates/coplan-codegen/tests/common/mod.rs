//! Two small hand-built programs (few samples, so snapshots stay readable).

#![allow(dead_code)]

use coplan_codegen::*;

fn joints(prefix: &str, n: usize) -> Vec<JointSetup> {
    (0..n)
        .map(|j| JointSetup {
            name: format!("{prefix}{}", j + 1),
            lower_rad: -2.0 - 0.1 * j as f64,
            upper_rad: 2.0 + 0.1 * j as f64,
            velocity_rad_s: 1.5 + 0.5 * j as f64,
            acceleration_rad_s2: 3.0 + j as f64,
        })
        .collect()
}

fn robot(name: &str, y_m: f64, state: &str, n: usize) -> RobotSetup {
    RobotSetup {
        name: name.to_string(),
        urdf_path: "robots/puma560/puma560.urdf".to_string(),
        world_from_base: Pose {
            translation_m: [0.0, y_m, 0.0],
            rpy_rad: [0.0, 0.0, if y_m < 0.0 { std::f64::consts::PI } else { 0.0 }],
        },
        flange_from_tool: Pose {
            translation_m: [0.0, 0.0, 0.1],
            rpy_rad: [0.0; 3],
        },
        kinematic_state: state.to_string(),
        joints: joints("joint_", n),
    }
}

/// Two arms carrying a plate: 5 samples, 3 joints each, no compliance, `OK` at T = 1.
pub fn transport() -> ControllerProgram {
    let times = [0.0, 0.004, 0.008, 0.012, 0.0135];
    let samples = times
        .iter()
        .enumerate()
        .map(|(k, &t)| {
            let u = k as f64 / 4.0;
            let ramp = u * u * (3.0 - 2.0 * u);
            let vel = if k == 0 || k == 4 {
                0.0
            } else {
                6.0 * u * (1.0 - u)
            };
            ControllerSampleBuilder::sample(
                t,
                vec![
                    vec![0.1 + 0.2 * ramp, -0.5 + 0.1 * ramp, 1.0 / 3.0],
                    vec![-0.1 - 0.2 * ramp, 0.5 - 0.1 * ramp, -1.0 / 3.0],
                ],
                vel,
            )
        })
        .collect();
    ControllerProgram {
        task: "Transport".to_string(),
        task_sha256: String::new(),
        robots: vec![
            robot("Puma_1", 0.5, "lefty_up_noflip", 3),
            robot("Puma_2", -0.5, "righty_up_noflip", 3),
        ],
        trajectory: Trajectory {
            rate_hz: 250.0,
            samples,
        },
        compliance: vec![],
        monitors: vec![],
        conditions: vec![],
        phases: vec![],
        result: ResultRecord {
            condition: "OK".to_string(),
            relations: vec![
                RelationTransform {
                    relation: "Welt_Platte".to_string(),
                    pose: Pose {
                        translation_m: [0.4, 0.0, 0.3],
                        rpy_rad: [0.0, 0.0, 0.5],
                    },
                },
                RelationTransform {
                    relation: "Griff_1".to_string(),
                    pose: Pose {
                        translation_m: [0.0, 0.2, 0.0],
                        rpy_rad: [std::f64::consts::PI, 0.0, 0.0],
                    },
                },
            ],
            sensors: vec![],
        },
        statistics: PlanningStatistics {
            seed: 7,
            entries: vec![
                Statistic {
                    name: "nodes".to_string(),
                    value: 42.0,
                    unit: "1".to_string(),
                },
                Statistic {
                    name: "planning_time".to_string(),
                    value: 0.125,
                    unit: "s".to_string(),
                },
            ],
        },
        obstacles: vec![Obstacle {
            name: "Tisch".to_string(),
            world_from_obstacle: Pose {
                translation_m: [0.6, 0.0, -0.4],
                rpy_rad: [0.0; 3],
            },
            shapes: vec![Shape {
                body_from_shape: Pose::default(),
                geometry: Geometry::Box {
                    half_extents_m: [0.4, 0.8, 0.02],
                },
            }],
        }],
        objects: vec![ObjectGeometry {
            name: "Platte".to_string(),
            world_from_object: Pose {
                translation_m: [0.4, 0.0, 0.2],
                rpy_rad: [0.0; 3],
            },
            shapes: vec![Shape {
                body_from_shape: Pose::default(),
                geometry: Geometry::Box {
                    half_extents_m: [0.1, 0.2, 0.005],
                },
            }],
            frames: vec![NamedFrame {
                name: "Griff_links".to_string(),
                object_from_frame: Pose {
                    translation_m: [0.0, 0.2, 0.0],
                    rpy_rad: [0.0; 3],
                },
            }],
            grasps: vec![
                Grasp {
                    robot: "Puma_1".to_string(),
                    tool_from_object: Pose {
                        translation_m: [0.0, -0.2, 0.0],
                        rpy_rad: [std::f64::consts::PI, 0.0, 0.0],
                    },
                },
                Grasp {
                    robot: "Puma_2".to_string(),
                    tool_from_object: Pose {
                        translation_m: [0.0, 0.2, 0.0],
                        rpy_rad: [std::f64::consts::PI, 0.0, 0.0],
                    },
                },
            ],
        }],
        clearance: None,
        planning: None,
    }
}

/// Inserting a bolt: compliance with set-points and TRACK, monitors and two
/// overall conditions, sensor values in RES; 4 samples, 2 joints per arm.
pub fn bolzen_einsetzen() -> ControllerProgram {
    let samples = [0.0, 0.004, 0.008, 0.01]
        .iter()
        .enumerate()
        .map(|(k, &t)| {
            let u = k as f64 / 3.0;
            let vel = if k == 0 || k == 3 { 0.0 } else { 0.25 };
            ControllerSampleBuilder::sample(
                t,
                vec![vec![0.25 * u, -1.25e-10], vec![-0.25 * u, 1.0 + 1e-3 * u]],
                vel,
            )
        })
        .collect();
    ControllerProgram {
        task: "Bolzen_einsetzen".to_string(),
        task_sha256: String::new(),
        robots: vec![
            robot("Puma_1", 0.5, "lefty_up_noflip", 2),
            robot("Puma_2", -0.5, "righty_down \"flip\"", 2),
        ],
        trajectory: Trajectory {
            rate_hz: 250.0,
            samples,
        },
        compliance: vec![Compliance {
            relation: "Einsetzen".to_string(),
            task_frame: "Passung".to_string(),
            set_points: vec![
                SetPoint {
                    dof: Dof::Tz,
                    op: CompareOp::Eq,
                    value: -10.0,
                },
                SetPoint {
                    dof: Dof::Rx,
                    op: CompareOp::Lt,
                    value: 0.5,
                },
            ],
            track: vec![Dof::Tx, Dof::Ty],
            mount: None,
        }],
        monitors: vec![
            Monitor {
                name: "Anschlag".to_string(),
                relation: "Einsetzen".to_string(),
                condition: "FORCE(TZ) < -15 N".to_string(),
            },
            Monitor {
                name: "Tiefe".to_string(),
                relation: "Einsetzen".to_string(),
                condition: "TZ < -0.02 m".to_string(),
            },
        ],
        conditions: vec![
            OverallCondition {
                name: "Eingesetzt".to_string(),
                expression: "Anschlag AND Tiefe".to_string(),
            },
            OverallCondition {
                name: "Verklemmt".to_string(),
                expression: "Anschlag AND NOT Tiefe".to_string(),
            },
        ],
        phases: vec![],
        result: ResultRecord {
            condition: "Eingesetzt".to_string(),
            relations: vec![RelationTransform {
                relation: "Einsetzen".to_string(),
                pose: Pose {
                    translation_m: [0.0, 0.0, -0.02],
                    rpy_rad: [0.0; 3],
                },
            }],
            sensors: vec![SensorValue {
                name: "Einsetzen_FORCE_TZ".to_string(),
                value: -15.0,
                unit: "N".to_string(),
            }],
        },
        statistics: PlanningStatistics {
            seed: 1,
            entries: vec![],
        },
        obstacles: vec![],
        objects: vec![],
        clearance: None,
        planning: None,
    }
}

/// The bolt driven into its hole as a guarded move: an approach followed
/// along the task's relations, then `SPEED(TZ) = 3 mm/s` until `STEHT_AN`
/// (at the latest after the guard), with a pressing force in the task frame
/// tied to Puma_1's tool; 5 samples, 2 joints per arm.
pub fn bolzen_guarded() -> ControllerProgram {
    let mut p = bolzen_einsetzen();
    p.task = "Bolzen_gefuehrt".to_string();
    p.trajectory.samples = [0.0, 0.004, 0.008, 2.008, 4.008]
        .iter()
        .enumerate()
        .map(|(k, &t)| {
            let u = k as f64 / 4.0;
            ControllerSampleBuilder::sample(
                t,
                vec![vec![0.25 * u, 0.5], vec![-0.25 * u, 1.0 - 1e-3 * u]],
                if k == 0 || k == 4 { 0.0 } else { 0.125 },
            )
        })
        .collect();
    p.compliance = vec![Compliance {
        relation: "Einsetzen".to_string(),
        task_frame: "Bolzen".to_string(),
        set_points: vec![SetPoint {
            dof: Dof::Tx,
            op: CompareOp::Eq,
            value: 0.0,
        }],
        track: vec![Dof::Rz],
        mount: Some(TaskFrameMount {
            robot: "Puma_1".to_string(),
            tcp_from_task_frame: Pose {
                translation_m: [0.0, 0.0, 0.04],
                rpy_rad: [0.0; 3],
            },
        }),
    }];
    p.monitors = vec![Monitor {
        name: "STEHT_AN".to_string(),
        relation: "Einsetzen".to_string(),
        condition: "FORCE(TZ) > 10 N".to_string(),
    }];
    p.conditions = vec![OverallCondition {
        name: "FERTIG".to_string(),
        expression: "STEHT_AN".to_string(),
    }];
    p.phases = vec![
        Phase {
            name: "Anfahren".to_string(),
            relation: "Einsetzen".to_string(),
            kind: PhaseKind::Determined,
            first_sample: 0,
            last_sample: 2,
        },
        Phase {
            name: "Einsetzen".to_string(),
            relation: "Einsetzen".to_string(),
            kind: PhaseKind::Guarded(GuardedMove {
                advanced: vec![
                    Advance {
                        dof: Dof::Tz,
                        speed: 0.003,
                        guard: 0.012,
                    },
                    Advance {
                        dof: Dof::Rz,
                        speed: -0.1,
                        guard: 0.4,
                    },
                ],
                until: vec!["STEHT_AN".to_string()],
            }),
            first_sample: 3,
            last_sample: 4,
        },
    ];
    p.result.condition = "FERTIG".to_string();
    p
}

/// Sample construction.
pub struct ControllerSampleBuilder;

impl ControllerSampleBuilder {
    /// A sample whose every joint velocity is `vel`.
    pub fn sample(time_s: f64, positions_rad: Vec<Vec<f64>>, vel: f64) -> Sample {
        let velocities_rad_s = positions_rad.iter().map(|q| vec![vel; q.len()]).collect();
        Sample {
            time_s,
            positions_rad,
            velocities_rad_s,
        }
    }
}
