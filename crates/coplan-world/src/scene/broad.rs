//! The broad phase of a collision query: oriented boxes that contain a
//! shape or a whole body, and a separating-axis test that proves two boxes
//! farther apart than a pair's margin. Only a proof counts: a pair the test
//! cannot separate goes on to the exact tests, so the answer of a query is
//! the exact tests' answer, reached with fewer of them.

use nalgebra::{Matrix3, Point3, Vector3};

use crate::pose::Pose;

/// What a separation must exceed beyond the margin to count: GJK, which
/// answers for the pairs the broad phase passes on, stops within a relative
/// 1.5e-7 of the distance, so a proof closer to the margin than this could
/// disagree with it.
const SLACK_M: f64 = 1e-6;

/// A box in the frame of its owner (a shape's body or a body): `owner_from_box`
/// and half extents.
#[derive(Debug, Clone, Copy)]
pub(super) struct BoundBox {
    pub(super) owner_from_box: Pose,
    pub(super) half_m: Vector3<f64>,
}

impl BoundBox {
    /// The box axis-aligned in the owner's frame around `boxes` (each in the owner's frame).
    pub(super) fn around(boxes: &[BoundBox]) -> BoundBox {
        let (mut lo, mut hi) = (Vector3::repeat(f64::MAX), Vector3::repeat(f64::MIN));
        for b in boxes {
            let axes = b.owner_from_box.rotation.to_rotation_matrix();
            // The extent of a rotated box along the owner's axes.
            let reach = axes.matrix().abs() * b.half_m;
            let c = b.owner_from_box.translation.vector;
            lo = lo.inf(&(c - reach));
            hi = hi.sup(&(c + reach));
        }
        BoundBox {
            owner_from_box: Pose::translation(
                (lo.x + hi.x) / 2.0,
                (lo.y + hi.y) / 2.0,
                (lo.z + hi.z) / 2.0,
            ),
            half_m: (hi - lo) / 2.0,
        }
    }

    /// The box placed in the world by `world_from_owner`.
    #[inline]
    pub(super) fn placed(&self, world_from_owner: &Pose) -> PlacedBox {
        let world_from_box = world_from_owner * self.owner_from_box;
        PlacedBox {
            axes: *world_from_box.rotation.to_rotation_matrix().matrix(),
            center: Point3::from(world_from_box.translation.vector),
            half_m: self.half_m,
        }
    }
}

/// A box in the world: its axes as the columns of `axes`.
#[derive(Debug, Clone, Copy)]
pub(super) struct PlacedBox {
    axes: Matrix3<f64>,
    center: Point3<f64>,
    half_m: Vector3<f64>,
}

impl Default for PlacedBox {
    fn default() -> Self {
        PlacedBox {
            axes: Matrix3::identity(),
            center: Point3::origin(),
            half_m: Vector3::zeros(),
        }
    }
}

impl PlacedBox {
    /// Whether the boxes lie farther apart than `margin_m` along one of
    /// their six face normals (the projections onto a unit axis lie at
    /// least as far apart as the boxes).
    #[inline]
    pub(super) fn apart(&self, other: &PlacedBox, margin_m: f64) -> bool {
        let limit = margin_m + SLACK_M;
        let t = other.center - self.center;
        let a_t = self.axes.transpose();
        // c[(i, j)] = |a_i · b_j|
        let c = (a_t * other.axes).abs();
        let along_a = (a_t * t).abs() - self.half_m - c * other.half_m;
        if along_a.max() > limit {
            return true;
        }
        let along_b =
            (other.axes.transpose() * t).abs() - other.half_m - c.transpose() * self.half_m;
        along_b.max() > limit
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    fn cube(half_m: f64, world_from_box: Pose) -> PlacedBox {
        BoundBox {
            owner_from_box: Pose::identity(),
            half_m: Vector3::repeat(half_m),
        }
        .placed(&world_from_box)
    }

    #[test]
    fn proves_only_what_holds() {
        let a = cube(0.5, Pose::identity());
        // 20 mm apart along x
        let b = cube(0.5, Pose::translation(1.02, 0.0, 0.0));
        assert!(a.apart(&b, 0.019));
        assert!(!a.apart(&b, 0.021));
        // turned by 45° about z: its corner reaches 0.5·√2 towards a
        let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_4);
        let c = cube(
            0.5,
            Pose::from_parts(
                nalgebra::Translation3::new(0.5 + 0.5 * 2f64.sqrt() + 0.02, 0.0, 0.0),
                turn,
            ),
        );
        assert!(a.apart(&c, 0.019));
        assert!(!a.apart(&c, 0.021));
    }

    #[test]
    fn around_contains_turned_boxes() {
        let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_4);
        let b = BoundBox {
            owner_from_box: Pose::from_parts(nalgebra::Translation3::new(1.0, 0.0, 0.0), turn),
            half_m: Vector3::new(1.0, 0.1, 0.1),
        };
        let all = BoundBox::around(&[b]);
        let r = (1.1) / 2f64.sqrt();
        assert!((all.half_m.x - r).abs() < 1e-12 && (all.half_m.z - 0.1).abs() < 1e-12);
        assert!((all.owner_from_box.translation.vector.x - 1.0).abs() < 1e-12);
    }
}
