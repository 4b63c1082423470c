//! The one module that talks to parry (parry3d-f64 0.25, nalgebra-native).
//!
//! Every solid becomes a convex support-mapped shape ([`Convex`]); a pair
//! is tested with parry's GJK (`gjk::closest_points` without the exact
//! distance) with the pair's inflation as the margin, which answers exactly
//! "is the distance below `d`" and stops as soon as a separating direction
//! proves the contrary or the distance is known to lie below `d`; a
//! direction that separated the pair before is tried first. Distances (clearance) use parry's GJK distance.
//! Why parry 0.25 and not the current glam-based parry: `docs/architecture.md`,
//! "World and collision".

use nalgebra::{Point3, Rotation3, Unit, UnitQuaternion, Vector3};
use parry3d_f64::query::details::distance_support_map_support_map;
use parry3d_f64::query::gjk::{self, CSOPoint, GJKResult, VoronoiSimplex};
use parry3d_f64::shape::{Ball, ConvexPolyhedron, Cuboid, Cylinder, SupportMap};

use crate::geometry::Geometry;
use crate::pose::Pose;

/// A convex shape in parry's conventions.
#[derive(Debug, Clone)]
pub(crate) enum Convex {
    Cuboid(Cuboid),
    Cylinder(Cylinder),
    Ball(Ball),
    Hull(ConvexPolyhedron),
}

impl SupportMap for Convex {
    #[inline]
    fn local_support_point(&self, dir: &Vector3<f64>) -> Point3<f64> {
        match self {
            Convex::Cuboid(s) => s.local_support_point(dir),
            Convex::Cylinder(s) => s.local_support_point(dir),
            Convex::Ball(s) => s.local_support_point(dir),
            Convex::Hull(s) => s.local_support_point(dir),
        }
    }
}

/// Converts a solid's geometry. Returns the parry shape and `shape_from_parry`
/// (parry's cylinders run along y, ours along z).
pub(crate) fn to_parry(geometry: &Geometry) -> Result<(Convex, Pose), String> {
    Ok(match geometry {
        Geometry::Box { half_extents_m } => (
            Convex::Cuboid(Cuboid::new(*half_extents_m)),
            Pose::identity(),
        ),
        Geometry::Cylinder { radius_m, length_m } => {
            let y_to_z = UnitQuaternion::from_rotation_matrix(&Rotation3::from_axis_angle(
                &Vector3::x_axis(),
                std::f64::consts::FRAC_PI_2,
            ));
            (
                Convex::Cylinder(Cylinder::new(length_m / 2.0, *radius_m)),
                Pose::from_parts(nalgebra::Translation3::identity(), y_to_z),
            )
        }
        Geometry::Sphere { radius_m } => (Convex::Ball(Ball::new(*radius_m)), Pose::identity()),
        Geometry::ConvexMesh { vertices_m, source } => {
            let hull = ConvexPolyhedron::from_convex_hull(vertices_m)
                .ok_or_else(|| format!("{source}: the mesh has no 3-dimensional convex hull"))?;
            (Convex::Hull(hull), Pose::identity())
        }
    })
}

/// The smallest box along the shape's own (parry) axes that contains it:
/// centre and half extents.
pub(crate) fn local_box(shape: &Convex) -> (Point3<f64>, Vector3<f64>) {
    match shape {
        Convex::Cuboid(s) => (Point3::origin(), s.half_extents),
        Convex::Cylinder(s) => (
            Point3::origin(),
            Vector3::new(s.radius, s.half_height, s.radius),
        ),
        Convex::Ball(s) => (Point3::origin(), Vector3::repeat(s.radius)),
        Convex::Hull(s) => {
            let (mut lo, mut hi) = (Vector3::repeat(f64::MAX), Vector3::repeat(f64::MIN));
            for p in s.points() {
                lo = lo.inf(&p.coords);
                hi = hi.sup(&p.coords);
            }
            (Point3::from((lo + hi) / 2.0), (hi - lo) / 2.0)
        }
    }
}

/// Converts a robot link's collision geometry. Meshes come back as `None`
/// (the caller loads their vertices).
pub(crate) fn robot_geometry(g: &coplan_robot::Geometry) -> Option<Geometry> {
    match g {
        coplan_robot::Geometry::Box { half_extents_m } => Some(Geometry::Box {
            half_extents_m: *half_extents_m,
        }),
        coplan_robot::Geometry::Cylinder { radius_m, length_m } => Some(Geometry::Cylinder {
            radius_m: *radius_m,
            length_m: *length_m,
        }),
        coplan_robot::Geometry::Sphere { radius_m } => Some(Geometry::Sphere {
            radius_m: *radius_m,
        }),
        _ => None,
    }
}

/// Whether two shapes come closer than `margin_m` (touching or overlapping
/// counts). Exact up to GJK's tolerance.
///
/// `apart_along` is a unit direction in `a`'s frame that proved the pair
/// apart in an earlier query (zero when none). Successive queries of a
/// planner lie close together, so it usually proves them apart again with
/// one pair of support points, before GJK runs; a direction GJK finds
/// replaces it. GJK stops as soon as
/// the pair is known to be within the margin (no exact distance needed).
#[inline]
pub(crate) fn closer_than(
    world_from_a: &Pose,
    a: &Convex,
    world_from_b: &Pose,
    b: &Convex,
    margin_m: f64,
    apart_along: &mut Vector3<f64>,
) -> bool {
    if let (Convex::Ball(x), Convex::Ball(y)) = (a, b) {
        let d = (world_from_a.translation.vector - world_from_b.translation.vector).norm();
        return d <= x.radius + y.radius + margin_m;
    }
    let a_from_b = world_from_a.inv_mul(world_from_b);
    let remembered = *apart_along != Vector3::zeros();
    if remembered {
        // The support point of the CSO `a - b` along the direction: when the
        // whole CSO lies farther than the margin beyond the origin against
        // it, the shapes are apart by more than the margin.
        let cso = CSOPoint::from_shapes(&a_from_b, a, b, apart_along);
        if -apart_along.dot(&cso.point.coords) > margin_m {
            return false;
        }
    }
    // GJK from the centres' difference (parry's default start): started
    // from the remembered direction it took longer on the measured tasks.
    let start =
        Unit::try_new(-a_from_b.translation.vector, f64::EPSILON).unwrap_or_else(Vector3::x_axis);
    let mut simplex = VoronoiSimplex::new();
    simplex.reset(CSOPoint::from_shapes(&a_from_b, a, b, &start));
    match gjk::closest_points(&a_from_b, a, b, margin_m, false, &mut simplex) {
        GJKResult::NoIntersection(dir) => {
            *apart_along = dir.into_inner();
            false
        }
        GJKResult::Intersection | GJKResult::Proximity(_) | GJKResult::ClosestPoints(..) => true,
    }
}

/// Distance between two shapes (0 when they overlap).
pub(crate) fn distance(world_from_a: &Pose, a: &Convex, world_from_b: &Pose, b: &Convex) -> f64 {
    let a_from_b = world_from_a.inv_mul(world_from_b);
    distance_support_map_support_map(&a_from_b, a, b).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cylinder_axis_is_z() {
        let (c, shape_from_parry) = to_parry(&Geometry::Cylinder {
            radius_m: 0.1,
            length_m: 1.0,
        })
        .unwrap();
        let (ball, _) = to_parry(&Geometry::Sphere { radius_m: 0.01 }).unwrap();
        // a ball 0.45 m up the z axis touches the cylinder, 0.45 m along y does not
        let on_z = Pose::translation(0.0, 0.0, 0.45);
        let on_y = Pose::translation(0.0, 0.45, 0.0);
        assert!(closer_than(
            &shape_from_parry,
            &c,
            &on_z,
            &ball,
            0.0,
            &mut Vector3::zeros()
        ));
        assert!(!closer_than(
            &shape_from_parry,
            &c,
            &on_y,
            &ball,
            0.0,
            &mut Vector3::zeros()
        ));
    }

    #[test]
    fn margin_is_exact_for_boxes() {
        let (b, _) = to_parry(&Geometry::Box {
            half_extents_m: Vector3::new(0.5, 0.5, 0.5),
        })
        .unwrap();
        let other = Pose::translation(1.0 + 0.02, 0.0, 0.0);
        let closer = |margin_m| {
            closer_than(
                &Pose::identity(),
                &b,
                &other,
                &b,
                margin_m,
                &mut Vector3::zeros(),
            )
        };
        assert!(!closer(0.019));
        assert!(closer(0.021));
        assert!((distance(&Pose::identity(), &b, &other, &b) - 0.02).abs() < 1e-9);
    }
}
