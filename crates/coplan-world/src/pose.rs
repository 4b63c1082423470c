//! The task language's pose convention as the world names it.
//!
//! A pose literal `(x, y, z, rx, ry, rz)` is millimetres and degrees with Paul's
//! roll-pitch-yaw: `T = Trans(x, y, z) · Rot(z, rz) · Rot(y, ry) · Rot(x, rx)`
//! (LANGUAGE.md 2.2). Inside coplan every transform is an
//! [`Isometry3<f64>`](nalgebra::Isometry3) in metres and radians. The
//! convention itself lives in [`coplan_values::pose`]; this module forwards to
//! it under the names the world's users import.

use nalgebra::Rotation3;

pub use coplan_values::pose::{Pose, pose_from_dofs, pose_from_language, pose_to_language};

/// The rotation part of [`pose_from_language`] alone, for callers that hold
/// angles only (degrees, Paul RPY).
pub fn rotation_from_language_deg(rx_deg: f64, ry_deg: f64, rz_deg: f64) -> Rotation3<f64> {
    coplan_values::rotation_from_rpy(
        rx_deg.to_radians(),
        ry_deg.to_radians(),
        rz_deg.to_radians(),
    )
    .to_rotation_matrix()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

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
