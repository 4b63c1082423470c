//! The Python module `coplan`: a coplan task as a planning problem, for
//! robotics users and for other planners (OMPL) on the identical problem.
//!
//! `task::Task` (Python `coplan.Task`) loads a `.coplan` file (parse, check, the cell, the
//! planning problem of `coplan-driver`'s bridge) and answers with the
//! planner's own world: the configuration space over the free coordinates,
//! the validity check, the motion check under the guard layer
//! (`motion`), the planner and the time-scaled trajectory of `coplanc
//! build`, as numpy arrays.

mod convert;
mod motion;
mod task;

use pyo3::prelude::*;

pyo3::create_exception!(
    coplan,
    TaskError,
    pyo3::exceptions::PyException,
    "A task that cannot be loaded or planned; the message is the diagnostics' text."
);

/// coplan's planning problems: configuration space, validity and motion
/// checks, the planner and the time-scaled trajectory.
#[pymodule]
fn coplan(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<task::Task>()?;
    m.add("TaskError", m.py().get_type::<TaskError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
