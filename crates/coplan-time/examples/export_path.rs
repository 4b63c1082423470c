//! Writes synthetic two-arm scaling problems, with coplan's result, as JSON
//! to stdout for `tests/toppra_compare.py`:
//!
//! ```text
//! cargo run -p coplan-time --example export_path > /tmp/paths.json
//! python3 tests/toppra_compare.py /tmp/paths.json
//! ```
//!
//! The output is a JSON array of `{ "problem": ScalingProblem, "grid_s": [...],
//! "coplan": { "fastest_duration_s", "certification_stretch" } }`; any file of
//! that shape (for example one written for a planned seed task) works with
//! the script.

use coplan_time::synthetic::{
    puma_like_limits, straight_single_joint, two_arm_wave, waypoints_path,
};
use coplan_time::{ArmLimits, JointRateLimit, ScalingOptions, ScalingProblem, TaskConstraints};

fn main() {
    let puma = [puma_like_limits(), puma_like_limits()];
    let one = ArmLimits {
        joints: vec![JointRateLimit {
            velocity_rad_s: 1.0,
            acceleration_rad_s2: 2.0,
        }],
    };
    let problems = vec![
        (
            "straight_single_joint",
            straight_single_joint(2.0, 11),
            [one.clone(), one],
        ),
        ("two_arm_wave_50", two_arm_wave(50), puma.clone()),
        ("two_arm_wave_1000", two_arm_wave(1000), puma.clone()),
        ("waypoints_7", waypoints_path(), puma),
    ];
    let mut out = Vec::new();
    for (name, mut path, limits) in problems {
        for p in &mut path {
            p.frame = None;
        }
        let problem = ScalingProblem {
            name: name.to_string(),
            path,
            limits,
            constraints: TaskConstraints::default(),
            options: ScalingOptions::default(),
        };
        let started = std::time::Instant::now();
        let result = match problem.solve() {
            Ok(r) => r,
            Err(e) => {
                eprintln!("{name}: {e}");
                std::process::exit(1);
            }
        };
        let elapsed_ms = started.elapsed().as_secs_f64() * 1e3;
        out.push(serde_json::json!({
            "problem": problem,
            "grid_s": result.law.s,
            "coplan": {
                "fastest_duration_s": result.fastest_duration_s,
                "certification_stretch": result.certification_stretch,
                "scaling_ms": elapsed_ms,
            },
        }));
    }
    println!("{}", serde_json::to_string(&out).expect("serialisable"));
}
