//! A synthetic 3-D problem: a bar held by two telescopic "arms" must pass a
//! slot in a wall, which it fits through only after turning (like the narrow
//! passage of the thesis's TRANSPORT task).
#![allow(dead_code)]

use coplan_plan::*;
use nalgebra::Point3;

/// Why a configuration of the slot world is not free.
#[derive(Debug, Clone, PartialEq)]
pub enum SlotWhy {
    Wall,
    Floor,
    ArmLength { arm: usize },
}

#[derive(Debug, Clone)]
pub struct SlotWorld {
    /// Object half extents (m).
    pub half: [f64; 3],
    samples: Vec<Point3<f64>>,
    corners: Vec<Point3<f64>>,
    bases: [Point3<f64>; 2],
    grasps: [Point3<f64>; 2],
    length: (f64, f64),
}

impl Default for SlotWorld {
    fn default() -> Self {
        let half = [0.2, 0.05, 0.05];
        let mut samples = Vec::new();
        for i in 0..9 {
            for j in 0..3 {
                for k in 0..3 {
                    samples.push(Point3::new(
                        half[0] * (i as f64 / 4.0 - 1.0),
                        half[1] * (j as f64 - 1.0),
                        half[2] * (k as f64 - 1.0),
                    ));
                }
            }
        }
        let mut corners = Vec::new();
        for sx in [-1.0, 1.0] {
            for sy in [-1.0, 1.0] {
                for sz in [-1.0, 1.0] {
                    corners.push(Point3::new(sx * half[0], sy * half[1], sz * half[2]));
                }
            }
        }
        Self {
            half,
            samples,
            corners,
            bases: [Point3::new(1.0, -1.0, 1.0), Point3::new(1.0, 1.0, 1.0)],
            grasps: [Point3::new(-0.2, 0.0, 0.0), Point3::new(0.2, 0.0, 0.0)],
            length: (0.2, 1.9),
        }
    }
}

impl SlotWorld {
    fn arm_lengths(&self, q: &Config) -> [f64; 2] {
        let iso = q.isometry();
        [0, 1].map(|i| (iso * self.grasps[i] - self.bases[i]).norm())
    }
}

impl ValidityChecker for SlotWorld {
    type Reason = SlotWhy;
    fn is_valid(&mut self, q: &Config, _k: KinematicStateIndex) -> Validity<SlotWhy> {
        for (arm, l) in self.arm_lengths(q).into_iter().enumerate() {
            if !(l > self.length.0 && l < self.length.1) {
                return Validity::Invalid(SlotWhy::ArmLength { arm });
            }
        }
        let iso = q.isometry();
        for p in &self.samples {
            let w = iso * p;
            if w.z < 0.3 {
                return Validity::Invalid(SlotWhy::Floor);
            }
            let in_slab = w.x > 0.95 && w.x < 1.05;
            let in_slot = w.y.abs() < 0.1 && (w.z - 1.0).abs() < 0.3;
            if in_slab && !in_slot {
                return Validity::Invalid(SlotWhy::Wall);
            }
        }
        Validity::Valid
    }
}

impl MotionValidator for SlotWorld {
    fn max_displacement_m(&mut self, a: &Config, b: &Config, _k: KinematicStateIndex) -> f64 {
        let (ia, ib) = (a.isometry(), b.isometry());
        let d_obj = self
            .corners
            .iter()
            .map(|c| (ib * c - ia * c).norm())
            .fold(0.0, f64::max);
        let (la, lb) = (self.arm_lengths(a), self.arm_lengths(b));
        d_obj.max((lb[0] - la[0]).abs()).max((lb[1] - la[1]).abs())
    }
}

impl JointLimits for SlotWorld {
    fn normalized_joints(
        &mut self,
        q: &Config,
        _k: KinematicStateIndex,
        out: &mut Vec<f64>,
    ) -> bool {
        let (lo, hi) = self.length;
        out.extend(self.arm_lengths(q).map(|l| (l - lo) / (hi - lo)));
        true
    }
}

/// The bar across the slot: start in front of the wall, goal behind it, both
/// turned by 90° about z (so the bar must turn to pass). `all_rotations`
/// frees rx and ry too (6 DOF + time), otherwise they are fixed to 0.
pub fn slot_problem(all_rotations: bool) -> Problem {
    use std::f64::consts::FRAC_PI_2;
    let pi = std::f64::consts::PI;
    let mut space = StateSpace::new([
        (0.2, 1.8),
        (-0.6, 0.6),
        (0.6, 1.4),
        (-pi, pi),
        (-pi, pi),
        (-pi, pi),
    ])
    .with_rotation_scale(0.2)
    .with_time_scale(0.1);
    if !all_rotations {
        space = space.fix(Dof::Rx, 0.0).fix(Dof::Ry, 0.0);
    }
    Problem {
        space,
        start: Config::new([0.5, 0.0, 1.0, 0.0, 0.0, FRAC_PI_2], 0.0),
        goal: GoalSpace::configuration(&Config::new([1.5, 0.0, 1.0, 0.0, 0.0, FRAC_PI_2], 1.0)),
        states: vec![KinematicStateIndex(0)],
    }
}
