//! Expressions of a relation's constraints evaluated at a configuration of
//! the planned relation: real arithmetic, the built-in functions, `t`, the
//! relation's own DOF, the DOF of determined relations and frames, frame
//! components (points, vectors, axes, planes) and the measures `DIST` and
//! `ANGLE` between them (thesis 5.2.2, appendix B).
//!
//! A configuration is the pose of A in B of the planned relation `A -> B`;
//! [`Frames`] places every other frame the task reaches through determined
//! relations, either on the static side (`world_from_frame(t)`) or rigidly
//! on the moving side (`A_from_frame(t)`). Frame selectors (`F.ORIGIN`,
//! `F.TX`) are in world coordinates, unqualified components (`Z_AXIS`) in
//! B's, as the language defines them.

use coplan_diagnostics::Span;
use coplan_sema::ir::{
    At, BinOp, Component, EdgeKind, Expr, ExprKind, FrameId, FrameRole, Qualifier, RelationId,
    TaskIr,
};
use coplan_values::dofs_from_pose;
use coplan_world::{Cell, Pose, PoseCurve};
use nalgebra::{Point3, Vector3};

use super::curves;

/// Below this a cross or dot product counts as zero (parallel, orthogonal).
const PARALLEL_EPS: f64 = 1e-9;

/// A value of an expression.
#[derive(Debug, Clone, Copy)]
pub(super) enum Value {
    Real(f64),
    Vector(Vector3<f64>),
    Point(Point3<f64>),
    Axis(Point3<f64>, Vector3<f64>),
    Plane(Point3<f64>, Vector3<f64>),
}

/// Where a frame is.
#[derive(Debug, Clone)]
pub(super) enum Place {
    /// `world_from_frame(t)`.
    Static(PoseCurve),
    /// `A_from_frame(t)`, A the planned relation's moving frame.
    Moving(PoseCurve),
}

/// Every frame's place, and the planned relation.
#[derive(Debug, Clone)]
pub(super) struct Frames {
    /// Per frame of the task, where the determined relations put it.
    pub places: Vec<Option<Place>>,
    /// `target_from_source(t)` of each determined relation other than the planned one.
    pub curves: Vec<Option<PoseCurve>>,
    /// The planned relation.
    pub planned: RelationId,
    /// `world_from_B(t)` of its reference frame B.
    pub world_from_b: PoseCurve,
}

impl Frames {
    /// Places the frames of `ir` around the planned relation `planned`
    /// (`A -> B`): A moving, the world, cell objects the task does not move
    /// and their named frames static, then along every determined relation;
    /// `None` when B is not static.
    pub fn new(ir: &TaskIr, cell: &Cell, planned: RelationId) -> Option<Frames> {
        let curves: Vec<Option<PoseCurve>> = ir
            .relations
            .iter()
            .enumerate()
            .map(|(i, r)| {
                (i != planned && r.is_fully_determined())
                    .then(|| curves::relation_curve(r, i).ok())
                    .flatten()
            })
            .collect();
        let mut places: Vec<Option<Place>> =
            ir.frames.iter().map(|f| cell_place(ir, f, cell)).collect();
        let rel = &ir.relations[planned];
        places[rel.source] = Some(Place::Moving(PoseCurve::Fixed(Pose::identity())));
        // A relation that places a frame the cell also places (an object the
        // task moves) decides: the cell pose is where it rests, not where it is.
        let moved: Vec<bool> = (0..ir.frames.len())
            .map(|f| ir.relations.iter().any(|r| r.source == f && r.described))
            .collect();
        for (f, m) in moved.iter().enumerate() {
            if *m && f != rel.source && !matches!(ir.frames[f].role, FrameRole::World) {
                if let Some(Place::Static(_)) = places[f] {
                    places[f] = None;
                }
            }
        }
        // Determined relations, and named frames fixed to a frame of the task.
        let mut edges: Vec<(FrameId, FrameId, PoseCurve)> = ir
            .relations
            .iter()
            .zip(&curves)
            .filter_map(|(r, c)| Some((r.source, r.target, c.clone()?)))
            .collect();
        for e in &ir.graph.edges {
            if let EdgeKind::NamedFrame {
                transform: Some(object_from_frame),
                ..
            } = &e.kind
            {
                if ir.frames[e.target].role != FrameRole::World {
                    edges.push((e.source, e.target, PoseCurve::Fixed(*object_from_frame)));
                }
            }
        }
        loop {
            let mut changed = false;
            for (s, t, c) in &edges {
                let (s, t) = (*s, *t);
                let next = match (&places[s], &places[t]) {
                    (None, Some(p)) => Some((s, compose(p, c.clone()))),
                    (Some(p), None) => Some((t, compose(p, c.clone().inverse()))),
                    _ => None,
                };
                if let Some((f, p)) = next {
                    places[f] = Some(p);
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        let Some(Place::Static(world_from_b)) = places[rel.target].clone() else {
            return None;
        };
        Some(Frames {
            places,
            curves,
            planned,
            world_from_b,
        })
    }

    /// `world_from_frame` at a configuration (`B_from_A` and `t`).
    fn world_from(&self, f: FrameId, b_from_a: &Pose, t: f64) -> Option<Pose> {
        match self.places.get(f)?.as_ref()? {
            Place::Static(c) => Some(c.at(t)),
            Place::Moving(c) => Some(self.world_from_b.at(t) * b_from_a * c.at(t)),
        }
    }
}

/// The place the cell gives a frame: the world, a cell object's resting
/// pose, a named frame on it.
/// (A named frame on an object of the task is placed through that object.)
fn cell_place(ir: &TaskIr, f: &coplan_sema::ir::Frame, cell: &Cell) -> Option<Place> {
    let fixed = |p: Pose| Some(Place::Static(PoseCurve::Fixed(p)));
    match &f.role {
        FrameRole::World => fixed(Pose::identity()),
        FrameRole::Object { cell_object } => fixed(cell.object(cell_object)?.world_from_object?),
        FrameRole::NamedFrame {
            object: Some(object),
            object_from_frame,
            world_from_frame,
        } if ir.frame_id(object).is_none() => match world_from_frame {
            Some(p) => fixed(*p),
            // A named frame on a cell object that rests where the cell puts it.
            None => fixed(cell.object(object)?.world_from_object? * (*object_from_frame)?),
        },
        _ => None,
    }
}

/// The place of a frame reached from a placed one through `from_frame(t)`.
fn compose(p: &Place, from_frame: PoseCurve) -> Place {
    match p {
        Place::Static(c) => Place::Static(PoseCurve::product(vec![c.clone(), from_frame])),
        Place::Moving(c) => Place::Moving(PoseCurve::product(vec![c.clone(), from_frame])),
    }
}

/// Why an expression cannot be evaluated at configurations: the part and a
/// sentence.
pub(super) type Unsupported = (Span, String);

/// Checks that `e` can be evaluated with `frames`; returns whether it
/// depends on the formal time.
pub(super) fn check(ir: &TaskIr, frames: &Frames, e: &Expr) -> Result<bool, Unsupported> {
    let mut depends_on_t = false;
    let mut bad = None;
    e.walk(&mut |x| {
        if bad.is_some() {
            return;
        }
        match &x.kind {
            ExprKind::Time => depends_on_t = true,
            ExprKind::Variable(v) => {
                bad = Some((x.span, format!("the real variable `{v}` has no value here")))
            }
            ExprKind::Sensor { .. } | ExprKind::RealTime { .. } => {
                bad = Some((
                    x.span,
                    "a sensor or real-time value is known only at run time".into(),
                ))
            }
            ExprKind::Error => bad = Some((x.span, "the expression did not type-check".into())),
            ExprKind::Dof { at, .. } if *at != At::Always => {
                bad = Some((
                    x.span,
                    "a DOF at one instant (`(0)`, `(1)`) in a constraint for every t".into(),
                ))
            }
            ExprKind::Dof {
                qualifier: Some(Qualifier::Frame(f)),
                dof,
                ..
            } if dof.is_rotational() => {
                bad = Some((
                    x.span,
                    format!(
                        "`{}.{dof}` is a rotation of a composed pose, whose roll–pitch–yaw triple is not unique: compare axes with `ANGLE`",
                        ir.frames[*f].name
                    ),
                ))
            }
            ExprKind::Dof {
                qualifier: Some(q),
                ..
            }
            | ExprKind::Component {
                qualifier: Some(q),
                ..
            } => {
                if let Err(why) = known(ir, frames, *q) {
                    bad = Some((x.span, why));
                } else if matches!(q, Qualifier::Frame(_)) || other_relation(frames, *q) {
                    depends_on_t = true;
                }
            }
            _ => {}
        }
    });
    match bad {
        Some(b) => Err(b),
        None => Ok(depends_on_t),
    }
}

fn other_relation(frames: &Frames, q: Qualifier) -> bool {
    matches!(q, Qualifier::Relation(r) if r != frames.planned)
}

/// Whether a qualifier's frame or relation has a known pose.
fn known(ir: &TaskIr, frames: &Frames, q: Qualifier) -> Result<(), String> {
    match q {
        Qualifier::Relation(r) if r == frames.planned || frames.curves[r].is_some() => Ok(()),
        Qualifier::Relation(r) => Err(format!(
            "the relation `{}` is not determined for every t",
            ir.relations[r].name
        )),
        Qualifier::Frame(f) if frames.places[f].is_some() => Ok(()),
        Qualifier::Frame(f) => Err(format!(
            "no determined relation and no cell pose places the frame `{}`",
            ir.frames[f].name
        )),
    }
}

/// The value of a real expression at a configuration (`NaN` when it has none).
pub(super) fn real(frames: &Frames, e: &Expr, q: &coplan_plan::Config) -> f64 {
    let b_from_a = q.isometry();
    match eval(frames, e, &b_from_a, q) {
        Some(Value::Real(x)) => x,
        _ => f64::NAN,
    }
}

fn eval(f: &Frames, e: &Expr, b_from_a: &Pose, q: &coplan_plan::Config) -> Option<Value> {
    let t = q.t;
    Some(match &e.kind {
        ExprKind::Number { value_si, .. } => Value::Real(*value_si),
        ExprKind::Time => Value::Real(t),
        ExprKind::Neg(x) => match eval(f, x, b_from_a, q)? {
            Value::Real(v) => Value::Real(-v),
            Value::Vector(v) => Value::Vector(-v),
            _ => return None,
        },
        ExprKind::Function { function, arg } => match eval(f, arg, b_from_a, q)? {
            Value::Real(v) => Value::Real(function.apply(v)),
            _ => return None,
        },
        ExprKind::Binary { first, rest } => {
            let mut a = eval(f, first, b_from_a, q)?;
            for step in rest {
                a = binary(a, step.op, eval(f, &step.right, b_from_a, q)?)?;
            }
            a
        }
        ExprKind::VectorLiteral(parts) => {
            let mut v = [0.0; 3];
            for (i, p) in parts.iter().take(3).enumerate() {
                v[i] = as_real(eval(f, p, b_from_a, q)?)?;
            }
            Value::Vector(Vector3::from(v))
        }
        ExprKind::Dof { qualifier, dof, .. } => {
            let i = dof.index();
            Value::Real(match qualifier {
                None => q.pose[i],
                Some(Qualifier::Relation(r)) if *r == f.planned => q.pose[i],
                Some(Qualifier::Relation(r)) => dofs_from_pose(&f.curves[*r].as_ref()?.at(t))[i],
                Some(Qualifier::Frame(fr)) => f.world_from(*fr, b_from_a, t)?.translation.vector[i],
            })
        }
        ExprKind::Component {
            qualifier,
            component,
        } => {
            let pose = match qualifier {
                None => *b_from_a,
                Some(Qualifier::Relation(r)) if *r == f.planned => *b_from_a,
                Some(Qualifier::Relation(r)) => f.curves[*r].as_ref()?.at(t),
                Some(Qualifier::Frame(fr)) => f.world_from(*fr, b_from_a, t)?,
            };
            component_of(&pose, *component)
        }
        ExprKind::Dist(a, b) => {
            Value::Real(dist(eval(f, a, b_from_a, q)?, eval(f, b, b_from_a, q)?)?)
        }
        ExprKind::Angle(a, b) => {
            Value::Real(angle(eval(f, a, b_from_a, q)?, eval(f, b, b_from_a, q)?)?)
        }
        _ => return None,
    })
}

fn as_real(v: Value) -> Option<f64> {
    match v {
        Value::Real(x) => Some(x),
        _ => None,
    }
}

fn binary(a: Value, op: BinOp, b: Value) -> Option<Value> {
    use Value::{Real, Vector};
    let v = |x: Value| match x {
        Vector(v) => Some(v),
        Value::Point(p) => Some(p.coords),
        _ => None,
    };
    Some(match (op, a, b) {
        (BinOp::Add, Real(x), Real(y)) => Real(x + y),
        (BinOp::Sub, Real(x), Real(y)) => Real(x - y),
        (BinOp::Mul, Real(x), Real(y)) => Real(x * y),
        (BinOp::Div, Real(x), Real(y)) if y != 0.0 => Real(x / y),
        (BinOp::Mul, Real(x), w) | (BinOp::Mul, w, Real(x)) => Vector(x * v(w)?),
        (BinOp::Div, w, Real(x)) if x != 0.0 => Vector(v(w)? / x),
        (BinOp::Add, x, y) => Vector(v(x)? + v(y)?),
        (BinOp::Sub, x, y) => Vector(v(x)? - v(y)?),
        (BinOp::Dot, x, y) => Real(v(x)?.dot(&v(y)?)),
        (BinOp::Cross, x, y) => Vector(v(x)?.cross(&v(y)?)),
        _ => return None,
    })
}

/// A frame component of `pose` (its columns and origin).
fn component_of(pose: &Pose, c: Component) -> Value {
    let o = Point3::from(pose.translation.vector);
    let col = |i: u8| pose.rotation * Vector3::ith(usize::from(i.min(2)), 1.0);
    match c {
        Component::Origin => Value::Point(o),
        Component::Vector(i) => Value::Vector(col(i)),
        Component::Axis(i) => Value::Axis(o, col(i)),
        Component::Plane(i) => Value::Plane(o, col(i)),
    }
}

/// `DIST` of appendix B; two parallel axes are as far apart as the points
/// of one from the other (the text of 5.2.2: the shortest distance between
/// points of both; the appendix's formula prints 0 there).
fn dist(a: Value, b: Value) -> Option<f64> {
    use Value::{Axis, Plane};
    let point = |v: Value| match v {
        Value::Point(p) => Some(p),
        Value::Vector(v) => Some(Point3::from(v)),
        _ => None,
    };
    Some(match (a, b) {
        (Plane(x, n), Plane(y, m)) | (Plane(x, n), Axis(y, m)) | (Axis(y, m), Plane(x, n)) => {
            let parallel = if matches!(b, Plane(..)) && matches!(a, Plane(..)) {
                n.cross(&m).norm() < PARALLEL_EPS
            } else {
                n.dot(&m).abs() < PARALLEL_EPS
            };
            if parallel { n.dot(&(y - x)).abs() } else { 0.0 }
        }
        (Plane(x, n), r) | (r, Plane(x, n)) => n.dot(&(point(r)? - x)).abs(),
        (Axis(u, a), Axis(v, b)) => {
            let d = a.cross(&b);
            if d.norm() < PARALLEL_EPS {
                a.cross(&(u - v)).norm()
            } else {
                (d / d.norm()).dot(&(u - v)).abs()
            }
        }
        (Axis(u, a), r) | (r, Axis(u, a)) => a.cross(&(u - point(r)?)).norm(),
        (r, s) => (point(r)? - point(s)?).norm(),
    })
}

/// `ANGLE`: between axes the angle of their directions (0–π, the language
/// guide's decision), with a plane appendix B's `arcsin` (0–π/2).
fn angle(a: Value, b: Value) -> Option<f64> {
    use Value::{Axis, Plane};
    Some(match (a, b) {
        (Axis(_, a), Axis(_, b)) => a.dot(&b).clamp(-1.0, 1.0).acos(),
        (Plane(_, n), Axis(_, a)) | (Axis(_, a), Plane(_, n)) => n.dot(&a).abs().min(1.0).asin(),
        (Plane(_, n), Plane(_, m)) => n.cross(&m).norm().min(1.0).asin(),
        _ => return None,
    })
}

/// The text of an expression, for messages (`DIST(Kamera.ORIGIN, Blickpunkt.ORIGIN)`).
pub(super) fn text(ir: &TaskIr, e: &Expr) -> String {
    let q = |q: &Option<Qualifier>| match q {
        None => String::new(),
        Some(Qualifier::Relation(r)) => format!("{}.", ir.relations[*r].name),
        Some(Qualifier::Frame(f)) => format!("{}.", ir.frames[*f].name),
    };
    match &e.kind {
        ExprKind::Number { written, .. } => format!("{written}"),
        ExprKind::Time => "t".into(),
        ExprKind::Variable(v) => v.clone(),
        ExprKind::Dof { qualifier, dof, .. } => format!("{}{dof}", q(qualifier)),
        ExprKind::Component {
            qualifier,
            component,
        } => format!("{}{}", q(qualifier), component_name(*component)),
        ExprKind::Neg(x) => format!("-{}", text(ir, x)),
        ExprKind::Binary { first, rest } => {
            let mut s = text(ir, first);
            for step in rest {
                let op = match step.op {
                    BinOp::Add => "+",
                    BinOp::Sub => "-",
                    BinOp::Mul | BinOp::Dot => "*",
                    BinOp::Div => "/",
                    BinOp::Cross => "×",
                };
                s = format!("{s} {op} {}", text(ir, &step.right));
            }
            s
        }
        ExprKind::Function { function, arg } => {
            format!(
                "{}({})",
                format!("{function:?}").to_uppercase(),
                text(ir, arg)
            )
        }
        ExprKind::Dist(a, b) => format!("DIST({}, {})", text(ir, a), text(ir, b)),
        ExprKind::Angle(a, b) => format!("ANGLE({}, {})", text(ir, a), text(ir, b)),
        _ => "…".into(),
    }
}

fn component_name(c: Component) -> String {
    let axis = |i: u8| ["X", "Y", "Z"][usize::from(i.min(2))];
    match c {
        Component::Origin => "ORIGIN".into(),
        Component::Vector(i) => format!("{}_VECTOR", axis(i)),
        Component::Axis(i) => format!("{}_AXIS", axis(i)),
        Component::Plane(i) => ["YZ_PLANE", "XZ_PLANE", "XY_PLANE"][usize::from(i.min(2))].into(),
    }
}
