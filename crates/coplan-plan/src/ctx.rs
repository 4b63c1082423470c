//! The planner's view of the world during one run: counted queries, the
//! potential (thesis 6.6.3, 6.9), the guard-layer step scaling (thesis 6.6.2),
//! budget and cancellation.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use crate::options::PlannerOptions;
use crate::result::{Phase, PlanStats};
use crate::space::{Config, KinematicStateIndex, StateSpace};
use crate::world::{PlanningWorld, Validity};

/// Why a run stops early.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stop {
    Cancelled,
    Budget,
}

pub(crate) struct Ctx<'a, W: PlanningWorld> {
    pub world: &'a mut W,
    pub space: &'a StateSpace,
    pub opts: &'a PlannerOptions,
    pub stats: PlanStats,
    /// The phase the checks are counted for.
    pub phase: Phase,
    started: Instant,
    cancel: &'a AtomicBool,
    joints: Vec<f64>,
    joint_derivs: Vec<f64>,
    polls: u32,
    stopped: Option<Stop>,
    last_displacement: f64,
}

impl<'a, W: PlanningWorld> Ctx<'a, W> {
    pub fn new(
        world: &'a mut W,
        space: &'a StateSpace,
        opts: &'a PlannerOptions,
        cancel: &'a AtomicBool,
    ) -> Self {
        Self {
            world,
            space,
            opts,
            stats: PlanStats::default(),
            phase: Phase::default(),
            started: Instant::now(),
            cancel,
            joints: Vec::new(),
            joint_derivs: Vec::new(),
            polls: 0,
            stopped: None,
            last_displacement: f64::INFINITY,
        }
    }

    /// A context that continues a finished run: its counters start at
    /// `stats` and its clock at `elapsed_s`, so that the budget covers both.
    pub fn resume(
        world: &'a mut W,
        space: &'a StateSpace,
        opts: &'a PlannerOptions,
        cancel: &'a AtomicBool,
        stats: PlanStats,
        elapsed_s: f64,
    ) -> Self {
        let mut ctx = Self::new(world, space, opts, cancel);
        ctx.stats = stats;
        ctx.started = Instant::now()
            .checked_sub(Duration::from_secs_f64(elapsed_s))
            .unwrap_or(ctx.started);
        ctx
    }

    pub fn elapsed_s(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// Budget and cancellation; sticky once tripped. The wall clock is read
    /// every call (cheap), so the only time-dependent branch is this one.
    pub fn interrupted(&mut self) -> Option<Stop> {
        if self.stopped.is_some() {
            return self.stopped;
        }
        self.polls = self.polls.wrapping_add(1);
        let t = &self.opts.termination;
        let stop = if self.cancel.load(Ordering::Relaxed) {
            Some(Stop::Cancelled)
        } else if t
            .max_checks
            .is_some_and(|m| self.stats.validity_checks + self.stats.motion_checks >= m)
            || t.max_local_plans
                .is_some_and(|m| self.stats.local_plans >= m)
            || t.max_time.is_some_and(|m| self.started.elapsed() >= m)
        {
            Some(Stop::Budget)
        } else {
            None
        };
        self.stopped = stop;
        stop
    }

    pub fn validity(&mut self, q: &Config, state: KinematicStateIndex) -> Validity<W::Reason> {
        self.stats.validity_checks += 1;
        self.stats.phase_checks.of(self.phase).validity += 1;
        if self.space.dependent.is_empty() {
            self.world.is_valid(q, state)
        } else {
            self.world.is_valid(&self.space.complete(q), state)
        }
    }

    /// Range and margin constraints first (thesis 6.6.6: rejected like a
    /// collision, no world query), then the validity check.
    pub fn admissible(&mut self, q: &Config, state: KinematicStateIndex) -> bool {
        if !self.space.in_ranges(q) {
            self.stats.range_rejections += 1;
            return false;
        }
        self.validity(q, state).is_valid()
    }

    pub fn displacement(&mut self, a: &Config, b: &Config, state: KinematicStateIndex) -> f64 {
        self.stats.motion_checks += 1;
        self.stats.phase_checks.of(self.phase).motion += 1;
        let d = if self.space.dependent.is_empty() {
            self.world.max_displacement_m(a, b, state)
        } else {
            let (a, b) = (self.space.complete(a), self.space.complete(b));
            self.world.max_displacement_m(&a, &b, state)
        };
        let d = if d.is_nan() { f64::INFINITY } else { d };
        self.last_displacement = d;
        d
    }

    /// `d_max` of the last measured step.
    pub fn last_displacement(&self) -> f64 {
        self.last_displacement
    }

    /// Whether the step `a → b` keeps the guard layer (`d_max < d_schutz`).
    pub fn guard_ok(&mut self, a: &Config, b: &Config, state: KinematicStateIndex) -> bool {
        self.displacement(a, b, state) < self.opts.local.d_schutz_m
    }

    /// Thesis 6.6.2: the step `from → to` scaled by the guard layer's step
    /// rule ([`crate::StepRule::scale`]); `None` when the step degenerates.
    pub fn scale_to_guard(
        &mut self,
        from: &Config,
        to: &Config,
        state: KinematicStateIndex,
    ) -> Option<Config> {
        let rule = self.opts.local.step_rule();
        rule.scale(from, to, |q| self.displacement(from, q, state))
            .map(|(q, _)| q)
    }

    /// [`Ctx::repulsion`] at `q` and its partial derivatives with respect to
    /// the coordinates `coords` (into `grad`, in their order), from the
    /// world's joint derivatives
    /// ([`crate::JointLimits::normalized_joints_with_derivatives`]); `None` when the
    /// world has none here (the caller differentiates numerically) or the
    /// potential is infinite at `q` (`Some((INFINITY, _))`).
    pub fn repulsion_with_gradient(
        &mut self,
        q: &Config,
        state: KinematicStateIndex,
        coords: &[usize],
        grad: &mut Vec<f64>,
    ) -> Option<f64> {
        // The world's derivatives know neither dependent DOF nor margins.
        let margins = self.opts.local.range_potential.is_some() && !self.space.margins.is_empty();
        if margins || !self.space.dependent.is_empty() {
            return None;
        }
        self.joints.clear();
        self.joint_derivs.clear();
        if !self.world.normalized_joints_with_derivatives(
            q,
            state,
            coords,
            &mut self.joints,
            &mut self.joint_derivs,
        ) {
            return None;
        }
        self.stats.potential_evaluations += 1;
        let n = self.joints.len();
        if self.joint_derivs.len() != n * coords.len() {
            return None;
        }
        grad.clear();
        grad.resize(coords.len(), 0.0);
        let w = self.opts.local.repulsion_weight;
        let mut rep = 0.0;
        for (j, &s) in self.joints.iter().enumerate() {
            if !(s > 0.0 && s < 1.0) {
                return Some(f64::INFINITY);
            }
            let p = s * (1.0 - s);
            rep += 1.0 / p - 4.0;
            // d/ds 1/(s(1 − s)) = −(1 − 2s)/(s(1 − s))²
            let dg = -(1.0 - 2.0 * s) / (p * p);
            for (k, g) in grad.iter_mut().enumerate() {
                *g += w * dg * self.joint_derivs[k * n + j];
            }
        }
        rep *= w;
        if let Some(rp) = self.opts.local.range_potential {
            for r in &self.space.ranges {
                let c = r.coordinate.index();
                let v = q.coord(c);
                for (margin, sign) in [
                    (r.lower.map(|l| v - l), 1.0),
                    (r.upper.map(|u| u - v), -1.0),
                ] {
                    let Some(margin) = margin else { continue };
                    if margin <= 0.0 {
                        return Some(f64::INFINITY);
                    }
                    rep += rp.weight / margin.powf(rp.exponent);
                    if let Some(k) = coords.iter().position(|&x| x == c) {
                        grad[k] += -sign * rp.exponent * rp.weight / margin.powf(rp.exponent + 1.0);
                    }
                }
            }
        }
        Some(rep)
    }

    /// How far each joint of both arms is from its nearer limit at `q`, as
    /// a share of its range (`min(s, 1 − s)` of the normalised position),
    /// into `out` (cleared first); `false` when no joint solution exists.
    /// Not counted: the world answers it from the joint solution of the
    /// validity check at `q`.
    pub fn joint_margins(
        &mut self,
        q: &Config,
        state: KinematicStateIndex,
        out: &mut Vec<f64>,
    ) -> bool {
        out.clear();
        let q = self.space.complete(q);
        if !self.world.normalized_joints(&q, state, out) {
            return false;
        }
        for s in out.iter_mut() {
            *s = s.min(1.0 - *s);
        }
        true
    }

    /// `POT_abstoßend` (joint limits, thesis 6.6.3) plus `POT_BerConstr` (seed
    /// 6.9, when enabled); infinite outside limits or ranges.
    pub fn repulsion(&mut self, q: &Config, state: KinematicStateIndex) -> f64 {
        self.stats.potential_evaluations += 1;
        self.joints.clear();
        let q = &self.space.complete(q);
        if !self.world.normalized_joints(q, state, &mut self.joints) {
            return f64::INFINITY;
        }
        let mut rep = 0.0;
        for &s in &self.joints {
            if !(s > 0.0 && s < 1.0) {
                return f64::INFINITY;
            }
            // 1/((og − J)(J − ug)) with J normalised; minus its minimum 4 so
            // that a centred joint contributes nothing.
            rep += 1.0 / (s * (1.0 - s)) - 4.0;
        }
        rep *= self.opts.local.repulsion_weight;
        if let Some(rp) = self.opts.local.range_potential {
            for r in &self.space.ranges {
                let v = q.coord(r.coordinate.index());
                for margin in [r.lower.map(|l| v - l), r.upper.map(|u| u - v)]
                    .into_iter()
                    .flatten()
                {
                    if margin <= 0.0 {
                        return f64::INFINITY;
                    }
                    rep += rp.weight / margin.powf(rp.exponent);
                }
            }
            for m in &self.space.margins {
                let margin = m.margin(q);
                if margin <= 0.0 {
                    return f64::INFINITY;
                }
                rep += rp.weight / margin.powf(rp.exponent);
            }
        }
        rep
    }
}
