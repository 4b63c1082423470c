//! The nearest point of a grasp path: a grasp with several entries is a path
//! of the tool along the object, joined by segments (linear in position,
//! slerp in rotation).

use coplan_world::{Pose, PoseError};
use nalgebra::Translation3;

use super::{CHAIN_ANGLE_TOLERANCE_RAD, CHAIN_POSITION_TOLERANCE_M};

/// The point of the grasp path `g` (entries joined by segments, linear in
/// position and slerp in rotation) nearest to `measured` among the segments
/// `segments` (segment `k` joins entries `k` and `k + 1`): its metric (the
/// larger of position and angle error, each in units of its tolerance, ≤ 1
/// within both), the errors (m, rad) and the segment.
///
/// Every segment that can beat the best so far is searched: the position
/// alone bounds the metric from below (a segment's positions form a line
/// segment), so a far segment is skipped without a search. A rim path
/// (PLATTE) turns at its corners and passes the same tool poses at other
/// times, so the nearest entry's neighbours alone are not enough.
pub(super) fn nearest_on_path(
    g: &[Pose],
    measured: &Pose,
    segments: std::ops::Range<usize>,
) -> (f64, (f64, f64), usize) {
    let metric = |p: &Pose| {
        let (d, r) = pose_error(p, measured);
        (d / CHAIN_POSITION_TOLERANCE_M).max(r / CHAIN_ANGLE_TOLERANCE_RAD)
    };
    let mut best = (
        f64::INFINITY,
        (f64::INFINITY, f64::INFINITY),
        segments.start,
    );
    let consider = |p: Pose, seg: usize, best: &mut (f64, (f64, f64), usize)| {
        let m = metric(&p);
        if m < best.0 {
            *best = (m, pose_error(&p, measured), seg);
        }
    };
    for k in segments.clone() {
        consider(g[k], k, &mut best);
        consider(g[k + 1], k, &mut best);
    }
    let p = measured.translation.vector;
    for k in segments {
        let (a, b) = (g[k], g[k + 1]);
        let (pa, pb) = (a.translation.vector, b.translation.vector);
        let ab = pb - pa;
        let l = if ab.norm_squared() > 0.0 {
            ((p - pa).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let bound = (pa + ab * l - p).norm() / CHAIN_POSITION_TOLERANCE_M;
        if bound >= best.0 {
            continue;
        }
        let at = |l: f64| {
            Pose::from_parts(
                Translation3::from(pa.lerp(&pb, l)),
                a.rotation.slerp(&b.rotation, l),
            )
        };
        // Golden-section search on [0, 1].
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        let r = 0.618_033_988_749_895;
        for _ in 0..40 {
            let (x1, x2) = (hi - r * (hi - lo), lo + r * (hi - lo));
            if metric(&at(x1)) < metric(&at(x2)) {
                hi = x2;
            } else {
                lo = x1;
            }
        }
        consider(at((lo + hi) / 2.0), k, &mut best);
    }
    best
}

/// Position and angle error of `a` against `b` (m, rad).
pub(super) fn pose_error(a: &Pose, b: &Pose) -> (f64, f64) {
    let e = PoseError::between(a, b);
    (e.position_m, e.angle_rad)
}
