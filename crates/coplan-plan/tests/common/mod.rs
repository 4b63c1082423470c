//! Small synthetic worlds for the planner tests.
#![allow(dead_code)]

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use coplan_plan::*;

/// A capsule obstacle in the plane: segment `a–b`, radius `r` (m).
#[derive(Debug, Clone, Copy)]
pub struct Capsule {
    pub a: [f64; 2],
    pub b: [f64; 2],
    pub r: f64,
}

impl Capsule {
    pub fn new(a: [f64; 2], b: [f64; 2], r: f64) -> Self {
        Self { a, b, r }
    }

    pub fn distance(&self, p: [f64; 2]) -> f64 {
        let (ax, ay, bx, by) = (self.a[0], self.a[1], self.b[0], self.b[1]);
        let (dx, dy) = (bx - ax, by - ay);
        let l2 = dx * dx + dy * dy;
        let s = if l2 > 0.0 {
            (((p[0] - ax) * dx + (p[1] - ay) * dy) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (cx, cy) = (ax + s * dx, ay + s * dy);
        ((p[0] - cx).powi(2) + (p[1] - cy).powi(2)).sqrt() - self.r
    }
}

/// Why a configuration of a test world is not free.
#[derive(Debug, Clone, PartialEq)]
pub enum Why {
    Obstacle(usize),
    JointLimit { robot: usize, joint: usize },
}

/// A point object in the plane (x, y free; z and rotations fixed) among
/// capsules; per kinematic state an own obstacle list.
#[derive(Debug, Clone)]
pub struct PointWorld {
    pub obstacles: Vec<Vec<Capsule>>,
    pub checks: u64,
    /// Set the flag after this many validity checks.
    pub cancel_after: Option<(u64, Arc<AtomicBool>)>,
    pub motion_calls: Arc<AtomicU64>,
}

impl PointWorld {
    pub fn new(obstacles: Vec<Capsule>) -> Self {
        Self::per_state(vec![obstacles])
    }

    pub fn per_state(obstacles: Vec<Vec<Capsule>>) -> Self {
        Self {
            obstacles,
            checks: 0,
            cancel_after: None,
            motion_calls: Arc::default(),
        }
    }
}

impl ValidityChecker for PointWorld {
    type Reason = Why;
    fn is_valid(&mut self, q: &Config, k: KinematicStateIndex) -> Validity<Why> {
        self.checks += 1;
        if let Some((n, flag)) = &self.cancel_after {
            if self.checks >= *n {
                flag.store(true, Ordering::Relaxed);
            }
        }
        let obs = &self.obstacles[k.0.min(self.obstacles.len() - 1)];
        for (i, c) in obs.iter().enumerate() {
            if c.distance([q.pose[0], q.pose[1]]) <= 0.0 {
                return Validity::Invalid(Why::Obstacle(i));
            }
        }
        Validity::Valid
    }
}

impl MotionValidator for PointWorld {
    fn max_displacement_m(&mut self, a: &Config, b: &Config, _k: KinematicStateIndex) -> f64 {
        self.motion_calls.fetch_add(1, Ordering::Relaxed);
        (b.translation_m() - a.translation_m()).norm()
    }
}

impl JointLimits for PointWorld {}

/// The plane space for the point world: x, y free, everything else fixed.
pub fn plane_space(time_scale_m: f64) -> StateSpace {
    StateSpace::new([
        (-0.5, 2.5),
        (-1.5, 1.5),
        (0.0, 0.0),
        (0.0, 0.0),
        (0.0, 0.0),
        (0.0, 0.0),
    ])
    .fix(Dof::Tz, 0.0)
    .fix(Dof::Rx, 0.0)
    .fix(Dof::Ry, 0.0)
    .fix(Dof::Rz, 0.0)
    .with_time_scale(time_scale_m)
}

pub fn xy(x: f64, y: f64, t: f64) -> Config {
    Config::new([x, y, 0.0, 0.0, 0.0, 0.0], t)
}

/// The two line robots of thesis Abb. 33: each a revolute joint at its base and
/// a telescopic link whose tip is the common TCP (the configuration).
#[derive(Debug, Clone)]
pub struct LineRobots {
    pub bases: [[f64; 2]; 2],
    /// Angle limits (rad) about the direction towards the other base.
    pub angle: (f64, f64),
    /// Link-length limits (m).
    pub length: (f64, f64),
}

impl LineRobots {
    pub fn abb33() -> Self {
        Self {
            bases: [[-1.0, 0.0], [1.0, 0.0]],
            angle: (-1.5, 1.5),
            length: (0.95, 3.0),
        }
    }

    /// (angle, length) of both robots for a TCP position.
    pub fn joints(&self, q: &Config) -> [[f64; 2]; 2] {
        let mut j = [[0.0; 2]; 2];
        for (r, b) in self.bases.iter().enumerate() {
            let dx = q.pose[0] - b[0];
            let dy = q.pose[1] - b[1];
            // Robot 0 looks along +x, robot 1 along −x.
            let ang = if r == 0 { dy.atan2(dx) } else { dy.atan2(-dx) };
            j[r] = [ang, (dx * dx + dy * dy).sqrt()];
        }
        j
    }

    fn normalised(&self, j: [[f64; 2]; 2]) -> [f64; 4] {
        let (a0, a1) = self.angle;
        let (l0, l1) = self.length;
        [
            (j[0][0] - a0) / (a1 - a0),
            (j[0][1] - l0) / (l1 - l0),
            (j[1][0] - a0) / (a1 - a0),
            (j[1][1] - l0) / (l1 - l0),
        ]
    }
}

impl ValidityChecker for LineRobots {
    type Reason = Why;
    fn is_valid(&mut self, q: &Config, _k: KinematicStateIndex) -> Validity<Why> {
        let s = self.normalised(self.joints(q));
        for (i, v) in s.iter().enumerate() {
            if !(*v > 0.0 && *v < 1.0) {
                return Validity::Invalid(Why::JointLimit {
                    robot: i / 2,
                    joint: i % 2,
                });
            }
        }
        Validity::Valid
    }
}

impl MotionValidator for LineRobots {
    fn max_displacement_m(&mut self, a: &Config, b: &Config, _k: KinematicStateIndex) -> f64 {
        // S1: the TCP; S2: radius of action l_max for the revolute joint, 1 for
        // the telescopic one.
        let d_obj = (b.translation_m() - a.translation_m()).norm();
        let (ja, jb) = (self.joints(a), self.joints(b));
        let mut d = d_obj;
        for r in 0..2 {
            let s2 = self.length.1 * (jb[r][0] - ja[r][0]).abs() + (jb[r][1] - ja[r][1]).abs();
            d = d.max(s2);
        }
        d
    }
}

impl JointLimits for LineRobots {
    fn normalized_joints(
        &mut self,
        q: &Config,
        _k: KinematicStateIndex,
        out: &mut Vec<f64>,
    ) -> bool {
        out.extend(self.normalised(self.joints(q)));
        true
    }
}

/// Re-validates a path independently at fine resolution: every configuration
/// valid, time monotone, and no point moved more than `d_schutz` between
/// neighbours (by the world's own measure).
pub fn assert_path_ok<W: PlanningWorld>(
    world: &mut W,
    path: &Path,
    start: &Config,
    goal: &GoalSpace,
    space: &StateSpace,
    d_schutz_m: f64,
) {
    assert_configs_ok(
        world,
        &path.configs,
        path.state,
        start,
        goal,
        space,
        d_schutz_m,
    );
}

/// [`assert_path_ok`] for the configurations of a path in kinematic state
/// `state` (a local-planner run's, say).
pub fn assert_configs_ok<W: PlanningWorld>(
    world: &mut W,
    cs: &[Config],
    state: KinematicStateIndex,
    start: &Config,
    goal: &GoalSpace,
    space: &StateSpace,
    d_schutz_m: f64,
) {
    assert!(cs.len() >= 2, "path too short");
    assert_eq!(cs[0], *start, "path does not begin at the start");
    assert!(
        goal.contains(space, cs.last().unwrap(), 1e-9),
        "path does not end in the goal space"
    );
    for w in cs.windows(2) {
        assert!(
            w[1].t >= w[0].t,
            "time runs backwards: {} -> {}",
            w[0].t,
            w[1].t
        );
        let d = world.max_displacement_m(&w[0], &w[1], state);
        assert!(d < d_schutz_m, "guard layer violated: {d} >= {d_schutz_m}");
    }
    for q in cs {
        assert!(
            world.is_valid(q, state).is_valid(),
            "invalid configuration on path: {q:?}"
        );
        assert!(space.in_ranges(q), "range constraint violated: {q:?}");
        for (i, f) in space.fixed.iter().enumerate() {
            if let Some(v) = f {
                assert_eq!(q.pose[i], *v, "value constraint changed");
            }
        }
    }
}

/// Plans and simplifies the path found, as every caller of the planner does.
#[allow(dead_code)]
pub fn plan_simplified<W: PlanningWorld>(
    problem: &Problem,
    world: &mut W,
    options: &PlannerOptions,
    seed: u64,
    cancel: &AtomicBool,
) -> Result<PlanResult<W::Reason>, ProblemError> {
    let mut result = plan(problem, world, options, seed, cancel)?;
    simplify(problem, world, options, seed, cancel, &mut result);
    Ok(result)
}
