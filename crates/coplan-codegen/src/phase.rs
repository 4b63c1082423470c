//! The program's motion in phases: which samples the planner searched, which
//! follow the task's relations, and which are a guarded move whose end the
//! controller decides at run time; and where a compliance entry's task frame
//! sits on a robot's tool.
//!
//! A program without phases (`phases` empty) is one planned motion over all
//! samples and is printed exactly as before phases existed.

use serde::{Deserialize, Serialize};

use crate::{CodegenError, ControllerProgram, Dof, Pose};

/// How the samples of a phase are given.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum PhaseKind {
    /// Planned: the samples are the planner's collision-free path.
    Free,
    /// Followed: the task's relations give the motion for every t, the
    /// samples are its inverse kinematics.
    Determined,
    /// A guarded move: some DOF advance at a speed, and the controller ends
    /// the move at run time when a monitor holds, at the latest at the guard.
    Guarded(GuardedMove),
}

/// What a guarded phase advances and what ends it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GuardedMove {
    /// The advancing DOF of the phase's relation, in DOF order.
    pub advanced: Vec<Advance>,
    /// The monitors ([`crate::Monitor::name`]) whose holding ends the phase
    /// early; empty when only the guard ends it.
    pub until: Vec<String>,
}

/// One DOF of a guarded move: `SPEED(dof) = speed` in the relation's source frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Advance {
    /// The DOF.
    pub dof: Dof,
    /// Its speed (m/s on `TX TY TZ`, rad/s on `RX RY RZ`), signed.
    pub speed: f64,
    /// How far the nominal samples advance it (m or rad, not negative): the
    /// bound at which the controller stops the move when no monitor has held.
    pub guard: f64,
}

/// A run of consecutive samples with one way of moving.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Phase {
    /// Its name (an identifier, unique among the phases).
    pub name: String,
    /// The relation whose constraints give the motion.
    pub relation: String,
    /// Planned, followed or guarded.
    pub kind: PhaseKind,
    /// Index of its first sample.
    pub first_sample: usize,
    /// Index of its last sample (inclusive); the next phase starts after it.
    pub last_sample: usize,
}

impl Phase {
    /// True for a guarded move.
    pub fn is_guarded(&self) -> bool {
        matches!(self.kind, PhaseKind::Guarded(_))
    }

    /// The guarded move, when it is one.
    pub fn guarded(&self) -> Option<&GuardedMove> {
        match &self.kind {
            PhaseKind::Guarded(g) => Some(g),
            _ => None,
        }
    }

    /// The kind's keyword in RAIL (`FREE`, `DETERMINED`, `GUARDED`).
    pub fn keyword(&self) -> &'static str {
        match self.kind {
            PhaseKind::Free => "FREE",
            PhaseKind::Determined => "DETERMINED",
            PhaseKind::Guarded(_) => "GUARDED",
        }
    }
}

/// Where a compliance entry's task frame sits on a robot: rigidly on its tool
/// centre point, as the task's fixed relations give it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskFrameMount {
    /// The robot whose tool carries the task frame.
    pub robot: String,
    /// The task frame in the robot's tool frame.
    pub tcp_from_task_frame: Pose,
}

impl ControllerProgram {
    /// The index of the phase that sample `k` belongs to; `None` when the
    /// program has no phases.
    pub fn phase_of_sample(&self, k: usize) -> Option<usize> {
        self.phases
            .iter()
            .position(|p| p.first_sample <= k && k <= p.last_sample)
    }

    /// True when some sample lies in a guarded phase.
    pub fn has_guarded_phase(&self) -> bool {
        self.phases.iter().any(Phase::is_guarded)
    }
}

fn phase_error(phase: &str, message: impl Into<String>) -> CodegenError {
    CodegenError::InvalidPhase {
        phase: phase.to_string(),
        message: message.into(),
    }
}

/// The phases cover the samples in order, one after the other; their names
/// are identifiers, unique; a guarded move's numbers are finite and its
/// `until` names monitors of the program.
pub(crate) fn validate_phases(program: &ControllerProgram) -> Result<(), CodegenError> {
    let samples = program.trajectory.samples.len();
    let mut next = 0;
    for (i, p) in program.phases.iter().enumerate() {
        crate::model::name("phase name", &p.name)?;
        crate::model::name("relation name", &p.relation)?;
        if program.phases[..i].iter().any(|q| q.name == p.name) {
            return Err(phase_error(&p.name, "two phases have this name"));
        }
        if p.first_sample != next || p.last_sample < p.first_sample {
            return Err(phase_error(
                &p.name,
                format!(
                    "covers samples {}..={}; it must start at sample {next} and not end before it starts",
                    p.first_sample, p.last_sample
                ),
            ));
        }
        next = p.last_sample + 1;
        if let Some(g) = p.guarded() {
            validate_guarded(program, &p.name, g)?;
        }
    }
    if !program.phases.is_empty() && next != samples {
        return Err(phase_error(
            &program.phases[program.phases.len() - 1].name,
            format!(
                "the phases end at sample {}, the program has {samples}",
                next
            ),
        ));
    }
    for c in &program.compliance {
        if let Some(m) = &c.mount {
            if !program.robots.iter().any(|r| r.name == m.robot) {
                return Err(CodegenError::UnknownName {
                    what: "robot of a task frame",
                    name: m.robot.clone(),
                });
            }
            if m.tcp_from_task_frame
                .to_array()
                .iter()
                .any(|x| !x.is_finite())
            {
                return Err(CodegenError::NonFinite {
                    what: "task frame pose",
                    sample: None,
                });
            }
        }
    }
    Ok(())
}

fn validate_guarded(
    program: &ControllerProgram,
    phase: &str,
    g: &GuardedMove,
) -> Result<(), CodegenError> {
    if g.advanced.is_empty() {
        return Err(phase_error(phase, "a guarded move advances no DOF"));
    }
    for a in &g.advanced {
        if !(a.speed.is_finite() && a.guard.is_finite() && a.guard >= 0.0) {
            return Err(phase_error(
                phase,
                format!(
                    "{}: the speed must be finite and the guard finite and not negative",
                    a.dof
                ),
            ));
        }
    }
    for m in &g.until {
        if !program.monitors.iter().any(|x| x.name == *m) {
            return Err(CodegenError::UnknownName {
                what: "monitor of a guarded move",
                name: m.clone(),
            });
        }
    }
    Ok(())
}
