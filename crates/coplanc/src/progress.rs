//! The spinner of long work (`build`, `plan`): the current phase on stderr,
//! drawn only when stderr is a terminal and `--quiet` is not given, so that
//! piped and logged output holds none of it.

use std::io::IsTerminal as _;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A spinner that shows a phase, or nothing.
#[derive(Debug)]
pub struct Spinner {
    bar: Option<ProgressBar>,
}

impl Spinner {
    /// A spinner on stderr, unless `quiet` or stderr is no terminal.
    pub fn new(quiet: bool) -> Spinner {
        let bar = shown(quiet, std::io::stderr().is_terminal()).then(|| {
            let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
            bar.set_style(
                ProgressStyle::with_template("{spinner} {prefix} {msg} {elapsed}")
                    .unwrap_or_else(|_| ProgressStyle::default_spinner()),
            );
            bar.enable_steady_tick(Duration::from_millis(100));
            bar
        });
        Spinner { bar }
    }

    /// Shows `phase` of the work on `what` (a file name).
    pub fn phase(&self, what: &str, phase: &str) {
        if let Some(bar) = &self.bar {
            bar.set_prefix(what.to_string());
            bar.set_message(phase.to_string());
        }
    }

    /// Runs `f` (which prints to the terminal) with the spinner hidden.
    pub fn suspend<R>(&self, f: impl FnOnce() -> R) -> R {
        match &self.bar {
            Some(bar) => bar.suspend(f),
            None => f(),
        }
    }

    /// Removes the spinner (before the results are printed).
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// Whether a spinner is drawn: on a terminal, unless `--quiet`.
fn shown(quiet: bool, stderr_is_terminal: bool) -> bool {
    !quiet && stderr_is_terminal
}

impl Drop for Spinner {
    fn drop(&mut self) {
        self.finish();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drawn_on_a_terminal_only_and_never_when_quiet() {
        assert!(shown(false, true));
        assert!(!shown(true, true));
        assert!(!shown(false, false));
        assert!(!shown(true, false));
        // A spinner that is not shown has no bar and draws nothing.
        assert!(Spinner::new(true).bar.is_none());
    }
}
