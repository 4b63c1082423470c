//! The planner's search on several threads (`coplan_driver::parallel`): one
//! thread is the sequential planner call for call, two threads give the same
//! path for the same seed every time, and that path is a valid one of the
//! task's planner states, re-validated by the independent walk.

use std::sync::atomic::AtomicBool;

use coplan_driver::bridge::{self, PlanningTask, walk};
use coplan_driver::build::RunControl;
use coplan_driver::plan::plan_on_threads;
use coplan_driver::planner::{PlanStatus, PlannerOptions, Termination};
use coplan_driver::world::CellSearchPath;

fn task(name: &str) -> PlanningTask {
    let text = std::fs::read_to_string(format!(
        "{}/../../tasks/{name}.coplan",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let a = coplan_driver::check_source(&text);
    bridge::prepare(&a, None, &CellSearchPath::new()).unwrap_or_else(|d| panic!("{d:?}"))
}

fn options(task: &PlanningTask) -> PlannerOptions {
    let mut o = task.default_options();
    o.termination = Termination::checks(1_000_000);
    o
}

#[test]
fn one_thread_is_the_sequential_planner() {
    let task = task("transport");
    let cancel = AtomicBool::new(false);
    let o = options(&task);
    let sequential = task.plan(&o, 2, &cancel).unwrap();
    let one = plan_on_threads(&task, &o, 2, 1, RunControl::quiet(&cancel)).unwrap();
    assert_eq!(one.parts, 1);
    assert_eq!(one.result.path, sequential.path);
    assert_eq!(
        one.result.stats.validity_checks,
        sequential.stats.validity_checks
    );
    assert_eq!(one.all_checks, sequential.stats.validity_checks);
}

#[test]
fn two_threads_give_one_valid_path_for_a_seed() {
    let task = task("transport");
    let cancel = AtomicBool::new(false);
    let o = options(&task);
    let runs: Vec<_> = (0..3)
        .map(|_| plan_on_threads(&task, &o, 2, 2, RunControl::quiet(&cancel)).unwrap())
        .collect();
    let first = &runs[0];
    assert_eq!(first.parts, 2);
    assert!(matches!(first.result.status, PlanStatus::Solved));
    for r in &runs[1..] {
        assert_eq!(r.result.path, first.result.path, "same seed, same path");
        assert_eq!(
            r.result.stats.validity_checks,
            first.result.stats.validity_checks
        );
    }
    let path = first.result.path.as_ref().unwrap();
    assert!(task.problem.states.contains(&path.state));
    assert!(first.problem.states.contains(&path.state));
    assert!(first.all_checks >= first.result.stats.validity_checks);
    walk::validate_path(&task, path, 4).unwrap_or_else(|e| panic!("walk: {e:?}"));
}

#[test]
fn a_cancelled_search_on_threads_stops() {
    let task = task("transport");
    let cancel = AtomicBool::new(true);
    let o = options(&task);
    let r = plan_on_threads(&task, &o, 2, 2, RunControl::quiet(&cancel)).unwrap();
    assert!(
        !matches!(r.result.status, PlanStatus::Solved),
        "{:?}",
        r.result.status
    );
}
