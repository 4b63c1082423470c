//! The seed's free-space measurement (6.8): the fraction of random object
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
    /// Uniform over SO(3) (the seed's free 6-DOF object pose).
    Uniform,
    /// Fixed orientation (value constraints such as TRANSPORT's `RX = 0 AND RY = 0`
    /// would fix some; this fixes all three).
    Fixed(UnitQuaternion<f64>),
    /// Uniform rotation about the world z axis only (`RX = RY = 0`).
    YawOnly,
}

/// Parameters of a measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeSpaceParams {
    pub workspace: WorkspaceBox,
    /// Number of sets (the seed: 10).
    pub sets: usize,
    /// Samples per set (the seed: 50 000).
    pub samples_per_set: usize,
    pub orientation: OrientationSampling,
    /// Fixed height of the object origin (TRANSPORT's `TZ = 1027`), metres.
    pub fixed_z_m: Option<f64>,
    pub seed: u64,
}

/// Result: per-set fractions, their mean and variance (as fractions, not percent).
#[derive(Debug, Clone, PartialEq)]
pub struct FreeSpaceFraction {
    pub per_set: Vec<f64>,
    pub mean: f64,
    pub variance: f64,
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

/// Measures the free fraction: for every sample, free when at least one
/// composite kinematic state is valid. Deterministic for a given seed.
pub fn free_space_fraction(scene: &TwoArmScene, params: &FreeSpaceParams) -> FreeSpaceFraction {
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let mut per_set = Vec::with_capacity(params.sets);
    let mut scratch = scene.scratch();
    for _ in 0..params.sets {
        let mut free = 0usize;
        for _ in 0..params.samples_per_set {
            let pose = sample_pose(&mut rng, params);
            if scene.any_state_valid(&mut scratch, &pose) {
                free += 1;
            }
        }
        per_set.push(if params.samples_per_set == 0 {
            0.0
        } else {
            free as f64 / params.samples_per_set as f64
        });
    }
    let n = per_set.len().max(1) as f64;
    let mean = per_set.iter().sum::<f64>() / n;
    let variance = per_set.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / n;
    FreeSpaceFraction {
        per_set,
        mean,
        variance,
        samples: params.sets * params.samples_per_set,
    }
}
