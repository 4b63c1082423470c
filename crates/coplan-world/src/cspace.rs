//! The thesis's free-space measurement (6.8): the fraction of random object
//! poses (uniform in a box both arms reach, uniform orientations) that are
//! valid in at least one composite kinematic state.

use nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::cell::WorkspaceBox;
use crate::pose::Pose;
use crate::two_arm::TwoArmScene;

/// Which degrees of freedom of the object pose are sampled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OrientationSampling {
    /// Uniform over SO(3) (the thesis's free 6-DOF object pose).
    Uniform,
    /// Fixed orientation (value constraints such as TRANSPORT's `RX = 0 AND RY = 0`
    /// would fix some; this fixes all three).
    Fixed(UnitQuaternion<f64>),
    /// Uniform rotation about the world z axis only (`RX = RY = 0`).
    YawOnly,
}

/// Parameters of a measurement.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeSpaceParams {
    pub workspace: WorkspaceBox,
    /// Number of sets (the thesis: 10).
    pub sets: usize,
    /// Samples per set (the thesis: 50 000).
    pub samples_per_set: usize,
    pub orientation: OrientationSampling,
    /// Fixed height of the object origin (TRANSPORT's `TZ = 1027`), metres.
    pub fixed_z_m: Option<f64>,
    /// Time-dependent grasps (an effector relation `LINEAR_INTERPOLATED` over
    /// these `object_from_tcp` pairs, equal formal time per segment): the
    /// formal time `t` is sampled too. `None`: the scene's constant grasps.
    pub grasp_waypoints: Option<Vec<[Pose; 2]>>,
    pub seed: u64,
}

impl FreeSpaceParams {
    /// The thesis's protocol (10 sets of 50 000 samples, 6.8) over `workspace`.
    pub fn seed_protocol(workspace: WorkspaceBox) -> Self {
        FreeSpaceParams {
            workspace,
            sets: 10,
            samples_per_set: 50_000,
            orientation: OrientationSampling::Uniform,
            fixed_z_m: None,
            grasp_waypoints: None,
            seed: 1995,
        }
    }
}

/// The grasps at formal time `t ∈ [0, 1]` along piecewise linear waypoints
/// (translation linear, rotation by slerp).
pub fn interpolate_grasps(waypoints: &[[Pose; 2]], t: f64) -> [Pose; 2] {
    match waypoints {
        [] => [Pose::identity(); 2],
        [only] => *only,
        _ => {
            let segments = (waypoints.len() - 1) as f64;
            let x = (t.clamp(0.0, 1.0) * segments).min(segments);
            let k = (x.floor() as usize).min(waypoints.len() - 2);
            let u = x - k as f64;
            let (a, b) = (&waypoints[k], &waypoints[k + 1]);
            [a[0].lerp_slerp(&b[0], u), a[1].lerp_slerp(&b[1], u)]
        }
    }
}

/// Result, as fractions (not percent): per set, mean and variance over the sets.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeSpaceFraction {
    /// Fraction of sampled object poses (× formal time) valid in at least one
    /// composite kinematic state.
    pub per_set: Vec<f64>,
    pub mean: f64,
    pub variance: f64,
    /// Fraction of sampled configurations (pose × time × k1 × k2) that are
    /// free, the thesis's measure (6.3: the composite state is a dimension).
    pub per_set_configurations: Vec<f64>,
    pub mean_configurations: f64,
    pub variance_configurations: f64,
    pub samples: usize,
}

/// A uniformly random rotation (Shoemake's method).
pub fn random_rotation<R: Rng + ?Sized>(rng: &mut R) -> UnitQuaternion<f64> {
    let (u1, u2, u3): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let q = nalgebra::Quaternion::new(
        b * (tau * u3).cos(),
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
    );
    UnitQuaternion::from_quaternion(q)
}

/// A random object pose for `params`.
pub fn sample_pose<R: Rng + ?Sized>(rng: &mut R, params: &FreeSpaceParams) -> Pose {
    let w = &params.workspace;
    let lerp = |lo: f64, hi: f64, u: f64| lo + (hi - lo) * u;
    let p = Point3::new(
        lerp(w.min_m.x, w.max_m.x, rng.random()),
        lerp(w.min_m.y, w.max_m.y, rng.random()),
        match params.fixed_z_m {
            Some(z) => z,
            None => lerp(w.min_m.z, w.max_m.z, rng.random()),
        },
    );
    let r = match params.orientation {
        OrientationSampling::Uniform => random_rotation(rng),
        OrientationSampling::Fixed(q) => q,
        OrientationSampling::YawOnly => UnitQuaternion::from_axis_angle(
            &Vector3::z_axis(),
            rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
        ),
    };
    Pose::from_parts(Translation3::from(p.coords), r)
}

/// Measures the free fraction: every sample (object pose, formal time) is
/// checked in every composite kinematic state. Deterministic for a given seed.
pub fn free_space_fraction(scene: &TwoArmScene, params: &FreeSpaceParams) -> FreeSpaceFraction {
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let mut per_set = Vec::with_capacity(params.sets);
    let mut per_set_configurations = Vec::with_capacity(params.sets);
    let mut scratch = scene.scratch();
    let states = scene.composite_states().len().max(1);
    for _ in 0..params.sets {
        let (mut free, mut free_configurations) = (0usize, 0usize);
        for _ in 0..params.samples_per_set {
            let pose = sample_pose(&mut rng, params);
            let grasps = match &params.grasp_waypoints {
                Some(w) => interpolate_grasps(w, rng.random()),
                None => *scene.anchor_poses(),
            };
            let n = scene
                .composite_states()
                .iter()
                .filter(|k| {
                    scene
                        .check_with_grasps(&mut scratch, **k, &pose, &grasps)
                        .is_valid()
                })
                .count();
            free += usize::from(n > 0);
            free_configurations += n;
        }
        let m = params.samples_per_set.max(1) as f64;
        per_set.push(free as f64 / m);
        per_set_configurations.push(free_configurations as f64 / (m * states as f64));
    }
    let (mean, variance) = mean_variance(&per_set);
    let (mean_configurations, variance_configurations) = mean_variance(&per_set_configurations);
    FreeSpaceFraction {
        per_set,
        mean,
        variance,
        per_set_configurations,
        mean_configurations,
        variance_configurations,
        samples: params.sets * params.samples_per_set,
    }
}

fn mean_variance(x: &[f64]) -> (f64, f64) {
    let n = x.len().max(1) as f64;
    let mean = x.iter().sum::<f64>() / n;
    (mean, x.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::pose_from_language;

    #[test]
    fn grasp_interpolation_hits_waypoints() {
        let w = [
            [
                pose_from_language(&[0.0; 6]),
                pose_from_language(&[0.0, 0.0, -1000.0, 0.0, 0.0, 0.0]),
            ],
            [
                pose_from_language(&[0.0; 6]),
                pose_from_language(&[0.0, 0.0, 1000.0, 0.0, 0.0, 0.0]),
            ],
        ];
        assert!((interpolate_grasps(&w, 0.5)[1].translation.vector.z).abs() < 1e-12);
        assert!((interpolate_grasps(&w, 1.0)[1].translation.vector.z - 1.0).abs() < 1e-12);
    }

    #[test]
    fn random_rotations_are_unit_and_seeded() {
        let mut a = ChaCha8Rng::seed_from_u64(7);
        let mut b = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..100 {
            let (x, y) = (random_rotation(&mut a), random_rotation(&mut b));
            assert_eq!(x, y);
            assert!((x.quaternion().norm() - 1.0).abs() < 1e-12);
        }
    }
}
