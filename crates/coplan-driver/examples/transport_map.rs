//! A map of TRANSPORT's free space: for every composite kinematic state valid
//! at START, the object positions (x, y in 25 mm steps; z, RX, RY as START)
//! at which some RZ in 5° steps from −90° to 90° is valid, marked by the
//! smallest such |RZ|: `.` 0°, `a`/`A` up to 20°, `b`/`B` up to 45°, `c`/`C`
//! more (lower case positive), `#` none. Shows whether and how wide the
//! passage between the arms is.
//!
//! `cargo run --release -p coplan-driver --example transport_map -- [TASK]
//! [CELL_DIR]`
//!
//! With `COPLAN_MAP_RZ=1` in the environment it prints instead, for the first
//! state valid at START and rows y = −100…500 mm in 50 mm steps, one line per
//! x = −450…0 mm (25 mm steps) with one character per RZ from −180° to 180°
//! in 5° steps: `.` valid, `0` valid at RZ = 0, `#` not — the valid
//! rotations along the passage beside the cube.
use std::path::Path;

use coplan_driver::planner::Config;
use coplan_driver::world::Validity;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = Path::new(args.get(1).map_or("tasks/transport.coplan", |s| s.as_str()));
    let extra: Vec<std::path::PathBuf> = args.get(2).map(|s| vec![s.into()]).unwrap_or_default();
    let text = std::fs::read_to_string(path).unwrap();
    let search = coplan_driver::cell_search_path(Some(path), &extra).unwrap();
    let analysis = coplan_driver::check_source_at(&text, Some(path), &search);
    let task = coplan_driver::bridge::prepare(&analysis, Some(path), &search).unwrap();
    let mut world = task.world().unwrap();
    let start = task.problem.start;
    if std::env::var_os("COPLAN_MAP_RZ").is_some() {
        let Some(k) = world
            .state_indices()
            .into_iter()
            .find(|&k| world.check(&start, k).is_valid())
        else {
            return;
        };
        println!("state {}", task.state_name(k));
        for y in (-2i32..=10).map(|i| i * 50) {
            println!("y = {y}");
            for x in (-18i32..=0).map(|i| i * 25) {
                let line: String = (-36i32..=36)
                    .map(|i| i * 5)
                    .map(|rz| {
                        let mut q = start;
                        q.pose[0] = f64::from(x) / 1000.0;
                        q.pose[1] = f64::from(y) / 1000.0;
                        q.pose[5] = f64::from(rz).to_radians();
                        match world.check(&Config::new(q.pose, 0.0), k) {
                            Validity::Valid { .. } if rz == 0 => '0',
                            Validity::Valid { .. } => '.',
                            _ => '#',
                        }
                    })
                    .collect();
                println!("  x {x:5} {line}");
            }
        }
        return;
    }
    for k in world.state_indices() {
        if !world.check(&start, k).is_valid() {
            continue;
        }
        println!("state {}", task.state_name(k));
        let mut y = 0.95;
        while y >= -0.15 {
            let mut line = String::new();
            let mut x = -0.45;
            while x <= 0.65 {
                let mut best: Option<i32> = None;
                for rz in (-18i32..=18).map(|i| i * 5) {
                    let mut q = start;
                    q.pose[0] = x;
                    q.pose[1] = y;
                    q.pose[5] = (rz as f64).to_radians();
                    let q = Config::new(q.pose, 0.0);
                    if let Validity::Valid { .. } = world.check(&q, k) {
                        if best.is_none_or(|b| rz.abs() < b.abs()) {
                            best = Some(rz);
                        }
                    }
                }
                line.push(match best {
                    None => '#',
                    Some(0) => '.',
                    Some(r) if r.abs() <= 20 => {
                        if r > 0 {
                            'a'
                        } else {
                            'A'
                        }
                    }
                    Some(r) if r.abs() <= 45 => {
                        if r > 0 {
                            'b'
                        } else {
                            'B'
                        }
                    }
                    Some(r) => {
                        if r > 0 {
                            'c'
                        } else {
                            'C'
                        }
                    }
                });
                x += 0.025;
            }
            println!("{:5.0} {line}", y * 1000.0);
            y -= 0.025;
        }
    }
}
