//! What the planner's failures say: the diagnostics of an unsuccessful
//! planning status (`CP5002` START invalid, `CP5003` GOAL invalid, `CP5004`
//! no path within the budget) at the relation responsible, and the reach of
//! an arm at START and GOAL.
//!
//! A pose that an arm's wrist cannot reach in any kinematic state is named
//! as such, with the distance of its wrist centre from the arm's reachable
//! set (`Robot::reach_shortfall_m` of `coplan-robot`); a pose that the arms
//! reach but only outside their joint limits or in a collision keeps the
//! per-state reasons.

use coplan_diagnostics::{Diagnostic, Span};
use coplan_plan::{Config, KinematicStateIndex, PlanStatus};
use coplan_world::Reason;

use super::{PlanningTask, codes};

/// Below this shortfall (m) a pose counts as reached: the closed-form
/// solver solves targets on the boundary of the reachable set.
const REACHED_M: f64 = 1e-9;

impl PlanningTask {
    /// The diagnostics of an unsuccessful planning status (none for a
    /// success or a cancellation).
    pub fn failure_diagnostics(
        &self,
        status: &PlanStatus<Reason>,
        budget_ms: Option<f64>,
    ) -> Vec<Diagnostic> {
        match status {
            PlanStatus::StartInvalid { reasons } => vec![self.invalid(
                &codes::START_INVALID,
                self.sources.start,
                Some(self.problem.start),
                format!(
                    "START of `{}` is not free in any of the {} composite kinematic states",
                    self.sources.object_relation_name,
                    reasons.len()
                ),
                reasons,
            )],
            PlanStatus::GoalInvalid { reasons } => vec![self.invalid(
                &codes::GOAL_INVALID,
                self.sources.goal.unwrap_or(self.sources.object_relation),
                self.goal_configuration(),
                format!(
                    "GOAL of `{}` is not free in any of the {} composite kinematic states in which START is free",
                    self.sources.object_relation_name,
                    reasons.len()
                ),
                reasons,
            )],
            PlanStatus::BudgetExhausted {
                best_distance_to_goal_m,
                intermediate_goal_spaces,
                validity_checks,
                motion_checks,
            } => {
                let budget = budget_ms.map_or(String::new(), |b| format!(" of {b:.0} ms"));
                let mut d = Diagnostic::error(
                    codes::NO_PATH.code,
                    self.sources.goal.unwrap_or(self.sources.object_relation),
                    format!(
                        "no path found within the budget{budget}: closest approach to the goal {:.1} mm",
                        best_distance_to_goal_m * 1000.0
                    ),
                )
                .with_note(format!(
                    "{intermediate_goal_spaces} intermediate goal space(s), {validity_checks} validity checks, {motion_checks} guard-layer checks"
                ))
                .with_help(if budget_ms.is_some() {
                    "raise the budget (`--budget-ms`) or try another `--seed`"
                } else {
                    "raise the budget (`--budget-ms`, `--max-checks`) or try another `--seed`"
                });
                if self.sources.goal.is_some() {
                    d = d.with_label(self.sources.start, "from here");
                }
                vec![d]
            }
            _ => Vec::new(),
        }
    }

    /// `CP5002`/`CP5003` at `span`: the pose `q` (when known) out of an
    /// arm's reach, or `message`; a note per reason with the states it
    /// holds in (an arm out of reach gets one note, not one per state), a
    /// label at the grasp of each arm blamed.
    fn invalid(
        &self,
        code: &coplan_diagnostics::CodeInfo,
        span: Span,
        q: Option<Config>,
        message: String,
        reasons: &[(KinematicStateIndex, Reason)],
    ) -> Diagnostic {
        let what = if code.code == codes::START_INVALID.code {
            "START"
        } else {
            "GOAL"
        };
        let shortfall = q.map_or([None, None], |q| self.reach_shortfalls_m(&q));
        let out_of_reach: [Option<f64>; 2] =
            std::array::from_fn(|arm| shortfall[arm].filter(|d| *d > REACHED_M));
        let mut arms_blamed = out_of_reach.map(|s| s.is_some());
        let reached: Vec<String> = out_of_reach
            .iter()
            .zip(&self.robots)
            .filter_map(|(s, robot)| s.map(|d| format!("`{robot}` by {:.0} mm", d * 1000.0)))
            .collect();
        let message = if reached.is_empty() {
            message
        } else {
            format!(
                "{what} of `{}` is out of reach of {}",
                self.sources.object_relation_name,
                reached.join(" and of ")
            )
        };
        let mut d = Diagnostic::error(code.code, span, message);
        if !reached.is_empty() {
            d = d.with_note(
                "the distance is how far the arm's wrist centre lies beyond the wrist centres it reaches in any kinematic state (joint limits aside)",
            );
        }
        // Group the states by reason; each note names every state of a group.
        let mut groups: Vec<(String, Vec<KinematicStateIndex>)> = Vec::new();
        for (k, r) in reasons {
            let robot = match r {
                Reason::NoIk { robot, .. } | Reason::JointLimit { robot, .. } => {
                    self.robots.iter().position(|n| **n == **robot)
                }
                _ => None,
            };
            if let Some(i) = robot {
                arms_blamed[i] = true;
                if out_of_reach[i].is_some() && matches!(r, Reason::NoIk { .. }) {
                    continue;
                }
            }
            let text = r.to_string();
            match groups.iter_mut().find(|(t, _)| *t == text) {
                Some((_, ks)) => ks.push(*k),
                None => groups.push((text, vec![*k])),
            }
        }
        for (text, ks) in &groups {
            let states: Vec<String> = ks.iter().map(|k| self.state_name(*k)).collect();
            d = d.with_note(format!("{text} in {}", states.join(", ")));
        }
        for (arm, blamed) in arms_blamed.iter().enumerate() {
            if !blamed {
                continue;
            }
            if let Some((span, name)) = self.sources.effector_relations[arm].last() {
                d = d.with_label(
                    *span,
                    format!("`{}` holds the object through `{name}`", self.robots[arm]),
                );
            }
        }
        d.with_help("move the pose, or change the grasps of the effector relations")
    }

    /// The configuration of GOAL that the planner checks before its search
    /// (the goal space projected from START), if the goal is one
    /// configuration.
    pub fn goal_configuration(&self) -> Option<Config> {
        let p = &self.problem;
        p.goal
            .is_configuration(&p.space)
            .then(|| p.goal.project(&p.space, &p.start))
    }

    /// How far each arm's wrist is out of reach at `q`, metres (0 when the
    /// arm reaches the pose in some kinematic state, `None` when the arm's
    /// reach is not known in closed form).
    pub fn reach_shortfalls_m(&self, q: &Config) -> [Option<f64>; 2] {
        let world_from_object = q.isometry();
        std::array::from_fn(|arm| {
            let robot = self.cell.robot(&self.robots[arm])?;
            let world_from_tcp = self.world_from_tcp_at(arm, &world_from_object, q.t);
            let base_from_flange =
                robot.world_from_base.inverse() * world_from_tcp * robot.flange_from_tcp.inverse();
            robot.robot.reach_shortfall_m(&base_from_flange)
        })
    }
}
