//! The synthetic 3-D slot problem (also the criterion benchmark).

mod common;

#[path = "common/slot.rs"]
mod slot;

use std::sync::atomic::AtomicBool;

use common::{assert_path_ok, plan_simplified};
use coplan_plan::*;
use slot::*;

fn opts() -> PlannerOptions {
    PlannerOptions {
        local: LocalOptions {
            d_schutz_m: 0.02,
            ..LocalOptions::default()
        },
        termination: Termination::checks(2_000_000),
        ..PlannerOptions::default()
    }
}

#[test]
fn bar_turns_through_the_slot() {
    for all_rotations in [false, true] {
        let problem = slot_problem(all_rotations);
        let mut world = SlotWorld::default();
        for seed in [0, 2] {
            let r = plan_simplified(&problem, &mut world, &opts(), seed, &AtomicBool::new(false))
                .unwrap();
            assert_eq!(
                r.status,
                PlanStatus::Solved,
                "rot {all_rotations} seed {seed}: {:?}",
                r.status
            );
            let path = r.path.unwrap();
            assert_path_ok(
                &mut world,
                &path,
                &problem.start,
                &problem.goal,
                &problem.space,
                0.02,
            );
            // The bar turned on the way.
            let max_turn = path
                .configs
                .iter()
                .map(|q| (q.pose[5] - std::f64::consts::FRAC_PI_2).abs())
                .fold(0.0, f64::max);
            assert!(max_turn > 0.5, "the bar never turned");
        }
    }
}
