//! The plain controller-program type: everything the emitters print, with no
//! syntax and no planner types. Units are SI (m, rad, s, N, Nm).

use serde::{Deserialize, Serialize};

use crate::CodegenError;

/// A rigid transform as `(TX, TY, TZ, RX, RY, RZ)`: translation in metres,
/// Paul's roll-pitch-yaw in radians, `T = Trans · Rot(z, RZ) · Rot(y, RY) · Rot(x, RX)`
/// (the convention of LANGUAGE.md).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// `(TX, TY, TZ)` (m).
    pub translation_m: [f64; 3],
    /// `(RX, RY, RZ)` (rad).
    pub rpy_rad: [f64; 3],
}

impl Pose {
    /// The six numbers in `(TX, TY, TZ, RX, RY, RZ)` order.
    pub fn to_array(&self) -> [f64; 6] {
        let [x, y, z] = self.translation_m;
        let [a, b, c] = self.rpy_rad;
        [x, y, z, a, b, c]
    }

    /// From `(TX, TY, TZ, RX, RY, RZ)`.
    pub fn from_array(v: [f64; 6]) -> Pose {
        Pose {
            translation_m: [v[0], v[1], v[2]],
            rpy_rad: [v[3], v[4], v[5]],
        }
    }
}

/// One joint of a robot, with the limits drawn in plots.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointSetup {
    /// Joint name (from the URDF).
    pub name: String,
    /// Lower position limit (rad); may be infinite for continuous joints.
    pub lower_rad: f64,
    /// Upper position limit (rad).
    pub upper_rad: f64,
    /// Velocity limit (rad/s).
    pub velocity_rad_s: f64,
    /// Acceleration limit (rad/s²).
    pub acceleration_rad_s2: f64,
}

/// One robot of the cell as the program uses it. The robot's index in
/// [`ControllerProgram::robots`] is its motion group minus one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotSetup {
    /// Robot name (an identifier of the task).
    pub name: String,
    /// Where the cell search path found the URDF: the file as it resolved it
    /// (a shipped robot as `robots/…`, relative to the repository root).
    pub urdf_path: String,
    /// Base pose in the world.
    pub world_from_base: Pose,
    /// Tool transform at the flange.
    pub flange_from_tool: Pose,
    /// The kinematic state chosen for the motion (e.g. `lefty_up_noflip`).
    pub kinematic_state: String,
    /// The joints, in order.
    pub joints: Vec<JointSetup>,
}

/// One controller sample of all robots.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Real time (s).
    pub time_s: f64,
    /// Joint positions per robot (rad), in robot and joint order.
    pub positions_rad: Vec<Vec<f64>>,
    /// Joint velocities per robot (rad/s).
    pub velocities_rad_s: Vec<Vec<f64>>,
}

/// The synchronous motion of all robots.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// Controller rate (Hz).
    pub rate_hz: f64,
    /// The samples, strictly increasing in time, first at 0.
    pub samples: Vec<Sample>,
}

/// A degree of freedom of a task frame (serialized by variant name, `Tx` … `Rz`).
pub use coplan_values::Dof;

/// A comparison operator (serialized by variant name, `Eq` … `Ge`).
pub use coplan_values::CompareOp;

/// A force (on `TX TY TZ`, N) or torque (on `RX RY RZ`, Nm) set-point or bound.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SetPoint {
    /// The DOF of the task frame; translational → `FORCE`, rotational → `TORQUE`.
    pub dof: Dof,
    /// `=` is a set-point, the others bounds.
    pub op: CompareOp,
    /// The value (N or Nm).
    pub value: f64,
}

/// The compliance settings of one relation (De Schutter's task frame).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Compliance {
    /// The relation.
    pub relation: String,
    /// The task frame the DOF refer to.
    pub task_frame: String,
    /// Force/torque set-points and bounds.
    pub set_points: Vec<SetPoint>,
    /// DOF that follow the geometric model (`TRACK`).
    pub track: Vec<Dof>,
    /// Where the task frame sits on a robot's tool, when the task's fixed
    /// relations tie it to one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mount: Option<crate::TaskFrameMount>,
}

/// A single termination condition, watched during the move.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Monitor {
    /// Its name.
    pub name: String,
    /// The relation it belongs to.
    pub relation: String,
    /// The sensor or geometric condition in a small printable form
    /// (`FORCE(TZ) < -5 N`, `DIST(a.ORIGIN, b.ORIGIN) < 0.002 m`); one line.
    pub condition: String,
}

/// An overall termination condition: a boolean expression over monitor names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OverallCondition {
    /// Its name, which the program reports as `tb` when it fires.
    pub name: String,
    /// `contact AND depth`, `NOT slip OR done` …; one line.
    pub expression: String,
}

/// The final transform of one relation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RelationTransform {
    /// The relation.
    pub relation: String,
    /// Its transform at the end of the task.
    pub pose: Pose,
}

/// A final sensor value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorValue {
    /// Name (`Bolzen.FORCE(TZ)`-like, an identifier here: `bolzen_force_tz`).
    pub name: String,
    /// The value (SI).
    pub value: f64,
    /// Its unit (`N`, `Nm`, `m`, `rad`).
    pub unit: String,
}

/// The result record `RES = (tb, T, si)` of thesis 4.5, as planned: the
/// condition name (`OK` when `T = 1` ends the task), the final transform of
/// every relation, the final sensor values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ResultRecord {
    /// `OK` or an overall condition's name.
    pub condition: String,
    /// Final transform of every relation.
    pub relations: Vec<RelationTransform>,
    /// Final sensor values.
    pub sensors: Vec<SensorValue>,
}

/// One planning figure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Statistic {
    /// Name (an identifier: `nodes`, `planning_time`).
    pub name: String,
    /// Value.
    pub value: f64,
    /// Unit (`s`, `1`, `m`).
    pub unit: String,
}

/// What the planner did that the samples do not show, for replays: the
/// formal time of every sample and the intermediate goal spaces the path
/// passes through.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PlanningRecord {
    /// The formal time `t` (0 at START, 1 at the end) of every sample, in
    /// sample order; empty when not known.
    pub formal_time: Vec<f64>,
    /// The intermediate goal spaces of the planner's path, in path order.
    pub goal_spaces: Vec<GoalSpaceRecord>,
}

/// One intermediate goal space (thesis 6.7.2) of the planner's path: the
/// object's world coordinates it fixes, the others free.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GoalSpaceRecord {
    /// `TX TY TZ` (m) and `RX RY RZ` (rad, Paul RPY) of the object in the
    /// world that the goal space fixes (with those the task fixes for the
    /// whole motion); `null` where it leaves the coordinate free.
    pub dofs: [Option<f64>; 6],
    /// The formal time the goal space fixes, if it fixes one.
    pub t: Option<f64>,
    /// Where the path arrives in it: the object's world pose.
    pub reached: Pose,
    /// The formal time of that arrival.
    pub reached_t: f64,
}

/// How the motion was planned.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PlanningStatistics {
    /// The planner's seed.
    pub seed: u64,
    /// Figures in the order the planner reports them.
    pub entries: Vec<Statistic>,
}

/// A collision shape.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Geometry {
    /// A box.
    Box {
        /// Half extents (m).
        half_extents_m: [f64; 3],
    },
    /// A sphere.
    Sphere {
        /// Radius (m).
        radius_m: f64,
    },
    /// A cylinder along its z axis.
    Cylinder {
        /// Radius (m).
        radius_m: f64,
        /// Half length (m).
        half_length_m: f64,
    },
    /// A mesh file.
    Mesh {
        /// Path as given by the cell.
        path: String,
        /// Scale per axis.
        scale: [f64; 3],
    },
}

/// A shape placed in its body's frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Shape {
    /// Pose of the shape in the body's frame.
    pub body_from_shape: Pose,
    /// The geometry.
    pub geometry: Geometry,
}

/// A fixed obstacle of the cell.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Obstacle {
    /// Name.
    pub name: String,
    /// Pose in the world.
    pub world_from_obstacle: Pose,
    /// Shapes.
    pub shapes: Vec<Shape>,
}

/// A named frame of an object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NamedFrame {
    /// Frame name.
    pub name: String,
    /// Its pose in the object's frame.
    pub object_from_frame: Pose,
}

/// How a robot holds an object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Grasp {
    /// The robot.
    pub robot: String,
    /// The object in the robot's tool frame.
    pub tool_from_object: Pose,
}

/// A manipulated object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObjectGeometry {
    /// Name.
    pub name: String,
    /// Pose in the world at the start of the task.
    pub world_from_object: Pose,
    /// Shapes.
    pub shapes: Vec<Shape>,
    /// Named frames.
    pub frames: Vec<NamedFrame>,
    /// Grasps (empty when no robot holds it).
    pub grasps: Vec<Grasp>,
}

/// A complete controller program for a cooperating pair (or more robots).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerProgram {
    /// The task's name.
    pub task: String,
    /// Hex SHA-256 of the task text the program was built from, so that
    /// `coplanc verify --task` can tell the program belongs to that task;
    /// empty in programs written before it was recorded.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub task_sha256: String,
    /// The robots; robot `i` moves in group `i + 1` along path `p{i+1}`.
    pub robots: Vec<RobotSetup>,
    /// The timed samples of all robots.
    pub trajectory: Trajectory,
    /// Compliance settings per relation.
    pub compliance: Vec<Compliance>,
    /// Single termination conditions.
    pub monitors: Vec<Monitor>,
    /// Overall termination conditions (`OK` for `T = 1` is implicit).
    pub conditions: Vec<OverallCondition>,
    /// The phases of the motion, covering the samples in order; empty for
    /// one planned motion over all samples (printed as before phases existed).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub phases: Vec<crate::Phase>,
    /// The planned result record.
    pub result: ResultRecord,
    /// Planning statistics.
    pub statistics: PlanningStatistics,
    /// Obstacles of the cell.
    pub obstacles: Vec<Obstacle>,
    /// Objects with geometry and grasps.
    pub objects: Vec<ObjectGeometry>,
    /// The smallest clearance over the samples, when the build measured it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clearance: Option<DeliveredClearance>,
    /// The formal time and the intermediate goal spaces, when the build
    /// recorded them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planning: Option<PlanningRecord>,
}

/// The smallest distance between any two bodies the planner keeps apart
/// (robot links, tools, the object, obstacles), over the program's samples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DeliveredClearance {
    /// The smallest distance between the real shapes (m).
    pub min_distance_m: f64,
    /// The guard layer the planner keeps between that pair (m); a smaller
    /// distance means the samples come closer than planned.
    pub guard_layer_m: f64,
    /// The two bodies.
    pub between: [String; 2],
    /// The time of the sample (s).
    pub time_s: f64,
}

/// True for an identifier of the task language: a letter or `_`, then
/// letters, digits, `_` (Unicode letters allowed: `Werkstück`).
pub fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_alphabetic() || c == '_')
        && chars.all(|c| c.is_alphanumeric() || c == '_')
}

pub(crate) fn name(what: &'static str, s: &str) -> Result<(), CodegenError> {
    if is_identifier(s) && s != "OK" {
        Ok(())
    } else {
        Err(CodegenError::InvalidName {
            what,
            name: s.to_string(),
        })
    }
}

fn line(what: &'static str, s: &str) -> Result<(), CodegenError> {
    if s.contains(['\n', '\r']) || s.trim().is_empty() {
        Err(CodegenError::InvalidText {
            what,
            text: s.to_string(),
        })
    } else {
        Ok(())
    }
}

fn text(what: &'static str, s: &str) -> Result<(), CodegenError> {
    if s.contains(['\n', '\r']) {
        Err(CodegenError::InvalidText {
            what,
            text: s.to_string(),
        })
    } else {
        Ok(())
    }
}

/// Units are printed as one word: letters, digits, `/`, `^`, `_`.
fn unit(what: &'static str, s: &str) -> Result<(), CodegenError> {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_alphanumeric() || matches!(c, '/' | '^' | '_'))
    {
        Ok(())
    } else {
        Err(CodegenError::InvalidText {
            what,
            text: s.to_string(),
        })
    }
}

fn finite(what: &'static str, sample: Option<usize>, v: &[f64]) -> Result<(), CodegenError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(CodegenError::NonFinite { what, sample })
    }
}

impl ControllerProgram {
    /// Checks what the emitters rely on: identifiers are identifiers, texts
    /// are single lines, every sample has every robot's joints, times start
    /// at 0 and increase, numbers are finite (joint position limits may be
    /// infinite).
    pub fn validate(&self) -> Result<(), CodegenError> {
        name("task name", &self.task)?;
        if self.robots.is_empty() {
            return Err(CodegenError::NoRobots);
        }
        for r in &self.robots {
            name("robot name", &r.name)?;
            text("URDF path", &r.urdf_path)?;
            line("kinematic state", &r.kinematic_state)?;
            finite("base pose", None, &r.world_from_base.to_array())?;
            finite("tool transform", None, &r.flange_from_tool.to_array())?;
            for j in &r.joints {
                name("joint name", &j.name)?;
                finite(
                    "joint velocity or acceleration limit",
                    None,
                    &[j.velocity_rad_s, j.acceleration_rad_s2],
                )?;
                if j.lower_rad.is_nan() || j.upper_rad.is_nan() {
                    return Err(CodegenError::NonFinite {
                        what: "joint position limit",
                        sample: None,
                    });
                }
            }
        }
        let t = &self.trajectory;
        if !(t.rate_hz.is_finite() && t.rate_hz > 0.0) {
            return Err(CodegenError::NonFinite {
                what: "controller rate",
                sample: None,
            });
        }
        if t.samples.is_empty() {
            return Err(CodegenError::NoSamples);
        }
        for (k, s) in t.samples.iter().enumerate() {
            finite("sample time", Some(k), &[s.time_s])?;
            if k == 0 && s.time_s != 0.0 {
                return Err(CodegenError::TimeNotIncreasing {
                    sample: 0,
                    previous_s: 0.0,
                    time_s: s.time_s,
                });
            }
            if k > 0 && s.time_s <= t.samples[k - 1].time_s {
                return Err(CodegenError::TimeNotIncreasing {
                    sample: k,
                    previous_s: t.samples[k - 1].time_s,
                    time_s: s.time_s,
                });
            }
            for (what, per_robot) in [
                ("positions", &s.positions_rad),
                ("velocities", &s.velocities_rad_s),
            ] {
                if per_robot.len() != self.robots.len() {
                    return Err(CodegenError::RobotCountMismatch {
                        sample: k,
                        what,
                        expected: self.robots.len(),
                        found: per_robot.len(),
                    });
                }
                for (r, v) in self.robots.iter().zip(per_robot) {
                    if v.len() != r.joints.len() {
                        return Err(CodegenError::JointCountMismatch {
                            sample: k,
                            what,
                            robot: r.name.clone(),
                            expected: r.joints.len(),
                            found: v.len(),
                        });
                    }
                    finite(what, Some(k), v)?;
                }
            }
        }
        for c in &self.compliance {
            name("relation name", &c.relation)?;
            name("task frame name", &c.task_frame)?;
            for p in &c.set_points {
                finite("set-point", None, &[p.value])?;
            }
        }
        for m in &self.monitors {
            name("monitor name", &m.name)?;
            name("relation name", &m.relation)?;
            line("monitor condition", &m.condition)?;
        }
        for c in &self.conditions {
            name("condition name", &c.name)?;
            line("condition expression", &c.expression)?;
        }
        if self.result.condition != "OK" {
            name("result condition", &self.result.condition)?;
        }
        for r in &self.result.relations {
            name("relation name", &r.relation)?;
            finite("final transform", None, &r.pose.to_array())?;
        }
        for s in &self.result.sensors {
            name("sensor name", &s.name)?;
            unit("sensor unit", &s.unit)?;
            finite("sensor value", None, &[s.value])?;
        }
        for s in &self.statistics.entries {
            name("statistic name", &s.name)?;
            unit("statistic unit", &s.unit)?;
            finite("statistic", None, &[s.value])?;
        }
        crate::phase::validate_phases(self)
    }
}
