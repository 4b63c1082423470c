//! Searches base placements of the two PUMA 560 under which the START/GOAL
//! poses of the seed's five planning tasks (6.8) are valid (robots and objects
//! only, no table or box). This is how `robots/cells/*.toml` were placed:
//! Puma_1 at (+x, y, h) facing -x, Puma_2 at (-x, y, h) facing +x.
//!
//! `cargo run --release -p coplan-world --example place_search`

use coplan_world::{CellSearchPath, TwoArmScene, pose_from_language as p};

/// Half the distance between the bases, their y and the pedestal height (mm).
#[derive(Debug, Clone, Copy)]
struct Placement {
    half_x: f64,
    y: f64,
    h: f64,
}

fn cell(pl: Placement) -> String {
    let Placement { half_x, y, h } = pl;
    let robot = |name: &str, x: f64, yaw: f64| {
        format!(
            "[[robot]]\nname = \"{name}\"\nurdf = \"puma560\"\nbase = [{x}, {y}, {h}, 0, 0, {yaw}]\n\
             tool = [0, 0, 140, 0, 0, 0]\n\
             tool_shape = [{{ kind = \"box\", size_mm = [70, 70, 100], pose = [0, 0, 50, 0, 0, 0] }}]\n"
        )
    };
    format!(
        "{}{}{}",
        robot("Puma_1", half_x, 180.0),
        robot("Puma_2", -half_x, 0.0),
        r#"
[[object]]
name = "Stange"
shape = [{ kind = "cylinder", radius_mm = 26, length_mm = 2000 }]
[[object]]
name = "Platte"
shape = [{ kind = "box", size_mm = [800, 800, 20], pose = [0, 0, 10, 0, 0, 0] }]
[[object]]
name = "Block"
shape = [{ kind = "box", size_mm = [700, 150, 120] }]
"#
    )
}

/// (case, object, object_from_tcp of Puma_1 and Puma_2, world_from_object), seed 6.8.
type Case = (&'static str, &'static str, [[f64; 6]; 2], [f64; 6]);

const CASES: [Case; 6] = [
    (
        "STANGE start",
        "Stange",
        [
            [-26.0, 0.0, 0.0, 90.0, 0.0, 90.0],
            [26.0, 0.0, -1000.0, -90.0, 0.0, 90.0],
        ],
        [67.0, -356.0, 1062.0, 86.0, -157.0, 1.0],
    ),
    (
        "PLATTE start",
        "Platte",
        [[0.0; 6], [400.0, 400.0, 10.0, -90.0, 0.0, 90.0]],
        [-98.0, -103.0, 1115.0, -4.0, -179.0, -52.0],
    ),
    (
        "TRANSPORT start",
        "Block",
        [
            [320.0, -5.0, 58.0, 174.0, 1.0, 22.0],
            [-255.0, 35.0, 60.0, 174.0, 1.0, 22.0],
        ],
        [94.0, -112.0, 1027.0, 0.0, 0.0, 0.0],
    ),
    (
        "TRANSPORT goal",
        "Block",
        [
            [320.0, -5.0, 58.0, 174.0, 1.0, 22.0],
            [-255.0, 35.0, 60.0, 174.0, 1.0, 22.0],
        ],
        [94.0, 900.0, 1027.0, 0.0, 0.0, 0.0],
    ),
    (
        "KISTE start",
        "Block",
        [
            [320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
            [-320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
        ],
        [0.0, 880.0, 900.0, 0.0, 0.0, 0.0],
    ),
    (
        "KISTE goal",
        "Block",
        [
            [320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
            [-320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
        ],
        [94.0, -230.0, 995.0, 0.0, 0.0, 0.0],
    ),
];

/// Number of valid composite states per case.
fn valid_counts(pl: Placement) -> Vec<usize> {
    let Ok(c) = CellSearchPath::new().load_str("Probe", "probe.toml", &cell(pl)) else {
        return vec![0; CASES.len()];
    };
    CASES
        .iter()
        .map(|(_, object, grasps, pose)| {
            let g = [p(&grasps[0]), p(&grasps[1])];
            let Ok(s) = TwoArmScene::new(&c, object, ["Puma_1", "Puma_2"], g, 0.01) else {
                return 0;
            };
            let mut scratch = s.scratch();
            s.composite_states()
                .iter()
                .filter(|k| s.check(&mut scratch, **k, &p(pose)).is_valid())
                .count()
        })
        .collect()
}

fn main() {
    let mut found = Vec::new();
    for h in [400.0, 500.0, 600.0, 700.0, 800.0, 900.0] {
        for half_x in [300.0, 400.0, 500.0, 600.0, 700.0] {
            for y in [100.0, 200.0, 300.0, 400.0, 500.0] {
                let pl = Placement { half_x, y, h };
                let counts = valid_counts(pl);
                let feasible = counts.iter().filter(|n| **n > 0).count();
                found.push((feasible, counts.iter().sum::<usize>(), pl, counts));
            }
        }
    }
    found.sort_by_key(|(f, total, _, _)| std::cmp::Reverse((*f, *total)));
    println!("cases: {:?}", CASES.iter().map(|c| c.0).collect::<Vec<_>>());
    for (f, total, pl, counts) in found.iter().take(12) {
        println!(
            "{f}/{} feasible, {total} valid states {counts:?}: {pl:?}",
            CASES.len()
        );
    }
}
