//! Poses against the constraints at their time (CP3001, CP3002, CP3014,
//! CP3017, CP3018).
//!
//! START holds at t = 0, GOAL at t = 1, FIXED at every t and the i-th of n
//! support poses of an interpolation at t = i / (n − 1). Each top-level
//! comparison or `IN` range of the relation is evaluated with the pose's DOF
//! values at that t (a function of t at that t); the conjuncts that the
//! plain value, function and range checks of `relation` already judge are
//! left to them, so each fact is reported once. The global constraint is
//! evaluated the same way at t = 0, t = 1 and the support times of the
//! relations it names: `R.TZ(t)` takes the pose that the task fixes for `R`
//! there, `F.TX`–`F.TZ` the position of frame `F` in the world when a chain
//! of such transforms reaches it from the world (rotations of a composed pose
//! are not compared: their roll–pitch–yaw triple is not unique).
//!
//! Conjuncts under `OR` or `NOT`, `<>`, and anything that needs a real
//! variable, a sensor, a real-time selector or a measure (`DIST`, `ANGLE`,
//! components) are not evaluated.

use coplan_diagnostics::Span;
use coplan_syntax::ast::CompareOp;

use super::domains::show_quantity;
use super::flip;
use crate::Checker;
use crate::codes::{self, diag};
use crate::graph::{CLOSE_TOL_M, CLOSE_TOL_RAD};
use crate::ir::{
    At, BinOp, Condition, ConditionKind, Dim, Dof, Expr, ExprKind, Qualifier, RelationConstraints,
    RelationId,
};

/// What fixes a relation's transform at some t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum PoseRole {
    /// `START`, t = 0.
    Start,
    /// `GOAL`, t = 1.
    Goal,
    /// `FIXED`, every t.
    Fixed,
    /// Support pose `index` of `count`, t = index / (count − 1).
    Support {
        /// 0-based.
        index: usize,
        /// The number of support poses.
        count: usize,
    },
    /// Value constraints (or functions of t) for all six DOF.
    Values,
    /// Composed along a chain of other relations' known transforms.
    Chain,
}

impl PoseRole {
    /// The formal time it holds at (`None`: every t).
    pub fn t(self) -> Option<f64> {
        match self {
            PoseRole::Start => Some(0.0),
            PoseRole::Goal => Some(1.0),
            PoseRole::Fixed | PoseRole::Values | PoseRole::Chain => None,
            PoseRole::Support { index, count } => Some(index as f64 / (count.max(2) - 1) as f64),
        }
    }

    /// `START`, `support pose 2`.
    pub fn describe(self) -> String {
        match self {
            PoseRole::Start => "START".into(),
            PoseRole::Goal => "GOAL".into(),
            PoseRole::Fixed => "FIXED pose".into(),
            PoseRole::Support { index, .. } => format!("support pose {}", index + 1),
            PoseRole::Values => "value constraints".into(),
            PoseRole::Chain => "transform the chain gives".into(),
        }
    }
}

/// A transform that the task fixes for a relation.
#[derive(Clone, Debug)]
pub(super) struct KnownPose {
    /// What fixes it.
    pub role: PoseRole,
    /// Its six DOF values (SI).
    pub dofs: [f64; 6],
    /// Where it is written.
    pub span: Span,
    /// True when it holds for every t.
    pub constant: bool,
    /// False when the rotational DOF are not the ones written (a composed
    /// pose: its roll–pitch–yaw triple is not unique); they are not compared.
    pub rotations: bool,
}

/// The poses a relation writes out: START, GOAL, FIXED, support poses.
pub(super) fn written_poses(rc: &RelationConstraints) -> Vec<KnownPose> {
    let known = |p: &crate::ir::PoseConstraint, role: PoseRole| {
        p.dofs_si.map(|dofs| KnownPose {
            role,
            dofs,
            span: p.span,
            constant: role == PoseRole::Fixed,
            rotations: true,
        })
    };
    let mut out: Vec<KnownPose> = [
        rc.start.as_ref().and_then(|p| known(p, PoseRole::Start)),
        rc.goal.as_ref().and_then(|p| known(p, PoseRole::Goal)),
        rc.fixed.as_ref().and_then(|p| known(p, PoseRole::Fixed)),
    ]
    .into_iter()
    .flatten()
    .collect();
    if let Some(i) = &rc.interpolation {
        let count = i.poses.len();
        for (index, p) in i.poses.iter().enumerate() {
            out.extend(known(p, PoseRole::Support { index, count }));
        }
    }
    out
}

/// The relation's transform at `t`, when the task fixes it there.
pub(super) fn pose_at(rc: &RelationConstraints, t: f64) -> Option<KnownPose> {
    let known = |p: Option<&crate::ir::PoseConstraint>, role: PoseRole| {
        let p = p?;
        Some(KnownPose {
            role,
            dofs: p.dofs_si?,
            span: p.span,
            constant: role == PoseRole::Fixed,
            rotations: true,
        })
    };
    let support = || {
        let poses = &rc.interpolation.as_ref()?.poses;
        let count = poses.len();
        // Support pose i is reached at t = i / (n − 1).
        let x = t * (count.max(2) - 1) as f64;
        let index = x.round();
        if (x - index).abs() > 1e-9 || index < 0.0 {
            return None;
        }
        let index = index as usize;
        let role = PoseRole::Support { index, count };
        known(poses.get(index), role)
    };
    known(rc.fixed.as_ref(), PoseRole::Fixed)
        .or_else(|| known(rc.start.as_ref().filter(|_| t == 0.0), PoseRole::Start))
        .or_else(|| known(rc.goal.as_ref().filter(|_| t == 1.0), PoseRole::Goal))
        .or_else(support)
        .or_else(|| values_at(rc, t))
}

/// The six DOF at `t` from value constraints and functions of t alone.
fn values_at(rc: &RelationConstraints, t: f64) -> Option<KnownPose> {
    let mut dofs = [0.0; 6];
    let mut span = None;
    let mut constant = true;
    for dof in Dof::ALL {
        let value = rc
            .values
            .iter()
            .find(|v| v.dof == dof && holds_at(v.at, t))
            .map(|v| (v.value_si, v.span, v.at == At::Always));
        let function = || {
            rc.functions
                .iter()
                .filter(|f| f.dof == dof && holds_at(f.at, t) && f.value.is_function_of_t())
                .find_map(|f| f.value.eval(Some(t)).map(|x| (x, f.span, false)))
        };
        let (x, s, always) = value.or_else(function)?;
        dofs[dof.index()] = x;
        span.get_or_insert(s);
        constant &= always;
    }
    Some(KnownPose {
        role: PoseRole::Values,
        dofs,
        span: span?,
        constant,
        rotations: true,
    })
}

/// Whether a selector evaluated `at` has a value at formal time `t`.
fn holds_at(at: At, t: f64) -> bool {
    match at {
        At::Always => true,
        At::Start => t == 0.0,
        At::End => t == 1.0,
    }
}

/// A frame's position in the world at one t, and the transforms that put it there.
#[derive(Clone, Debug)]
pub(super) struct FramePlace {
    /// The origin in world coordinates (m).
    pub position: [f64; 3],
    /// The transforms of the chain from the world.
    pub via: Vec<Span>,
}

/// What the selectors of a conjunct take at one instant.
pub(super) struct Instant<'a> {
    /// The formal time.
    pub t: f64,
    /// The relation of an unqualified selector, with its pose at t.
    pub own: Option<(&'a str, &'a KnownPose)>,
    /// `R.TZ`: each relation's name and pose at t (empty inside a relation).
    pub relations: &'a [(String, Option<KnownPose>)],
    /// `F.TZ`: each frame's name and world position at t.
    pub frames: &'a [(String, Option<FramePlace>)],
}

/// How a conjunct fails at an instant.
#[derive(Clone, Debug)]
pub(super) struct Violation {
    /// The compared quantity's value.
    pub value: f64,
    /// What it should be (`≥ 200 mm`, `in [0 mm, 5 mm]`).
    pub needed: String,
    /// By how much it misses.
    pub by: f64,
    /// Its dimension.
    pub dim: Dim,
    /// The poses that gave the value, with a label each.
    pub used: Vec<(Span, String)>,
}

/// How `c` fails at `at`, if it can be evaluated there and fails.
pub(super) fn violation(c: &Condition, at: &Instant<'_>) -> Option<Violation> {
    let mut used = Vec::new();
    let (value, dim, needed, by) = match &c.kind {
        ConditionKind::Compare { left, op, right } => {
            let (q, op, v) = if left.is_constant() && !right.is_constant() {
                (right, flip(*op), left)
            } else {
                (left, *op, right)
            };
            let x = eval(q, at, &mut used)?;
            let y = eval(v, at, &mut used)?;
            let dim = q.dim().or(v.dim()).unwrap_or(Dim::FREE);
            let d = x - y;
            let (by, sign) = match op {
                CompareOp::Eq if dim.same(Dim::ANGLE) && !dim.free => (wrapped(d).abs(), "="),
                CompareOp::Eq => (d.abs(), "="),
                CompareOp::Lt => (d, "<"),
                CompareOp::Le => (d, "≤"),
                CompareOp::Gt => (-d, ">"),
                CompareOp::Ge => (-d, "≥"),
                CompareOp::Ne => return None,
            };
            (x, dim, format!("{sign} {}", show_quantity(dim, y)), by)
        }
        ConditionKind::InRange {
            value,
            lower,
            upper,
        } => {
            let x = eval(value, at, &mut used)?;
            let lo = eval(lower, at, &mut used)?;
            let hi = eval(upper, at, &mut used)?;
            let dim = value.dim().unwrap_or(Dim::FREE);
            let needed = format!(
                "in [{}, {}]",
                show_quantity(dim, lo),
                show_quantity(dim, hi)
            );
            (x, dim, needed, (lo - x).max(x - hi))
        }
        _ => return None,
    };
    (by > tolerance(dim, value)).then_some(Violation {
        value,
        needed,
        by,
        dim,
        used,
    })
}

/// The tolerance of a comparison of quantities of dimension `dim` near `x`.
fn tolerance(dim: Dim, x: f64) -> f64 {
    if dim.same(Dim::LENGTH) && !dim.free {
        CLOSE_TOL_M
    } else if dim.same(Dim::ANGLE) && !dim.free {
        CLOSE_TOL_RAD
    } else {
        1e-9 * (1.0 + x.abs())
    }
}

/// An angle difference in (−π, π].
fn wrapped(d: f64) -> f64 {
    let w = d.rem_euclid(std::f64::consts::TAU);
    if w > std::f64::consts::PI {
        w - std::f64::consts::TAU
    } else {
        w
    }
}

/// Evaluates a real expression at an instant; records the poses it reads.
fn eval(e: &Expr, at: &Instant<'_>, used: &mut Vec<(Span, String)>) -> Option<f64> {
    let v = match &e.kind {
        ExprKind::Number { value_si, .. } => *value_si,
        ExprKind::Time => at.t,
        ExprKind::Neg(x) => -eval(x, at, used)?,
        ExprKind::Binary { first, rest } => {
            let mut a = eval(first, at, used)?;
            for step in rest {
                let b = eval(&step.right, at, used)?;
                a = match step.op {
                    BinOp::Add => a + b,
                    BinOp::Sub => a - b,
                    BinOp::Mul => a * b,
                    BinOp::Div if b != 0.0 => a / b,
                    _ => return None,
                };
            }
            a
        }
        ExprKind::Function { function, arg } => function.apply(eval(arg, at, used)?),
        ExprKind::Dof {
            qualifier,
            dof,
            at: when,
        } if holds_at(*when, at.t) => dof_value(*qualifier, *dof, at, used)?,
        _ => return None,
    };
    v.is_finite().then_some(v)
}

/// A DOF selector's value at an instant.
fn dof_value(
    qualifier: Option<Qualifier>,
    dof: Dof,
    at: &Instant<'_>,
    used: &mut Vec<(Span, String)>,
) -> Option<f64> {
    let (span, label, x) = match qualifier {
        None => {
            let (name, pose) = at.own?;
            if dof.is_rotational() && !pose.rotations {
                return None;
            }
            let x = pose.dofs[dof.index()];
            let label = match pose.role {
                PoseRole::Chain => format!("the chain gives `{name}`"),
                role => format!("{} of `{name}`", role.describe()),
            };
            (pose.span, label, x)
        }
        Some(Qualifier::Relation(r)) => {
            let (name, pose) = at.relations.get(r)?;
            let pose = pose.as_ref()?;
            let x = pose.dofs[dof.index()];
            (
                pose.span,
                format!("{} of `{name}`", pose.role.describe()),
                x,
            )
        }
        Some(Qualifier::Frame(f)) => {
            let (name, place) = at.frames.get(f)?;
            let place = place.as_ref().filter(|_| dof.is_translation())?;
            let x = place.position[dof.index()];
            let label = format!("the chain that places `{name}` in the world");
            let (&last, rest) = place.via.split_last()?;
            push_label(used, last, value_label(&label, dof, x));
            for s in rest {
                push_label(used, *s, format!("part of {label}"));
            }
            return Some(x);
        }
    };
    push_label(used, span, value_label(&label, dof, x));
    Some(x)
}

/// `START of `Transport`: TZ = 100 mm`.
fn value_label(what: &str, dof: Dof, x: f64) -> String {
    format!("{what}: {} = {}", dof.as_str(), super::show(dof, x))
}

/// Adds a label, or the value to the label already at `span`.
fn push_label(used: &mut Vec<(Span, String)>, span: Span, label: String) {
    match used.iter_mut().find(|(s, _)| *s == span) {
        Some((_, old)) => {
            if let Some((_, value)) = label.split_once(": ")
                && !old.contains(value)
            {
                old.push_str(", ");
                old.push_str(value);
            }
        }
        None => used.push((span, label)),
    }
}

/// True when the value, function and range checks of `relation` judge `c`
/// against START, GOAL and FIXED already.
fn judged_by_value_checks(c: &Condition) -> bool {
    let own = |e: &Expr| {
        matches!(
            e.kind,
            ExprKind::Dof {
                qualifier: None,
                ..
            }
        )
    };
    let constant = |e: &Expr| e.is_constant() && e.eval(None).is_some();
    match &c.kind {
        ConditionKind::Compare { left, op, right } => {
            let (op, v) = if own(left) {
                (*op, right)
            } else if own(right) {
                (flip(*op), left)
            } else {
                return false;
            };
            match op {
                CompareOp::Eq => constant(v) || v.is_function_of_t(),
                CompareOp::Ne => false,
                _ => constant(v),
            }
        }
        ConditionKind::InRange {
            value,
            lower,
            upper,
        } => own(value) && constant(lower) && constant(upper),
        _ => false,
    }
}

impl Checker<'_> {
    /// Every written pose of relation `id` against its conjuncts at the pose's t.
    pub(super) fn check_poses_at_their_time(
        &mut self,
        id: RelationId,
        conjuncts: &[&Condition],
        rc: &RelationConstraints,
    ) {
        let name = self.ir.relations[id].name.clone();
        for pose in written_poses(rc) {
            let support = matches!(pose.role, PoseRole::Support { .. });
            // A support pose where START, GOAL or FIXED also holds is judged as that pose.
            if support && (rc.fixed.is_some() || pose_at_written(rc, pose.role.t())) {
                continue;
            }
            let times = pose.role.t().map_or(vec![0.0, 1.0], |t| vec![t]);
            for c in conjuncts {
                if !support && judged_by_value_checks(c) {
                    continue;
                }
                let found = times.iter().find_map(|&t| {
                    let at = Instant {
                        t,
                        own: Some((&name, &pose)),
                        relations: &[],
                        frames: &[],
                    };
                    violation(c, &at).map(|v| (t, v))
                });
                if let Some((t, v)) = found {
                    let what = format!("the {} of `{name}`", pose.role.describe());
                    let d = pose_violation((&what, false), code_of(pose.role), c.span, t, &v);
                    self.emit(d);
                }
            }
        }
    }

    /// The global constraint's conjuncts against the poses the task fixes.
    pub(super) fn check_global_at_poses(&mut self, conjuncts: &[&Condition]) {
        let mut cache: std::collections::HashMap<(u64, bool), KnownAt> = Default::default();
        for c in conjuncts {
            let Some((relations, frames)) = named_in(c) else {
                continue;
            };
            let mut times = vec![0.0, 1.0];
            for &r in &relations {
                if let Some(i) = &self.ir.relations[r].constraints.interpolation {
                    let count = i.poses.len();
                    times.extend(
                        (0..count).filter_map(|index| PoseRole::Support { index, count }.t()),
                    );
                }
            }
            times.sort_by(f64::total_cmp);
            times.dedup();
            for t in times {
                let with_frames = !frames.is_empty();
                let known = cache
                    .entry((t.to_bits(), with_frames))
                    .or_insert_with(|| self.instant_data(t, with_frames));
                let at = Instant {
                    t,
                    own: None,
                    relations: &known.relations,
                    frames: &known.frames,
                };
                if let Some(v) = violation(c, &at) {
                    let names = poses_named(&v);
                    let d = pose_violation(
                        (&names.join(" and "), names.len() > 1),
                        &codes::GLOBAL_CONTRADICTS_POSE,
                        c.span,
                        t,
                        &v,
                    );
                    self.emit(d);
                    break;
                }
            }
        }
    }

    /// Each relation's pose and each frame's world position at `t`.
    fn instant_data(&self, t: f64, with_frames: bool) -> KnownAt {
        let relations = self
            .ir
            .relations
            .iter()
            .map(|r| (r.name.clone(), pose_at(&r.constraints, t)))
            .collect();
        let frames = if with_frames && (t == 0.0 || t == 1.0) {
            let places = self.world_places(t);
            self.ir
                .frames
                .iter()
                .zip(places)
                .map(|(f, p)| (f.name.clone(), p))
                .collect()
        } else {
            Vec::new()
        };
        KnownAt { relations, frames }
    }
}

/// What the task fixes at one t: each relation's pose, each frame's place.
struct KnownAt {
    relations: Vec<(String, Option<KnownPose>)>,
    frames: Vec<(String, Option<FramePlace>)>,
}

/// True when START (t = 0), GOAL (t = 1) is written for the time `t`.
fn pose_at_written(rc: &RelationConstraints, t: Option<f64>) -> bool {
    match t {
        Some(0.0) => rc.start.is_some(),
        Some(1.0) => rc.goal.is_some(),
        _ => false,
    }
}

/// The relations and frames that qualify selectors of `c` (`None`: none).
fn named_in(c: &Condition) -> Option<(Vec<RelationId>, Vec<usize>)> {
    let (mut relations, mut frames) = (Vec::new(), Vec::new());
    let mut visit = |e: &Expr| {
        e.walk(&mut |x| match x.kind {
            ExprKind::Dof {
                qualifier: Some(Qualifier::Relation(r)),
                ..
            } => relations.push(r),
            ExprKind::Dof {
                qualifier: Some(Qualifier::Frame(f)),
                ..
            } => frames.push(f),
            _ => {}
        })
    };
    for e in c.compared_exprs() {
        visit(e);
    }
    relations.sort_unstable();
    relations.dedup();
    frames.sort_unstable();
    frames.dedup();
    (!relations.is_empty() || !frames.is_empty()).then_some((relations, frames))
}

/// `the START of `A``, `the FIXED pose of `B``: the poses a violation read.
fn poses_named(v: &Violation) -> Vec<String> {
    v.used
        .iter()
        .filter(|(_, l)| !l.starts_with("part of "))
        .map(|(_, l)| {
            let name = l.split(": ").next().unwrap_or(l);
            if name.starts_with("the ") {
                name.to_string()
            } else {
                format!("the {name}")
            }
        })
        .collect()
}

/// The code of a relation's own pose that violates one of its constraints.
pub(super) fn code_of(role: PoseRole) -> &'static coplan_diagnostics::CodeInfo {
    match role {
        PoseRole::Start => &codes::VALUE_CONTRADICTS_START,
        PoseRole::Goal => &codes::VALUE_CONTRADICTS_GOAL,
        PoseRole::Fixed | PoseRole::Values => &codes::VALUE_CONTRADICTS_FIXED,
        PoseRole::Support { .. } => &codes::CONSTRAINT_CONTRADICTS_SUPPORT,
        PoseRole::Chain => &codes::CONSTRAINT_CONTRADICTS_CHAIN,
    }
}

/// The diagnostic of a pose that violates the constraint at `span` at `t`.
pub(super) fn pose_violation(
    (what, plural): (&str, bool),
    code: &'static coplan_diagnostics::CodeInfo,
    span: Span,
    t: f64,
    v: &Violation,
) -> coplan_diagnostics::Diagnostic {
    let t_text = super::trim(t);
    let mut d = diag(
        code,
        span,
        format!(
            "{what} {} this constraint at t = {t_text} by {}",
            if plural { "violate" } else { "violates" },
            show_quantity(v.dim, v.by)
        ),
    )
    .with_label(
        span,
        format!(
            "at t = {t_text} this is {}, but it must be {}",
            show_quantity(v.dim, v.value),
            v.needed
        ),
    );
    for (s, label) in &v.used {
        d = d.with_label(*s, label.clone());
    }
    d.with_help(format!(
        "change the pose or the constraint so that they agree at t = {t_text}"
    ))
    .with_note("thesis 6.6.6: a constraint holds for every t, so every pose the task fixes must satisfy it at its t")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn support_poses_lie_at_equal_steps_of_t() {
        let t = |index, count| PoseRole::Support { index, count }.t();
        assert_eq!(t(0, 3), Some(0.0));
        assert_eq!(t(1, 3), Some(0.5));
        assert_eq!(t(2, 3), Some(1.0));
        assert_eq!(PoseRole::Fixed.t(), None);
    }

    #[test]
    fn angle_differences_wrap_and_tolerances_follow_the_dimension() {
        assert!((wrapped(std::f64::consts::TAU + 0.1) - 0.1).abs() < 1e-12);
        assert!((wrapped(-0.1) + 0.1).abs() < 1e-12);
        assert_eq!(tolerance(Dim::LENGTH, 5.0), CLOSE_TOL_M);
        assert_eq!(tolerance(Dim::ANGLE, 5.0), CLOSE_TOL_RAD);
        assert!(tolerance(Dim::NONE, 1e6) > 1e-4);
    }

    #[test]
    fn selectors_at_another_time_have_no_value() {
        assert!(holds_at(At::Start, 0.0) && !holds_at(At::Start, 0.5));
        assert!(holds_at(At::End, 1.0) && !holds_at(At::End, 0.0));
        assert!(holds_at(At::Always, 0.25));
    }
}
