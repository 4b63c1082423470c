//! Planner parameters, the seed's values as defaults, and the ablation
//! switches.

use std::time::Duration;

use serde::Serialize;

/// How the attractive potential is weighted (seed 6.6.4).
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
    /// The seed's adaptive weighting: `u = 0.6`, `o = 0.9`, `n = 2`, start at 1,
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

/// What the global strategy uses as intermediate goals (seed 6.7.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[non_exhaustive]
pub enum GoalMode {
    /// Intermediate goal *spaces*: a random free configuration with its
    /// rotational DOF freed (the seed's prototype).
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
}

/// All planner parameters.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlannerOptions {
    /// Guard-layer thickness `d_schutz`, metres (seed 6.6.1).
    pub d_schutz_m: f64,
    /// Step scaling factor `k < 1` iterated until `d_max < d_schutz` (seed 0.9).
    pub step_scale_k: f64,
    /// Weighting of the attractive potential.
    pub weighting: Weighting,
    /// Factor on the joint-limit repulsion `Σ 1/(s(1−s))`.
    pub repulsion_weight: f64,
    /// Range constraints as potentials `weight / margin^k` (seed 6.9); `None`
    /// only rejects steps (seed 6.6.6).
    pub range_potential: Option<RangePotential>,
    /// Sliding along obstacles (seed 6.6.2, appendix D); `false` is an ablation.
    pub sliding: bool,
    /// Beyond the seed: when no side step of the seed's sliding is free, the
    /// colliding step with some of its coordinate groups (x, y, z, rotation)
    /// dropped, its time kept and at least a quarter of its pose part kept
    /// (a channel's free direction, such as straight up out of a box);
    /// `false` keeps the seed's sliding alone.
    pub component_slides: bool,
    /// Intermediate goal spaces or configurations.
    pub goal_mode: GoalMode,
    /// Number `N` of nearest goal spaces a new intermediate goal space is
    /// connected to (seed 5–10).
    pub nearest_n: usize,
    /// Beyond the seed: a run towards a goal space starts only from a
    /// member of the other space that no time-monotone path of the graph
    /// already joins to a member of the target space (the run would add a
    /// node to a component the space already has); a job with no such
    /// member is dropped. `false` runs from the nearest untried member, as
    /// the seed's connection to the `N` nearest spaces does.
    pub skip_connected_reaches: bool,
    /// Beyond the seed: when the run that connects two components inside a
    /// goal space ends in a dead end, a *turning connection* is tried: a
    /// run into the target's values of the coordinates the space leaves
    /// open (an intermediate goal space's rotations) with the others free,
    /// so that the object may move aside to turn, then a run from there to
    /// the target. On TRANSPORT the block can turn from about 80° back to
    /// 0° only about 0.3 m aside from where the two components meet.
    pub turning_connections: bool,
    /// Beyond the seed: when a run towards a goal space that selects
    /// rotational DOF (the start, the task's goal) ends in a dead end whose
    /// rotation makes up at least 60 % of its distance from the space, a
    /// *turning reach* continues it: a run into the space's rotation with
    /// translation and time free, then a run into the space. On TRANSPORT
    /// the joined ones had shares of 0.69–0.89 and the others 0.03–0.47;
    /// on KISTE all stayed below 0.56 and none of those tried joined.
    pub turning_reaches: bool,
    /// Shortcut post-processing (beyond the seed): shortcuts by halving,
    /// then random shortcuts (see `shortcut_split_depth`,
    /// `shortcut_attempts`); `false` returns the path as found.
    pub post_process: bool,
    /// Levels of the deterministic halving before the random shortcuts: the
    /// whole path is tried as one straight line, where that fails its two
    /// halves by arc length, and so on down to this many levels (at most
    /// `2^depth − 1` lines; 0 skips the pass, at most 32). Default 6: over
    /// seeds 0–5 together with the other defaults PLATTE's programs took
    /// 23.1 s instead of 25.8 s and KISTE's 10.4 s instead of 12.6 s; 4
    /// levels left PLATTE at 25.0 s, 8 spent more checks for no shorter
    /// programs.
    pub shortcut_split_depth: usize,
    /// Number of random shortcut attempts after the halving. Only draws
    /// whose line could gain its share (`shortcut_min_gain`) are counted;
    /// the others are drawn again, up to 16 draws per attempt. The two ends
    /// are drawn uniformly by arc length.
    pub shortcut_attempts: usize,
    /// A shortcut is taken only when it shortens the stretch it replaces
    /// by at least this fraction (default 1 %; 0 takes every gain). On
    /// STANGE most attempts gained less than 0.1 % and still walked their
    /// line: with 1 % the median of all checks fell from 19 322 to 11 563
    /// over seeds 0–11 (the post-processing's share by about 60 %) and the
    /// paths grew by 0.6 %; the built programs' durations over seeds 0–5
    /// changed by −0.7 % (STANGE), +5.7 % (STANGE_TISCH), +1.0 % (PLATTE)
    /// and −3.4 % (KISTE, seeds 0–4).
    pub shortcut_min_gain: f64,
    /// The samples a shortcut inserts keep at least this share of every
    /// joint's range from its limits (or as much as the nearer end of the
    /// line has), in `[0, 0.5)`; default 0.005 (1° of the PUMA's wrist
    /// joint 5). The controller's joint path between two samples may bulge
    /// beyond them: a shortcut along the limit left PLATTE's joint 5 0.3°
    /// outside it between samples, and the build refused the program.
    pub shortcut_joint_margin: f64,
    /// Boundary heuristic scale (seed 6.6.5, `n ≈ 0.8`).
    pub boundary_scale: f64,
    /// Incremental gradient steps per guard-layer radius (seed 6.6.5).
    pub gradient_increments: usize,
    /// Beyond the seed: after a sliding step, a step that collides is first
    /// answered by the same sliding step again (one check), the seed's
    /// sliding only when that is not free or does not come closer.
    pub slide_continuation: bool,
    /// Bisection iterations that locate `q_m` before a sliding step.
    pub bisection_iterations: usize,
    /// Largest number of re-weightings of `AG` for one step (seed 6.6.4)
    /// before the step counts as a dead end.
    pub max_weighting_retries: usize,
    /// Largest number of steps of one local-planner run.
    pub max_local_steps: usize,
    /// A local-planner run is a dead end after this many consecutive steps
    /// that bring it less than `d_schutz / 100` closer than its best so far
    /// (sliding towards a goal configuration along a wall across the way
    /// creeps; sliding inside a goal space's free coordinates needs room).
    pub max_stagnant_steps: usize,
    /// A configuration within this metric distance (m) of a goal space counts
    /// as arrived (after the final projection step it is 0).
    pub goal_tolerance_m: f64,
    /// Half of the intermediate goal spaces are sampled within this
    /// translational distance (m, per coordinate) of an earlier run's dead
    /// end; 0 samples all of them uniformly (the seed's 6.7.2).
    pub near_dead_end_m: f64,
    /// Once two components of one goal space failed to connect (a
    /// *meeting point*: both reach the space, but no local run joins them
    /// inside it), this share of the intermediate goal spaces is sampled
    /// within `near_dead_end_m` (per translational coordinate) of such a
    /// point instead; 0 switches it off (beyond the seed). On TRANSPORT the
    /// start's and the goal's components meet in front of the cube with the
    /// block turned by about 20° and 80°, and the turn between the two needs
    /// a detour that no run inside the space finds (docs/benchmarks.md).
    pub near_meeting_share: f64,
    /// The graphs of the admissible planner states get local-planner runs
    /// in proportion to `((1 + e_min) / (1 + e))^x`, where `e` is the
    /// joint-limit repulsion at START in that state (above its minimum, 4
    /// per joint) and `e_min` the smallest over the states: a state that
    /// starts with joints nearer their limits gets fewer runs (at least a
    /// fiftieth of the best one's). 0 gives every state the same share,
    /// the seed's round robin (6.7.3); default 8 (beyond the seed): with
    /// the turning connections and reaches the transports solve in their
    /// best state in every seed, and 8 against 4 saved TRANSPORT 14 % and
    /// KISTE 17 % of their mean queries over the bench's 40 seeds, with
    /// fewer in the worst runs as well (docs/benchmarks.md, 2026-12-20).
    pub state_share_exponent: f64,
    /// Random configurations tried per intermediate goal space.
    pub sample_attempts: usize,
    /// The budget.
    pub termination: Termination,
}

/// Range constraints as potentials (seed 6.9).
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
            d_schutz_m: 0.01,
            step_scale_k: 0.9,
            weighting: Weighting::seed_adaptive(),
            repulsion_weight: 1.0,
            range_potential: None,
            sliding: true,
            component_slides: true,
            goal_mode: GoalMode::Spaces,
            nearest_n: 6,
            skip_connected_reaches: true,
            turning_connections: true,
            turning_reaches: true,
            post_process: true,
            shortcut_split_depth: 6,
            shortcut_attempts: 128,
            shortcut_min_gain: 0.01,
            shortcut_joint_margin: 0.005,
            boundary_scale: 0.8,
            gradient_increments: 4,
            slide_continuation: true,
            bisection_iterations: 6,
            max_weighting_retries: 12,
            max_local_steps: 4000,
            max_stagnant_steps: 100,
            goal_tolerance_m: 1e-9,
            near_dead_end_m: 0.25,
            near_meeting_share: 0.5,
            state_share_exponent: 8.0,
            sample_attempts: 10_000,
            termination: Termination::time(Duration::from_secs(10)),
        }
    }
}
