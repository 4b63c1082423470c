//! The task language's pose convention and its conversion to SI transforms.
//!
//! A pose literal `(x, y, z, rx, ry, rz)` is millimetres and degrees with Paul's
//! roll-pitch-yaw: `T = Trans(x, y, z) · Rot(z, rz) · Rot(y, ry) · Rot(x, rx)`
//! (LANGUAGE.md 2.2). Inside coplan every transform is an
//! [`Isometry3<f64>`](nalgebra::Isometry3) in metres and radians; the
//! conversion happens once, at load, through these two functions.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion};

/// A rigid transform in SI units, named by its frames (`world_from_object`).
/// The same type as `coplan_robot::Pose`.
pub type Pose = Isometry3<f64>;

const MM_PER_M: f64 = 1000.0;

/// Converts a language pose `[x_mm, y_mm, z_mm, rx_deg, ry_deg, rz_deg]`
/// (Paul RPY, `T = Trans · Rot(z,RZ) · Rot(y,RY) · Rot(x,RX)`) to an SI [`Pose`].
///
/// ```
/// use coplan_world::pose_from_language;
/// let p = pose_from_language(&[100.0, 0.0, 0.0, 0.0, 0.0, 90.0]);
/// assert!((p.translation.vector.x - 0.1).abs() < 1e-12);
/// // x axis of the rotated frame points along world y
/// let x_axis = p.rotation * nalgebra::Vector3::x();
/// assert!((x_axis.y - 1.0).abs() < 1e-12);
/// ```
pub fn pose_from_language(p: &[f64; 6]) -> Pose {
    let [x, y, z, rx, ry, rz] = *p;
    // nalgebra: from_euler_angles(roll, pitch, yaw) = Rz(yaw) · Ry(pitch) · Rx(roll)
    let rotation =
        UnitQuaternion::from_euler_angles(rx.to_radians(), ry.to_radians(), rz.to_radians());
    Isometry3::from_parts(
        Translation3::new(x / MM_PER_M, y / MM_PER_M, z / MM_PER_M),
        rotation,
    )
}

/// The inverse of [`pose_from_language`]: `[x_mm, y_mm, z_mm, rx_deg, ry_deg, rz_deg]`
/// with `ry ∈ [-90°, 90°]`, `rx, rz ∈ (-180°, 180°]`. At `ry = ±90°` (gimbal
/// lock) `rz` is reported as 0 and the whole rotation about the vertical goes to `rx`.
/// Every transform the tools print goes through this function.
pub fn pose_to_language(pose: &Pose) -> [f64; 6] {
    let t = pose.translation.vector * MM_PER_M;
    let m: Matrix3<f64> = *pose.rotation.to_rotation_matrix().matrix();
    let (rx, ry, rz) = rpy_from_matrix(&m);
    [
        t.x,
        t.y,
        t.z,
        rx.to_degrees(),
        ry.to_degrees(),
        rz.to_degrees(),
    ]
}

/// Paul RPY angles `(rx, ry, rz)` in radians from `R = Rz(rz) · Ry(ry) · Rx(rx)`.
fn rpy_from_matrix(m: &Matrix3<f64>) -> (f64, f64, f64) {
    let cos_ry = m[(0, 0)].hypot(m[(1, 0)]);
    let ry = (-m[(2, 0)]).atan2(cos_ry);
    if cos_ry > 1e-9 {
        let rz = m[(1, 0)].atan2(m[(0, 0)]);
        let rx = m[(2, 1)].atan2(m[(2, 2)]);
        (rx, ry, rz)
    } else if m[(2, 0)] < 0.0 {
        // ry = +90°: R = [[0, sin(rx-rz), cos(rx-rz)], [0, cos(rx-rz), -sin(rx-rz)], [-1, 0, 0]]
        (m[(0, 1)].atan2(m[(1, 1)]), std::f64::consts::FRAC_PI_2, 0.0)
    } else {
        // ry = -90°: R = [[0, -sin(rx+rz), -cos(rx+rz)], [0, cos(rx+rz), -sin(rx+rz)], [1, 0, 0]]
        (
            (-m[(0, 1)]).atan2(m[(1, 1)]),
            -std::f64::consts::FRAC_PI_2,
            0.0,
        )
    }
}

/// The rotation part of [`pose_from_language`] alone, for callers that hold
/// angles only (degrees, Paul RPY).
pub fn rotation_from_language_deg(rx_deg: f64, ry_deg: f64, rz_deg: f64) -> Rotation3<f64> {
    Rotation3::from_euler_angles(
        rx_deg.to_radians(),
        ry_deg.to_radians(),
        rz_deg.to_radians(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::{Matrix4, Vector3};

    fn rot(axis: Vector3<f64>, deg: f64) -> Matrix4<f64> {
        Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), deg.to_radians())
            .to_homogeneous()
    }

    #[test]
    fn matches_trans_rz_ry_rx_product() {
        let p = [67.0, -356.0, 1062.0, 86.0, -157.0, 1.0];
        let expected = Translation3::new(0.067, -0.356, 1.062).to_homogeneous()
            * rot(Vector3::z(), 1.0)
            * rot(Vector3::y(), -157.0)
            * rot(Vector3::x(), 86.0);
        assert_relative_eq!(
            pose_from_language(&p).to_homogeneous(),
            expected,
            epsilon = 1e-12
        );
    }

    #[test]
    fn single_axis_rotations_follow_the_right_hand_rule() {
        let rx = pose_from_language(&[0.0, 0.0, 0.0, 90.0, 0.0, 0.0]);
        assert_relative_eq!(rx.rotation * Vector3::y(), Vector3::z(), epsilon = 1e-12);
        let ry = pose_from_language(&[0.0, 0.0, 0.0, 0.0, 90.0, 0.0]);
        assert_relative_eq!(ry.rotation * Vector3::z(), Vector3::x(), epsilon = 1e-12);
        let rz = pose_from_language(&[0.0, 0.0, 0.0, 0.0, 0.0, 90.0]);
        assert_relative_eq!(rz.rotation * Vector3::x(), Vector3::y(), epsilon = 1e-12);
    }

    #[test]
    fn round_trip_regular_and_gimbal_lock() {
        let cases = [
            [94.0, -112.0, 1027.0, 0.0, 0.0, 0.0],
            [320.0, -5.0, 58.0, 174.0, 1.0, 22.0],
            [-98.0, -103.0, 1115.0, -4.0, -89.0, -52.0],
            [-26.0, 0.0, 0.0, 90.0, 0.0, 90.0],
            [1.0, 2.0, 3.0, 30.0, 90.0, 0.0],
            [1.0, 2.0, 3.0, -30.0, -90.0, 0.0],
            [1.0, 2.0, 3.0, 10.0, 90.0, 40.0],
            [1.0, 2.0, 3.0, 170.0, -179.0, -52.0],
        ];
        for c in cases {
            let pose = pose_from_language(&c);
            let back = pose_to_language(&pose);
            let again = pose_from_language(&back);
            assert_relative_eq!(
                pose.to_homogeneous(),
                again.to_homogeneous(),
                epsilon = 1e-9
            );
            assert!(back[4].abs() <= 90.0 + 1e-9);
        }
        // regular case returns the same numbers
        let back = pose_to_language(&pose_from_language(&[320.0, -5.0, 58.0, 174.0, 1.0, 22.0]));
        for (a, b) in back.iter().zip([320.0, -5.0, 58.0, 174.0, 1.0, 22.0]) {
            assert_relative_eq!(*a, b, epsilon = 1e-9);
        }
    }

    #[test]
    fn rotation_helper_agrees() {
        let r = rotation_from_language_deg(10.0, 20.0, 30.0);
        let p = pose_from_language(&[0.0, 0.0, 0.0, 10.0, 20.0, 30.0]);
        assert_relative_eq!(
            r.matrix(),
            p.rotation.to_rotation_matrix().matrix(),
            epsilon = 1e-12
        );
    }
}
