//! Poses as functions of the formal time `t ∈ [0, 1]`: the effector
//! relations of a task (`object_from_tcp(t)`), built by the driver from the
//! task IR (FIXED, `…_INTERPOLATED`, per-DOF functions of `t`, chains of
//! relations).
//!
//! Interpolations place their support poses at equal steps of formal time
//! (`t_i = i / (n − 1)`):
//! - [`Interpolation::Linear`]: translation linear, rotation by slerp between
//!   neighbouring supports (the shortest rotation; for supports that differ
//!   in one angle of the language's roll–pitch–yaw triple this is the
//!   rotation about that axis);
//! - [`Interpolation::Quadratic`]: per DOF of `(x, y, z, rx, ry, rz)` the
//!   parabola through the support, its right neighbour and the one after
//!   (the last segment uses its left neighbour instead);
//! - [`Interpolation::Cubic`]: per DOF a Catmull–Rom cubic (C¹, through every
//!   support);
//! - [`Interpolation::Spline`]: per DOF the natural cubic spline (C²).
//!
//! Evaluation never allocates.

use std::fmt;
use std::sync::Arc;

use nalgebra::{Translation3, UnitQuaternion};

use coplan_values::rotation_from_rpy;

use crate::pose::{Pose, pose_from_dofs};

/// How an interpolated relation moves between its support poses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Interpolation {
    /// `LINEAR_INTERPOLATED`.
    Linear,
    /// `QUADRATIC_INTERPOLATED`.
    Quadratic,
    /// `CUBIC_INTERPOLATED`.
    Cubic,
    /// `SPLINE_INTERPOLATED`.
    Spline,
}

/// Six DOF values `(x, y, z, rx, ry, rz)` in m and rad as functions of `t`.
pub type DofFunction = Arc<dyn Fn(f64) -> [f64; 6] + Send + Sync>;

/// A pose as a function of the formal time.
#[derive(Clone)]
#[non_exhaustive]
pub enum PoseCurve {
    /// The same pose for every `t`.
    Fixed(Pose),
    /// Support poses at equal steps of formal time.
    Interpolated(Arc<InterpolatedCurve>),
    /// Six DOF (Paul roll–pitch–yaw) as a function of `t`.
    Dofs(DofFunction),
    /// `first · second · …` (a chain of relations, evaluated at the same `t`).
    Product(Arc<[PoseCurve]>),
    /// The inverse of a curve (a relation traversed against its direction).
    Inverse(Arc<PoseCurve>),
}

impl fmt::Debug for PoseCurve {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PoseCurve::Fixed(p) => f.debug_tuple("Fixed").field(p).finish(),
            PoseCurve::Interpolated(c) => f.debug_tuple("Interpolated").field(c).finish(),
            PoseCurve::Dofs(_) => f.write_str("Dofs(..)"),
            PoseCurve::Product(c) => f.debug_tuple("Product").field(c).finish(),
            PoseCurve::Inverse(c) => f.debug_tuple("Inverse").field(c).finish(),
        }
    }
}

impl PoseCurve {
    /// An interpolation through `supports` (six DOF each, m and rad, Paul
    /// roll–pitch–yaw). One support gives a fixed pose; none, the identity.
    pub fn interpolated(kind: Interpolation, supports: &[[f64; 6]]) -> PoseCurve {
        match supports {
            [] => PoseCurve::Fixed(Pose::identity()),
            [only] => PoseCurve::Fixed(pose_from_dofs(only)),
            _ => PoseCurve::Interpolated(Arc::new(InterpolatedCurve::new(kind, supports))),
        }
    }

    /// Chains curves: `curves[0] · curves[1] · …`.
    pub fn product(curves: Vec<PoseCurve>) -> PoseCurve {
        match curves.len() {
            0 => PoseCurve::Fixed(Pose::identity()),
            1 => curves
                .into_iter()
                .next()
                .unwrap_or(PoseCurve::Fixed(Pose::identity())),
            _ => PoseCurve::Product(curves.into()),
        }
    }

    /// The inverse curve.
    pub fn inverse(self) -> PoseCurve {
        match self {
            PoseCurve::Fixed(p) => PoseCurve::Fixed(p.inverse()),
            other => PoseCurve::Inverse(Arc::new(other)),
        }
    }

    /// The pose at formal time `t` (clamped to `[0, 1]`).
    pub fn at(&self, t: f64) -> Pose {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        match self {
            PoseCurve::Fixed(p) => *p,
            PoseCurve::Interpolated(c) => c.at(t),
            PoseCurve::Dofs(f) => pose_from_dofs(&f(t)),
            PoseCurve::Product(cs) => cs.iter().fold(Pose::identity(), |acc, c| acc * c.at(t)),
            PoseCurve::Inverse(c) => c.at(t).inverse(),
        }
    }

    /// Whether the pose is the same for every `t`.
    pub fn is_constant(&self) -> bool {
        match self {
            PoseCurve::Fixed(_) => true,
            PoseCurve::Interpolated(_) | PoseCurve::Dofs(_) => false,
            PoseCurve::Product(cs) => cs.iter().all(PoseCurve::is_constant),
            PoseCurve::Inverse(c) => c.is_constant(),
        }
    }
}

/// An interpolation with its precomputed coefficients.
#[derive(Debug, Clone)]
pub struct InterpolatedCurve {
    kind: Interpolation,
    supports: Vec<[f64; 6]>,
    rotations: Vec<UnitQuaternion<f64>>,
    /// Natural spline: second derivatives per support and DOF (per unit of
    /// the support index).
    second: Vec<[f64; 6]>,
}

impl InterpolatedCurve {
    fn new(kind: Interpolation, supports: &[[f64; 6]]) -> Self {
        let rotations = supports
            .iter()
            .map(|d| rotation_from_rpy(d[3], d[4], d[5]))
            .collect();
        let second = if kind == Interpolation::Spline {
            natural_second_derivatives(supports)
        } else {
            Vec::new()
        };
        InterpolatedCurve {
            kind,
            supports: supports.to_vec(),
            rotations,
            second,
        }
    }

    /// The support poses.
    pub fn supports(&self) -> &[[f64; 6]] {
        &self.supports
    }

    /// The kind.
    pub fn kind(&self) -> Interpolation {
        self.kind
    }

    fn at(&self, t: f64) -> Pose {
        let n = self.supports.len();
        let segments = (n - 1) as f64;
        let x = t * segments;
        let k = (x.floor() as usize).min(n - 2);
        let u = x - k as f64;
        let p = &self.supports;
        if self.kind == Interpolation::Linear {
            let (a, b) = (&p[k], &p[k + 1]);
            let tr = Translation3::new(
                a[0] + u * (b[0] - a[0]),
                a[1] + u * (b[1] - a[1]),
                a[2] + u * (b[2] - a[2]),
            );
            let r = self.rotations[k]
                .try_slerp(&self.rotations[k + 1], u, 1e-12)
                .unwrap_or(self.rotations[k]);
            return Pose::from_parts(tr, r);
        }
        let mut d = [0.0; 6];
        for (i, v) in d.iter_mut().enumerate() {
            *v = match self.kind {
                Interpolation::Quadratic => {
                    let (base, x0) = if k + 2 < n { (k, u) } else { (k - 1, u + 1.0) };
                    let (y0, y1, y2) = (p[base][i], p[base + 1][i], p[base + 2][i]);
                    // Lagrange through (0, y0), (1, y1), (2, y2).
                    y0 * (x0 - 1.0) * (x0 - 2.0) / 2.0 - y1 * x0 * (x0 - 2.0)
                        + y2 * x0 * (x0 - 1.0) / 2.0
                }
                Interpolation::Cubic => {
                    let y1 = p[k][i];
                    let y2 = p[k + 1][i];
                    let y0 = if k > 0 { p[k - 1][i] } else { 2.0 * y1 - y2 };
                    let y3 = if k + 2 < n {
                        p[k + 2][i]
                    } else {
                        2.0 * y2 - y1
                    };
                    let (m1, m2) = ((y2 - y0) / 2.0, (y3 - y1) / 2.0);
                    let (u2, u3) = (u * u, u * u * u);
                    (2.0 * u3 - 3.0 * u2 + 1.0) * y1
                        + (u3 - 2.0 * u2 + u) * m1
                        + (-2.0 * u3 + 3.0 * u2) * y2
                        + (u3 - u2) * m2
                }
                _ => {
                    let (ya, yb) = (p[k][i], p[k + 1][i]);
                    let (ma, mb) = (self.second[k][i], self.second[k + 1][i]);
                    let w = 1.0 - u;
                    w * ya + u * yb + ((w * w * w - w) * ma + (u * u * u - u) * mb) / 6.0
                }
            };
        }
        pose_from_dofs(&d)
    }
}

/// Second derivatives of the natural cubic spline through `p` at unit knot
/// spacing (Thomas algorithm), per DOF.
fn natural_second_derivatives(p: &[[f64; 6]]) -> Vec<[f64; 6]> {
    let n = p.len();
    let mut m = vec![[0.0; 6]; n];
    if n < 3 {
        return m;
    }
    for i in 0..6 {
        // Interior equations: m[j-1] + 4 m[j] + m[j+1] = 6 (p[j+1] - 2 p[j] + p[j-1]).
        let inner = n - 2;
        let mut c = vec![0.0; inner];
        let mut d = vec![0.0; inner];
        for j in 0..inner {
            let rhs = 6.0 * (p[j + 2][i] - 2.0 * p[j + 1][i] + p[j][i]);
            if j == 0 {
                c[j] = 1.0 / 4.0;
                d[j] = rhs / 4.0;
            } else {
                let denom = 4.0 - c[j - 1];
                c[j] = 1.0 / denom;
                d[j] = (rhs - d[j - 1]) / denom;
            }
        }
        for j in (0..inner).rev() {
            let next = if j + 1 < inner { m[j + 2][i] } else { 0.0 };
            m[j + 1][i] = d[j] - c[j] * next;
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Pose, b: &Pose) -> bool {
        (a.translation.vector - b.translation.vector).norm() < 1e-9
            && a.rotation.angle_to(&b.rotation) < 1e-9
    }

    const SUPPORTS: [[f64; 6]; 4] = [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [1.0, 0.5, 0.0, 0.0, 0.0, 0.3],
        [2.0, 0.0, 0.2, 0.0, 0.0, 0.6],
        [3.0, 1.0, 0.0, 0.0, 0.0, 0.0],
    ];

    #[test]
    fn every_interpolation_passes_through_its_supports() {
        for kind in [
            Interpolation::Linear,
            Interpolation::Quadratic,
            Interpolation::Cubic,
            Interpolation::Spline,
        ] {
            let c = PoseCurve::interpolated(kind, &SUPPORTS);
            for (i, s) in SUPPORTS.iter().enumerate() {
                let t = i as f64 / 3.0;
                assert!(close(&c.at(t), &pose_from_dofs(s)), "{kind:?} at {t}");
            }
            assert!(!c.is_constant());
        }
    }

    #[test]
    fn linear_is_linear_and_spline_is_smooth() {
        let c = PoseCurve::interpolated(Interpolation::Linear, &SUPPORTS[..2]);
        let mid = c.at(0.5);
        assert!((mid.translation.x - 0.5).abs() < 1e-12);
        assert!((mid.rotation.angle() - 0.15).abs() < 1e-12);
        // natural spline: first derivative continuous at an inner support
        let s = PoseCurve::interpolated(Interpolation::Spline, &SUPPORTS);
        let h = 1e-6;
        let t = 1.0 / 3.0;
        let left = (s.at(t).translation.y - s.at(t - h).translation.y) / h;
        let right = (s.at(t + h).translation.y - s.at(t).translation.y) / h;
        assert!((left - right).abs() < 1e-3, "{left} {right}");
    }

    #[test]
    fn products_and_inverses_compose() {
        let a = pose_from_dofs(&[0.1, 0.2, 0.3, 0.4, 0.5, 0.6]);
        let b = PoseCurve::interpolated(Interpolation::Linear, &SUPPORTS[..2]);
        let c = PoseCurve::product(vec![PoseCurve::Fixed(a), b.clone().inverse()]);
        assert!(close(&c.at(0.7), &(a * b.at(0.7).inverse())));
        assert!(PoseCurve::Fixed(a).inverse().is_constant());
        let f = PoseCurve::Dofs(Arc::new(|t| [t, 0.0, 0.0, 0.0, 0.0, 0.0]));
        assert!((f.at(2.0).translation.x - 1.0).abs() < 1e-12, "clamped");
    }
}
