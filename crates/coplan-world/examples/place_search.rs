//! Searches robot base placements under which the START/GOAL poses of the
//! seed's five planning tasks (6.8) are valid (robots and objects only, no
//! obstacles). Used to reconstruct the cells; see `robots/cells/*.toml`.
//!
//! `cargo run --release -p coplan-world --example place_search`

use coplan_world::{CellSearchPath, Pose, TwoArmScene, pose_from_language as p};

fn cell(x1: f64, y1: f64, x2: f64, y2: f64, h: f64, yaw1: f64, yaw2: f64, tool: f64) -> String {
    format!(
        r#"
[[robot]]
name = "Puma_1"
urdf = "puma560"
base = [{x1}, {y1}, {h}, 0, 0, {yaw1}]
tool = [0, 0, {tool}, 0, 0, 0]
tool_shape = [{{ kind = "box", size_mm = [70, 70, {b}], pose = [0, 0, {bz}, 0, 0, 0] }}]
[[robot]]
name = "Puma_2"
urdf = "puma560"
base = [{x2}, {y2}, {h}, 0, 0, {yaw2}]
tool = [0, 0, {tool}, 0, 0, 0]
tool_shape = [{{ kind = "box", size_mm = [70, 70, {b}], pose = [0, 0, {bz}, 0, 0, 0] }}]
[[object]]
name = "Stange"
shape = [{{ kind = "cylinder", radius_mm = 26, length_mm = 2000 }}]
[[object]]
name = "Platte"
shape = [{{ kind = "box", size_mm = [800, 800, 20], pose = [0, 0, 10, 0, 0, 0] }}]
[[object]]
name = "Block"
shape = [{{ kind = "box", size_mm = [700, 150, 120] }}]
"#,
        b = tool - 40.0,
        bz = (tool - 40.0) / 2.0
    )
}

#[derive(Debug)]
pub struct Case {
    pub name: &'static str,
    pub object: &'static str,
    pub grasps: [[f64; 6]; 2],
    pub pose: [f64; 6],
}

pub const CASES: [Case; 8] = [
    Case {
        name: "STANGE start",
        object: "Stange",
        grasps: [
            [26.0, 0.0, -1000.0, -90.0, 0.0, 90.0],
            [-26.0, 0.0, 0.0, 90.0, 0.0, 90.0],
        ],
        pose: [67.0, -356.0, 1062.0, 86.0, -157.0, 1.0],
    },
    Case {
        name: "STANGE t=1",
        object: "Stange",
        grasps: [
            [26.0, 0.0, 1000.0, -90.0, 0.0, 90.0],
            [-26.0, 0.0, 0.0, 90.0, 0.0, 90.0],
        ],
        pose: [67.0, -356.0, 1062.0, 86.0, -157.0, 1.0],
    },
    Case {
        name: "PLATTE start",
        object: "Platte",
        grasps: [[400.0, 400.0, 10.0, -90.0, 0.0, 90.0], [0.0; 6]],
        pose: [-98.0, -103.0, 1115.0, -4.0, -179.0, -52.0],
    },
    Case {
        name: "TRANSPORT start",
        object: "Block",
        grasps: [
            [320.0, -5.0, 58.0, 174.0, 1.0, 22.0],
            [-255.0, 35.0, 60.0, 174.0, 1.0, 22.0],
        ],
        pose: [94.0, -112.0, 1027.0, 0.0, 0.0, 0.0],
    },
    Case {
        name: "TRANSPORT goal",
        object: "Block",
        grasps: [
            [320.0, -5.0, 58.0, 174.0, 1.0, 22.0],
            [-255.0, 35.0, 60.0, 174.0, 1.0, 22.0],
        ],
        pose: [94.0, 900.0, 1027.0, 0.0, 0.0, 0.0],
    },
    Case {
        name: "KISTE start",
        object: "Block",
        grasps: [
            [320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
            [-320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
        ],
        pose: [0.0, 880.0, 900.0, 0.0, 0.0, 0.0],
    },
    Case {
        name: "KISTE goal",
        object: "Block",
        grasps: [
            [320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
            [-320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
        ],
        pose: [94.0, -230.0, 995.0, 0.0, 0.0, 0.0],
    },
    Case {
        name: "KISTE goal",
        object: "Block",
        grasps: [
            [320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
            [-320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
        ],
        pose: [94.0, -230.0, 995.0, 0.0, 0.0, 0.0],
    },
];

fn count(text: &str) -> Option<(usize, Vec<usize>)> {
    let c = CellSearchPath::new()
        .load_str("Probe", "probe.toml", text)
        .ok()?;
    let mut ok = 0;
    let mut per = Vec::new();
    for case in &CASES[..7] {
        let mut g = [p(&case.grasps[0]), p(&case.grasps[1])];
        if std::env::var("SWAP").is_ok() && case.object != "Block" {
            g.swap(0, 1);
        }
        let s = TwoArmScene::new(&c, case.object, ["Puma_1", "Puma_2"], g, 0.01).ok()?;
        let mut scratch = s.scratch();
        let pose: Pose = p(&case.pose);
        let n = s
            .composite_states()
            .iter()
            .filter(|k| s.check(&mut scratch, **k, &pose).is_valid())
            .count();
        per.push(n);
        if n > 0 {
            ok += 1;
        }
    }
    Some((ok, per))
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some("reach") {
        reach();
        return;
    }
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    if args.len() == 8 {
        let t = cell(
            args[0], args[1], args[2], args[3], args[4], args[5], args[6], args[7],
        );
        println!("{:?}", count(&t));
        let c = CellSearchPath::new()
            .load_str("Probe", "probe.toml", &t)
            .unwrap();
        for case in &CASES[..7] {
            let g = [p(&case.grasps[0]), p(&case.grasps[1])];
            let s = TwoArmScene::new(&c, case.object, ["Puma_1", "Puma_2"], g, 0.01).unwrap();
            let mut scratch = s.scratch();
            let mut hist = std::collections::BTreeMap::new();
            for k in s.composite_states() {
                let v = s.check(&mut scratch, *k, &p(&case.pose));
                let key = match v {
                    coplan_world::Validity::Valid { .. } => "valid".to_owned(),
                    coplan_world::Validity::Invalid(r) => match r {
                        coplan_world::Reason::JointLimit {
                            robot, joint_name, ..
                        } => format!("limit {robot} {joint_name}"),
                        coplan_world::Reason::NoIk { robot, .. } => format!("noik {robot}"),
                        other => other.to_string(),
                    },
                };
                *hist.entry(key).or_insert(0) += 1;
            }
            println!("{}: {:?}", case.name, hist);
        }
        return;
    }
    let mut best = Vec::new();
    for h in [500.0, 600.0, 700.0, 800.0] {
        for tool in [140.0] {
            for x1 in [500.0, 700.0, 900.0] {
                for x2 in [-100.0, 100.0, 300.0] {
                    for y1 in [200.0, 300.0, 400.0, 500.0, 600.0] {
                        for y2 in [200.0, 300.0, 400.0, 500.0] {
                            for (yaw1, yaw2) in
                                [(0.0, 180.0), (90.0, 90.0), (-90.0, -90.0), (180.0, 0.0)]
                            {
                                let t = cell(x1, y1, x2, y2, h, yaw1, yaw2, tool);
                                if let Some((ok, per)) = count(&t) {
                                    if ok >= 6 {
                                        println!(
                                            "{ok} {per:?} x1={x1} y1={y1} x2={x2} y2={y2} h={h} yaw=({yaw1},{yaw2}) tool={tool}"
                                        );
                                    }
                                    best.push((ok, per.iter().sum::<usize>(), format!("{per:?} x1={x1} y1={y1} x2={x2} y2={y2} h={h} yaw=({yaw1},{yaw2}) tool={tool}")));
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    best.sort_by(|a, b| (b.0, b.1).cmp(&(a.0, a.1)));
    for b in best.iter().take(15) {
        println!("best {} {} {}", b.0, b.1, b.2);
    }
}

/// Per robot: base placements from which the arm reaches its tool pose of every case within limits.
fn reach() {
    let urdf = CellSearchPath::builtin_urdf("puma560").unwrap();
    let robot = coplan_robot::Robot::from_urdf_str(urdf).unwrap();
    for tool in [100.0, 140.0, 180.0] {
        let flange_from_tcp = p(&[0.0, 0.0, tool, 0.0, 0.0, 0.0]);
        for arm in 0..2 {
            let mut best: Vec<(usize, String)> = Vec::new();
            for h in [200.0, 300.0, 400.0, 500.0, 600.0] {
                for yaw in [0.0, 90.0, 180.0, 270.0] {
                    for xi in -12..=12 {
                        if std::env::var("SIDES").is_ok()
                            && ((arm == 0 && xi < 5) || (arm == 1 && xi > -4))
                        {
                            continue;
                        }
                        for yi in -8..=14 {
                            let (x, y) = (xi as f64 * 100.0, yi as f64 * 100.0);
                            let world_from_base = p(&[x, y, h, 0.0, 0.0, yaw]);
                            let base_from_world = world_from_base.inverse();
                            let mut n = 0;
                            let mut states = 0;
                            for case in &CASES[..7] {
                                let world_from_tcp = p(&case.pose) * p(&case.grasps[arm]);
                                let target =
                                    base_from_world * world_from_tcp * flange_from_tcp.inverse();
                                let sols = robot.inverse(&target);
                                let k = sols.iter().filter(|s| s.2).count();
                                if k > 0 {
                                    n += 1;
                                } else if std::env::var("SIDES").is_ok()
                                    && x.abs() == 700.0
                                    && y == 400.0
                                {
                                    println!(
                                        "arm {} at {x},{y},{h},{yaw} tool {tool}: {} unreachable ({} IK solutions)",
                                        arm + 1,
                                        case.name,
                                        sols.len()
                                    );
                                }
                                states += k;
                            }
                            best.push((n * 100 + states, format!("arm {} tool {tool} n={n} states={states} x={x} y={y} h={h} yaw={yaw}", arm + 1)));
                        }
                    }
                }
            }
            if std::env::var("MAP").is_ok() {
                for b in &best {
                    if b.0 >= 600 {
                        println!("MAP {}", b.1);
                    }
                }
            }
            best.sort_by(|a, b| b.0.cmp(&a.0));
            for b in best.iter().take(6) {
                println!("{}", b.1);
            }
        }
    }
}
