//! Sliding along obstacles (thesis 6.6.2, appendix D): the bisection on a
//! colliding step, the translational and rotational side steps, component
//! slides and slide continuation, and the geometry they rest on.

use nalgebra::{Rotation3, Unit, Vector3};

use super::*;

impl<W: PlanningWorld> LocalPlanner<'_, '_, W> {
    /// Beyond the thesis: the last sliding step's displacement `v` again from
    /// `q` (its time kept inside the run's time interval), scaled to the
    /// guard layer, when it keeps the time direction, comes closer to the
    /// goal space than `d` and is admissible.
    pub(super) fn continue_slide(&mut self, q: &Config, v: &V, d: f64) -> Option<Config> {
        let tint = time_interval(q.t, self.dir, &self.target)?;
        let mut c = add_scaled(q, v, 1.0);
        c.t = c.t.clamp(tint.0, tint.1);
        if !self.time_ok(q, &c) || c == *q {
            return None;
        }
        let c = self.ctx.scale_to_guard(q, &c, self.state)?;
        if self.goal_distance(&c) < d - 1e-12 && self.ctx.admissible(&c, self.state) {
            Some(c)
        } else {
            None
        }
    }

    /// Thesis 6.6.2 and appendix D: a sliding step after the step `q → bad`
    /// was found not free.
    pub(super) fn slide(&mut self, q: &Config, bad: &Config) -> Option<Config> {
        let opts = self.ctx.opts;
        // Bisection on the colliding step: q_m is the last free configuration
        // on its grid of 2^iterations cells, found by bisection started at
        // the cell after the later of the last two slides' contacts.
        let bits = opts
            .local
            .bisection_iterations
            .min(MAX_BISECTION_ITERATIONS);
        let cells = 1u64 << bits;
        let hint = self.contacts.iter().flatten().max().map(|&c| c + 1);
        let lo = last_free_index(cells, hint, |i| {
            let probe = q.lerp(bad, i as f64 / cells as f64);
            self.ctx.admissible(&probe, self.state)
        });
        self.contacts = [self.contacts[1], Some(lo)];
        let lo = lo as f64 / cells as f64;
        let qm = q.lerp(bad, lo);
        let d = self.goal_distance(q);
        let step = sub(bad, q);
        let space = self.ctx.space;
        let step_len = space.distance(q, bad);
        let max_len = step_len.max(opts.local.d_schutz_m);

        let mut cands: Vec<Config> = Vec::new();
        let trans: Vec<usize> = (0..3).filter(|&i| space.is_free(i)).collect();
        let rot: Vec<usize> = (3..6).filter(|&i| space.is_free(i)).collect();
        self.linear_side_steps(q, &qm, &step, &trans, max_len, d, &mut cands);
        if rot.len() == 3 {
            self.rotational_side_steps(q, &qm, bad, d, &mut cands);
        } else {
            self.linear_side_steps(q, &qm, &step, &rot, max_len, d, &mut cands);
        }
        // Closest to the goal first; ties keep generation order.
        let mut keyed: Vec<(f64, Config)> = cands
            .into_iter()
            .map(|c| (self.goal_distance(&c), c))
            .collect();
        keyed.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (_, c) in keyed {
            let Some(c) = self.ctx.scale_to_guard(q, &c, self.state) else {
                continue;
            };
            if self.goal_distance(&c) > d + 1e-12 || c == *q {
                continue;
            }
            if self.ctx.admissible(&c, self.state) {
                return Some(c);
            }
        }
        if opts.local.component_slides {
            return self.component_step(q, &step, d);
        }
        None
    }

    /// Beyond the thesis: the colliding step with some of its coordinate
    /// groups (x, y, z, the rotation) dropped, closest to the goal space
    /// first; the first free one that comes closer to the goal space is
    /// taken. In a channel (the block in its box, touching a side and an end
    /// wall) every side step orthogonal to a step that points out of the
    /// channel runs into a wall, while the step's own component along the
    /// channel is free. The time component is always kept, and what is kept
    /// of the pose must be at least [`COMPONENT_SHARE`] of the step's pose
    /// part: at a wall across the way the step's component along the wall
    /// is nearly nothing, and a run that only let the time pass or crept
    /// along there would spend the formal time at a dead end.
    pub(super) fn component_step(&mut self, q: &Config, step: &V, d: f64) -> Option<Config> {
        let space = self.ctx.space;
        let metric = |i: usize| space.weight(i) * step[i];
        let groups: Vec<&[usize]> = [&[0][..], &[1], &[2], &[3, 4, 5]]
            .into_iter()
            .filter(|g| g.iter().any(|&i| space.is_free(i) && step[i] != 0.0))
            .collect();
        let n = groups.len();
        if n < 2 {
            return None;
        }
        let norm2 = |g: &[usize]| g.iter().map(|&i| metric(i).powi(2)).sum::<f64>();
        let full: f64 = groups.iter().map(|g| norm2(g)).sum();
        let mut cands: Vec<(f64, Config)> = Vec::new();
        for mask in 1..(1u32 << n) - 1 {
            let mut c = *q;
            c.t = q.t + step[TIME];
            let mut kept = 0.0;
            for (k, g) in groups.iter().enumerate() {
                if mask & (1 << k) != 0 {
                    kept += norm2(g);
                    for &i in *g {
                        c.set_coord(i, q.coord(i) + step[i]);
                    }
                }
            }
            if kept < COMPONENT_SHARE * COMPONENT_SHARE * full {
                continue;
            }
            let dc = self.goal_distance(&c);
            if dc < d - 1e-12 {
                cands.push((dc, c));
            }
        }
        cands.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (_, c) in cands {
            let Some(c) = self.ctx.scale_to_guard(q, &c, self.state) else {
                continue;
            };
            if self.goal_distance(&c) < d - 1e-12 && self.ctx.admissible(&c, self.state) {
                self.ctx.stats.component_slides += 1;
                return Some(c);
            }
        }
        None
    }

    /// Translational (or coordinate-wise rotational) sliding steps in the
    /// coordinates `block`, orthogonal to the colliding step.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn linear_side_steps(
        &self,
        q: &Config,
        qm: &Config,
        step: &V,
        block: &[usize],
        max_len: f64,
        d: f64,
        out: &mut Vec<Config>,
    ) {
        if block.is_empty() {
            return;
        }
        let space = self.space();
        // Metric coordinates.
        let w: V = std::array::from_fn(|i| space.weight(i));
        let mut v: Vec<f64> = block.iter().map(|&i| w[i] * step[i]).collect();
        let vn = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut basis: Vec<Vec<f64>> = Vec::new();
        if vn > 1e-12 {
            v.iter_mut().for_each(|x| *x /= vn);
            basis.push(v);
        }
        for k in 0..block.len() {
            let mut e = vec![0.0; block.len()];
            e[k] = 1.0;
            for b in &basis {
                let dot: f64 = e.iter().zip(b).map(|(x, y)| x * y).sum();
                e.iter_mut().zip(b).for_each(|(x, y)| *x -= dot * y);
            }
            let n = e.iter().map(|x| x * x).sum::<f64>().sqrt();
            if n > 1e-6 {
                e.iter_mut().for_each(|x| *x /= n);
                basis.push(e);
            }
        }
        // A block of one coordinate (RZ alone when RX, RY are fixed by value
        // constraints) has no direction orthogonal to the step inside it:
        // its side steps are both senses of that coordinate.
        let skip = usize::from(vn > 1e-12 && block.len() > 1);
        // u: metric vector q → q_m; r: metric residual of q_m to the goal.
        let u: V = std::array::from_fn(|i| w[i] * (qm.coord(i) - q.coord(i)));
        let r: V = std::array::from_fn(|i| match self.target.values[i] {
            Some(g) => w[i] * (qm.coord(i) - g),
            None => 0.0,
        });
        let uu: f64 = u.iter().map(|x| x * x).sum();
        let rr: f64 = r.iter().map(|x| x * x).sum();
        for b in basis.iter().skip(skip) {
            for sign in [1.0, -1.0] {
                let mut e = [0.0; COORDS];
                for (k, &i) in block.iter().enumerate() {
                    e[i] = sign * b[k];
                }
                // Condition 1: |u + x e| ≤ max_len.
                let ue: f64 = (0..COORDS).map(|i| u[i] * e[i]).sum();
                let disc1 = ue * ue - uu + max_len * max_len;
                if disc1 <= 0.0 {
                    continue;
                }
                let x1 = -ue + disc1.sqrt();
                // Condition 2: |r + x e_sel| ≤ d (x = √(2dh − h²) for a goal
                // configuration; unbounded in free goal-space coordinates).
                let es: V = std::array::from_fn(|i| {
                    if self.target.values[i].is_some() {
                        e[i]
                    } else {
                        0.0
                    }
                });
                let ee: f64 = es.iter().map(|x| x * x).sum();
                let re: f64 = (0..COORDS).map(|i| r[i] * es[i]).sum();
                let x2 = if ee < 1e-18 {
                    f64::INFINITY
                } else {
                    let disc2 = re * re - ee * (rr - d * d);
                    if disc2 <= 0.0 {
                        0.0
                    } else {
                        (-re + disc2.sqrt()) / ee
                    }
                };
                let x = x1.min(x2);
                if x <= 1e-12 {
                    continue;
                }
                let mut c = *qm;
                for &i in block {
                    c.set_coord(i, qm.coord(i) + x * e[i] / w[i]);
                }
                out.push(c);
            }
        }
    }

    /// Appendix D: rotational sliding steps on SO(3) (all three rotational
    /// DOF free).
    pub(super) fn rotational_side_steps(
        &self,
        q: &Config,
        qm: &Config,
        bad: &Config,
        _d: f64,
        out: &mut Vec<Config>,
    ) {
        let space = self.space();
        let rq = q.rotation();
        let step_rot = bad.rotation() * rq.transpose();
        let sigma1 = step_rot.angle();
        let beta = (qm.rotation() * rq.transpose()).angle();
        // Condition 1: σ'' ≤ σ' (the colliding step's angle; at least the
        // guard layer's angle when the colliding step did not rotate).
        let sigma_lim = sigma1.max(self.ctx.opts.local.d_schutz_m / space.rotation_scale_m_per_rad);
        let gamma1 = gamma_bound(sigma_lim.min(1.5), beta);
        // Condition 2: δ' ≤ δ (only if the goal space selects the rotation).
        let rot_selected = (3..6).all(|i| self.target.values[i].is_some());
        let gamma2 = if rot_selected {
            let mut g = *q;
            for i in 3..6 {
                g.pose[i] = self.target.values[i].unwrap_or(q.pose[i]);
            }
            let delta = (g.rotation() * rq.transpose()).angle();
            gamma_bound(delta.min(1.5), beta).min(gamma_goal(delta, beta))
        } else {
            f64::INFINITY
        };
        let gamma = gamma1.min(gamma2);
        if !lt(1e-9, gamma) {
            return;
        }
        // Side axes orthogonal to the colliding step's rotation axis.
        let axes: Vec<Vector3<f64>> = match step_rot.axis() {
            Some(a) if sigma1 > 1e-9 => {
                let a = a.into_inner();
                let mut v: Vec<Vector3<f64>> = Vec::new();
                for e in [Vector3::x(), Vector3::y(), Vector3::z()] {
                    let mut e = e - a * a.dot(&e);
                    for b in &v {
                        e -= b * b.dot(&e);
                    }
                    if e.norm() > 1e-6 && v.len() < 2 {
                        v.push(e.normalize());
                    }
                }
                v
            }
            _ => vec![Vector3::x(), Vector3::y(), Vector3::z()],
        };
        let rm = qm.rotation();
        for n in axes {
            for sign in [1.0, -1.0] {
                let r = Rotation3::from_axis_angle(&Unit::new_normalize(n), sign * gamma) * rm;
                let mut c = *qm;
                let rpy = nearest_rpy(&r, [qm.pose[3], qm.pose[4], qm.pose[5]]);
                c.pose[3..6].copy_from_slice(&rpy);
                out.push(c);
            }
        }
    }
}

/// Bisection steps beyond which the grid of [`last_free_index`] is not
/// refined (`2^30` cells: far below any guard layer).
pub const MAX_BISECTION_ITERATIONS: usize = 30;

/// The last free cell of a step divided into `cells` (a power of two) whose
/// start (index 0) is free and whose end (index `cells`) is not:
/// bisection on `[0, cells]` for an index `i` free with `i + 1` not, each
/// probe one call of `free`. When `hint` lies strictly inside, it is probed
/// first and the bisection continues on the side it leaves: on a step that
/// is free up to one contact and not after (the usual case over one guard
/// step) the answer is the plain bisection's, in fewer probes when the
/// contact lies near the hint (1 + log2 of the side's cells), one more
/// when it does not.
pub fn last_free_index(cells: u64, hint: Option<u64>, mut free: impl FnMut(u64) -> bool) -> u64 {
    let (mut lo, mut hi) = (0u64, cells);
    if let Some(h) = hint.filter(|&h| h > 0 && h < cells) {
        if free(h) {
            lo = h;
        } else {
            hi = h;
        }
    }
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if free(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Appendix D, condition 1: largest side angle `γ` with `σ'' ≤ σ'` after the
/// approach rotation `β`: `γ ≤ arccos((2 cos σ' + 1 − cos β) / (1 + cos β))`.
pub fn gamma_bound(sigma: f64, beta: f64) -> f64 {
    let cb = beta.cos();
    ((2.0 * sigma.cos() + 1.0 - cb) / (1.0 + cb))
        .clamp(-1.0, 1.0)
        .acos()
}

/// Appendix D, condition 2: largest side angle `γ` with `δ' = δ`, `α = δ − β`:
/// `γ = arccos((2 cos δ + 1 − cos α) / (1 + cos α))`.
pub fn gamma_goal(delta: f64, beta: f64) -> f64 {
    let ca = (delta - beta).cos();
    ((2.0 * delta.cos() + 1.0 - ca) / (1.0 + ca))
        .clamp(-1.0, 1.0)
        .acos()
}

/// Roll–pitch–yaw of `r`, unwrapped to the triple nearest to `reference`
/// (both equivalent triples are considered).
pub fn nearest_rpy(r: &Rotation3<f64>, reference: [f64; 3]) -> [f64; 3] {
    use std::f64::consts::{PI, TAU};
    let (a, b, c) = coplan_values::rpy_from_matrix(r);
    let unwrap = |v: f64, refv: f64| v + TAU * ((refv - v) / TAU).round();
    let cands = [[a, b, c], [a + PI, PI - b, c + PI]];
    let mut best = [0.0; 3];
    let mut best_d = f64::INFINITY;
    for cand in cands {
        let u: [f64; 3] = std::array::from_fn(|k| unwrap(cand[k], reference[k]));
        let dist: f64 = (0..3).map(|k| (u[k] - reference[k]).powi(2)).sum();
        if dist < best_d {
            best_d = dist;
            best = u;
        }
    }
    best
}
