//! The general constraints of thesis 6.9 over a whole configuration: range
//! constraints `f(q) < g(q)` given by their margin `g(q) − f(q)`, dependent
//! DOF given by a solved equation, and the search for a configuration inside
//! the region they bound.
//!
//! The planner knows nothing of the expressions behind them: a bridge
//! compiles each constraint into a function of the [`Config`]. A margin is
//! in metres or radians and `≥ 0` inside the region (the closure of a strict
//! bound, within [`MARGIN_TOLERANCE`]: a bound that closes to nothing at one
//! instant is reached there at the limit). A configuration with a negative margin is rejected like a
//! collision before any world query (thesis 6.6.6), and with
//! [`crate::LocalOptions::range_potential`] each margin enters the repulsive
//! potential as `weight / margin^k` (thesis 6.9, `POT_BerConstr`).
//!
//! A dependent DOF is no planning coordinate: every configuration the world
//! or a margin sees is first [completed](crate::StateSpace::complete), its
//! dependent DOF set from the others in the order given.

use std::fmt;
use std::sync::Arc;

use serde::{Serialize, Serializer};

use crate::goal::GoalSpace;
use crate::space::{Config, Dof, POSE_DOF, StateSpace};

/// How far below 0 a margin may lie and still hold (metres or radians): a
/// bound that closes to nothing (`< 20 · (1 − t) cm` at t = 1) is reached at
/// the limit, which a numerical search meets only to within this.
pub const MARGIN_TOLERANCE: f64 = 1e-6;

/// A function of the configuration (a margin, a dependent DOF's value).
pub type ConfigFn = Arc<dyn Fn(&Config) -> f64 + Send + Sync>;

/// A range constraint over the whole configuration, by its margin.
#[derive(Clone)]
pub struct MarginConstraint {
    /// What it is, for reasons and messages (the constraint as written).
    pub name: String,
    /// Whether its margin changes with the formal time alone.
    pub time_dependent: bool,
    margin: ConfigFn,
}

impl MarginConstraint {
    /// A constraint `name` whose margin at `q` is `margin(q)` (`≥ 0` inside).
    pub fn new(
        name: impl Into<String>,
        margin: impl Fn(&Config) -> f64 + Send + Sync + 'static,
    ) -> Self {
        Self {
            name: name.into(),
            time_dependent: false,
            margin: Arc::new(margin),
        }
    }

    /// Marks the margin as depending on the formal time.
    pub fn with_time_dependence(mut self, yes: bool) -> Self {
        self.time_dependent = yes;
        self
    }

    /// The margin at a completed configuration; a margin that cannot be
    /// evaluated (NaN) counts as outside.
    pub fn margin(&self, q: &Config) -> f64 {
        let m = (self.margin)(q);
        if m.is_nan() { f64::NEG_INFINITY } else { m }
    }

    /// Whether a completed configuration lies inside (margin `≥ 0`, within
    /// [`MARGIN_TOLERANCE`]).
    pub fn holds(&self, q: &Config) -> bool {
        self.margin(q) >= -MARGIN_TOLERANCE
    }
}

impl fmt::Debug for MarginConstraint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("MarginConstraint")
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

impl PartialEq for MarginConstraint {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name && Arc::ptr_eq(&self.margin, &other.margin)
    }
}

impl Serialize for MarginConstraint {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.name)
    }
}

/// A DOF given by a solved equation of the others and the formal time
/// (seed 6.9: one explicit equation per DOF, `TX(t) = TY(t) + 100`).
#[derive(Clone)]
pub struct DependentDof {
    /// The DOF the equation gives.
    pub dof: Dof,
    /// The equation as written, for messages.
    pub name: String,
    /// Whether its value changes with the formal time alone.
    pub time_dependent: bool,
    value: ConfigFn,
}

impl DependentDof {
    /// `dof = value(q)`; `value` may read the DOF given before it.
    pub fn new(
        dof: Dof,
        name: impl Into<String>,
        value: impl Fn(&Config) -> f64 + Send + Sync + 'static,
    ) -> Self {
        Self {
            dof,
            name: name.into(),
            time_dependent: false,
            value: Arc::new(value),
        }
    }

    /// Marks the value as depending on the formal time.
    pub fn with_time_dependence(mut self, yes: bool) -> Self {
        self.time_dependent = yes;
        self
    }

    /// The DOF's value at `q`.
    pub fn value(&self, q: &Config) -> f64 {
        (self.value)(q)
    }
}

impl fmt::Debug for DependentDof {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("DependentDof")
            .field("dof", &self.dof)
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

impl PartialEq for DependentDof {
    fn eq(&self, other: &Self) -> bool {
        self.dof == other.dof && self.name == other.name && Arc::ptr_eq(&self.value, &other.value)
    }
}

impl Serialize for DependentDof {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.name)
    }
}

/// Interior margin the region search aims for (metres or radians): a
/// configuration exactly on a boundary would have an infinite potential.
const INTERIOR_M: f64 = 1e-3;
/// Depth inside every margin that [`StateSpace::region_goal`] aims for
/// (metres or radians).
pub const GOAL_DEPTH: f64 = 0.05;
/// Steps of the region search's coordinate probes (metric metres).
const PATTERN_STEPS: [f64; 3] = [0.05, 0.01, 0.002];
/// Iterations of the region search.
const SETTLE_ITERATIONS: usize = 400;

impl StateSpace {
    /// Completes every configuration of a path (see [`StateSpace::complete`]).
    pub fn complete_path(&self, configs: &mut [Config]) {
        if self.dependent.is_empty() {
            return;
        }
        for q in configs {
            *q = self.complete(q);
        }
    }

    /// The first margin constraint `q` (completed) violates.
    pub fn violated_margin(&self, q: &Config) -> Option<&MarginConstraint> {
        if self.margins.is_empty() {
            return None;
        }
        let q = self.complete(q);
        self.margins.iter().find(|m| !m.holds(&q))
    }

    /// The configuration of the region nearest along a descent to `from`,
    /// at `from`'s time: starting at `from` (completed), the free pose DOF
    /// descend the squared shortfall `Σ max(0, ε − margin)²` of every margin
    /// constraint (ε a small interior margin) until all hold; `None` when
    /// the descent ends outside (the region is empty there, or out of its
    /// reach). Deterministic: a fixed step rule, no random numbers.
    pub fn settle(&self, from: &Config) -> Option<Config> {
        self.settle_to_depth(from, INTERIOR_M)
    }

    /// The goal space of a region at formal time `t` without a goal pose: the
    /// configuration [`StateSpace::settle`] reaches from `from` moved to `t`,
    /// aiming at a margin of up to [`GOAL_DEPTH`] inside every constraint
    /// (so that the way in is not along a boundary), a shallower one where
    /// the region is thinner; `None` when the region is empty there.
    pub fn region_goal(&self, from: &Config, t: f64) -> Option<GoalSpace> {
        let mut at = *from;
        at.t = t;
        [GOAL_DEPTH, 0.1 * GOAL_DEPTH, INTERIOR_M]
            .into_iter()
            .find_map(|depth| {
                let q = self.settle_to_depth(&at, depth)?;
                let deep = self.margins.iter().all(|m| m.margin(&q) >= 0.5 * depth);
                (deep || depth == INTERIOR_M).then_some(q)
            })
            .map(|q| GoalSpace::configuration(&q))
    }

    fn settle_to_depth(&self, from: &Config, depth: f64) -> Option<Config> {
        let free: Vec<usize> = (0..POSE_DOF).filter(|&i| self.is_free(i)).collect();
        let shortfall = |q: &Config| -> f64 {
            let q = self.complete(q);
            self.margins
                .iter()
                .map(|m| (depth - m.margin(&q)).max(0.0).powi(2))
                .sum()
        };
        let mut q = self.complete(from);
        let mut step = 0.05;
        for _ in 0..SETTLE_ITERATIONS {
            let f = shortfall(&q);
            if f == 0.0 {
                break;
            }
            // Central differences; each coordinate's scale by its metric weight.
            let h = 1e-6;
            let grad: Vec<f64> = free
                .iter()
                .map(|&i| {
                    let (mut a, mut b) = (q, q);
                    a.set_coord(i, q.coord(i) + h);
                    b.set_coord(i, q.coord(i) - h);
                    (shortfall(&a) - shortfall(&b)) / (2.0 * h)
                })
                .collect();
            let norm = grad.iter().map(|g| g * g).sum::<f64>().sqrt();
            let mut next = None;
            if norm > 0.0 && norm.is_finite() {
                while step > 1e-9 {
                    let mut p = q;
                    for (k, &i) in free.iter().enumerate() {
                        let w = self.weight(i);
                        p.set_coord(i, q.coord(i) - step * grad[k] / norm / w);
                    }
                    let p = self.complete(&p);
                    if shortfall(&p) < f {
                        next = Some(p);
                        step *= 1.5;
                        break;
                    }
                    step *= 0.5;
                }
            }
            // Where the gradient vanishes or leads nowhere (a symmetric
            // point such as two parallel axes under `ANGLE > c`): one
            // coordinate at a time, each way, coarse to fine.
            let next = next.or_else(|| {
                PATTERN_STEPS.iter().find_map(|&s| {
                    free.iter().find_map(|&i| {
                        [s, -s].iter().find_map(|&d| {
                            let mut p = q;
                            p.set_coord(i, q.coord(i) + d / self.weight(i));
                            let p = self.complete(&p);
                            (shortfall(&p) < f).then_some(p)
                        })
                    })
                })
            });
            match next {
                Some(p) => {
                    q = p;
                    step = step.max(1e-3);
                }
                None => break,
            }
        }
        let q = self.complete(&q);
        self.margins.iter().all(|m| m.holds(&q)).then_some(q)
    }

    /// The free pose DOF in which the region at `q` (a configuration inside)
    /// is pinned: moving the DOF by `probe` either way leaves it, so a goal
    /// space at `q`'s time must select the DOF at its value.
    pub fn pinned_dofs(&self, q: &Config, probe: f64) -> Vec<Dof> {
        Dof::ALL
            .into_iter()
            .filter(|d| self.is_free(d.index()))
            .filter(|d| {
                [probe, -probe].iter().all(|s| {
                    let mut p = *q;
                    let i = d.index();
                    p.set_coord(i, q.coord(i) + s / self.weight(i));
                    self.violated_margin(&p).is_some()
                })
            })
            .collect()
    }
}
