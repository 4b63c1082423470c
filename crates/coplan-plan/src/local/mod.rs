//! The local planner (thesis 6.6, flow chart Abb. 29).
//!
//! From a configuration towards a goal space, one step at a time:
//!
//! 1. **Step generation** (6.6.5): bounded gradient descent on
//!    `POT = AG · POT_anziehend + POT_abstoßend (+ POT_BerConstr)` from the
//!    empty step in increments `ds`; after every increment the guard layer
//!    `d_max < d_schutz` of the whole step is checked; at the boundary the
//!    step is scaled by `n ≈ 0.8` (boundary heuristic) and the descent goes on
//!    until the potential at the boundary no longer improves.
//! 2. **Adaptive weighting** (6.6.4): the progress
//!    `f = (d(q) − d(s∘q)) / |s|` of the step raises `AG` by `n` below `u`,
//!    lowers it above `o`; a step is taken once it comes closer; `AG` above
//!    its maximum is a dead end. With [`Weighting::Fixed`] a step that does
//!    not come closer is a dead end.
//! 3. **Validity** (6.6.1, 6.6.6): range constraints, then the world's check.
//! 4. **Sliding** (6.6.2, appendix D) when the step is not free: bisection on
//!    the colliding step for `q_m`, side directions orthogonal to it (Gram–
//!    Schmidt, translational and rotational separately), the largest side
//!    step that does not increase the distance to the goal space
//!    (translational: `x = √(2dh − h²)` generalised to goal spaces;
//!    rotational: the two bounds of appendix D on SO(3)), each scaled to the
//!    guard layer with `k`; the first free one is taken. Beyond the thesis,
//!    when none is free, the colliding step with some of its coordinate
//!    groups dropped (a component slide: straight up out of a box whose
//!    side and end walls the step touches). Also beyond the thesis: after a
//!    sliding step, a colliding step is first answered by the same sliding
//!    step again (a *continued slide*, one check instead of the bisection
//!    and the side steps), and the bisection starts next to where the last
//!    two slides met the obstacle.
//! 5. **Arrival**: within reach the final step projects onto the goal space,
//!    so arrival configurations lie exactly in it.
//!
//! Time never runs against the run's [`TimeDirection`].

use crate::ctx::{Ctx, Stop};
use crate::goal::GoalSpace;
use crate::options::Weighting;
use crate::result::Phase;
use crate::space::{COORDS, Config, KinematicStateIndex, StateSpace, TIME};
use crate::world::PlanningWorld;

mod slide;

pub use slide::{MAX_BISECTION_ITERATIONS, gamma_bound, gamma_goal, last_free_index, nearest_rpy};

/// In which direction formal time may move during a local-planner run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum TimeDirection {
    /// `t` never decreases (paths from the start side).
    Forward,
    /// `t` never increases (paths built from the goal side; reversed later).
    Backward,
}

/// How a local-planner run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[non_exhaustive]
pub enum LocalOutcome {
    /// The last configuration lies in the goal space.
    Arrived,
    /// No admissible step comes closer (a dead end, thesis 6.7.1).
    DeadEnd,
    /// The budget ran out.
    BudgetExhausted,
    /// The cancellation flag was set.
    Cancelled,
}

/// A local-planner run: its outcome and the configurations visited (the first
/// is the start; consecutive ones keep the guard layer).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LocalPath {
    /// How the run ended.
    pub outcome: LocalOutcome,
    /// Visited configurations, start first.
    pub configs: Vec<Config>,
    /// Smallest distance to the goal space on the way, metric metres.
    pub best_distance_m: f64,
}

type V = [f64; COORDS];

/// The smallest share of a colliding step's pose part (metric length) that
/// a component slide keeps ([`LocalPlanner::component_step`]).
const COMPONENT_SHARE: f64 = 0.25;

/// `a < b`, false when either is NaN.
fn lt(a: f64, b: f64) -> bool {
    a < b
}

fn sub(a: &Config, b: &Config) -> V {
    let mut v = [0.0; COORDS];
    for (i, x) in v.iter_mut().enumerate() {
        *x = a.coord(i) - b.coord(i);
    }
    v
}

fn add_scaled(q: &Config, v: &V, s: f64) -> Config {
    let mut out = *q;
    for (i, x) in v.iter().enumerate() {
        out.set_coord(i, q.coord(i) + s * x);
    }
    out
}

/// Allowed interval for the time of a step from `t` in `dir` towards `target`.
fn time_interval(t: f64, dir: TimeDirection, target: &GoalSpace) -> Option<(f64, f64)> {
    match dir {
        TimeDirection::Forward => {
            let hi = target.time().unwrap_or(1.0);
            (hi >= t - 1e-12).then_some((t, hi.max(t)))
        }
        TimeDirection::Backward => {
            let lo = target.time().unwrap_or(0.0);
            (lo <= t + 1e-12).then_some((lo.min(t), t))
        }
    }
}

pub(crate) struct LocalPlanner<'c, 'a, W: PlanningWorld> {
    pub ctx: &'c mut Ctx<'a, W>,
    pub state: KinematicStateIndex,
    pub target: GoalSpace,
    pub dir: TimeDirection,
    free: Vec<usize>,
    /// Scratch for the repulsion's gradient.
    grad_buf: Vec<f64>,
    /// `d_max / |s|` of the last measured step (predicts the next step's
    /// length under the guard layer).
    ratio: f64,
    /// Where the last two sliding steps of this run found `q_m` (grid
    /// indices of [`last_free_index`]): consecutive slides along one
    /// obstacle meet it at similar fractions of their steps.
    contacts: [Option<u64>; 2],
}

/// A local-planner run's state before its present chain of continued
/// slides: the number of configurations then, the best goal distance, the
/// stagnant steps and the weight `AG`.
struct Chain {
    len: usize,
    best: f64,
    stagnant: usize,
    weight: f64,
}

/// The potential's gradients at one configuration (metric coordinates).
struct Gradient {
    /// Of `POT_anziehend` (unit length or zero).
    attract: V,
    /// Of `POT_abstoßend` (+ `POT_BerConstr`).
    repulse: V,
    /// `POT_abstoßend` at the configuration.
    rep0: f64,
}

impl<'c, 'a, W: PlanningWorld> LocalPlanner<'c, 'a, W> {
    pub fn new(
        ctx: &'c mut Ctx<'a, W>,
        state: KinematicStateIndex,
        target: GoalSpace,
        dir: TimeDirection,
    ) -> Self {
        let free = ctx.space.free_coords();
        Self {
            ctx,
            state,
            target,
            dir,
            free,
            grad_buf: Vec::new(),
            ratio: 1.0,
            contacts: [None; 2],
        }
    }

    fn space(&self) -> &StateSpace {
        self.ctx.space
    }

    fn goal_distance(&self, q: &Config) -> f64 {
        self.target.distance(self.ctx.space, q)
    }

    /// Runs the local planner from `from`.
    pub fn run(&mut self, from: &Config) -> LocalPath {
        self.ctx.stats.local_plans += 1;
        let mut q = *from;
        let mut configs = vec![q];
        let mut best = self.goal_distance(&q);
        let opts = self.ctx.opts;
        let mut weight = match opts.local.weighting {
            Weighting::Adaptive { initial, .. } => initial,
            Weighting::Fixed(k) => k,
        };
        let reach = 2.0 * opts.local.d_schutz_m;
        let mut stagnant = 0usize;
        // The last sliding step (continued by the next colliding step), where
        // the present chain of continued slides began, and whether they may
        // be taken (not after backing out of a chain, until a free step).
        let mut last_slide: Option<V> = None;
        let mut chain: Option<Chain> = None;
        let mut may_continue = true;
        let outcome = 'run: {
            if time_interval(q.t, self.dir, &self.target).is_none() {
                break 'run LocalOutcome::DeadEnd;
            }
            for _ in 0..opts.local.max_local_steps {
                match self.ctx.interrupted() {
                    Some(Stop::Cancelled) => break 'run LocalOutcome::Cancelled,
                    Some(Stop::Budget) => break 'run LocalOutcome::BudgetExhausted,
                    None => {}
                }
                let d = self.goal_distance(&q);
                if d <= opts.local.goal_tolerance_m {
                    break 'run LocalOutcome::Arrived;
                }
                // Final step: project onto the goal space when within reach.
                if d <= reach {
                    let p = self.target.project(self.space(), &q);
                    if self.time_ok(&q, &p)
                        && self.ctx.guard_ok(&q, &p, self.state)
                        && self.ctx.admissible(&p, self.state)
                    {
                        configs.push(p);
                        best = 0.0;
                        break 'run LocalOutcome::Arrived;
                    }
                }
                let Some(s) = self.potential_step(&q, &mut weight) else {
                    break 'run LocalOutcome::DeadEnd;
                };
                let next = if self.ctx.admissible(&s, self.state) {
                    last_slide = None;
                    chain = None;
                    may_continue = true;
                    s
                } else if opts.local.sliding {
                    let cont = match last_slide {
                        Some(v) if opts.local.slide_continuation && may_continue => {
                            self.sliding(|p| p.continue_slide(&q, &v, d))
                        }
                        _ => None,
                    };
                    let n = match cont {
                        Some(n) => {
                            self.ctx.stats.continued_slides += 1;
                            chain.get_or_insert(Chain {
                                len: configs.len(),
                                best,
                                stagnant,
                                weight,
                            });
                            n
                        }
                        None => match self.sliding(|p| p.slide(&q, &s)) {
                            Some(n) => {
                                chain = None;
                                n
                            }
                            None => {
                                // Continued slides can end where the thesis's
                                // sliding has no side step (at the obstacle,
                                // q_m = q): back to where they began, and the
                                // seed's sliding from there until a free step.
                                if let Some(c) = chain.take() {
                                    configs.truncate(c.len);
                                    q = configs[c.len - 1];
                                    (best, stagnant, weight) = (c.best, c.stagnant, c.weight);
                                    last_slide = None;
                                    may_continue = false;
                                    self.ctx.stats.slide_backtracks += 1;
                                    continue;
                                }
                                break 'run LocalOutcome::DeadEnd;
                            }
                        },
                    };
                    self.ctx.stats.sliding_steps += 1;
                    last_slide = Some(sub(&n, &q));
                    n
                } else {
                    break 'run LocalOutcome::DeadEnd;
                };
                let dn = self.goal_distance(&next);
                if dn < best - 0.01 * opts.local.d_schutz_m {
                    stagnant = 0;
                } else {
                    stagnant += 1;
                    if stagnant > opts.local.max_stagnant_steps {
                        break 'run LocalOutcome::DeadEnd;
                    }
                }
                best = best.min(dn);
                q = next;
                configs.push(q);
            }
            LocalOutcome::DeadEnd
        };
        if outcome == LocalOutcome::Arrived {
            self.ctx.stats.local_plans_arrived += 1;
        }
        LocalPath {
            outcome,
            configs,
            best_distance_m: best,
        }
    }

    /// `f` with its checks counted as sliding steps'.
    fn sliding<T>(&mut self, f: impl FnOnce(&mut Self) -> T) -> T {
        let outer = std::mem::replace(&mut self.ctx.phase, Phase::Slides);
        let r = f(self);
        self.ctx.phase = outer;
        r
    }

    fn time_ok(&self, from: &Config, to: &Config) -> bool {
        match self.dir {
            TimeDirection::Forward => to.t >= from.t,
            TimeDirection::Backward => to.t <= from.t,
        }
    }

    /// Thesis 6.6.4: adaptive weighting around the bounded gradient step.
    ///
    /// The gradient of both potential terms is computed once per
    /// configuration ([`Gradient`]); a change of `AG` only re-weights it, so
    /// the retries of the weighting cost one trial step each, no new
    /// differences. The retries are capped at
    /// [`crate::LocalOptions::max_weighting_retries`].
    fn potential_step(&mut self, q: &Config, weight: &mut f64) -> Option<Config> {
        let d0 = self.goal_distance(q);
        let eps = 1e-9 * (1.0 + d0);
        let tint = time_interval(q.t, self.dir, &self.target)?;
        let grad = self.gradient(q, d0, tint)?;
        match self.ctx.opts.local.weighting {
            Weighting::Fixed(k) => {
                let s = self.bounded_gradient_step(q, &grad, k, tint)?;
                (self.goal_distance(&s) < d0 - eps).then_some(s)
            }
            Weighting::Adaptive {
                initial,
                lower_u,
                upper_o,
                factor_n,
                max,
            } => {
                for _ in 0..self.ctx.opts.local.max_weighting_retries.max(1) {
                    let s = self.bounded_gradient_step(q, &grad, *weight, tint);
                    let (f, closer) = match &s {
                        Some(s) => {
                            let len = self.space().distance(q, s);
                            let ds = self.goal_distance(s);
                            ((d0 - ds) / len.max(1e-300), ds < d0 - eps)
                        }
                        None => (f64::NEG_INFINITY, false),
                    };
                    if f < lower_u {
                        *weight *= factor_n;
                        if *weight > max {
                            *weight = initial;
                            return None;
                        }
                    } else if f > upper_o {
                        *weight = (*weight / factor_n).max(initial * 1e-6);
                    }
                    if closer {
                        return s;
                    }
                }
                None
            }
        }
    }

    /// Both gradients of the potential at `c` in metric coordinates: the
    /// attraction analytically (the weighted distance to the goal space), the
    /// joint-limit repulsion by one-sided differences over the free
    /// coordinates only (one inverse kinematics per probe).
    fn gradient(&mut self, c: &Config, d0: f64, tint: (f64, f64)) -> Option<Gradient> {
        let mut attract = [0.0; COORDS];
        let mut repulse = [0.0; COORDS];
        for &i in &self.free {
            if let Some(v) = self.target.values[i] {
                if d0 > 1e-300 {
                    // ∂d/∂q_i = w² (q_i − v) / d; the metric gradient divides by w².
                    attract[i] = (c.coord(i) - v) / d0;
                }
            }
        }
        // The repulsion's derivatives from the world's joint derivatives
        // where it has them (one joint solution instead of one per
        // coordinate), else by forward differences.
        let mut grad = std::mem::take(&mut self.grad_buf);
        let analytic = self
            .ctx
            .repulsion_with_gradient(c, self.state, &self.free, &mut grad);
        if let Some(rep0) = analytic {
            self.grad_buf = grad;
            if !rep0.is_finite() {
                return None;
            }
            for (k, &i) in self.free.iter().enumerate() {
                let w = self.space().weight(i);
                repulse[i] = self.grad_buf[k] / (w * w);
            }
            return Some(Gradient {
                attract,
                repulse,
                rep0,
            });
        }
        self.grad_buf = grad;
        let rep0 = self.ctx.repulsion(c, self.state);
        if !rep0.is_finite() {
            return None;
        }
        let h_m = 1e-4 * self.ctx.opts.local.d_schutz_m;
        for k in 0..self.free.len() {
            let i = self.free[k];
            let w = self.space().weight(i);
            let h = h_m / w;
            let mut probe = *c;
            let (sign, v) = if i == TIME && c.t + h > tint.1 {
                (-1.0, c.t - h)
            } else {
                (1.0, c.coord(i) + h)
            };
            probe.set_coord(i, v);
            let p = self.ctx.repulsion(&probe, self.state);
            let g = if p.is_finite() {
                sign * (p - rep0) / h
            } else {
                sign * 1e12
            };
            repulse[i] = g / (w * w);
        }
        Some(Gradient {
            attract,
            repulse,
            rep0,
        })
    }

    /// Unit (metric) descent direction of `AG · POT_anziehend + POT_abstoßend`
    /// from the gradients, respecting the time direction and interval.
    fn descent(&self, c: &Config, grad: &Gradient, weight: f64, tint: (f64, f64)) -> Option<V> {
        let mut dir: V = std::array::from_fn(|i| -(weight * grad.attract[i] + grad.repulse[i]));
        match self.dir {
            TimeDirection::Forward => {
                if dir[TIME] < 0.0 || c.t >= tint.1 {
                    dir[TIME] = 0.0;
                }
            }
            TimeDirection::Backward => {
                if dir[TIME] > 0.0 || c.t <= tint.0 {
                    dir[TIME] = 0.0;
                }
            }
        }
        let norm = (0..COORDS)
            .map(|i| {
                let x = self.space().weight(i) * dir[i];
                x * x
            })
            .sum::<f64>()
            .sqrt();
        if !lt(1e-12, norm) || !norm.is_finite() {
            return None;
        }
        for x in &mut dir {
            *x /= norm;
        }
        Some(dir)
    }

    /// Thesis 6.6.5: the gradient step bounded by the guard layer.
    ///
    /// The step is sized by the guard layer from the start: its metric length
    /// is predicted from the ratio `d_max / |s|` of the previous step (seed
    /// 6.6.2's `f = k · d_schutz / d_max`), then scaled until
    /// `d_max < d_schutz`. If the potential at its end does not fall below the
    /// potential at `q0` (curvature), it is shortened by the boundary
    /// heuristic's factor `n` a few times; the first shorter step that
    /// lowers the potential is accepted.
    fn bounded_gradient_step(
        &mut self,
        q0: &Config,
        grad: &Gradient,
        weight: f64,
        tint: (f64, f64),
    ) -> Option<Config> {
        let opts = self.ctx.opts;
        let dir = self.descent(q0, grad, weight, tint)?;
        let pc = weight * self.goal_distance(q0) + grad.rep0;
        let mut len = (opts.local.step_scale_k * opts.local.d_schutz_m / self.ratio.max(1e-6))
            .min(4.0 * opts.local.d_schutz_m)
            .max(1e-3 * opts.local.d_schutz_m);
        for _ in 0..4 {
            if self.ctx.interrupted().is_some() {
                return None;
            }
            let mut n = add_scaled(q0, &dir, len);
            n.t = n.t.clamp(tint.0, tint.1);
            let s = self.ctx.scale_to_guard(q0, &n, self.state)?;
            let slen = self.space().distance(q0, &s);
            if slen <= 1e-300 {
                return None;
            }
            let dmax = self.ctx.last_displacement();
            if dmax.is_finite() && dmax > 0.0 {
                self.ratio = dmax / slen;
            }
            let ps = weight * self.goal_distance(&s) + self.ctx.repulsion(&s, self.state);
            if lt(ps, pc) {
                return Some(s);
            }
            len = slen * opts.local.boundary_scale * 0.5;
        }
        None
    }
}
