//! Angles of START and GOAL are orientations: a GOAL that turns the object by
//! full turns is planned as the orientation it names.

use std::sync::atomic::AtomicBool;
use std::time::Duration;

use coplan_driver::bridge;
use coplan_driver::plan::{PlanOptions, PlannerSwitches, plan_task};
use coplan_driver::planner::{Coordinate, Dof, PlanStatus};
use coplan_driver::world::CellSearchPath;

fn transport_with_goal(goal: &str) -> String {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tasks/transport.coplan"
    ))
    .unwrap();
    let original = "GOAL : (94, 900, 1027, 0, 0, 0)";
    assert!(text.contains(original));
    text.replace(original, &format!("GOAL : {goal}"))
}

#[test]
fn a_goal_two_full_turns_away_plans_as_the_unturned_goal() {
    let text = transport_with_goal("(94, 900, 1027, 0, 0, 720)");
    let analysis = coplan_driver::check_source(&text);
    let task = bridge::prepare(&analysis, None, &CellSearchPath::new())
        .unwrap_or_else(|d| panic!("{d:?}"));
    assert_eq!(
        task.problem.goal.values[Coordinate::Pose(Dof::Rz).index()],
        Some(0.0)
    );
    // The unturned GOAL plans in about 3 500 checks at seed 0; the wall
    // clock is only a guard for slow debug builds.
    let options = PlanOptions {
        time_budget: Duration::from_secs(300),
        seed: 0,
        switches: PlannerSwitches {
            max_checks: Some(20_000),
            ..PlannerSwitches::default()
        },
        ..PlanOptions::default()
    };
    let run = plan_task(&task, &options, &AtomicBool::new(false)).unwrap();
    assert!(
        matches!(run.result.status, PlanStatus::Solved),
        "{:?}",
        run.result.status
    );
}
