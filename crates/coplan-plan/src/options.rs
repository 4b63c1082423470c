//! Planner parameters, the thesis's values as defaults, and the ablation
//! switches, grouped by the part of the planner they steer: the local
//! strategy ([`LocalOptions`]), the global strategy ([`GlobalOptions`]), the
//! path simplification ([`SimplificationOptions`]) and when planning stops
//! ([`Termination`]). Each group's `validate()` says which value is out of
//! its documented range.

use std::time::Duration;

use serde::Serialize;

use crate::result::ProblemError;

/// How the attractive potential is weighted (thesis 6.6.4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
pub enum Weighting {
    /// Adaptive weight `AG`: multiplied by `n` when the progress `f` of a step
    /// falls below `u`, divided by `n` when it exceeds `o`; the local planner
    /// gives up when `AG` exceeds `max`.
    Adaptive {
        /// Initial `AG`.
        initial: f64,
        /// Lower progress bound `u` (seed ≈ 0.6).
        lower_u: f64,
        /// Upper progress bound `o` (seed ≈ 0.9).
        upper_o: f64,
        /// Scaling factor `n` (seed ≈ 2).
        factor_n: f64,
        /// Largest admissible `AG`.
        max: f64,
    },
    /// A fixed weight `k` (ablation: `POT = k · POT_anziehend + POT_abstoßend`).
    Fixed(f64),
}

impl Weighting {
    /// The thesis's adaptive weighting: `u = 0.6`, `o = 0.9`, `n = 2`, start at 1,
    /// maximum 2^20.
    pub fn seed_adaptive() -> Self {
        Weighting::Adaptive {
            initial: 1.0,
            lower_u: 0.6,
            upper_o: 0.9,
            factor_n: 2.0,
            max: 1_048_576.0,
        }
    }
}

/// What the global strategy uses as intermediate goals (thesis 6.7.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[non_exhaustive]
pub enum GoalMode {
    /// Intermediate goal *spaces*: a random free configuration with its
    /// rotational DOF freed (the thesis's prototype).
    Spaces,
    /// Ablation: intermediate goal *configurations* (Glavina's random
    /// subgoals). The task's own goal is used as given.
    Configurations,
}

/// When planning stops without a solution. Any limit that is `None` is not
/// applied; with only `max_checks`/`max_local_plans` set the run is fully
/// deterministic.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Termination {
    /// Wall-clock budget.
    pub max_time: Option<Duration>,
    /// Budget of world queries (validity checks plus motion checks).
    pub max_checks: Option<u64>,
    /// Budget of local-planner calls.
    pub max_local_plans: Option<u64>,
}

impl Termination {
    /// Only a wall-clock budget.
    pub fn time(max: Duration) -> Self {
        Self {
            max_time: Some(max),
            max_checks: None,
            max_local_plans: None,
        }
    }

    /// Only a budget of world queries (deterministic).
    pub fn checks(max: u64) -> Self {
        Self {
            max_time: None,
            max_checks: Some(max),
            max_local_plans: None,
        }
    }

    /// Every budget is valid (a zero budget stops before the first run).
    pub fn validate(&self) -> Result<(), ProblemError> {
        Ok(())
    }
}

/// All planner parameters, by the part of the planner they steer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlannerOptions {
    /// The local strategy: steps, potential, sliding (thesis 6.6).
    pub local: LocalOptions,
    /// The global strategy: graphs and intermediate goal spaces (thesis 6.7).
    pub global: GlobalOptions,
    /// The shortcut simplification of a found path (beyond the thesis).
    pub simplification: SimplificationOptions,
    /// The budget.
    pub termination: Termination,
}

impl PlannerOptions {
    /// Checks every group; the error names the first value out of its range.
    pub fn validate(&self) -> Result<(), ProblemError> {
        self.local.validate()?;
        self.global.validate()?;
        self.simplification.validate()?;
        self.termination.validate()
    }
}

/// The local strategy's parameters (thesis 6.6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LocalOptions {
    /// Guard-layer thickness `d_schutz` (thesis 6.6.1): no point of the arms
    /// or the object moves farther on one step. Metres, `> 0`, finite;
    /// default 0.01.
    pub d_schutz_m: f64,
    /// Step scaling factor `k`, iterated until `d_max < d_schutz` (seed
    /// 6.6.1). Unitless, in `(0, 1)`; default 0.9.
    pub step_scale_k: f64,
    /// Weighting of the attractive potential (thesis 6.6.4); default the
    /// seed's adaptive weighting.
    pub weighting: Weighting,
    /// Factor on the joint-limit repulsion `Σ 1/(s(1−s))` (thesis 6.6.3).
    /// Unitless, `≥ 0`, finite; default 1.
    pub repulsion_weight: f64,
    /// Range constraints as potentials `weight / margin^k` (thesis 6.9);
    /// `None` (default) only rejects steps (thesis 6.6.6).
    pub range_potential: Option<RangePotential>,
    /// Sliding along obstacles (thesis 6.6.2, appendix D); `false` is an
    /// ablation. Default `true`.
    pub sliding: bool,
    /// Beyond the thesis: when no side step of the thesis's sliding is free, the
    /// colliding step with some of its coordinate groups (x, y, z, rotation)
    /// dropped, its time kept and at least a quarter of its pose part kept
    /// (a channel's free direction, such as straight up out of a box);
    /// `false` keeps the thesis's sliding alone. Default `true`.
    pub component_slides: bool,
    /// Beyond the thesis: after a sliding step, a step that collides is first
    /// answered by the same sliding step again (one check), the thesis's
    /// sliding only when that is not free or does not come closer. Default
    /// `true`.
    pub slide_continuation: bool,
    /// Boundary heuristic scale `n` (thesis 6.6.5). Unitless, in `(0, 1)`;
    /// default 0.8.
    pub boundary_scale: f64,
    /// Incremental gradient steps per guard-layer radius (thesis 6.6.5).
    /// Count, `≥ 1`; default 4.
    pub gradient_increments: usize,
    /// Bisection iterations that locate `q_m` before a sliding step (seed
    /// 6.6.2). Count, at most 30; default 6.
    pub bisection_iterations: usize,
    /// Largest number of re-weightings of `AG` for one step (thesis 6.6.4)
    /// before the step counts as a dead end. Count; default 12.
    pub max_weighting_retries: usize,
    /// Largest number of steps of one local-planner run. Count; default 4000.
    pub max_local_steps: usize,
    /// A local-planner run is a dead end after this many consecutive steps
    /// that bring it less than `d_schutz / 100` closer than its best so far
    /// (sliding along a wall across the way creeps; sliding inside a goal
    /// space's free coordinates needs room). Count; default 100.
    pub max_stagnant_steps: usize,
    /// A configuration within this metric distance of a goal space counts
    /// as arrived (after the final projection step it is 0). Metres, `≥ 0`,
    /// finite; default 1e-9.
    pub goal_tolerance_m: f64,
}

impl Default for LocalOptions {
    fn default() -> Self {
        Self {
            d_schutz_m: 0.01,
            step_scale_k: 0.9,
            weighting: Weighting::seed_adaptive(),
            repulsion_weight: 1.0,
            range_potential: None,
            sliding: true,
            component_slides: true,
            slide_continuation: true,
            boundary_scale: 0.8,
            gradient_increments: 4,
            bisection_iterations: 6,
            max_weighting_retries: 12,
            max_local_steps: 4000,
            max_stagnant_steps: 100,
            goal_tolerance_m: 1e-9,
        }
    }
}

impl LocalOptions {
    /// The guard layer and step factor as the step rule the planner walks by.
    pub fn step_rule(&self) -> crate::StepRule {
        crate::StepRule {
            d_schutz_m: self.d_schutz_m,
            step_scale_k: self.step_scale_k,
        }
    }

    /// Checks the documented ranges.
    pub fn validate(&self) -> Result<(), ProblemError> {
        positive("d_schutz_m", self.d_schutz_m)?;
        positive("step_scale_k", self.step_scale_k)?;
        if self.step_scale_k >= 1.0 {
            return Err(out_of_range("step_scale_k", self.step_scale_k, "< 1"));
        }
        if self.bisection_iterations > crate::local::MAX_BISECTION_ITERATIONS {
            return Err(out_of_range(
                "bisection_iterations",
                self.bisection_iterations as f64,
                "at most 30",
            ));
        }
        if !(self.boundary_scale > 0.0 && self.boundary_scale < 1.0) {
            return Err(out_of_range(
                "boundary_scale",
                self.boundary_scale,
                "in (0, 1)",
            ));
        }
        Ok(())
    }
}

/// The global strategy's parameters (thesis 6.7).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GlobalOptions {
    /// Intermediate goal spaces (default) or configurations (thesis 6.7.2).
    pub goal_mode: GoalMode,
    /// Number `N` of nearest goal spaces a new intermediate goal space is
    /// connected to (seed: 5–10). Count; default 6.
    pub nearest_n: usize,
    /// Beyond the thesis: a run towards a goal space starts only from a
    /// member of the other space that no time-monotone path of the graph
    /// already joins to a member of the target space (the run would add a
    /// node to a component the space already has); a job with no such
    /// member is dropped. `false` runs from the nearest untried member, as
    /// the thesis's connection to the `N` nearest spaces does. Default `true`.
    pub skip_connected_reaches: bool,
    /// Beyond the thesis: when the run that connects two components inside a
    /// goal space ends in a dead end, a *turning connection* is tried: a
    /// run into the target's values of the coordinates the space leaves
    /// open (an intermediate goal space's rotations) with the others free,
    /// so that the object may move aside to turn, then a run from there to
    /// the target. Default `true`.
    pub turning_connections: bool,
    /// Beyond the thesis: when a run towards a goal space that selects
    /// rotational DOF (the start, the task's goal) ends in a dead end whose
    /// rotation makes up at least 60 % of its distance from the space, a
    /// *turning reach* continues it: a run into the space's rotation with
    /// translation and time free, then a run into the space. Default `true`.
    pub turning_reaches: bool,
    /// Half of the intermediate goal spaces are sampled within this
    /// translational distance (per coordinate) of an earlier run's dead
    /// end; 0 samples all of them uniformly (the thesis's 6.7.2). Metres,
    /// `≥ 0`, finite; default 0.25.
    pub near_dead_end_m: f64,
    /// Once two components of one goal space failed to connect (a *meeting
    /// point*: both reach the space, but no local run joins them inside
    /// it), this share of the intermediate goal spaces is sampled within
    /// `near_dead_end_m` (per translational coordinate) of such a point
    /// instead; 0 switches it off (beyond the thesis). Share, in `[0, 1]`;
    /// default 0.5.
    pub near_meeting_share: f64,
    /// The graphs of the admissible planner states get local-planner runs
    /// in proportion to `((1 + e_min) / (1 + e))^x`, where `e` is the
    /// joint-limit repulsion at START in that state (above its minimum, 4
    /// per joint) and `e_min` the smallest over the states: a state that
    /// starts with joints nearer their limits gets fewer runs (at least a
    /// fiftieth of the best one's). 0 gives every state the same share, the
    /// seed's round robin (6.7.3). Exponent `x`, `≥ 0`, finite; default 8.
    pub state_share_exponent: f64,
    /// Random configurations tried per intermediate goal space. Count;
    /// default 10 000.
    pub sample_attempts: usize,
}

impl Default for GlobalOptions {
    fn default() -> Self {
        Self {
            goal_mode: GoalMode::Spaces,
            nearest_n: 6,
            skip_connected_reaches: true,
            turning_connections: true,
            turning_reaches: true,
            near_dead_end_m: 0.25,
            near_meeting_share: 0.5,
            state_share_exponent: 8.0,
            sample_attempts: 10_000,
        }
    }
}

impl GlobalOptions {
    /// Checks the documented ranges.
    pub fn validate(&self) -> Result<(), ProblemError> {
        if !(self.state_share_exponent >= 0.0 && self.state_share_exponent.is_finite()) {
            return Err(out_of_range(
                "state_share_exponent",
                self.state_share_exponent,
                ">= 0 and finite",
            ));
        }
        if !(0.0..=1.0).contains(&self.near_meeting_share) {
            return Err(out_of_range(
                "near_meeting_share",
                self.near_meeting_share,
                "in [0, 1]",
            ));
        }
        Ok(())
    }
}

/// Largest [`SimplificationOptions::shortcut_split_depth`] (the halving
/// recurses that deep at most).
pub const MAX_SPLIT_DEPTH: usize = 32;

/// The parameters of the shortcut simplification of a found path (beyond the
/// seed): shortcuts by halving, then random shortcuts, keeping the guard
/// layer, the joint margins and time monotonicity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SimplificationOptions {
    /// Whether a found path is simplified at all; `false` returns it as
    /// found. Default `true`.
    pub post_process: bool,
    /// Levels of the deterministic halving before the random shortcuts: the
    /// whole path is tried as one straight line, where that fails its two
    /// halves by arc length, and so on down to this many levels (at most
    /// `2^depth − 1` lines; 0 skips the pass). Levels, at most
    /// [`MAX_SPLIT_DEPTH`]; default 6.
    pub shortcut_split_depth: usize,
    /// Number of random shortcut attempts after the halving. Only draws
    /// whose line could gain its share (`shortcut_min_gain`) are counted;
    /// the others are drawn again, up to 16 draws per attempt. The two ends
    /// are drawn uniformly by arc length. Count; default 128.
    pub shortcut_attempts: usize,
    /// A shortcut is taken only when it shortens the stretch it replaces by
    /// at least this fraction (0 takes every gain); most attempts gain
    /// very little and would still walk their line. Fraction, in `[0, 1)`;
    /// default 0.01.
    pub shortcut_min_gain: f64,
    /// The samples a shortcut inserts keep at least this share of every
    /// joint's range from its limits (or as much as the nearer end of the
    /// line has): the controller's joint path between two samples may bulge
    /// beyond them. Share of the joint range, in `[0, 0.5)`; default 0.005
    /// (1° of the PUMA's wrist joint 5).
    pub shortcut_joint_margin: f64,
}

impl Default for SimplificationOptions {
    fn default() -> Self {
        Self {
            post_process: true,
            shortcut_split_depth: 6,
            shortcut_attempts: 128,
            shortcut_min_gain: 0.01,
            shortcut_joint_margin: 0.005,
        }
    }
}

impl SimplificationOptions {
    /// Checks the documented ranges.
    pub fn validate(&self) -> Result<(), ProblemError> {
        if !(self.shortcut_min_gain >= 0.0 && self.shortcut_min_gain < 1.0) {
            return Err(out_of_range(
                "shortcut_min_gain",
                self.shortcut_min_gain,
                "in [0, 1)",
            ));
        }
        if !(self.shortcut_joint_margin >= 0.0 && self.shortcut_joint_margin < 0.5) {
            return Err(out_of_range(
                "shortcut_joint_margin",
                self.shortcut_joint_margin,
                "in [0, 0.5)",
            ));
        }
        if self.shortcut_split_depth > MAX_SPLIT_DEPTH {
            return Err(out_of_range(
                "shortcut_split_depth",
                self.shortcut_split_depth as f64,
                "at most 32",
            ));
        }
        Ok(())
    }
}

/// Range constraints as potentials (thesis 6.9).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RangePotential {
    /// Weight of each `1/margin^k` term.
    pub weight: f64,
    /// Exponent `k > 0`.
    pub exponent: f64,
}

impl Default for PlannerOptions {
    fn default() -> Self {
        Self {
            local: LocalOptions::default(),
            global: GlobalOptions::default(),
            simplification: SimplificationOptions::default(),
            termination: Termination::time(Duration::from_secs(10)),
        }
    }
}

fn out_of_range(name: &'static str, value: f64, expected: &'static str) -> ProblemError {
    ProblemError::InvalidOption {
        name,
        value,
        expected,
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), ProblemError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(out_of_range(name, value, "> 0 and finite"))
    }
}
