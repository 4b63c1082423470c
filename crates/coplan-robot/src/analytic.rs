//! Closed-form inverse kinematics for PUMA-type geometry.
//!
//! Detected from the chain at its zero configuration (all in the base frame):
//! joint 2's axis is perpendicular to joint 1's (at any distance `a1`),
//! joint 3's axis is parallel to joint 2's, and the axes of joints 4, 5, 6
//! meet in one point (the wrist centre) with 4 ⟂ 5, 5 ⟂ 6 and 6 ∥ 4. Offsets
//! are arbitrary: the shoulder offset (PUMA `d3`) is the wrist centre's
//! constant coordinate `b` along joint 2's axis.
//!
//! With `z'` = joint 1's axis, `y'` = joint 2's axis and `x' = y' × z'`
//! (origin `O'` on joint 1's axis, at the foot of its common perpendicular with
//! joint 2's axis), the wrist centre `c` solves, in product-of-exponentials
//! form,
//!
//! ```text
//! c = O' + Rz(q1) · [ (a1, b, 0) + Ry(q2) · (e2 + Ry(σ3·q3) · e3) ]
//! ```
//!
//! where `e2` (shoulder → elbow) and `e3` (elbow → wrist centre) are the
//! in-plane vectors at zero. `x'² + b² = X² + Y²` gives the two arm
//! branches, the law of cosines `A cos φ + B sin φ = K` the two elbow
//! branches, and the wrist `Rot(u4,q4)·Rot(u5,q5)·Rot(u6,q6)` is a Z-Y-Z
//! Euler decomposition with its two branches. All of it is a handful of
//! `atan2`/`sqrt` per solution, without allocation.

use nalgebra::{Matrix3, Vector3};

use crate::state::{OFFSET_EPS, classify};
use crate::{
    Arm, Elbow, IkSolution, IkSolutions, JointKind, JointVector, KinematicState, Pose, Robot, Wrist,
};

/// Geometric tolerance of the detection (m, and rad for axis directions).
const DETECT_TOL: f64 = 1e-9;
/// How far (m²) outside the reachable annulus a target may be and still be
/// solved as on its boundary.
const REACH_TOL: f64 = 1e-14;
/// Below this `|sin q5|` the wrist is treated as singular.
const WRIST_SINGULAR: f64 = 1e-12;

#[derive(Clone, Debug)]
pub(crate) struct PumaSolver {
    /// Columns x', y', z' in base coordinates.
    rb: Matrix3<f64>,
    o: Vector3<f64>,
    a1: f64,
    b: f64,
    e2: [f64; 2],
    e3: [f64; 2],
    sigma3: f64,
    s6: f64,
    big_a: f64,
    big_b: f64,
    r_len: f64,
    delta: f64,
    len_sum: f64,
    /// `Wᵀ·Rb`.
    g: Matrix3<f64>,
    /// `R_f0ᵀ·W`.
    hr: Matrix3<f64>,
    /// Wrist centre in flange coordinates.
    v: Vector3<f64>,
    offset_positive: bool,
}

/// Closest points of two non-parallel lines `p + s·u`, `q + t·w` (unit u, w).
fn closest_points(
    p: &Vector3<f64>,
    u: &Vector3<f64>,
    q: &Vector3<f64>,
    w: &Vector3<f64>,
) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let r = p - q;
    let b = u.dot(w);
    let d = u.dot(&r);
    let e = w.dot(&r);
    let denom = 1.0 - b * b;
    if denom < 1e-12 {
        return None;
    }
    let s = (b * e - d) / denom;
    let t = (e - b * d) / denom;
    Some((p + u * s, q + w * t))
}

fn rz_t_cs(c: f64, s: f64) -> Matrix3<f64> {
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

fn ry_t_cs(c: f64, s: f64) -> Matrix3<f64> {
    Matrix3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)
}

fn rz_t(q: f64) -> Matrix3<f64> {
    let (s, c) = q.sin_cos();
    rz_t_cs(c, s)
}

fn ry_t(q: f64) -> Matrix3<f64> {
    let (s, c) = q.sin_cos();
    ry_t_cs(c, s)
}

/// Pose-dependent quantities shared by all branches.
struct Target {
    x: f64,
    y: f64,
    z: f64,
    /// `Rbᵀ·R_t·R_f0ᵀ·W`.
    h: Matrix3<f64>,
}

impl PumaSolver {
    pub(crate) fn detect(robot: &Robot) -> Option<PumaSolver> {
        if robot.dof() != 6
            || robot
                .segments
                .iter()
                .any(|s| s.kind == JointKind::Prismatic)
        {
            return None;
        }
        let q0 = [0.0; crate::MAX_DOF];
        let frames = robot.frames(&q0);
        let axes = robot.axes(&frames);
        let (p, u): (Vec<_>, Vec<_>) = axes.iter().map(|(p, u)| (*p, u.normalize())).unzip();
        let perpendicular = |a: &Vector3<f64>, b: &Vector3<f64>| a.dot(b).abs() < DETECT_TOL;
        let parallel = |a: &Vector3<f64>, b: &Vector3<f64>| a.cross(b).norm() < DETECT_TOL;
        if !(perpendicular(&u[0], &u[1])
            && parallel(&u[1], &u[2])
            && perpendicular(&u[3], &u[4])
            && perpendicular(&u[4], &u[5])
            && parallel(&u[3], &u[5]))
        {
            return None;
        }
        // wrist centre
        let (c4, c5) = closest_points(&p[3], &u[3], &p[4], &u[4])?;
        if (c4 - c5).norm() > DETECT_TOL {
            return None;
        }
        let c0 = 0.5 * (c4 + c5);
        if (c0 - p[5]).cross(&u[5]).norm() > DETECT_TOL {
            return None;
        }
        // shoulder frame
        let (o, p2c) = closest_points(&p[0], &u[0], &p[1], &u[1])?;
        let zp = u[0];
        let yp = (u[1] - zp * u[1].dot(&zp)).normalize();
        let xp = yp.cross(&zp);
        let rb = Matrix3::from_columns(&[xp, yp, zp]);
        let plane = |x: &Vector3<f64>| {
            let d = x - o;
            [d.dot(&xp), d.dot(&zp)]
        };
        let a1 = (p2c - o).dot(&xp);
        let p3 = plane(&p[2]);
        let cw = plane(&c0);
        let b = (c0 - o).dot(&yp);
        let e2 = [p3[0] - a1, p3[1]];
        let e3 = [cw[0] - p3[0], cw[1] - p3[1]];
        let big_a = e2[0] * e3[0] + e2[1] * e3[1];
        let big_b = e2[0] * e3[1] - e2[1] * e3[0];
        let r_len = big_a.hypot(big_b);
        if r_len < 1e-9 {
            return None;
        }
        let sigma3 = u[1].dot(&u[2]).signum();
        let s6 = u[3].dot(&u[5]).signum();
        let w = Matrix3::from_columns(&[u[4].cross(&u[3]), u[4], u[3]]);
        let flange0 = robot.forward(&q0);
        let rf0 = *flange0.rotation.to_rotation_matrix().matrix();
        let v = rf0.transpose() * (c0 - flange0.translation.vector);
        Some(PumaSolver {
            rb,
            o,
            a1,
            b,
            e2,
            e3,
            sigma3,
            s6,
            big_a,
            big_b,
            r_len,
            delta: big_b.atan2(big_a),
            len_sum: e2[0] * e2[0] + e2[1] * e2[1] + e3[0] * e3[0] + e3[1] * e3[1],
            g: w.transpose() * rb,
            hr: rf0.transpose() * w,
            v,
            offset_positive: b > OFFSET_EPS,
        })
    }

    fn target(&self, pose: &Pose) -> Target {
        let rt = *pose.rotation.to_rotation_matrix().matrix();
        let c = pose.translation.vector + rt * self.v;
        let d = self.rb.transpose() * (c - self.o);
        Target {
            x: d.x,
            y: d.y,
            z: d.z,
            h: self.rb.transpose() * rt * self.hr,
        }
    }

    /// How far the wrist centre of `pose` lies outside the set the arm
    /// reaches, m (0 inside): in the plane of the upper and fore arm, the
    /// distance to the annulus `|L2 − L3| ≤ r ≤ L2 + L3` about joint 2's axis
    /// (of the nearer arm branch), combined with how far the centre lies
    /// inside the cylinder of radius `b` about joint 1's axis that the
    /// shoulder offset keeps it out of. The distance in space is at most
    /// this, and equal to it up to a few per cent when the wrist centre is
    /// far from joint 1's axis compared with the offset `b`.
    pub(crate) fn reach_shortfall_m(&self, pose: &Pose) -> f64 {
        let t = self.target(pose);
        let rho = t.x.hypot(t.y);
        let inside_cylinder = (self.b.abs() - rho).max(0.0);
        let xs = (rho * rho - self.b * self.b).max(0.0).sqrt();
        let l2 = self.e2[0].hypot(self.e2[1]);
        let l3 = self.e3[0].hypot(self.e3[1]);
        let planar = |x: f64| {
            let r = (x - self.a1).hypot(t.z);
            (r - (l2 + l3)).max((l2 - l3).abs() - r).max(0.0)
        };
        let shortfall = planar(xs).min(planar(-xs));
        shortfall.hypot(inside_cylinder)
    }

    /// `x'` of the arm branch, or `None` when out of reach.
    fn reach(&self, t: &Target) -> Option<f64> {
        let rr = t.x * t.x + t.y * t.y - self.b * self.b;
        if rr < -REACH_TOL {
            return None;
        }
        Some(rr.max(0.0).sqrt())
    }

    /// q1 (with its cosine and sine) of one arm branch.
    fn shoulder(&self, t: &Target, xs: f64) -> (f64, f64, f64) {
        let rho2 = t.x * t.x + t.y * t.y;
        if rho2 < 1e-24 {
            let q1 = t.y.atan2(t.x) - self.b.atan2(xs);
            return (q1, q1.cos(), q1.sin());
        }
        // q1 = atan2(Y, X) − atan2(b, x') as one atan2 of the difference's
        // (unnormalised) cosine and sine; `Robot::fit` wraps it.
        let (c, s) = (t.x * xs + t.y * self.b, t.y * xs - t.x * self.b);
        (s.atan2(c), c / rho2, s / rho2)
    }

    /// q1, q2, φ (= σ3·q3) and the wrist matrix `M` of one arm/elbow branch.
    fn arm_elbow(
        &self,
        t: &Target,
        xs: f64,
        shoulder: (f64, f64, f64),
        elbow_plus: bool,
    ) -> Option<(f64, f64, f64, Matrix3<f64>)> {
        let (q1, c1, s1) = shoulder;
        let tx = xs - self.a1;
        let tz = t.z;
        let tt = tx * tx + tz * tz;
        if tt < 1e-24 {
            return None;
        }
        let k = 0.5 * (tt - self.len_sum);
        let r2 = self.r_len * self.r_len;
        let disc = r2 - k * k;
        let tol = REACH_TOL * self.r_len.max(1.0);
        if disc < -tol {
            return None;
        }
        let sd = if elbow_plus {
            disc.max(0.0).sqrt()
        } else {
            -disc.max(0.0).sqrt()
        };
        let phi = self.delta + sd.atan2(k);
        // cos/sin of φ = δ + ψ, cos ψ = K/R, sin ψ = sd/R
        let cp = (self.big_a * k - self.big_b * sd) / r2;
        let sp = (self.big_b * k + self.big_a * sd) / r2;
        let vx = self.e2[0] + self.e3[0] * cp + self.e3[1] * sp;
        let vz = self.e2[1] - self.e3[0] * sp + self.e3[1] * cp;
        // q2 = angle(v) − angle(t), |v| = |t|: one atan2 of its cosine and
        // sine.
        let c2 = (vx * tx + vz * tz) / tt;
        let s2 = (vz * tx - vx * tz) / tt;
        let q2 = s2.atan2(c2);
        let (c23, s23) = (c2 * cp - s2 * sp, s2 * cp + c2 * sp);
        let m = self.g * ry_t_cs(c23, s23) * rz_t_cs(c1, s1) * t.h;
        Some((q1, q2, phi, m))
    }

    /// Z-Y-Z decomposition `M = Rz(α)·Ry(β)·Rz(γ)`: the `noflip` branch
    /// (`sin β >= 0`) and the `flip` branch (`sin β <= 0`).
    fn wrist_both(m: &Matrix3<f64>) -> [(f64, f64, f64); 2] {
        use std::f64::consts::PI;
        let sb = m[(0, 2)].hypot(m[(1, 2)]);
        if sb < WRIST_SINGULAR {
            // singular: only α + γ (β = 0) or α − γ (β = π) is determined
            let beta0 = 0.0f64.atan2(m[(2, 2)]);
            let branch = |alpha: f64, beta: f64| {
                let rest = ry_t(beta) * rz_t(alpha) * m;
                (alpha, beta, rest[(1, 0)].atan2(rest[(0, 0)]))
            };
            return [branch(0.0, beta0), branch(PI, -beta0)];
        }
        let alpha = m[(1, 2)].atan2(m[(0, 2)]);
        let beta = sb.atan2(m[(2, 2)]);
        let gamma = m[(2, 1)].atan2(-m[(2, 0)]);
        // Rz(α+π)·Ry(−β)·Rz(γ+π) = Rz(α)·Ry(β)·Rz(γ)
        let turn = |a: f64| if a > 0.0 { a - PI } else { a + PI };
        [(alpha, beta, gamma), (turn(alpha), -beta, turn(gamma))]
    }

    #[cfg(test)]
    fn wrist(m: &Matrix3<f64>, noflip: bool) -> (f64, f64, f64) {
        Self::wrist_both(m)[usize::from(!noflip)]
    }

    fn finish(
        &self,
        robot: &Robot,
        q123: (f64, f64, f64),
        wrist: (f64, f64, f64),
        state: KinematicState,
    ) -> IkSolution {
        let (q1, q2, phi) = q123;
        let (q4, q5, q6) = wrist;
        let mut q = [q1, q2, self.sigma3 * phi, q4, q5, self.s6 * q6];
        let violated = robot.fit(&mut q);
        IkSolution {
            state,
            q,
            within_limits: violated.is_none(),
            violated_joint: violated,
        }
    }

    pub(crate) fn solve_all(&self, robot: &Robot, pose: &Pose, out: &mut IkSolutions) {
        let t = self.target(pose);
        let Some(r) = self.reach(&t) else {
            return;
        };
        for forward in [true, false] {
            let xs = if forward { r } else { -r };
            let shoulder = self.shoulder(&t, xs);
            for elbow_plus in [true, false] {
                let Some((q1, q2, phi, m)) = self.arm_elbow(&t, xs, shoulder, elbow_plus) else {
                    continue;
                };
                let wrists = Self::wrist_both(&m);
                for (w, noflip) in wrists.into_iter().zip([true, false]) {
                    let state = classify(forward, self.offset_positive, elbow_plus, noflip);
                    out.push_unique(self.finish(robot, (q1, q2, phi), w, state));
                }
            }
        }
    }

    pub(crate) fn solve_one(
        &self,
        robot: &Robot,
        pose: &Pose,
        state: KinematicState,
    ) -> Option<IkSolution> {
        let t = self.target(pose);
        let r = self.reach(&t)?;
        let forward = (state.arm() == Arm::Right) != self.offset_positive;
        let elbow_plus = (state.elbow() == Elbow::Above) == forward;
        let noflip = state.wrist() == Wrist::NoFlip;
        let xs = if forward { r } else { -r };
        let shoulder = self.shoulder(&t, xs);
        let (q1, q2, phi, m) = self.arm_elbow(&t, xs, shoulder, elbow_plus)?;
        let w = Self::wrist_both(&m)[usize::from(!noflip)];
        Some(self.finish(robot, (q1, q2, phi), w, state))
    }

    /// The closed-form state function (same definition as
    /// `StateGeometry::state_of`).
    pub(crate) fn state_of(&self, q: &JointVector) -> KinematicState {
        let phi = self.sigma3 * q[2];
        let (sp, cp) = phi.sin_cos();
        let vx = self.e2[0] + self.e3[0] * cp + self.e3[1] * sp;
        let vz = self.e2[1] - self.e3[0] * sp + self.e3[1] * cp;
        let (s2, c2) = q[1].sin_cos();
        let x = self.a1 + vx * c2 + vz * s2;
        let cross2 = self.big_a * sp - self.big_b * cp;
        classify(
            x >= 0.0,
            self.offset_positive,
            cross2 >= 0.0,
            q[4].sin() >= 0.0,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ry(q: f64) -> Matrix3<f64> {
        ry_t(q).transpose()
    }

    #[test]
    fn zyz_roundtrip() {
        for &(a, b, c) in &[(0.3, 0.7, -1.2), (-2.0, -0.4, 2.5), (1.0, 3.0, 0.1)] {
            let m = rz_t(a).transpose() * ry(b) * rz_t(c).transpose();
            for noflip in [true, false] {
                let (x, y, z) = PumaSolver::wrist(&m, noflip);
                let back = rz_t(x).transpose() * ry(y) * rz_t(z).transpose();
                assert!((back - m).norm() < 1e-12);
                assert_eq!(y.sin() >= 0.0, noflip);
            }
        }
    }

    #[test]
    fn zyz_singular() {
        let m = rz_t(0.8).transpose();
        for noflip in [true, false] {
            let (x, y, z) = PumaSolver::wrist(&m, noflip);
            let back = rz_t(x).transpose() * ry(y) * rz_t(z).transpose();
            assert!((back - m).norm() < 1e-12);
        }
    }
}
