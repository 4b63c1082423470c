//! `coplan.Task`: one loaded task, its configuration space and the
//! planner's world, checks counted as the planner counts them.
//!
//! A configuration from Python is the vector of the free coordinates (the
//! pose DOF no value constraint fixes, in the order `TX TY TZ RX RY RZ`, in
//! metres and radians, then the formal time `t` unless the problem is
//! time-independent); the other coordinates are START's. `k` indexes
//! [`Task::kinematic_states`], the planner's states. A task may be called
//! from OMPL's threads (PRM grows its roadmap in one): the interpreter's lock
//! serialises the calls.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use coplan_driver::Analysis;
use coplan_driver::bridge::{self, PlanningTask};
use coplan_driver::build::{self, BuildOptions, RunControl};
use coplan_driver::plan::{PlanOptions, PlannerSwitches, plan_task};
use coplan_driver::planner::{Config, KinematicStateIndex, PlanStatus, Validity, ValidityChecker};
use coplan_driver::world::TwoArmWorld;
use numpy::PyArray1;
use pyo3::exceptions::{PyIndexError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::TaskError;
use crate::convert::{
    all_of, config_from_free, coordinate_name, diagnostics_error, free_coords, free_of, matrix,
    vector,
};
use crate::motion::{self, Counts};
use coplan_driver::planner::StepRule;

/// The planner's world borrows its task.
type World<'a> = TwoArmWorld<'a>;

self_cell::self_cell!(
    /// A planning task with the world the planner plans in.
    struct Loaded {
        owner: PlanningTask,
        #[covariant]
        dependent: World,
    }
    impl {Debug}
);

/// A coplan task as a planning problem: load it with `Task.load(path)`.
#[pyclass(module = "coplan")]
#[derive(Debug)]
pub struct Task {
    loaded: Loaded,
    analysis: Analysis,
    text: String,
    path: String,
    free: Vec<usize>,
    rule: StepRule,
    counts: Counts,
}

impl Task {
    fn task(&self) -> &PlanningTask {
        self.loaded.borrow_owner()
    }

    fn config(&self, q: &[f64]) -> PyResult<Config> {
        config_from_free(&self.task().problem.start, &self.free, q)
    }

    fn state(&self, k: usize) -> PyResult<KinematicStateIndex> {
        if k < self.task().planning_states.len() {
            Ok(KinematicStateIndex(k))
        } else {
            Err(PyIndexError::new_err(format!(
                "kinematic state {k} of {}",
                self.task().planning_states.len()
            )))
        }
    }

    /// Runs `f` on the world and the task's space with the task's counters.
    fn with_world<T>(
        &mut self,
        f: impl FnOnce(&mut TwoArmWorld<'_>, &PlanningTask, &mut Counts) -> T,
    ) -> T {
        let counts = &mut self.counts;
        self.loaded
            .with_dependent_mut(|task, world| f(world, task, counts))
    }
}

#[pymethods]
impl Task {
    /// Reads, checks and prepares a task file: its cell is found as `coplanc`
    /// finds it (`coplan.toml` next to the task, then `cell_dirs`, then the
    /// shipped cells). Raises `TaskError` with the diagnostics' text.
    #[staticmethod]
    #[pyo3(signature = (path, cell_dirs = Vec::new()))]
    fn load(path: PathBuf, cell_dirs: Vec<PathBuf>) -> PyResult<Task> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(&path)
            .map_err(|e| TaskError::new_err(format!("{shown}: {e}")))?;
        let search = coplan_driver::cell_search_path(Some(&path), &cell_dirs)
            .map_err(|e| TaskError::new_err(format!("{shown}: {e}")))?;
        let analysis = coplan_driver::check_source_at(&text, Some(&path), &search);
        let task = bridge::prepare(&analysis, Some(&path), &search)
            .map_err(|d| diagnostics_error(&shown, &text, &d))?;
        let free = free_coords(&task.problem.space);
        let rule = StepRule {
            d_schutz_m: task.d_schutz_m,
            step_scale_k: task.default_options().local.step_scale_k,
        };
        let loaded = Loaded::try_new(task, |t| t.world())
            .map_err(|e| TaskError::new_err(format!("{shown}: {e}")))?;
        Ok(Task {
            loaded,
            analysis,
            text,
            path: shown,
            free,
            rule,
            counts: Counts::default(),
        })
    }

    /// The configuration space: `names` of the free coordinates, their
    /// `lower` and `upper` bounds (the planner's sampling box; `t` in
    /// [0, 1]), `start`, `goal` (NaN where the goal space leaves a
    /// coordinate open), `fixed` (the DOF value constraints fix, by name),
    /// `weights` (the metric's: 1 per metre, m/rad, m per unit of formal
    /// time) and `time_independent`.
    #[getter]
    fn space<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let problem = &self.task().problem;
        let space = &problem.space;
        let bound = |i: usize, upper: bool| match (i, upper) {
            (6, false) => 0.0,
            (6, true) => 1.0,
            (i, false) => space.bounds[i].0,
            (i, true) => space.bounds[i].1,
        };
        let end_t = problem.goal.time();
        let goal: Vec<f64> = self
            .free
            .iter()
            .map(|&i| problem.goal.values[i].or(if i == 6 { end_t } else { None }))
            .map(|v| v.unwrap_or(f64::NAN))
            .collect();
        let d = PyDict::new(py);
        let names: Vec<&str> = self.free.iter().map(|&i| coordinate_name(i)).collect();
        d.set_item("names", names)?;
        d.set_item(
            "lower",
            vector(py, self.free.iter().map(|&i| bound(i, false)).collect()),
        )?;
        d.set_item(
            "upper",
            vector(py, self.free.iter().map(|&i| bound(i, true)).collect()),
        )?;
        d.set_item("start", vector(py, free_of(&problem.start, &self.free)))?;
        d.set_item("goal", vector(py, goal))?;
        let fixed = PyDict::new(py);
        for (i, v) in space.fixed.iter().enumerate() {
            if let Some(v) = v {
                fixed.set_item(coordinate_name(i), *v)?;
            }
        }
        d.set_item("fixed", fixed)?;
        d.set_item(
            "weights",
            vector(py, self.free.iter().map(|&i| space.weight(i)).collect()),
        )?;
        d.set_item("time_independent", space.time_independent)?;
        Ok(d)
    }

    /// The planner's states (composite kinematic state of both arms and
    /// turn windows), by index `k`.
    #[getter]
    fn kinematic_states(&self) -> Vec<String> {
        let task = self.task();
        (0..task.planning_states.len())
            .map(|k| task.state_name(KinematicStateIndex(k)))
            .collect()
    }

    /// The guard layer `d_schutz` of the cell (m): the motion check keeps
    /// every step's largest displacement below it.
    #[getter]
    fn guard_distance(&self) -> f64 {
        self.task().d_schutz_m
    }

    /// The validity checks spent by `is_valid` and `motion_valid` since the
    /// last `reset_counts()` (the planner's count; range rejections are
    /// free).
    #[getter]
    fn check_count(&self) -> u64 {
        self.counts.validity
    }

    /// The guard-layer checks (step measures) spent by `motion_valid`.
    #[getter]
    fn motion_check_count(&self) -> u64 {
        self.counts.motion
    }

    /// Sets both counters to zero.
    fn reset_counts(&mut self) {
        self.counts = Counts::default();
    }

    /// Whether `q` is admissible in state `k`: the planner's range
    /// constraints, then its validity check (both inverse kinematics in the
    /// state, joint limits, collisions with the guard layer).
    fn is_valid(&mut self, q: Vec<f64>, k: usize) -> PyResult<bool> {
        let (q, k) = (self.config(&q)?, self.state(k)?);
        Ok(self.with_world(|world, task, counts| {
            motion::admissible(world, &task.problem.space, &q, k, counts)
        }))
    }

    /// Why `q` is not free in state `k` (the colliding pair, the joint at
    /// its limit, no inverse kinematics), `None` when it is; not counted.
    fn why_invalid(&mut self, q: Vec<f64>, k: usize) -> PyResult<Option<String>> {
        let (q, k) = (self.config(&q)?, self.state(k)?);
        if !self.task().problem.space.in_ranges(&q) {
            return Ok(Some("outside a range constraint".into()));
        }
        Ok(self.with_world(|world, _, _| match world.is_valid(&q, k) {
            Validity::Valid => None,
            Validity::Invalid(r) => Some(r.to_string()),
        }))
    }

    /// Whether the straight motion `q1 → q2` is free in state `k`, walked
    /// in the planner's steps under the guard layer (`q1` is taken as
    /// valid; the formal time may not decrease).
    fn motion_valid(&mut self, q1: Vec<f64>, q2: Vec<f64>, k: usize) -> PyResult<bool> {
        let (a, b, k) = (self.config(&q1)?, self.config(&q2)?, self.state(k)?);
        let rule = self.rule;
        Ok(self.with_world(|world, task, counts| {
            motion::motion_valid(world, &task.problem.space, rule, (&a, &b), k, counts)
        }))
    }

    /// The planner's metric distance (m) between two configurations.
    fn distance(&self, q1: Vec<f64>, q2: Vec<f64>) -> PyResult<f64> {
        let space = &self.task().problem.space;
        Ok(space.distance(&self.config(&q1)?, &self.config(&q2)?))
    }

    /// The length (m) of a path (rows: configurations) in the planner's
    /// metric, as `coplanc bench` reports `path_length_m`.
    fn path_length(&self, path: Vec<Vec<f64>>) -> PyResult<f64> {
        let configs: Vec<Config> = path
            .iter()
            .map(|q| self.config(q))
            .collect::<PyResult<_>>()?;
        let space = &self.task().problem.space;
        Ok(configs
            .windows(2)
            .map(|w| space.distance(&w[0], &w[1]))
            .sum())
    }

    /// The metric distance (m) from `q` to the task's goal space.
    fn goal_distance(&self, q: Vec<f64>) -> PyResult<f64> {
        let problem = &self.task().problem;
        let mut q = self.config(&q)?;
        if problem.space.time_independent {
            // The goal's time is met by timing the path afterwards.
            q.t = problem.goal.time().unwrap_or(q.t);
        }
        Ok(problem.goal.distance(&problem.space, &q))
    }

    /// The object pose `(TX … RZ)` (m, rad) that arm `arm` holds with joint
    /// positions `joints` (rad) at formal time `t`: its forward kinematics
    /// and its grasp.
    #[pyo3(signature = (joints, t, arm = 0))]
    fn object_pose<'py>(
        &self,
        py: Python<'py>,
        joints: Vec<f64>,
        t: f64,
        arm: usize,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let task = self.task();
        let name = task
            .robots
            .get(arm)
            .ok_or_else(|| PyIndexError::new_err(format!("arm {arm} of 2")))?;
        let robot = task
            .cell
            .robot(name)
            .ok_or_else(|| TaskError::new_err(format!("no robot `{name}` in the cell")))?;
        if joints.len() != robot.robot.dof() {
            return Err(PyValueError::new_err(format!(
                "`{name}` has {} joints, got {}",
                robot.robot.dof(),
                joints.len()
            )));
        }
        let coplan_driver::world::ArmAnchor::Carried(grasp) = &task.anchors[arm] else {
            return Err(PyValueError::new_err(format!(
                "`{name}` does not hold the object"
            )));
        };
        let world_from_object = robot.world_from_tcp(&joints) * grasp.at(t).inverse();
        Ok(vector(
            py,
            Config::from_isometry(&world_from_object, t).pose.to_vec(),
        ))
    }

    /// Plans with `coplanc plan`'s planner and defaults (search and
    /// post-processing), stopped after `max_checks` world queries or
    /// `budget_s` seconds. Returns a dict: `solved`, `status`, `state`
    /// (index `k`), `state_name`, `path` (configurations × free
    /// coordinates), `full_path` (× `TX … RZ, t`), `validity_checks`,
    /// `motion_checks`, `path_length_m`, `planning_time_s`; with
    /// `trajectory=True` also `trajectory` (`coplanc build`'s time scaling:
    /// `time` (samples), `positions` and `velocities` (samples × joints of
    /// both arms, rad), `robots`, `joint_names`).
    #[pyo3(signature = (seed = 0, max_checks = 1_000_000, budget_s = 600.0, trajectory = true))]
    fn plan<'py>(
        &self,
        py: Python<'py>,
        seed: u64,
        max_checks: u64,
        budget_s: f64,
        trajectory: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let budget = Duration::try_from_secs_f64(budget_s)
            .map_err(|e| PyValueError::new_err(format!("budget_s: {e}")))?;
        let options = PlanOptions {
            time_budget: budget,
            seed,
            switches: PlannerSwitches {
                max_checks: Some(max_checks),
                ..PlannerSwitches::default()
            },
            ..PlanOptions::default()
        };
        let task = self.task();
        let run = plan_task(task, &options, &AtomicBool::new(false))
            .map_err(|e| TaskError::new_err(format!("the planner refuses the problem: {e}")))?;
        let result = &run.result;
        let d = PyDict::new(py);
        let solved = matches!(result.status, PlanStatus::Solved);
        d.set_item("solved", solved)?;
        d.set_item("status", result.status.name())?;
        d.set_item("validity_checks", result.stats.validity_checks)?;
        d.set_item("motion_checks", result.stats.motion_checks)?;
        d.set_item("path_length_m", result.stats.path_length_m)?;
        d.set_item("planning_time_s", result.stats.planning_time_s)?;
        if let (true, Some(path)) = (solved, &result.path) {
            let free: Vec<Vec<f64>> = path
                .configs
                .iter()
                .map(|c| free_of(c, &self.free))
                .collect();
            let full: Vec<Vec<f64>> = path.configs.iter().map(all_of).collect();
            d.set_item("state", path.state.0)?;
            d.set_item("state_name", task.state_name(path.state))?;
            d.set_item("path", matrix(py, &free, self.free.len())?)?;
            d.set_item("full_path", matrix(py, &full, 7)?)?;
            if trajectory {
                d.set_item("trajectory", self.trajectory(py, seed, max_checks, budget)?)?;
            }
        } else if !run.diagnostics.is_empty() {
            d.set_item(
                "message",
                diagnostics_error(&self.path, &self.text, &run.diagnostics).to_string(),
            )?;
        }
        Ok(d)
    }
}

impl Task {
    /// `coplanc build`'s trajectory of the run with `seed` (the build plans
    /// with the same planner options, so it finds the same path).
    fn trajectory<'py>(
        &self,
        py: Python<'py>,
        seed: u64,
        max_checks: u64,
        budget: Duration,
    ) -> PyResult<Bound<'py, PyDict>> {
        let ir = self
            .analysis
            .ir
            .as_ref()
            .ok_or_else(|| TaskError::new_err("the task has no checked IR"))?;
        let anchor = coplan_driver::plan::anchor(ir).unwrap_or_else(|| self.analysis.task_span());
        let options = BuildOptions {
            seed,
            time_budget: budget,
            max_checks,
            formats: Vec::new(),
            ..BuildOptions::default()
        };
        let stem = build::output_stem(None, Some(ir));
        let cancel = AtomicBool::new(false);
        let built = build::build_task(
            self.task(),
            ir,
            &self.text,
            &stem,
            &options,
            RunControl::quiet(&cancel),
            anchor,
        )
        .map_err(|d| diagnostics_error(&self.path, &self.text, &d))?;
        let program = &built.program;
        let samples = &program.trajectory.samples;
        let joints: usize = program.robots.iter().map(|r| r.joints.len()).sum();
        let positions: Vec<Vec<f64>> = samples.iter().map(|s| s.positions_rad.concat()).collect();
        let velocities: Vec<Vec<f64>> = samples
            .iter()
            .map(|s| s.velocities_rad_s.concat())
            .collect();
        let d = PyDict::new(py);
        d.set_item(
            "time",
            vector(py, samples.iter().map(|s| s.time_s).collect()),
        )?;
        d.set_item("positions", matrix(py, &positions, joints)?)?;
        d.set_item("velocities", matrix(py, &velocities, joints)?)?;
        let robots: Vec<&str> = program.robots.iter().map(|r| r.name.as_str()).collect();
        d.set_item("robots", robots)?;
        let names: Vec<String> = program
            .robots
            .iter()
            .flat_map(|r| {
                r.joints
                    .iter()
                    .map(move |j| format!("{}.{}", r.name, j.name))
            })
            .collect();
        d.set_item("joint_names", names)?;
        d.set_item("rate_hz", program.trajectory.rate_hz)?;
        d.set_item("kinematic_state", built.kinematic_state.clone())?;
        Ok(d)
    }
}

