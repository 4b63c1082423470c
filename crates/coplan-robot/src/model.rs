//! URDF → chain.

use std::collections::HashMap;

use nalgebra::{Translation3, Unit, Vector3};

use crate::{
    BoundingSphere, CollisionShape, Geometry, Joint, JointKind, JointLimits, Link, MAX_DOF, Pose,
    Robot, RobotError, Segment, analytic, state,
};

/// URDF's fixed-axis roll-pitch-yaw is the same `Rot(z) · Rot(y) · Rot(x)`
/// product as the language's Paul convention.
fn pose_of(origin: &urdf_rs::Pose) -> Pose {
    let [x, y, z] = origin.xyz.0;
    let [roll, pitch, yaw] = origin.rpy.0;
    coplan_values::pose_from_dofs(&[x, y, z, roll, pitch, yaw])
}

fn finite_pose(origin: &urdf_rs::Pose) -> bool {
    origin
        .xyz
        .0
        .iter()
        .chain(origin.rpy.0.iter())
        .all(|v| v.is_finite())
}

pub(crate) fn build(urdf: urdf_rs::Robot) -> Result<Robot, RobotError> {
    let tree = Tree::index(&urdf)?;
    let root = tree.root()?;
    let root_name = urdf.links[root].name.clone();
    tree.check_reachable(root, &root_name)?;
    let tip = tree.tip()?;
    let tip_name = urdf.links[tip].name.clone();
    let path = tree.path_to(tip, &root_name, &tip_name)?;
    let mut on_path = vec![false; urdf.links.len()];
    on_path[root] = true;
    for &j in &path {
        on_path[tree.child(j)] = true;
    }
    check_joints(&urdf)?;
    let ends = (root_name.as_str(), tip_name.as_str());
    tree.check_serial(&on_path, ends)?;
    check_movable_count(&urdf, &path, ends)?;
    let chain = Chain::along(&tree, root, &path)?;
    let mut placement = chain.placement;
    tree.place_off_chain(&mut placement);
    // link order: chain first, then the others in URDF order
    let mut order = vec![root];
    order.extend(path.iter().map(|&j| tree.child(j)));
    order.extend((0..urdf.links.len()).filter(|l| !on_path[*l]));
    let (links, link_frames, spheres) = placed_links(&urdf, &order, &placement, &root_name)?;

    let mut robot = Robot {
        name: urdf.name.clone(),
        joints: chain.joints,
        links,
        link_frames,
        segments: chain.segments,
        last_from_flange: chain.last_from_flange,
        spheres,
        mesh_bounding_radius_m: 0.0,
        analytic: None,
        labels: state::StateGeometry::default(),
        states: Vec::new(),
    };
    robot.labels = state::StateGeometry::new(&robot);
    robot.analytic = analytic::PumaSolver::detect(&robot);
    robot.states = robot.labels.states(robot.analytic.is_some());
    Ok(robot)
}

/// The URDF's links and joints, indexed: which joint holds each link, which
/// joints hang from it.
struct Tree<'u> {
    urdf: &'u urdf_rs::Robot,
    link_index: HashMap<&'u str, usize>,
    /// The joint whose child each link is.
    parent_joint: Vec<Option<usize>>,
    /// The joints whose parent each link is.
    children: Vec<Vec<usize>>,
}

impl<'u> Tree<'u> {
    /// Indexes the links and joints; every name once, every link with at most one parent.
    fn index(urdf: &'u urdf_rs::Robot) -> Result<Tree<'u>, RobotError> {
        if urdf.links.is_empty() {
            return Err(RobotError::NoLinks);
        }
        let mut link_index: HashMap<&str, usize> = HashMap::new();
        for (i, link) in urdf.links.iter().enumerate() {
            if link_index.insert(link.name.as_str(), i).is_some() {
                return Err(RobotError::DuplicateLink {
                    link: link.name.clone(),
                });
            }
        }
        let mut joint_names: HashMap<&str, usize> = HashMap::new();
        let mut parent_joint: Vec<Option<usize>> = vec![None; urdf.links.len()];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); urdf.links.len()];
        for (j, joint) in urdf.joints.iter().enumerate() {
            if joint_names.insert(joint.name.as_str(), j).is_some() {
                return Err(RobotError::DuplicateJoint {
                    joint: joint.name.clone(),
                });
            }
            let lookup = |name: &str, role: &'static str| {
                link_index
                    .get(name)
                    .copied()
                    .ok_or_else(|| RobotError::UnknownLink {
                        joint: joint.name.clone(),
                        role,
                        link: name.to_owned(),
                    })
            };
            let parent = lookup(&joint.parent.link, "parent")?;
            let child = lookup(&joint.child.link, "child")?;
            if let Some(other) = parent_joint[child] {
                return Err(RobotError::MultipleParents {
                    link: joint.child.link.clone(),
                    joints: vec![urdf.joints[other].name.clone(), joint.name.clone()],
                });
            }
            parent_joint[child] = Some(j);
            children[parent].push(j);
        }
        Ok(Tree {
            urdf,
            link_index,
            parent_joint,
            children,
        })
    }

    fn child(&self, joint: usize) -> usize {
        self.link_index[self.urdf.joints[joint].child.link.as_str()]
    }

    fn parent(&self, joint: usize) -> usize {
        self.link_index[self.urdf.joints[joint].parent.link.as_str()]
    }

    /// The one link that `is` holds for, else the names of all it holds for.
    fn only_link(&self, is: impl Fn(usize) -> bool) -> Result<usize, Vec<String>> {
        let found: Vec<usize> = (0..self.urdf.links.len()).filter(|&l| is(l)).collect();
        match found[..] {
            [one] => Ok(one),
            _ => Err(found
                .iter()
                .map(|&l| self.urdf.links[l].name.clone())
                .collect()),
        }
    }

    /// The one link without a parent joint.
    fn root(&self) -> Result<usize, RobotError> {
        self.only_link(|l| self.parent_joint[l].is_none())
            .map_err(|roots| RobotError::RootNotUnique { roots })
    }

    /// Every link hangs from the root (detects cycles in other components).
    fn check_reachable(&self, root: usize, root_name: &str) -> Result<(), RobotError> {
        let mut reached = vec![false; self.urdf.links.len()];
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            if std::mem::replace(&mut reached[l], true) {
                continue;
            }
            for &j in &self.children[l] {
                stack.push(self.child(j));
            }
        }
        match reached.iter().position(|r| !r) {
            Some(l) => Err(RobotError::Disconnected {
                link: self.urdf.links[l].name.clone(),
                root: root_name.to_owned(),
            }),
            None => Ok(()),
        }
    }

    /// The tip link: `flange` (or else `tool0`) when present, else the unique leaf.
    fn tip(&self) -> Result<usize, RobotError> {
        let named = self.link_index.get("flange");
        if let Some(&t) = named.or_else(|| self.link_index.get("tool0")) {
            return Ok(t);
        }
        self.only_link(|l| self.children[l].is_empty())
            .map_err(|leaves| RobotError::AmbiguousTip { leaves })
    }

    /// The joints from the root to `tip`, in order.
    fn path_to(
        &self,
        tip: usize,
        root_name: &str,
        tip_name: &str,
    ) -> Result<Vec<usize>, RobotError> {
        let mut path = Vec::new();
        let mut l = tip;
        while let Some(j) = self.parent_joint[l] {
            path.push(j);
            l = self.parent(j);
            if path.len() > self.urdf.joints.len() {
                // unreachable after the reachability check, kept as a guard
                return Err(RobotError::Disconnected {
                    link: tip_name.to_owned(),
                    root: root_name.to_owned(),
                });
            }
        }
        path.reverse();
        Ok(path)
    }

    /// Subtrees off the chain must be rigid.
    fn check_serial(&self, on_path: &[bool], (root, tip): (&str, &str)) -> Result<(), RobotError> {
        for (j, joint) in self.urdf.joints.iter().enumerate() {
            if !on_path[self.child(j)] && movable(joint) {
                return Err(RobotError::NonSerialChain {
                    joint: joint.name.clone(),
                    link: joint.child.link.clone(),
                    root: root.to_owned(),
                    tip: tip.to_owned(),
                });
            }
        }
        Ok(())
    }

    /// Places the rigid links off the chain from their placed ancestors.
    fn place_off_chain(&self, placement: &mut [Option<(usize, Pose)>]) {
        let mut changed = true;
        while changed {
            changed = false;
            for (j, joint) in self.urdf.joints.iter().enumerate() {
                let (parent, child) = (self.parent(j), self.child(j));
                if placement[child].is_none() {
                    if let Some((frame, p)) = placement[parent] {
                        placement[child] = Some((frame, p * pose_of(&joint.origin)));
                        changed = true;
                    }
                }
            }
        }
    }
}

fn movable(j: &urdf_rs::Joint) -> bool {
    j.joint_type != urdf_rs::JointType::Fixed
}

/// Every joint has a finite origin and no mimic.
fn check_joints(urdf: &urdf_rs::Robot) -> Result<(), RobotError> {
    for joint in &urdf.joints {
        if !finite_pose(&joint.origin) {
            return Err(RobotError::InvalidOrigin {
                joint: joint.name.clone(),
            });
        }
        if joint.mimic.is_some() {
            return Err(RobotError::MimicJoint {
                joint: joint.name.clone(),
            });
        }
    }
    Ok(())
}

/// The chain moves: 1 to [`MAX_DOF`] of its joints are not fixed.
fn check_movable_count(
    urdf: &urdf_rs::Robot,
    path: &[usize],
    (root, tip): (&str, &str),
) -> Result<(), RobotError> {
    let movable_path: Vec<usize> = path
        .iter()
        .copied()
        .filter(|&j| movable(&urdf.joints[j]))
        .collect();
    if movable_path.is_empty() {
        return Err(RobotError::NoMovableJoints {
            root: root.to_owned(),
            tip: tip.to_owned(),
        });
    }
    if movable_path.len() > MAX_DOF {
        return Err(RobotError::TooManyJoints {
            count: movable_path.len(),
            max: MAX_DOF,
            joints: movable_path
                .iter()
                .map(|&j| urdf.joints[j].name.clone())
                .collect(),
        });
    }
    Ok(())
}

/// The movable joints of the chain, their segments, and where each link of
/// the chain sits.
struct Chain {
    joints: Vec<Joint>,
    segments: Vec<Segment>,
    /// Per URDF link: (chain frame, frame_from_link), for the links placed so far.
    placement: Vec<Option<(usize, Pose)>>,
    last_from_flange: Pose,
}

impl Chain {
    /// Walks the chain's joints from the root, folding fixed joints into the next segment.
    fn along(tree: &Tree<'_>, root: usize, path: &[usize]) -> Result<Chain, RobotError> {
        let mut joints = Vec::new();
        let mut segments = Vec::new();
        let mut placement: Vec<Option<(usize, Pose)>> = vec![None; tree.urdf.links.len()];
        placement[root] = Some((0, Pose::identity()));
        let mut acc = Pose::identity();
        for &j in path {
            let joint = &tree.urdf.joints[j];
            let child = tree.child(j);
            let origin = pose_of(&joint.origin);
            let kind = match joint.joint_type {
                urdf_rs::JointType::Fixed => {
                    acc *= origin;
                    placement[child] = Some((segments.len(), acc));
                    continue;
                }
                urdf_rs::JointType::Revolute => JointKind::Revolute,
                urdf_rs::JointType::Continuous => JointKind::Continuous,
                urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                ref other => {
                    return Err(RobotError::UnsupportedJointType {
                        joint: joint.name.clone(),
                        kind: format!("{other:?}").to_lowercase(),
                    });
                }
            };
            let a = Vector3::from(joint.axis.xyz.0);
            if !a.iter().all(|v| v.is_finite()) || a.norm() < 1e-12 {
                return Err(RobotError::InvalidAxis {
                    joint: joint.name.clone(),
                    axis: joint.axis.xyz.0,
                });
            }
            joints.push(Joint {
                name: joint.name.clone(),
                kind,
                limits: limits_of(joint, kind)?,
            });
            segments.push(Segment {
                origin: acc * origin,
                axis: Unit::new_normalize(a),
                kind,
            });
            acc = Pose::identity();
            placement[child] = Some((segments.len(), Pose::identity()));
        }
        Ok(Chain {
            joints,
            segments,
            placement,
            last_from_flange: acc,
        })
    }
}

/// The links in `order` with their collision shapes, chain frames and bounding spheres.
type PlacedLinks = (Vec<Link>, Vec<(usize, Pose)>, Vec<BoundingSphere>);

fn placed_links(
    urdf: &urdf_rs::Robot,
    order: &[usize],
    placement: &[Option<(usize, Pose)>],
    root_name: &str,
) -> Result<PlacedLinks, RobotError> {
    let mut links = Vec::new();
    let mut link_frames = Vec::new();
    let mut spheres = Vec::new();
    for &l in order {
        let ul = &urdf.links[l];
        let Some((frame, frame_from_link)) = placement[l] else {
            return Err(RobotError::Disconnected {
                link: ul.name.clone(),
                root: root_name.to_owned(),
            });
        };
        let mut collision = Vec::new();
        for c in &ul.collision {
            if !finite_pose(&c.origin) {
                return Err(RobotError::InvalidGeometry {
                    link: ul.name.clone(),
                    reason: "non-finite origin".into(),
                });
            }
            convert_geometry(&ul.name, pose_of(&c.origin), &c.geometry, &mut collision)?;
        }
        spheres.push(BoundingSphere {
            frame,
            center: frame_from_link.translation.vector,
            radius: 0.0,
        });
        for shape in &collision {
            let frame_from_shape = frame_from_link * shape.link_from_shape;
            spheres.push(BoundingSphere {
                frame,
                center: frame_from_shape.translation.vector,
                radius: shape.geometry.bounding_radius_m().unwrap_or(f64::NAN),
            });
        }
        links.push(Link {
            name: ul.name.clone(),
            collision,
        });
        link_frames.push((frame, frame_from_link));
    }
    Ok((links, link_frames, spheres))
}

fn limits_of(joint: &urdf_rs::Joint, kind: JointKind) -> Result<JointLimits, RobotError> {
    let l = &joint.limit;
    let invalid = |reason: String| RobotError::InvalidJointLimits {
        joint: joint.name.clone(),
        reason,
    };
    let acceleration =
        (l.acceleration.is_finite() && l.acceleration > 0.0).then_some(l.acceleration);
    let effort = if l.effort.is_nan() || l.effort < 0.0 {
        return Err(invalid(format!("effort {} is negative", l.effort)));
    } else {
        l.effort
    };
    match kind {
        JointKind::Continuous => {
            let velocity = if l.velocity > 0.0 {
                l.velocity
            } else {
                f64::INFINITY
            };
            Ok(JointLimits {
                lower_rad: f64::NEG_INFINITY,
                upper_rad: f64::INFINITY,
                velocity_rad_s: velocity,
                acceleration_rad_s2: acceleration,
                effort,
            })
        }
        JointKind::Revolute | JointKind::Prismatic => {
            // urdf-rs fills an absent <limit> with zeros (URDF < 1.2) or with
            // infinities (URDF 1.2).
            let absent_old =
                l.lower == 0.0 && l.upper == 0.0 && l.velocity == 0.0 && l.effort == 0.0;
            let absent_new = l.lower == f64::NEG_INFINITY
                && l.upper == f64::INFINITY
                && l.velocity == f64::INFINITY;
            if absent_old || absent_new {
                return Err(RobotError::MissingJointLimits {
                    joint: joint.name.clone(),
                });
            }
            if !(l.lower.is_finite() && l.upper.is_finite()) {
                return Err(invalid(format!(
                    "position limits [{}, {}] must be finite",
                    l.lower, l.upper
                )));
            }
            if l.lower >= l.upper {
                return Err(invalid(format!(
                    "lower {} is not below upper {}",
                    l.lower, l.upper
                )));
            }
            if !(l.velocity.is_finite() && l.velocity > 0.0) {
                return Err(invalid(format!(
                    "velocity {} is not positive and finite",
                    l.velocity
                )));
            }
            Ok(JointLimits {
                lower_rad: l.lower,
                upper_rad: l.upper,
                velocity_rad_s: l.velocity,
                acceleration_rad_s2: acceleration,
                effort,
            })
        }
    }
}

fn convert_geometry(
    link: &str,
    origin: Pose,
    geometry: &urdf_rs::Geometry,
    out: &mut Vec<CollisionShape>,
) -> Result<(), RobotError> {
    let bad = |reason: String| RobotError::InvalidGeometry {
        link: link.to_owned(),
        reason,
    };
    let positive = |v: f64| v.is_finite() && v > 0.0;
    match geometry {
        urdf_rs::Geometry::Box { size } => {
            let s = Vector3::from(size.0);
            if !s.iter().all(|v| positive(*v)) {
                return Err(bad(format!("box size {:?} must be positive", size.0)));
            }
            out.push(CollisionShape {
                link_from_shape: origin,
                geometry: Geometry::Box {
                    half_extents_m: s * 0.5,
                },
            });
        }
        urdf_rs::Geometry::Cylinder { radius, length } => {
            if !(positive(*radius) && positive(*length)) {
                return Err(bad(format!(
                    "cylinder radius {radius} and length {length} must be positive"
                )));
            }
            out.push(CollisionShape {
                link_from_shape: origin,
                geometry: Geometry::Cylinder {
                    radius_m: *radius,
                    length_m: *length,
                },
            });
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            if !(positive(*radius) && positive(*length)) {
                return Err(bad(format!(
                    "capsule radius {radius} and length {length} must be positive"
                )));
            }
            out.push(CollisionShape {
                link_from_shape: origin,
                geometry: Geometry::Cylinder {
                    radius_m: *radius,
                    length_m: *length,
                },
            });
            for sign in [-0.5, 0.5] {
                out.push(CollisionShape {
                    link_from_shape: origin * Translation3::new(0.0, 0.0, sign * length),
                    geometry: Geometry::Sphere { radius_m: *radius },
                });
            }
        }
        urdf_rs::Geometry::Sphere { radius } => {
            if !positive(*radius) {
                return Err(bad(format!("sphere radius {radius} must be positive")));
            }
            out.push(CollisionShape {
                link_from_shape: origin,
                geometry: Geometry::Sphere { radius_m: *radius },
            });
        }
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let s = scale
                .as_ref()
                .map_or(Vector3::new(1.0, 1.0, 1.0), |s| Vector3::from(s.0));
            if !s.iter().all(|v| v.is_finite()) {
                return Err(bad(format!("mesh `{filename}` has a non-finite scale")));
            }
            out.push(CollisionShape {
                link_from_shape: origin,
                geometry: Geometry::Mesh {
                    path: filename.clone(),
                    scale: s,
                },
            });
        }
    }
    Ok(())
}
