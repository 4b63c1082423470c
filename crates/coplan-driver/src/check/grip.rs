//! `CP5030 grip-not-touching`: a grip's fingers meet the surface of the
//! object they hold.
//!
//! A grip is a FIXED relation between an effector and a cell object (or a
//! named frame of one): the tool centre point's pose in the object. Placed
//! there, the tool's solids (the cell's `tool_shape`, in the flange frame)
//! should touch the object: neither stand off it (the grip holds nothing)
//! nor reach into it (the fingers are inside the solid). The measure is the
//! signed distance to the object's solids of points sampled on the surfaces
//! of the tool's solids, the smallest over all points: positive is the gap
//! between fingers and object, negative the depth of the deepest finger
//! point inside it. Boxes, cylinders and spheres are measured; a grip whose
//! tool or object has a mesh solid, or no solid at all, is not checked.

use coplan_diagnostics::{Code, CodeInfo, Diagnostic, Severity, Span};
use coplan_sema::ir::{FrameRole, Relation, TaskIr};
use coplan_world::{Cell, CellObject, CellRobot, Geometry, Pose, Solid};
use nalgebra::{Point3, Vector3};

/// A grip's fingers stand off the object or reach into it.
pub const GRIP_NOT_TOUCHING: CodeInfo = CodeInfo {
    code: Code {
        code: "CP5030",
        name: "grip-not-touching",
    },
    severity: Severity::Warning,
    summary: "At a FIXED grip of an effector on an object, the tool's fingers do not meet the object's surface.",
    why: "A grip holds the object where the tool touches it. Placed at the grip, the tool's solids (the cell's `tool_shape`) should touch the object's solids: the signed distance between them, sampled on the tool's surfaces, must lie within 1 mm of zero. More and the fingers hold nothing; less and they stand inside the object, whose collision with its own tool the planner never tests. The message gives the gap or the depth.",
    example: "Greifpunkt_1 : FIXED : (320, -5, 50, 174, 1, 22)   # fingers 10 mm deep in a block whose top face is at z = 60 mm",
    fix: "Move the grip along the tool's approach by the distance the message gives, or correct the object's or the tool's geometry in the cell so that the fingers end on the object's face.",
};

/// How far a grip's fingers may stand off the object or reach into it (m):
/// a reconstructed grip is not more exact than a millimetre.
pub const TOUCH_TOLERANCE_M: f64 = 1.5e-3;

/// Sample points per edge of a box face (and along a cylinder's side).
const FACE_SAMPLES: usize = 9;
/// Sample points around a cylinder or sphere.
const ROUND_SAMPLES: usize = 36;

/// `CP5030` for every grip of `ir` in `cell` whose fingers do not touch.
pub(super) fn grip_warnings(ir: &TaskIr, cell: &Cell) -> Vec<Diagnostic> {
    ir.relations
        .iter()
        .filter_map(|r| grip_of(ir, cell, r))
        .filter_map(|grip| {
            let distance_m = finger_distance_m(grip.robot, grip.object, &grip.object_from_tcp)?;
            (distance_m.abs() > TOUCH_TOLERANCE_M).then(|| warning(&grip, distance_m))
        })
        .collect()
}

/// One grip: the robot whose tool holds, the object held, the tool centre
/// point in the object's frame, and where the task gives it.
struct Grip<'a> {
    relation: &'a Relation,
    robot: &'a CellRobot,
    object: &'a CellObject,
    object_from_tcp: Pose,
    span: Span,
}

/// The grip a relation describes, when it is a FIXED relation between an
/// effector and a cell object (or a named frame of one).
fn grip_of<'a>(ir: &TaskIr, cell: &'a Cell, relation: &'a Relation) -> Option<Grip<'a>> {
    let fixed = relation.constraints.fixed.as_ref()?;
    let target_from_source = fixed.target_from_source?;
    let source = &ir.frames[relation.source].role;
    let target = &ir.frames[relation.target].role;
    let (manipulator, held, object_from_tcp) = match (source, target) {
        (FrameRole::Effector { manipulator }, held) => (manipulator, held, target_from_source),
        (held, FrameRole::Effector { manipulator }) => {
            (manipulator, held, target_from_source.inverse())
        }
        _ => return None,
    };
    let (object, object_from_held) = match held {
        FrameRole::Object { cell_object } => (cell_object, Pose::identity()),
        FrameRole::NamedFrame {
            object: Some(object),
            object_from_frame: Some(object_from_frame),
            ..
        } => (object, *object_from_frame),
        _ => return None,
    };
    Some(Grip {
        relation,
        robot: cell.robot(manipulator)?,
        object: cell.object(object)?,
        object_from_tcp: object_from_held * object_from_tcp,
        span: fixed.span,
    })
}

fn warning(grip: &Grip<'_>, distance_m: f64) -> Diagnostic {
    let mm = distance_m.abs() * 1000.0;
    let (robot, object) = (&grip.robot.name, &grip.object.name);
    let (message, help) = if distance_m > 0.0 {
        (
            format!(
                "at the grip `{}` the fingers of `{robot}` stay {mm:.1} mm off `{object}`",
                grip.relation.name
            ),
            format!(
                "move the grip {mm:.1} mm towards `{object}` along the tool's approach, or correct the geometry of `{object}` or of the tool in the cell"
            ),
        )
    } else {
        (
            format!(
                "at the grip `{}` the fingers of `{robot}` reach {mm:.1} mm into `{object}`",
                grip.relation.name
            ),
            format!(
                "move the grip {mm:.1} mm back along the tool's approach, or correct the geometry of `{object}` or of the tool in the cell"
            ),
        )
    };
    Diagnostic::warning(GRIP_NOT_TOUCHING.code, grip.span, message)
        .with_help(help)
        .with_note(format!(
            "a grip's fingers touch the object within {:.0} mm (the cell's `tool_shape` against the object's `shape`)",
            TOUCH_TOLERANCE_M * 1000.0
        ))
}

/// The signed distance between the tool's solids at the grip and the
/// object's solids (m): the gap when positive, the depth when negative.
/// `None` when either has no solid or a solid that is not measured.
pub(crate) fn finger_distance_m(
    robot: &CellRobot,
    object: &CellObject,
    object_from_tcp: &Pose,
) -> Option<f64> {
    if robot.tool.is_empty() || object.solids.is_empty() {
        return None;
    }
    let object_from_flange = object_from_tcp * robot.flange_from_tcp.inverse();
    let mut best = f64::INFINITY;
    for solid in &robot.tool {
        let object_from_shape = object_from_flange * solid.body_from_shape;
        for p in surface_points(&solid.geometry)? {
            best = best.min(object_distance_m(object, &(object_from_shape * p))?);
        }
    }
    Some(best)
}

/// The signed distance of a point (object frame) to the union of the
/// object's solids.
fn object_distance_m(object: &CellObject, p: &Point3<f64>) -> Option<f64> {
    object.solids.iter().try_fold(f64::INFINITY, |best, s| {
        Some(best.min(solid_distance_m(s, p)?))
    })
}

fn solid_distance_m(solid: &Solid, p: &Point3<f64>) -> Option<f64> {
    let local = solid.body_from_shape.inverse_transform_point(p);
    signed_distance_m(&solid.geometry, &local)
}

/// The signed distance of a point in the shape's frame to the shape:
/// negative inside.
fn signed_distance_m(geometry: &Geometry, p: &Point3<f64>) -> Option<f64> {
    let outside_inside = |q: Vector3<f64>| {
        let outside = q.map(|c| c.max(0.0)).norm();
        outside + q.max().min(0.0)
    };
    match geometry {
        Geometry::Box { half_extents_m } => Some(outside_inside(p.coords.abs() - half_extents_m)),
        Geometry::Cylinder { radius_m, length_m } => {
            let radial = p.x.hypot(p.y) - radius_m;
            let axial = p.z.abs() - length_m / 2.0;
            let outside = radial.max(0.0).hypot(axial.max(0.0));
            Some(outside + radial.max(axial).min(0.0))
        }
        Geometry::Sphere { radius_m } => Some(p.coords.norm() - radius_m),
        _ => None,
    }
}

/// Points on a solid's surface, in its shape frame: a grid on each box face,
/// rings and lines on a cylinder, a latitude-longitude net on a sphere.
fn surface_points(geometry: &Geometry) -> Option<Vec<Point3<f64>>> {
    let steps = |n: usize| (0..n).map(move |i| i as f64 / (n - 1) as f64 * 2.0 - 1.0);
    let turns = |n: usize| (0..n).map(move |i| i as f64 / n as f64 * std::f64::consts::TAU);
    let mut out = Vec::new();
    match geometry {
        Geometry::Box { half_extents_m: h } => {
            for axis in 0..3 {
                let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                for side in [-1.0, 1.0] {
                    for a in steps(FACE_SAMPLES) {
                        for b in steps(FACE_SAMPLES) {
                            let mut p = Vector3::zeros();
                            p[axis] = side * h[axis];
                            p[u] = a * h[u];
                            p[v] = b * h[v];
                            out.push(Point3::from(p));
                        }
                    }
                }
            }
        }
        Geometry::Cylinder { radius_m, length_m } => {
            for angle in turns(ROUND_SAMPLES) {
                let (s, c) = angle.sin_cos();
                for z in steps(FACE_SAMPLES) {
                    out.push(Point3::new(radius_m * c, radius_m * s, z * length_m / 2.0));
                }
                for r in steps(FACE_SAMPLES).filter(|r| *r >= 0.0) {
                    for side in [-1.0, 1.0] {
                        let (x, y) = (r * radius_m * c, r * radius_m * s);
                        out.push(Point3::new(x, y, side * length_m / 2.0));
                    }
                }
            }
        }
        Geometry::Sphere { radius_m } => {
            for polar in steps(FACE_SAMPLES) {
                let polar = polar * std::f64::consts::FRAC_PI_2;
                for angle in turns(ROUND_SAMPLES) {
                    let (s, c) = angle.sin_cos();
                    let ring = radius_m * polar.cos();
                    out.push(Point3::new(ring * c, ring * s, radius_m * polar.sin()));
                }
            }
        }
        _ => return None,
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use coplan_world::{CellSearchPath, pose_from_language};

    /// The signed finger distance of Puma_1 gripping TRANSPORT's block
    /// straight from above with the tool centre point at height `z_mm`.
    fn block_grip_m(z_mm: f64) -> f64 {
        let cell = CellSearchPath::new().load("Zwei_Pumas_mit_Tisch").unwrap();
        let robot = cell.robot("Puma_1").unwrap();
        let block = cell.object("Block").unwrap();
        let grip = pose_from_language(&[320.0, -5.0, z_mm, 180.0, 0.0, 0.0]);
        finger_distance_m(robot, block, &grip).unwrap()
    }

    #[test]
    fn fingers_ending_on_the_top_face_touch() {
        assert!(block_grip_m(57.0).abs() < 1e-9);
    }

    #[test]
    fn a_floating_grip_measures_its_gap() {
        assert!((block_grip_m(67.0) - 0.010).abs() < 1e-9);
    }

    #[test]
    fn a_penetrating_grip_measures_its_depth() {
        assert!((block_grip_m(50.0) + 0.007).abs() < 1e-9);
    }

    #[test]
    fn the_rod_is_touched_by_fingers_astride_its_line() {
        let cell = CellSearchPath::new().load("Zwei_Pumas").unwrap();
        let grip = pose_from_language(&[-26.0, 0.0, 0.0, 90.0, 0.0, 90.0]);
        let robot = cell.robot("Puma_1").unwrap();
        let rod = cell.object("Stange").unwrap();
        let d = finger_distance_m(robot, rod, &grip).unwrap();
        assert!(d.abs() <= TOUCH_TOLERANCE_M, "{d}");
    }

    #[test]
    fn signed_distances_of_the_primitives() {
        let cube = Geometry::Box {
            half_extents_m: Vector3::new(1.0, 1.0, 1.0),
        };
        let rod = Geometry::Cylinder {
            radius_m: 1.0,
            length_m: 4.0,
        };
        let at = |x, y, z| Point3::new(x, y, z);
        assert_eq!(signed_distance_m(&cube, &at(0.0, 0.0, 3.0)), Some(2.0));
        assert_eq!(signed_distance_m(&cube, &at(0.0, 0.5, 0.0)), Some(-0.5));
        assert_eq!(signed_distance_m(&rod, &at(3.0, 0.0, 0.0)), Some(2.0));
        assert_eq!(signed_distance_m(&rod, &at(0.0, 0.0, 1.5)), Some(-0.5));
        assert_eq!(signed_distance_m(&rod, &at(0.0, 4.0, 6.0)), Some(5.0));
    }
}
