//! The planning problem, the outcome and the statistics (the figures of seed
//! 6.8).

use serde::Serialize;

use crate::goal::GoalSpace;
use crate::space::{COORDS, Config, Coordinate, KinematicStateIndex, StateSpace};

/// A planning problem: space, start, goal space and the composite kinematic
/// states the planner may use.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Problem {
    /// The configuration space (value and range constraints).
    pub space: StateSpace,
    /// The start configuration (usually at `t = 0`).
    pub start: Config,
    /// The goal space (a configuration, or e.g. "any configuration at t = 1").
    pub goal: GoalSpace,
    /// Candidate composite kinematic states; the admissible ones are those in
    /// which the start (and a goal configuration) is valid (thesis 6.7.3).
    pub states: Vec<KinematicStateIndex>,
}

/// A problem the planner refuses before any world query.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ProblemError {
    /// No composite kinematic state was given.
    #[error("no composite kinematic state to plan in")]
    NoKinematicStates,
    /// A coordinate of the start or goal, or a parameter, is not finite.
    #[error("`{what}` is not finite")]
    NonFinite {
        /// What is not finite.
        what: String,
    },
    /// A planner parameter is out of its range.
    #[error("option `{name}` = {value} is out of range ({expected})")]
    InvalidOption {
        /// Option name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is expected.
        expected: &'static str,
    },
    /// The start violates a value constraint.
    #[error("start has {coordinate:?} = {start}, but a value constraint fixes it to {fixed}")]
    StartContradictsValue {
        /// The coordinate.
        coordinate: Coordinate,
        /// The start's value.
        start: f64,
        /// The constraint's value.
        fixed: f64,
    },
    /// The goal selects a value that contradicts a value constraint.
    #[error("goal requires {coordinate:?} = {goal}, but a value constraint fixes it to {fixed}")]
    GoalContradictsValue {
        /// The coordinate.
        coordinate: Coordinate,
        /// The goal's value.
        goal: f64,
        /// The constraint's value.
        fixed: f64,
    },
    /// The start violates a range constraint.
    #[error("start violates the range constraint on {coordinate:?}")]
    StartOutsideRange {
        /// The constrained coordinate.
        coordinate: Coordinate,
    },
    /// The goal configuration violates a range constraint.
    #[error("goal violates the range constraint on {coordinate:?}")]
    GoalOutsideRange {
        /// The constrained coordinate.
        coordinate: Coordinate,
    },
    /// The start violates a margin constraint (thesis 6.9).
    #[error("start violates the range constraint `{constraint}`")]
    StartOutsideRegion {
        /// The constraint's name.
        constraint: String,
    },
    /// The goal configuration violates a margin constraint (thesis 6.9).
    #[error("goal violates the range constraint `{constraint}`")]
    GoalOutsideRegion {
        /// The constraint's name.
        constraint: String,
    },
    /// The goal's formal time lies before the start's (time never runs backwards).
    #[error("goal time {goal_t} lies before start time {start_t}")]
    GoalBeforeStart {
        /// Start time.
        start_t: f64,
        /// Goal time.
        goal_t: f64,
    },
    /// Formal time outside `[0, 1]`.
    #[error("formal time {t} outside [0, 1]")]
    TimeOutOfRange {
        /// The time.
        t: f64,
    },
}

/// A found path: configurations with their formal time, one composite
/// kinematic state for the whole path (no state changes, thesis 6.7.3).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Path {
    /// The composite kinematic state of the path.
    pub state: KinematicStateIndex,
    /// The configurations; `t` never decreases and no point moves more than
    /// `d_schutz` between neighbours (as measured by the world).
    pub configs: Vec<Config>,
    /// The intermediate goal spaces the path found by the search passes
    /// through, in path order (simplification keeps them as they were).
    pub goal_spaces: Vec<PassedGoalSpace>,
}

/// An intermediate goal space (thesis 6.7.2) a found path passes through.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PassedGoalSpace {
    /// The goal space.
    pub goal: GoalSpace,
    /// The configuration at which the search's path arrives in it (its
    /// formal time that of the path, also for a time-independent problem).
    pub reached: Config,
}

impl Path {
    /// Length in the configuration metric of `space`, metres.
    pub fn length_m(&self, space: &StateSpace) -> f64 {
        self.configs
            .windows(2)
            .map(|w| space.distance(&w[0], &w[1]))
            .sum()
    }
}

/// How planning ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub enum PlanStatus<R> {
    /// A path was found ([`PlanResult::path`]).
    Solved,
    /// The start is invalid in every candidate kinematic state; the world's
    /// reason per state.
    StartInvalid {
        /// `(state, reason)` for every candidate state.
        reasons: Vec<(KinematicStateIndex, R)>,
    },
    /// The goal configuration is invalid in every state in which the start is
    /// valid; the world's reason per such state.
    GoalInvalid {
        /// `(state, reason)` for every state with a valid start.
        reasons: Vec<(KinematicStateIndex, R)>,
    },
    /// The budget ran out.
    BudgetExhausted {
        /// Smallest distance to the goal space (metric, m) of a configuration
        /// reached from the start by a time-monotone path.
        best_distance_to_goal_m: f64,
        /// Intermediate goal spaces generated.
        intermediate_goal_spaces: u64,
        /// Validity checks spent.
        validity_checks: u64,
        /// Motion (guard-layer) checks spent.
        motion_checks: u64,
    },
    /// The cancellation flag was set.
    Cancelled,
}

impl<R> PlanStatus<R> {
    /// The status as the JSON outputs spell it (`solved`, `start-invalid`,
    /// `goal-invalid`, `budget-exhausted`, `cancelled`).
    pub fn name(&self) -> &'static str {
        match self {
            PlanStatus::Solved => "solved",
            PlanStatus::StartInvalid { .. } => "start-invalid",
            PlanStatus::GoalInvalid { .. } => "goal-invalid",
            PlanStatus::BudgetExhausted { .. } => "budget-exhausted",
            PlanStatus::Cancelled => "cancelled",
        }
    }
}

/// Planner statistics (the thesis's figures of 6.8 and more).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct PlanStats {
    /// Wall-clock planning time, seconds.
    pub planning_time_s: f64,
    /// Validity checks ([`crate::ValidityChecker::is_valid`] calls).
    pub validity_checks: u64,
    /// Motion checks ([`crate::MotionValidator::max_displacement_m`] calls).
    pub motion_checks: u64,
    /// Potential evaluations ([`crate::JointLimits::normalized_joints`] calls).
    pub potential_evaluations: u64,
    /// Steps rejected by range constraints before a validity check.
    pub range_rejections: u64,
    /// Local-planner runs.
    pub local_plans: u64,
    /// Local-planner runs that arrived.
    pub local_plans_arrived: u64,
    /// Sliding steps taken.
    pub sliding_steps: u64,
    /// Of the sliding steps, those that dropped coordinate groups of the
    /// colliding step ([`crate::LocalOptions::component_slides`]).
    pub component_slides: u64,
    /// Of the sliding steps, those that repeated the last sliding step
    /// ([`crate::LocalOptions::slide_continuation`]).
    pub continued_slides: u64,
    /// Chains of continued slides given up because the thesis's sliding had
    /// no free side step where they ended (the run went back to where the
    /// chain began).
    pub slide_backtracks: u64,
    /// Intermediate goal spaces generated (all kinematic states).
    pub intermediate_goal_spaces: u64,
    /// Failed connections of two components inside one goal space (the
    /// meeting points of [`crate::GlobalOptions::near_meeting_share`]).
    pub meeting_points: u64,
    /// Turning connections tried after a failed connection inside a goal
    /// space ([`crate::GlobalOptions::turning_connections`]).
    pub turning_connections: u64,
    /// Of those, the ones that joined the two components.
    pub turning_connections_joined: u64,
    /// Turning reaches tried after a dead end mostly a rotation away from
    /// its goal space ([`crate::GlobalOptions::turning_reaches`]).
    pub turning_reaches: u64,
    /// Of those, the ones that arrived in the goal space.
    pub turning_reaches_arrived: u64,
    /// Intermediate goal spaces sampled near a meeting point (included in
    /// `intermediate_goal_spaces`).
    pub near_meeting_samples: u64,
    /// Graph nodes (start, goal, arrival configurations; all states).
    pub nodes: u64,
    /// Graph edges (local paths; all states).
    pub edges: u64,
    /// Admissible composite kinematic states worked on.
    pub admissible_states: Vec<KinematicStateIndex>,
    /// Per admissible state (same order): the share of the local-planner
    /// runs its graph gets ([`crate::GlobalOptions::state_share_exponent`]).
    pub state_shares: Vec<f64>,
    /// Per admissible state (same order): the turns its graph was worked
    /// (one local-planner run each, the last perhaps cut short).
    pub state_turns: Vec<u64>,
    /// Path length before post-processing, metric metres.
    pub raw_path_length_m: f64,
    /// Path length returned, metric metres.
    pub path_length_m: f64,
    /// Number of configurations of the returned path.
    pub path_configs: u64,
    /// Checks spent by post-processing (included in the totals).
    pub post_process_checks: u64,
    /// Wall-clock time of post-processing, seconds (included in
    /// `planning_time_s`; the search alone, the thesis's planner, took the
    /// difference).
    pub post_process_time_s: f64,
    /// The checks of the totals by the phase that spent them.
    pub phase_checks: PhaseChecks,
}

/// Validity and motion checks spent by one phase of a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Checks {
    /// Validity checks.
    pub validity: u64,
    /// Motion (guard-layer) checks.
    pub motion: u64,
}

/// The checks of a run by the phase that spent them (they add up to
/// [`PlanStats::validity_checks`] and [`PlanStats::motion_checks`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct PhaseChecks {
    /// Start and goal in every candidate kinematic state.
    pub states: Checks,
    /// Random configurations tried for intermediate goal spaces.
    pub sampling: Checks,
    /// Local-planner runs towards a goal space (turning reaches included),
    /// their sliding steps excepted.
    pub reaches: Checks,
    /// Local-planner runs that connect two components inside a goal space
    /// (turning connections included), their sliding steps excepted.
    pub connections: Checks,
    /// Sliding steps of every local-planner run (bisection and side steps).
    pub slides: Checks,
    /// Post-processing: the probes of the halving pass.
    pub halving: Checks,
    /// Post-processing: the probes of the random shortcuts.
    pub shortcuts: Checks,
    /// Post-processing: the walks of the lines taken on their probes.
    pub walks: Checks,
}

/// The phase of a run that the next checks are counted for
/// ([`PhaseChecks`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) enum Phase {
    #[default]
    States,
    Sampling,
    Reaches,
    Connections,
    Slides,
    Halving,
    Shortcuts,
    Walks,
}

impl PhaseChecks {
    /// The counters of `phase`.
    pub(crate) fn of(&mut self, phase: Phase) -> &mut Checks {
        match phase {
            Phase::States => &mut self.states,
            Phase::Sampling => &mut self.sampling,
            Phase::Reaches => &mut self.reaches,
            Phase::Connections => &mut self.connections,
            Phase::Slides => &mut self.slides,
            Phase::Halving => &mut self.halving,
            Phase::Shortcuts => &mut self.shortcuts,
            Phase::Walks => &mut self.walks,
        }
    }

    /// The phases by name, in run order.
    pub fn named(&self) -> [(&'static str, Checks); 8] {
        [
            ("states", self.states),
            ("sampling", self.sampling),
            ("reaches", self.reaches),
            ("connections", self.connections),
            ("slides", self.slides),
            ("halving", self.halving),
            ("shortcuts", self.shortcuts),
            ("walks", self.walks),
        ]
    }
}

/// The planner's answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanResult<R> {
    /// How planning ended.
    pub status: PlanStatus<R>,
    /// The path when [`PlanStatus::Solved`].
    pub path: Option<Path>,
    /// Statistics.
    pub stats: PlanStats,
}

impl Problem {
    /// Checks the problem for contradictions that need no world query, and
    /// its space ([`StateSpace::validate`]).
    pub fn validate(&self) -> Result<(), ProblemError> {
        if self.states.is_empty() {
            return Err(ProblemError::NoKinematicStates);
        }
        if !self.start.is_finite() {
            return Err(ProblemError::NonFinite {
                what: "start".into(),
            });
        }
        if self.goal.values.iter().flatten().any(|v| !v.is_finite()) {
            return Err(ProblemError::NonFinite {
                what: "goal".into(),
            });
        }
        if !(0.0..=1.0).contains(&self.start.t) {
            return Err(ProblemError::TimeOutOfRange { t: self.start.t });
        }
        if let Some(t) = self.goal.time() {
            if !(0.0..=1.0).contains(&t) {
                return Err(ProblemError::TimeOutOfRange { t });
            }
            if t < self.start.t {
                return Err(ProblemError::GoalBeforeStart {
                    start_t: self.start.t,
                    goal_t: t,
                });
            }
        }
        for (i, f) in self.space.fixed.iter().enumerate() {
            let Some(fixed) = *f else { continue };
            let coordinate = Coordinate::Pose(crate::space::Dof::ALL[i]);
            if (self.start.pose[i] - fixed).abs() > 1e-9 {
                return Err(ProblemError::StartContradictsValue {
                    coordinate,
                    start: self.start.pose[i],
                    fixed,
                });
            }
            if let Some(goal) = self.goal.values[i] {
                if (goal - fixed).abs() > 1e-9 {
                    return Err(ProblemError::GoalContradictsValue {
                        coordinate,
                        goal,
                        fixed,
                    });
                }
            }
        }
        if let Some(r) = self.space.ranges.iter().find(|r| !r.holds(&self.start)) {
            return Err(ProblemError::StartOutsideRange {
                coordinate: r.coordinate,
            });
        }
        if let Some(m) = self.space.violated_margin(&self.start) {
            return Err(ProblemError::StartOutsideRegion {
                constraint: m.name.clone(),
            });
        }
        if self.goal.is_configuration(&self.space) {
            let g = self.goal.project(&self.space, &self.start);
            if let Some(r) = self.space.ranges.iter().find(|r| !r.holds(&g)) {
                return Err(ProblemError::GoalOutsideRange {
                    coordinate: r.coordinate,
                });
            }
            if let Some(m) = self.space.violated_margin(&g) {
                return Err(ProblemError::GoalOutsideRegion {
                    constraint: m.name.clone(),
                });
            }
        }
        debug_assert_eq!(self.goal.values.len(), COORDS);
        self.space.validate()
    }
}
