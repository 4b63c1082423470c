//! The cell's bodies as the page draws them: robot links with their URDF
//! primitives and the tool (the world crate's view of the robot), the
//! obstacles and the object with their solids and named frames.

use coplan_driver::world::{self, Cell, CellObject, CellRobot, JointVector, Obstacle, Pose, Solid};

use crate::data::{BodyView, FrameView, GeometryView, RobotView, ShapeView, pose7};

/// One moving body of a robot: a link (index into `Robot::links`) or the
/// tool at the flange (`link: None`).
#[derive(Debug, Clone)]
pub struct RobotBody {
    /// What the page draws.
    pub view: BodyView,
    /// The link, or `None` for the tool.
    pub link: Option<usize>,
}

/// The bodies of a robot that have a shape the page can draw (URDF meshes,
/// which the world crate does not load, are left out).
pub fn robot_bodies(c: &CellRobot) -> Vec<RobotBody> {
    let mut out = Vec::new();
    for (k, link) in c.robot.links().iter().enumerate() {
        let shapes: Vec<ShapeView> = link.collision.iter().filter_map(link_shape).collect();
        if !shapes.is_empty() {
            out.push(RobotBody {
                view: moving_body(format!("{}/{}", c.name, link.name), shapes),
                link: Some(k),
            });
        }
    }
    let tool: Vec<ShapeView> = c.tool.iter().filter_map(solid_shape).collect();
    if !tool.is_empty() {
        out.push(RobotBody {
            view: moving_body(format!("{}/tool", c.name), tool),
            link: None,
        });
    }
    out
}

fn moving_body(name: String, shapes: Vec<ShapeView>) -> BodyView {
    BodyView {
        name,
        pose: None,
        shapes,
        frames: Vec::new(),
    }
}

/// The page's view of a robot.
pub fn robot_view(c: &CellRobot, bodies: &[RobotBody], state: Option<String>) -> RobotView {
    RobotView {
        name: c.name.clone(),
        state,
        bodies: bodies.iter().map(|b| b.view.clone()).collect(),
    }
}

/// Appends the world poses of `bodies` at joint positions `q` to `out`
/// (7 numbers each); `scratch` holds the link poses.
pub fn push_body_poses(
    c: &CellRobot,
    bodies: &[RobotBody],
    q: &JointVector,
    scratch: &mut Vec<Pose>,
    out: &mut Vec<f64>,
) {
    c.robot.link_poses(q, scratch);
    for b in bodies {
        let base_from_body = match b.link {
            Some(k) => scratch.get(k).copied().unwrap_or_else(Pose::identity),
            None => c.robot.forward(q),
        };
        out.extend(pose7(&(c.world_from_base * base_from_body)));
    }
}

/// Joint positions as a [`JointVector`] (extra entries dropped, missing ones 0).
pub fn joint_vector(q: &[f64]) -> JointVector {
    let mut out = [0.0; 6];
    for (o, v) in out.iter_mut().zip(q) {
        *o = *v;
    }
    out
}

/// The page's view of an obstacle (fixed, with its world pose).
pub fn obstacle_view(o: &Obstacle) -> BodyView {
    BodyView {
        name: o.name.clone(),
        pose: Some(pose7(&o.world_from_obstacle)),
        shapes: o.solids.iter().filter_map(solid_shape).collect(),
        frames: frames(&o.frames),
    }
}

/// The page's view of an object (it moves: no fixed pose).
pub fn object_view(o: &CellObject) -> BodyView {
    BodyView {
        name: o.name.clone(),
        pose: None,
        shapes: o.solids.iter().filter_map(solid_shape).collect(),
        frames: frames(&o.frames),
    }
}

fn frames(f: &std::collections::BTreeMap<String, Pose>) -> Vec<FrameView> {
    f.iter()
        .map(|(name, p)| FrameView {
            name: name.clone(),
            pose: pose7(p),
        })
        .collect()
}

/// The robots, obstacles and (when named) the object of a cell.
pub fn cell_parts(
    cell: &Cell,
    object: Option<&str>,
) -> (Vec<Vec<RobotBody>>, Vec<BodyView>, Option<BodyView>) {
    let robots = cell.robots.iter().map(robot_bodies).collect();
    let obstacles = cell.obstacles.iter().map(obstacle_view).collect();
    let object = object.and_then(|o| cell.object(o)).map(object_view);
    (robots, obstacles, object)
}

fn solid_shape(s: &Solid) -> Option<ShapeView> {
    let geometry = match &s.geometry {
        world::Geometry::Box { half_extents_m: h } => GeometryView::Box {
            size: [2.0 * h.x, 2.0 * h.y, 2.0 * h.z],
        },
        world::Geometry::Cylinder { radius_m, length_m } => GeometryView::Cylinder {
            radius: *radius_m,
            length: *length_m,
        },
        world::Geometry::Sphere { radius_m } => GeometryView::Sphere { radius: *radius_m },
        world::Geometry::ConvexMesh { vertices_m, .. } => GeometryView::Mesh {
            vertices: vertices_m
                .iter()
                .flat_map(|v| [v.x, v.y, v.z])
                .map(|x| crate::data::round(x, 1e5))
                .collect(),
        },
        _ => return None,
    };
    Some(ShapeView {
        pose: pose7(&s.body_from_shape),
        geometry,
    })
}

fn link_shape(c: &coplan_robot::CollisionShape) -> Option<ShapeView> {
    let geometry = match &c.geometry {
        coplan_robot::Geometry::Box { half_extents_m: h } => GeometryView::Box {
            size: [2.0 * h.x, 2.0 * h.y, 2.0 * h.z],
        },
        coplan_robot::Geometry::Cylinder { radius_m, length_m } => GeometryView::Cylinder {
            radius: *radius_m,
            length: *length_m,
        },
        coplan_robot::Geometry::Sphere { radius_m } => GeometryView::Sphere { radius: *radius_m },
        coplan_robot::Geometry::Mesh { .. } => return None,
    };
    Some(ShapeView {
        pose: pose7(&c.link_from_shape),
        geometry,
    })
}
