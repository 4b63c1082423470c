//! Conversions at the module's edge: configurations from Python vectors,
//! numpy arrays from rows, diagnostics to an exception's text.

use coplan_driver::diagnostics::Diagnostic;
use coplan_driver::diagnostics::render::{self, Source};
use coplan_driver::planner::{COORDS, Config, Dof, StateSpace, TIME};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::TaskError;

/// The name of coordinate `i` of a configuration (`TX` … `RZ`, `t`).
pub fn coordinate_name(i: usize) -> &'static str {
    if i == TIME { "t" } else { Dof::ALL[i].as_str() }
}

/// The free coordinates of `space`, indices into a [`Config`].
pub fn free_coords(space: &StateSpace) -> Vec<usize> {
    (0..COORDS).filter(|&i| space.is_free(i)).collect()
}

/// The configuration with the free coordinates `q` (in the order of
/// `free`) and every other coordinate as in `base` (fixed DOF, and the
/// formal time of a time-independent problem).
pub fn config_from_free(base: &Config, free: &[usize], q: &[f64]) -> PyResult<Config> {
    if q.len() != free.len() {
        return Err(PyValueError::new_err(format!(
            "a configuration has {} free coordinates, got {}",
            free.len(),
            q.len()
        )));
    }
    let mut c = *base;
    for (&i, &v) in free.iter().zip(q) {
        c.set_coord(i, v);
    }
    Ok(c)
}

/// The free coordinates of `c`.
pub fn free_of(c: &Config, free: &[usize]) -> Vec<f64> {
    free.iter().map(|&i| c.coord(i)).collect()
}

/// All seven coordinates of `c` (`TX … RZ` in m and rad, then `t`).
pub fn all_of(c: &Config) -> Vec<f64> {
    (0..COORDS).map(|i| c.coord(i)).collect()
}

/// A numpy vector.
pub fn vector<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

/// A numpy matrix of `rows` rows of `columns` values (`rows` may be empty).
pub fn matrix<'py>(
    py: Python<'py>,
    rows: &[Vec<f64>],
    columns: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    if flat.len() != rows.len() * columns {
        return Err(PyValueError::new_err("rows of unequal length"));
    }
    let array = PyArray1::from_vec(py, flat);
    array.reshape([rows.len(), columns])
}

/// The exception for diagnostics against the task text.
pub fn diagnostics_error(path: &str, text: &str, diagnostics: &[Diagnostic]) -> PyErr {
    let source = Source { path, text };
    let options = render::human::Options { color: false };
    let shown = render::human::render_all(source, diagnostics, options);
    TaskError::new_err(if shown.trim().is_empty() {
        format!("{path}: the task cannot be planned")
    } else {
        shown.trim_end().to_string()
    })
}
