//! What a running build or planning run reports: the phase it begins, for a
//! front end to show (a spinner on a terminal); and the flag that cancels it.

use std::sync::atomic::AtomicBool;

/// A phase of a build, reported as it begins.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Phase {
    /// The planner searches the path.
    Planning,
    /// The planner shortens the path it found.
    Simplifying,
    /// Smoothing the path and solving every configuration's joints.
    SolvingJoints,
    /// Scaling the joint path in time.
    TimeScaling,
    /// Assembling the program and emitting its files (in memory).
    Writing,
}

impl Phase {
    /// `planning`, `simplifying`, `solving joints`, `time scaling`, `writing`.
    pub fn as_str(self) -> &'static str {
        match self {
            Phase::Planning => "planning",
            Phase::Simplifying => "simplifying",
            Phase::SolvingJoints => "solving joints",
            Phase::TimeScaling => "time scaling",
            Phase::Writing => "writing",
        }
    }
}

impl std::fmt::Display for Phase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// How the caller steers a running build: the cancel flag and the phase
/// callback.
#[derive(Clone, Copy)]
pub struct RunControl<'a> {
    /// Set to cancel the planner.
    pub cancel: &'a AtomicBool,
    /// Called as each [`Phase`] begins.
    pub progress: &'a dyn Fn(Phase),
}

impl<'a> RunControl<'a> {
    /// `cancel` with no progress reported.
    pub fn quiet(cancel: &'a AtomicBool) -> RunControl<'a> {
        RunControl {
            cancel,
            progress: &|_| {},
        }
    }
}

impl std::fmt::Debug for RunControl<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunControl")
            .field("cancel", &self.cancel)
            .finish_non_exhaustive()
    }
}
