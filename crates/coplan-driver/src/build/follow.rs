//! Following a prescribed object motion instead of searching for one.
//!
//! Where the object relation gives the object's pose for every t
//! ([`PlanningTask::trajectory`]), there is nothing to search: the formal
//! time is sampled from 0 to 1 so that no point of the object or of an arm
//! moves more than the guard layer between consecutive samples (the world's
//! own measure, [`coplan_plan::MotionValidator::max_displacement_m`], under
//! the planner's [`coplan_plan::StepRule`]), and every sample is checked with
//! the world's validity check (inverse kinematics, joint limits, collisions
//! with the guard layer, the relation's ranges) in each planner state.
//!
//! One planner state carries the whole motion, since a path never switches
//! kinematic states: of the states valid at every sample, the one whose
//! joints keep the largest margin to their limits (the smallest normalised
//! distance to a limit over all joints and samples), the first in
//! [`PlanningTask::planning_states`] order on a tie. The margin makes the
//! choice robust to small changes of the motion, where "the first valid
//! state" would depend on the order states are enumerated in.
//!
//! The answer has the planner's shape ([`PlanResult`] with a [`Path`]), so
//! time scaling, code generation and verification take it unchanged; the
//! statistics count the checks spent (no search: no nodes, no goal spaces).
//! When no state is valid at t = 0 the status is START invalid (`CP5002`);
//! when every state that starts stops before t = 1 it is GOAL invalid with
//! `CP5010` at the support pose nearest to where the farthest state stops.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use coplan_diagnostics::{Diagnostic, Span};
use coplan_plan::{
    Config, JointLimits as _, KinematicStateIndex, MotionValidator as _, Path, PlanResult,
    PlanStats, PlanStatus, StepRule, Validity, ValidityChecker as _,
};
use coplan_world::{PoseCurve, Reason, TwoArmWorld};

use crate::bridge::{PlanningTask, codes};

/// The formal-time step tried first; each accepted step doubles the next try.
const FIRST_STEP: f64 = 1.0 / 64.0;

/// Formal-time steps below this count as a degenerate motion.
const MIN_STEP: f64 = 1e-9;

/// The outcome of following: the planner-shaped result and, for a failure,
/// its diagnostics.
pub(crate) struct Following {
    /// Status, path and statistics.
    pub result: PlanResult<Reason>,
    /// `CP5002`/`CP5010` when the motion cannot be followed.
    pub diagnostics: Vec<Diagnostic>,
}

/// How far one planner state follows the motion.
enum Walk {
    /// To t = 1: the samples and the smallest joint-limit margin on the way.
    Through { configs: Vec<Config>, margin: f64 },
    /// Not free at `t` (t = 0: the state does not start).
    Stops { t: f64, reason: Option<Reason> },
}

/// Counters of the world queries.
#[derive(Default)]
struct Spent {
    validity: u64,
    motion: u64,
    potential: u64,
}

/// Follows `curve` (`world_from_object(t)`) in every planner state of `task`
/// and keeps the state with the largest joint-limit margin.
pub(crate) fn follow(task: &PlanningTask, curve: &PoseCurve, cancel: &AtomicBool) -> Following {
    let clock = Instant::now();
    let rule = task.default_options().local.step_rule();
    let mut spent = Spent::default();
    let mut stats = PlanStats::default();
    let Ok(mut world) = task.world() else {
        return failed(
            stats,
            Vec::new(),
            "the planning world cannot be built",
            task,
        );
    };
    let states: Vec<KinematicStateIndex> = task.problem.states.clone();
    let mut best: Option<(KinematicStateIndex, Vec<Config>, f64)> = None;
    let mut stops: Vec<(KinematicStateIndex, f64, Option<Reason>)> = Vec::new();
    for &k in &states {
        if cancel.load(Ordering::Relaxed) {
            stats.planning_time_s = clock.elapsed().as_secs_f64();
            return Following {
                result: PlanResult {
                    status: PlanStatus::Cancelled,
                    path: None,
                    stats,
                },
                diagnostics: Vec::new(),
            };
        }
        match walk(task, &mut world, curve, k, rule, &mut spent) {
            Walk::Through { configs, margin } => {
                stats.admissible_states.push(k);
                if best.as_ref().is_none_or(|(_, _, m)| margin > *m) {
                    best = Some((k, configs, margin));
                }
            }
            Walk::Stops { t, reason } => {
                if t > 0.0 {
                    stats.admissible_states.push(k);
                }
                stops.push((k, t, reason));
            }
        }
    }
    stats.validity_checks = spent.validity;
    stats.motion_checks = spent.motion;
    stats.potential_evaluations = spent.potential;
    stats.planning_time_s = clock.elapsed().as_secs_f64();
    let Some((state, configs, _)) = best else {
        return not_followed(task, &mut world, curve, stats, stops);
    };
    let length = configs
        .windows(2)
        .map(|w| task.problem.space.distance(&w[0], &w[1]))
        .sum();
    stats.raw_path_length_m = length;
    stats.path_length_m = length;
    stats.path_configs = configs.len() as u64;
    Following {
        result: PlanResult {
            status: PlanStatus::Solved,
            path: Some(Path {
                state,
                configs,
                goal_spaces: Vec::new(),
            }),
            stats,
        },
        diagnostics: Vec::new(),
    }
}

/// The configuration on the curve at `t`, its rotation coordinates the
/// same orientation nearest to `near`'s (the planner's paths keep angles
/// continuous).
fn on_curve(curve: &PoseCurve, t: f64, near: Option<&Config>) -> Config {
    let mut q = Config::from_isometry(&curve.at(t), t);
    if let Some(n) = near {
        for i in 3..6 {
            let v = q.pose[i];
            q.pose[i] = n.pose[i] + coplan_values::wrap_angle(v - n.pose[i]);
        }
    }
    q
}

/// Walks the motion in state `k` from t = 0 as far as it is free.
fn walk(
    task: &PlanningTask,
    world: &mut TwoArmWorld<'_>,
    curve: &PoseCurve,
    k: KinematicStateIndex,
    rule: StepRule,
    spent: &mut Spent,
) -> Walk {
    let mut q = on_curve(curve, 0.0, None);
    if let Err(reason) = free(task, world, &q, k, spent) {
        return Walk::Stops { t: 0.0, reason };
    }
    let mut margin = joint_margin(world, &q, k, spent);
    let mut configs = vec![q];
    let mut dt = FIRST_STEP;
    while q.t < 1.0 {
        let from = q;
        let to = on_curve(curve, (from.t + dt).min(1.0), Some(&from));
        let scaled = rule.scale(&from, &to, |c| {
            spent.motion += 1;
            world.max_displacement_m(&from, &on_curve(curve, c.t, Some(&from)), k)
        });
        let next = match scaled {
            Some((c, _)) if c.t - from.t > MIN_STEP => on_curve(curve, c.t, Some(&from)),
            _ => {
                // The step cannot be measured: the motion leaves the state
                // right after `from`; the validity check there says why.
                let probe = on_curve(curve, (from.t + 1e-6).min(1.0), Some(&from));
                let reason = free(task, world, &probe, k, spent).err().flatten();
                return Walk::Stops { t: from.t, reason };
            }
        };
        if let Err(reason) = free(task, world, &next, k, spent) {
            return Walk::Stops { t: next.t, reason };
        }
        margin = margin.min(joint_margin(world, &next, k, spent));
        dt = 2.0 * (next.t - from.t);
        configs.push(next);
        q = next;
    }
    Walk::Through { configs, margin }
}

/// Whether `q` is free in `k` and inside the relation's ranges; the world's
/// reason when it is not (none for a range).
fn free(
    task: &PlanningTask,
    world: &mut TwoArmWorld<'_>,
    q: &Config,
    k: KinematicStateIndex,
    spent: &mut Spent,
) -> Result<(), Option<Reason>> {
    if !task.problem.space.in_ranges(q) {
        return Err(None);
    }
    spent.validity += 1;
    match world.is_valid(q, k) {
        Validity::Valid => Ok(()),
        Validity::Invalid(r) => Err(Some(r)),
    }
}

/// The smallest normalised distance of any joint to its nearer limit at `q`.
fn joint_margin(
    world: &mut TwoArmWorld<'_>,
    q: &Config,
    k: KinematicStateIndex,
    spent: &mut Spent,
) -> f64 {
    let mut s = Vec::new();
    spent.potential += 1;
    if !world.normalized_joints(q, k, &mut s) {
        return 0.0;
    }
    s.iter().map(|x| x.min(1.0 - x)).fold(0.5, f64::min)
}

/// The failure: START invalid when no state starts, else `CP5010` where
/// the state that follows the motion farthest stops.
fn not_followed(
    task: &PlanningTask,
    world: &mut TwoArmWorld<'_>,
    curve: &PoseCurve,
    stats: PlanStats,
    stops: Vec<(KinematicStateIndex, f64, Option<Reason>)>,
) -> Following {
    let farthest = stops
        .iter()
        .enumerate()
        .max_by(|(i, a), (j, b)| a.1.total_cmp(&b.1).then(j.cmp(i)))
        .map(|(_, s)| s.clone());
    let Some((k, t, reason)) = farthest.filter(|s| s.1 > 0.0) else {
        let reasons: Vec<(KinematicStateIndex, Reason)> = stops
            .into_iter()
            .filter_map(|(k, _, r)| r.map(|r| (k, r)))
            .collect();
        let status = PlanStatus::StartInvalid { reasons };
        let diagnostics = task.failure_diagnostics(&status, None);
        return Following {
            result: PlanResult {
                status,
                path: None,
                stats,
            },
            diagnostics,
        };
    };
    let q = on_curve(curve, t, None);
    let others: Vec<KinematicStateIndex> = task
        .problem
        .states
        .iter()
        .copied()
        .filter(|&s| s != k && world.is_valid(&q, s).is_valid())
        .collect();
    let d = stop_diagnostic(task, k, t, reason.as_ref(), &q, &others);
    let reasons = stops
        .into_iter()
        .filter(|s| s.1 > 0.0)
        .filter_map(|(k, _, r)| r.map(|r| (k, r)))
        .collect();
    Following {
        result: PlanResult {
            status: PlanStatus::GoalInvalid { reasons },
            path: None,
            stats,
        },
        diagnostics: vec![d],
    }
}

/// `CP5010` at the support pose nearest to `t` (the relation where the
/// motion is not interpolated).
fn stop_diagnostic(
    task: &PlanningTask,
    k: KinematicStateIndex,
    t: f64,
    reason: Option<&Reason>,
    q: &Config,
    others: &[KinematicStateIndex],
) -> Diagnostic {
    let pose = coplan_values::pose::pose_to_language(&q.isometry());
    let pose = format!(
        "({:.0}, {:.0}, {:.0}, {:.1}, {:.1}, {:.1})",
        pose[0], pose[1], pose[2], pose[3], pose[4], pose[5]
    );
    let why = reason.map_or("it leaves a range of the relation".to_string(), |r| {
        r.to_string()
    });
    let name = &task.sources.object_relation_name;
    let mut d = Diagnostic::error(
        codes::NOT_FOLLOWABLE.code,
        support_near(task, t),
        format!(
            "no kinematic state follows `{name}` to its end: `{}`, the one that follows it farthest, stops at t = {t:.3}, pose {pose}: {why}",
            task.state_name(k)
        ),
    );
    d = match others.first() {
        Some(&other) => d.with_note(format!(
            "`{}` is free there: following on would need a switch of kinematic state, which a path does not make",
            task.state_name(other)
        )),
        None => d.with_note("no kinematic state is free at that pose"),
    };
    d.with_help(format!(
        "move the support poses of `{name}` near t = {t:.3} (or the grasps) so that one kinematic state reaches the whole motion, or split the task there"
    ))
}

/// The support pose nearest to formal time `t` (supports at equal steps of
/// t), else where the motion is written.
fn support_near(task: &PlanningTask, t: f64) -> Span {
    let s = &task.sources.motion_supports;
    match s.len() {
        0 => task.sources.start,
        1 => s[0],
        n => s[((t * (n - 1) as f64).round() as usize).min(n - 1)],
    }
}

/// A failure before any state was walked.
fn failed(
    stats: PlanStats,
    reasons: Vec<(KinematicStateIndex, Reason)>,
    why: &str,
    task: &PlanningTask,
) -> Following {
    Following {
        result: PlanResult {
            status: PlanStatus::StartInvalid { reasons },
            path: None,
            stats,
        },
        diagnostics: vec![Diagnostic::error(
            codes::SETUP_ERROR.code,
            task.sources.object_relation,
            why,
        )],
    }
}
