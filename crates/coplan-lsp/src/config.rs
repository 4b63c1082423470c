//! Server settings: from `initializationOptions` and
//! `workspace/didChangeConfiguration` (see `docs/lsp.md`).

use std::time::Duration;

use serde_json::Value;

/// The settings of the server.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    /// Plan a plannable task on every save (`planOnSave`, default true).
    pub plan_on_save: bool,
    /// The planner's wall-clock budget (`planTimeBudgetMs`, default 10 000).
    pub plan_time_budget: Duration,
    /// The planner's seed (`planSeed`, default 0).
    pub plan_seed: u64,
    /// Quiet time after a change before checking (`debounceMs`, default 50).
    pub debounce: Duration,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            plan_on_save: true,
            plan_time_budget: Duration::from_secs(10),
            plan_seed: 0,
            debounce: Duration::from_millis(50),
        }
    }
}

impl Config {
    /// Applies the settings in `value` (either flat or under a `coplan`
    /// key); unknown keys and values of the wrong type are ignored.
    pub fn update(&mut self, value: &Value) {
        let v = value.get("coplan").unwrap_or(value);
        if let Some(b) = v.get("planOnSave").and_then(Value::as_bool) {
            self.plan_on_save = b;
        }
        if let Some(ms) = v.get("planTimeBudgetMs").and_then(Value::as_u64) {
            self.plan_time_budget = Duration::from_millis(ms.clamp(1, 3_600_000));
        }
        if let Some(s) = v.get("planSeed").and_then(Value::as_u64) {
            self.plan_seed = s;
        }
        if let Some(ms) = v.get("debounceMs").and_then(Value::as_u64) {
            self.debounce = Duration::from_millis(ms.min(10_000));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_and_nested_settings_apply_and_bad_ones_are_ignored() {
        let mut c = Config::default();
        c.update(&serde_json::json!({"planOnSave": false, "planTimeBudgetMs": 250}));
        assert!(!c.plan_on_save);
        assert_eq!(c.plan_time_budget, Duration::from_millis(250));
        c.update(&serde_json::json!({"coplan": {"planOnSave": true, "debounceMs": "x"}}));
        assert!(c.plan_on_save);
        assert_eq!(c.debounce, Duration::from_millis(50));
        c.update(&serde_json::json!(null));
    }
}
