//! The thesis's free-space measurement (6.8) for a plannable task: which
//! fraction of the configuration space is free (`coplanc cspace`).
//!
//! Object poses are sampled uniformly in the cell's workspace box with
//! uniform orientations, except that DOF fixed by value constraints keep
//! their value (TRANSPORT's `TZ = 1027`, `RX = RY = 0`); for time-dependent
//! grasps the formal time is sampled too. A configuration is free when both
//! inverse kinematics exist in the composite kinematic state, the joints are
//! inside their limits and nothing collides (guard layer included).

use std::path::Path;

use coplan_diagnostics::{Diagnostic, Span};
use coplan_world::{
    CellSearchPath, FreeSpaceParams, OrientationSampling, Pose, free_space_fraction,
};
use serde::Serialize;

use crate::bridge;

/// How many samples.
#[derive(Debug, Clone, Copy)]
pub struct CspaceOptions {
    /// Sets of samples (the thesis: 10).
    pub sets: usize,
    /// Samples per set (the thesis: 50 000).
    pub samples_per_set: usize,
    /// Seed of the random numbers.
    pub seed: u64,
}

impl Default for CspaceOptions {
    fn default() -> Self {
        CspaceOptions {
            sets: 10,
            samples_per_set: 50_000,
            seed: 1995,
        }
    }
}

/// The measurement of one task.
#[derive(Debug, Clone, Serialize)]
pub struct CspaceReport {
    /// The task.
    pub task: String,
    /// The cell.
    pub environment: String,
    /// Percentage of configurations (pose × time × composite state) that are free: the thesis's measure.
    pub free_configurations_percent: f64,
    /// Variance over the sets of the free percentage (in %², the thesis's
    /// "Varianz" of 6.8).
    pub free_configurations_variance_percent2: f64,
    /// Percentage of object poses free in at least one composite state.
    pub free_poses_percent: f64,
    /// Samples drawn (object poses).
    pub samples: usize,
    /// Composite kinematic states counted per pose.
    pub composite_states: usize,
}

/// Measures the free space of a task text.
pub fn cspace_source(
    text: &str,
    task_path: Option<&Path>,
    search: &CellSearchPath,
    options: CspaceOptions,
) -> Result<CspaceReport, Vec<Diagnostic>> {
    let analysis = crate::check_source_at(text, task_path, search);
    let task = bridge::prepare(&analysis, task_path, search)?;
    let Some(workspace) = task.cell.workspace else {
        return Err(vec![
            Diagnostic::error(
                crate::CELL_ERROR.code,
                analysis
                    .parse
                    .ast
                    .environment
                    .as_ref()
                    .map_or(Span::empty(0), |e| e.span),
                format!(
                    "cell `{}` has no `workspace` box to sample in",
                    task.cell.name
                ),
            )
            .with_help(
                "add `[workspace] min_mm = [...] max_mm = [...]` to the cell (docs/cells.md)",
            ),
        ]);
    };
    let fixed = task.problem.space.fixed;
    let orientation = match (fixed[3], fixed[4], fixed[5]) {
        (Some(rx), Some(ry), Some(rz)) => OrientationSampling::Fixed(
            coplan_world::pose_from_dofs(&[0.0, 0.0, 0.0, rx, ry, rz]).rotation,
        ),
        (Some(_), Some(_), None) => OrientationSampling::YawOnly,
        _ => OrientationSampling::Uniform,
    };
    let grasp_waypoints = if task.anchors.iter().all(|a| a.pose_curve().is_constant()) {
        None
    } else {
        // The grasps as functions of formal time, sampled finely enough for
        // the piecewise-linear interpolation the measurement uses.
        const STEPS: usize = 64;
        Some(
            (0..=STEPS)
                .map(|i| {
                    let t = i as f64 / STEPS as f64;
                    task.anchor_poses(t)
                })
                .collect::<Vec<[Pose; 2]>>(),
        )
    };
    let params = FreeSpaceParams {
        workspace,
        sets: options.sets.max(1),
        samples_per_set: options.samples_per_set.max(1),
        orientation,
        fixed_z_m: fixed[2],
        grasp_waypoints,
        seed: options.seed,
    };
    let result = free_space_fraction(&task.scene, &params);
    Ok(CspaceReport {
        task: analysis
            .parse
            .ast
            .name
            .as_ref()
            .map_or_else(String::new, |n| n.text.clone()),
        environment: task.cell.name.clone(),
        free_configurations_percent: result.mean_configurations * 100.0,
        free_configurations_variance_percent2: result.variance_configurations * 1e4,
        free_poses_percent: result.mean * 100.0,
        samples: result.samples,
        composite_states: task.scene.composite_states().len(),
    })
}
