//! The task language's pose convention, in SI and in the language's units.
//!
//! A pose `(x, y, z, rx, ry, rz)` is a translation followed by Paul's
//! roll-pitch-yaw: `T = Trans(x, y, z) · Rot(z, rz) · Rot(y, ry) · Rot(x, rx)`
//! (the thesis, 5.2; LANGUAGE.md 2.2). In a task it is written in millimetres
//! and degrees; inside coplan every transform is an [`Isometry3<f64>`] in
//! metres and radians. Every conversion between the two goes through this module.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// A rigid transform in SI units, named by its frames (`world_from_object`).
pub type Pose = Isometry3<f64>;

const MM_PER_M: f64 = 1000.0;

/// The rotation `Rot(z, rz) · Rot(y, ry) · Rot(x, rx)` (radians).
pub fn rotation_from_rpy(rx: f64, ry: f64, rz: f64) -> UnitQuaternion<f64> {
    // nalgebra's from_euler_angles(roll, pitch, yaw) is Rz(yaw) · Ry(pitch) · Rx(roll).
    UnitQuaternion::from_euler_angles(rx, ry, rz)
}

/// [`rotation_from_rpy`] as a rotation matrix.
pub fn rotation_matrix_from_rpy(rx: f64, ry: f64, rz: f64) -> Rotation3<f64> {
    Rotation3::from_euler_angles(rx, ry, rz)
}

/// The Paul angles `(rx, ry, rz)` (radians) of a rotation, with
/// `ry ∈ [-π/2, π/2]` and `rx, rz ∈ (-π, π]`. At `ry = ±π/2` (gimbal lock)
/// `rz` is 0 and the whole rotation about the vertical goes to `rx`.
pub fn rpy_from_rotation(rotation: &UnitQuaternion<f64>) -> (f64, f64, f64) {
    rpy_from_matrix(&rotation.to_rotation_matrix())
}

/// [`rpy_from_rotation`] of a rotation matrix.
pub fn rpy_from_matrix(rotation: &Rotation3<f64>) -> (f64, f64, f64) {
    let m: Matrix3<f64> = *rotation.matrix();
    let cos_ry = m[(0, 0)].hypot(m[(1, 0)]);
    if cos_ry > 1e-6 {
        // Away from the lock nalgebra's formula, bit for bit (the planner's
        // reproducible runs rest on it).
        return rotation.euler_angles();
    }
    // Near the lock asin loses digits: ry from atan2.
    let ry = (-m[(2, 0)]).atan2(cos_ry);
    if cos_ry > 1e-9 {
        let rz = m[(1, 0)].atan2(m[(0, 0)]);
        let rx = m[(2, 1)].atan2(m[(2, 2)]);
        (rx, ry, rz)
    } else if m[(2, 0)] < 0.0 {
        // ry = +90°: R = [[0, sin(rx-rz), cos(rx-rz)], [0, cos(rx-rz), -sin(rx-rz)], [-1, 0, 0]]
        (m[(0, 1)].atan2(m[(1, 1)]), FRAC_PI_2, 0.0)
    } else {
        // ry = -90°: R = [[0, -sin(rx+rz), -cos(rx+rz)], [0, cos(rx+rz), -sin(rx+rz)], [1, 0, 0]]
        ((-m[(0, 1)]).atan2(m[(1, 1)]), -FRAC_PI_2, 0.0)
    }
}

/// Six DOF values in SI (m, rad) as a transform.
pub fn pose_from_dofs(d: &[f64; 6]) -> Pose {
    Isometry3::from_parts(
        Translation3::new(d[0], d[1], d[2]),
        rotation_from_rpy(d[3], d[4], d[5]),
    )
}

/// The inverse of [`pose_from_dofs`], angles as in [`rpy_from_rotation`].
pub fn dofs_from_pose(pose: &Pose) -> [f64; 6] {
    let t = pose.translation.vector;
    let (rx, ry, rz) = rpy_from_rotation(&pose.rotation);
    [t.x, t.y, t.z, rx, ry, rz]
}

/// A pose of the language, `[x_mm, y_mm, z_mm, rx_deg, ry_deg, rz_deg]`, as an SI [`Pose`].
///
/// ```
/// use coplan_values::pose_from_language;
/// let p = pose_from_language(&[100.0, 0.0, 0.0, 0.0, 0.0, 90.0]);
/// assert!((p.translation.vector.x - 0.1).abs() < 1e-12);
/// // the x axis of the rotated frame points along world y
/// let x_axis = p.rotation * nalgebra::Vector3::x();
/// assert!((x_axis.y - 1.0).abs() < 1e-12);
/// ```
pub fn pose_from_language(p: &[f64; 6]) -> Pose {
    let [x, y, z, rx, ry, rz] = *p;
    pose_from_dofs(&[
        x / MM_PER_M,
        y / MM_PER_M,
        z / MM_PER_M,
        rx.to_radians(),
        ry.to_radians(),
        rz.to_radians(),
    ])
}

/// The inverse of [`pose_from_language`], angles as in [`rpy_from_rotation`];
/// every transform the tools print goes through it.
pub fn pose_to_language(pose: &Pose) -> [f64; 6] {
    dofs_to_language(&dofs_from_pose(pose))
}

/// Six DOF values in SI (m, rad) in the language's units (mm, deg).
pub fn dofs_to_language(d: &[f64; 6]) -> [f64; 6] {
    let [x, y, z, rx, ry, rz] = *d;
    [
        x * MM_PER_M,
        y * MM_PER_M,
        z * MM_PER_M,
        rx.to_degrees(),
        ry.to_degrees(),
        rz.to_degrees(),
    ]
}

/// An angle (radians) brought into `(-π, π]`: `RZ = 720°` is the orientation of `RZ = 0`.
pub fn wrap_angle(angle: f64) -> f64 {
    if !angle.is_finite() || (-PI < angle && angle <= PI) {
        return angle;
    }
    let wrapped = angle.rem_euclid(TAU);
    if wrapped > PI { wrapped - TAU } else { wrapped }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::{Matrix4, Vector3};

    /// `Trans · Rot(z) · Rot(y) · Rot(x)` written out with cosines and sines,
    /// independent of nalgebra's Euler angles.
    fn paul_matrix(p: &[f64; 6]) -> Matrix4<f64> {
        let [x, y, z, a, b, c] = *p;
        let (a, b, c) = (a.to_radians(), b.to_radians(), c.to_radians());
        let (sa, ca, sb, cb, sc, cc) = (a.sin(), a.cos(), b.sin(), b.cos(), c.sin(), c.cos());
        #[rustfmt::skip]
        let m = Matrix4::new(
            cc * cb, cc * sb * sa - sc * ca, cc * sb * ca + sc * sa, x / 1000.0,
            sc * cb, sc * sb * sa + cc * ca, sc * sb * ca - cc * sa, y / 1000.0,
            -sb,     cb * sa,                cb * ca,                z / 1000.0,
            0.0,     0.0,                    0.0,                    1.0,
        );
        m
    }

    const CASES: [[f64; 6]; 8] = [
        [94.0, -112.0, 1027.0, 0.0, 0.0, 0.0],
        [320.0, -5.0, 58.0, 174.0, 1.0, 22.0],
        [-98.0, -103.0, 1115.0, -4.0, -89.0, -52.0],
        [-26.0, 0.0, 0.0, 90.0, 0.0, 90.0],
        [1.0, 2.0, 3.0, 30.0, 90.0, 0.0],
        [1.0, 2.0, 3.0, -30.0, -90.0, 0.0],
        [1.0, 2.0, 3.0, 10.0, 90.0, 40.0],
        [67.0, -356.0, 1062.0, 86.0, -157.0, 1.0],
    ];

    #[test]
    fn matches_the_written_out_rotation_matrix() {
        for c in CASES {
            assert_relative_eq!(
                pose_from_language(&c).to_homogeneous(),
                paul_matrix(&c),
                epsilon = 1e-12
            );
        }
    }

    #[test]
    fn matrix_and_quaternion_forms_agree() {
        for c in CASES {
            let (a, b, g) = (c[3].to_radians(), c[4].to_radians(), c[5].to_radians());
            let q = rotation_from_rpy(a, b, g).to_rotation_matrix();
            assert_relative_eq!(
                *q.matrix(),
                *rotation_matrix_from_rpy(a, b, g).matrix(),
                epsilon = 1e-12
            );
        }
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
    fn round_trips_in_range_and_at_the_gimbal_lock() {
        for c in CASES {
            let back = pose_to_language(&pose_from_language(&c));
            assert_relative_eq!(paul_matrix(&back), paul_matrix(&c), epsilon = 1e-9);
            assert!((-90.0..=90.0).contains(&back[4]), "{back:?}");
            assert!(back[3] > -180.0 && back[3] <= 180.0 && back[5] > -180.0 && back[5] <= 180.0);
        }
        let locked = pose_to_language(&pose_from_language(&[0.0, 0.0, 0.0, 10.0, 90.0, 40.0]));
        assert_relative_eq!(locked[4], 90.0, epsilon = 1e-9);
        assert_eq!(locked[5], 0.0);
        let regular = [1.0, 2.0, 3.0, 12.0, -34.0, 56.0];
        let back = pose_to_language(&pose_from_language(&regular));
        for i in 0..6 {
            assert_relative_eq!(back[i], regular[i], epsilon = 1e-9);
        }
    }

    #[test]
    fn near_the_lock_the_angles_keep_their_digits() {
        for ry in [89.9999, 89.99999999, 90.0, -89.99999999] {
            let back = pose_to_language(&pose_from_language(&[0.0, 0.0, 0.0, 10.0, ry, 0.0]));
            assert_relative_eq!(back[4], ry, epsilon = 1e-7);
            let c = [0.0, 0.0, 0.0, 10.0, ry, 0.0];
            assert_relative_eq!(paul_matrix(&back), paul_matrix(&c), epsilon = 1e-9);
        }
    }

    #[test]
    fn si_and_language_forms_agree() {
        let si = pose_from_dofs(&[0.094, -0.112, 1.027, 0.1, -0.2, 0.3]);
        let lang = pose_from_language(&[
            94.0,
            -112.0,
            1027.0,
            0.1f64.to_degrees(),
            -0.2f64.to_degrees(),
            0.3f64.to_degrees(),
        ]);
        assert_relative_eq!(si.to_homogeneous(), lang.to_homogeneous(), epsilon = 1e-12);
        let d = dofs_from_pose(&si);
        assert_relative_eq!(d[3], 0.1, epsilon = 1e-12);
        assert_relative_eq!(d[5], 0.3, epsilon = 1e-12);
    }

    #[test]
    fn wrapped_angles_name_the_same_orientation() {
        assert_relative_eq!(wrap_angle(4.0 * PI), 0.0, epsilon = 1e-12);
        assert_relative_eq!(wrap_angle(720f64.to_radians()), 0.0, epsilon = 1e-12);
        assert_relative_eq!(wrap_angle(-3.0 * FRAC_PI_2), FRAC_PI_2, epsilon = 1e-12);
        assert_eq!(wrap_angle(PI), PI);
        assert_relative_eq!(wrap_angle(-PI), PI, epsilon = 1e-12);
        assert_eq!(wrap_angle(0.5), 0.5);
        assert!(wrap_angle(f64::NAN).is_nan());
    }
}
