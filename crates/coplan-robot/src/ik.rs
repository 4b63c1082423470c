//! Inverse kinematics of a [`Robot`]: every solution labelled with its
//! kinematic state, the solution in one state, and the joint limits a state allows.

use crate::{JointKind, JointLimits, JointVector, KinematicState, MAX_DOF, Pose, Robot, numeric};

/// One solution of [`Robot::inverse`].
#[derive(Copy, Clone, PartialEq, Debug)]
pub struct IkSolution {
    /// The kinematic state of `q` (equal to [`Robot::kinematic_state`]`(q)`
    /// away from singular configurations).
    pub state: KinematicState,
    /// The joint vector; each angle is the representative inside the joint's
    /// limits when there is one, else the one in `(-π, π]`.
    pub q: JointVector,
    /// Whether every joint lies within its position limits.
    pub within_limits: bool,
    /// The first joint (index into [`Robot::joints`]) outside its limits.
    pub violated_joint: Option<usize>,
}

/// Every solution of an inverse kinematics query, at most one per kinematic
/// state (so at most 8); stored inline, without heap allocation.
#[derive(Copy, Clone, Debug)]
pub struct IkSolutions {
    pub(crate) items: [IkSolution; 8],
    pub(crate) len: usize,
}

impl Default for IkSolutions {
    fn default() -> Self {
        let empty = IkSolution {
            state: KinematicState::default(),
            q: [0.0; MAX_DOF],
            within_limits: false,
            violated_joint: None,
        };
        IkSolutions {
            items: [empty; 8],
            len: 0,
        }
    }
}

impl IkSolutions {
    /// Number of solutions.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there is no solution (the pose is out of reach).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The solutions as a slice, in the order of [`KinematicState::ALL`].
    pub fn as_slice(&self) -> &[IkSolution] {
        &self.items[..self.len]
    }

    /// The solution in `state`, if the pose has one there.
    pub fn get(&self, state: KinematicState) -> Option<&IkSolution> {
        self.as_slice().iter().find(|s| s.state == state)
    }

    /// Iterates over `(state, q, within_limits)`.
    pub fn iter(&self) -> IkIter<'_> {
        IkIter {
            inner: self.as_slice().iter(),
        }
    }

    /// Keeps at most one solution per state (first wins) and sorts by state.
    pub(crate) fn push(&mut self, solution: IkSolution) {
        if self.len < self.items.len() && self.get(solution.state).is_none() {
            self.items[self.len] = solution;
            self.len += 1;
        }
    }

    /// Appends a solution whose state is known not to be present yet.
    pub(crate) fn push_unique(&mut self, solution: IkSolution) {
        if self.len < self.items.len() {
            self.items[self.len] = solution;
            self.len += 1;
        }
    }

    fn sort(&mut self) {
        self.items[..self.len].sort_by_key(|s| s.state);
    }
}

/// Iterator over `(state, q, within_limits)` of an [`IkSolutions`].
#[derive(Clone, Debug)]
pub struct IkIter<'a> {
    inner: std::slice::Iter<'a, IkSolution>,
}

impl Iterator for IkIter<'_> {
    type Item = (KinematicState, JointVector, bool);

    fn next(&mut self) -> Option<Self::Item> {
        self.inner.next().map(|s| (s.state, s.q, s.within_limits))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        self.inner.size_hint()
    }
}

impl ExactSizeIterator for IkIter<'_> {}

impl<'a> IntoIterator for &'a IkSolutions {
    type Item = (KinematicState, JointVector, bool);
    type IntoIter = IkIter<'a>;

    fn into_iter(self) -> IkIter<'a> {
        self.iter()
    }
}

impl Robot {
    /// Every inverse kinematics solution of `base_from_flange`, at most one per
    /// kinematic state, each flagged whether it lies within the joint limits.
    /// Empty when the pose is out of reach.
    pub fn inverse(&self, base_from_flange: &Pose) -> IkSolutions {
        let mut out = IkSolutions::default();
        match &self.analytic {
            Some(solver) => solver.solve_all(self, base_from_flange, &mut out),
            None => numeric::solve(self, base_from_flange, None, None, &mut out),
        }
        out.sort();
        out
    }

    /// How far `base_from_flange` lies out of the arm's reach, metres: the
    /// distance of its wrist centre from the set of wrist centres that some
    /// kinematic state reaches (joint limits aside); 0 when one does. `None`
    /// for a robot without closed-form inverse kinematics, whose reach is
    /// not known in closed form. See the PUMA solver for how it is measured.
    pub fn reach_shortfall_m(&self, base_from_flange: &Pose) -> Option<f64> {
        self.analytic
            .as_ref()
            .map(|solver| solver.reach_shortfall_m(base_from_flange))
    }

    /// The solution in `state`, whether or not it lies within the limits.
    pub fn solve_in_state(
        &self,
        base_from_flange: &Pose,
        state: KinematicState,
    ) -> Option<IkSolution> {
        match &self.analytic {
            Some(solver) => solver.solve_one(self, base_from_flange, state),
            None => {
                let mut out = IkSolutions::default();
                numeric::solve(self, base_from_flange, Some(state), None, &mut out);
                out.get(state).copied()
            }
        }
    }

    /// The joint vector reaching `base_from_flange` in `state`, if there is one
    /// and it lies within the joint limits.
    pub fn inverse_in_state(
        &self,
        base_from_flange: &Pose,
        state: KinematicState,
    ) -> Option<JointVector> {
        self.solve_in_state(base_from_flange, state)
            .filter(|s| s.within_limits)
            .map(|s| s.q)
    }

    /// Like [`Robot::inverse_in_state`], but among the representatives of each
    /// angle modulo 2π within the limits picks the one nearest `reference`
    /// (for continuity along a path; matters for joints with more than 360°).
    pub fn inverse_in_state_near(
        &self,
        base_from_flange: &Pose,
        state: KinematicState,
        reference: &JointVector,
    ) -> Option<JointVector> {
        let solution = match &self.analytic {
            Some(solver) => solver.solve_one(self, base_from_flange, state),
            None => {
                let mut out = IkSolutions::default();
                numeric::solve(
                    self,
                    base_from_flange,
                    Some(state),
                    Some(reference),
                    &mut out,
                );
                out.get(state).copied()
            }
        }?;
        let mut q = solution.q;
        for (i, joint) in self.joints.iter().enumerate() {
            if joint.kind == JointKind::Prismatic {
                continue;
            }
            q[i] = nearest_representative(q[i], reference[i], &joint.limits)?;
        }
        Some(q)
    }

    /// The kinematic state of `q` (deterministic; agrees with the labels of
    /// [`Robot::inverse`] away from singular configurations).
    pub fn kinematic_state(&self, q: &JointVector) -> KinematicState {
        match &self.analytic {
            Some(solver) => solver.state_of(q),
            None => self.labels.state_of(self, q),
        }
    }

    /// The joint limits `lower..upper` narrowed to what `state` allows.
    ///
    /// A kinematic state is bounded by singular configurations, and for a
    /// solver-backed (PUMA-type) arm two of its terms depend on one joint
    /// each: the wrist term on joint 5 only (`sin q5`), the elbow term, given
    /// the arm term, on joint 3 only. Inside `state` those joints can therefore move only
    /// within the part of their limits where the term matches; this returns
    /// the largest such contiguous interval (exact to 1e-9 rad) for joints 3
    /// and 5 and the limits unchanged for the other joints (the arm term
    /// depends on joints 2 and 3 together and is not a joint interval). A
    /// path that stays in one state never crosses these bounds, so a planner
    /// can treat them as joint limits (its repulsive potential then keeps the
    /// arm away from the wrist and elbow singularities). Robots without an
    /// analytic solver get the limits unchanged. When the state's term does
    /// not occur inside the limits at all, the joint's interval is empty
    /// (`lower == upper`, at the upper limit).
    pub fn limits_in_state(
        &self,
        state: KinematicState,
        lower: &JointVector,
        upper: &JointVector,
    ) -> (JointVector, JointVector) {
        let (mut lo, mut hi) = (*lower, *upper);
        if self.analytic.is_none() || self.dof() < 6 {
            return (lo, hi);
        }
        let matches = |joint: usize, v: f64| {
            let mut q = [0.0; 6];
            q[joint] = v;
            let s = self.kinematic_state(&q);
            match joint {
                // The elbow term is named in the arm plane: reaching the other
                // way round (the other arm term) swaps above and below for the
                // same joint-3 angle.
                2 => (s.elbow() == state.elbow()) == (s.arm() == state.arm()),
                _ => s.wrist() == state.wrist(),
            }
        };
        for joint in [2, 4] {
            let (a, b) = (lower[joint], upper[joint]);
            if !(a.is_finite() && b.is_finite() && b > a) {
                continue;
            }
            let (l, h) = largest_matching_run(a, b, |v| matches(joint, v));
            lo[joint] = l;
            hi[joint] = h;
        }
        (lo, hi)
    }

    /// All kinematic states this robot distinguishes, sorted.
    pub fn kinematic_states(&self) -> &[KinematicState] {
        &self.states
    }

    /// Fits every angle of `q` into the limits modulo 2π (see `fit_angle`)
    /// and reports the first joint that does not fit.
    pub(crate) fn fit(&self, q: &mut JointVector) -> Option<usize> {
        let mut violated = None;
        for (i, (joint, value)) in self.joints.iter().zip(q.iter_mut()).enumerate() {
            let (v, ok) = fit_angle(*value, &joint.limits, joint.kind);
            *value = v;
            if !ok && violated.is_none() {
                violated = Some(i);
            }
        }
        violated
    }
}

/// Maps an angle into the joint's limits modulo 2π: the representative in
/// `(-π, π]` when it is inside, else the inside one nearest the middle of the
/// range; `(wrapped, false)` when none is inside.
fn fit_angle(angle: f64, limits: &JointLimits, kind: JointKind) -> (f64, bool) {
    use std::f64::consts::TAU;
    if kind == JointKind::Prismatic {
        return (angle, limits.contains(angle));
    }
    if !angle.is_finite() {
        return (angle, false);
    }
    let clamp = |v: f64| v.clamp(limits.lower_rad, limits.upper_rad);
    let w = coplan_values::wrap_angle(angle);
    if limits.contains(w) {
        return (clamp(w), true);
    }
    let mid = if limits.lower_rad.is_finite() && limits.upper_rad.is_finite() {
        0.5 * (limits.lower_rad + limits.upper_rad)
    } else {
        0.0
    };
    let candidate = w + TAU * ((mid - w) / TAU).round();
    for c in [candidate, candidate - TAU, candidate + TAU] {
        if limits.contains(c) {
            return (clamp(c), true);
        }
    }
    (w, false)
}

fn nearest_representative(angle: f64, reference: f64, limits: &JointLimits) -> Option<f64> {
    use std::f64::consts::TAU;
    let reference = if reference.is_finite() {
        reference
    } else {
        0.0
    };
    let base = angle + TAU * ((reference - angle) / TAU).round();
    let mut best: Option<f64> = None;
    for c in [
        base,
        base - TAU,
        base + TAU,
        base - 2.0 * TAU,
        base + 2.0 * TAU,
    ] {
        if limits.contains(c) && best.is_none_or(|b| (c - reference).abs() < (b - reference).abs())
        {
            best = Some(c.clamp(limits.lower_rad, limits.upper_rad));
        }
    }
    best
}

/// The largest contiguous sub-interval of `[a, b]` on which `matches` holds,
/// assuming `matches` changes value only finitely often (found on a grid of
/// 256 cells, its ends refined by bisection to 1e-9); `(b, b)` when no grid
/// point matches.
fn largest_matching_run(a: f64, b: f64, matches: impl Fn(f64) -> bool) -> (f64, f64) {
    const CELLS: usize = 256;
    let at = |i: usize| a + (b - a) * i as f64 / CELLS as f64;
    let hits: Vec<bool> = (0..=CELLS).map(|i| matches(at(i))).collect();
    let mut best: Option<(usize, usize)> = None;
    let mut i = 0;
    while i <= CELLS {
        if hits[i] {
            let start = i;
            while i < CELLS && hits[i + 1] {
                i += 1;
            }
            if best.is_none_or(|(s, e)| i - start > e - s) {
                best = Some((start, i));
            }
        }
        i += 1;
    }
    let Some((s, e)) = best else {
        return (b, b);
    };
    // Refine a boundary between a matching grid point `inside` and a
    // non-matching one `outside`.
    let refine = |mut inside: f64, mut outside: f64| {
        while (outside - inside).abs() > 1e-9 {
            let mid = 0.5 * (inside + outside);
            if matches(mid) {
                inside = mid;
            } else {
                outside = mid;
            }
        }
        inside
    };
    let lo = if s == 0 { a } else { refine(at(s), at(s - 1)) };
    let hi = if e == CELLS {
        b
    } else {
        refine(at(e), at(e + 1))
    };
    (lo, hi)
}
