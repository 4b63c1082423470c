//! The step rule under the guard layer (thesis 6.6.2), shared by the
//! planner and by callers outside it that walk a motion as the planner does.

use crate::space::Config;

/// How often a step is scaled before it counts as degenerate.
const MAX_SCALINGS: usize = 24;

/// The guard layer and the step scaling factor of the local planner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRule {
    /// `d_schutz`, metres: no point may move this far in one step.
    pub d_schutz_m: f64,
    /// `k` of `f = k · d_schutz / d_max` (below 1, so a scaled step lands inside the layer).
    pub step_scale_k: f64,
}

impl StepRule {
    /// Scales the step `from → to` by `f = k · d_schutz / d_max` (at most
    /// 0.95 per round) until `d_max` — measured by `d_max` — is below the guard
    /// layer; a non-finite measure halves the step. Returns the step's end
    /// and whether it is `to` itself, or `None` when the step degenerates.
    pub fn scale(
        &self,
        from: &Config,
        to: &Config,
        mut d_max: impl FnMut(&Config) -> f64,
    ) -> Option<(Config, bool)> {
        let mut lambda = 1.0;
        let mut q = *to;
        for _ in 0..MAX_SCALINGS {
            let d = d_max(&q);
            if d < self.d_schutz_m {
                return Some((q, lambda == 1.0));
            }
            let f = if d.is_finite() {
                self.step_scale_k * self.d_schutz_m / d
            } else {
                0.5
            };
            lambda *= f.min(0.95);
            if lambda < 1e-9 {
                return None;
            }
            q = from.lerp(to, lambda);
        }
        None
    }
}
