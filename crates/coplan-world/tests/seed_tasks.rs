//! For each planning task of thesis 6.8, START (and GOAL where given) is valid
//! in at least one composite kinematic state of the shipped cells; the test
//! lists which. Numbers: thesis 6.8.1-6.8.5 (= tasks/*.coplan).
//!
//! Robot roles: Puma_1 is the +x robot (it holds Greifpunkt_1 at x = +320 in
//! TRANSPORT/KISTE); in STANGE and PLATTE the holding grip (Greifpunkt) is
//! reached only from the +x side, so Puma_1 holds and Puma_2 carries the
//! machining tool (Bearbeitung) — see robots/cells/Zwei_Pumas.toml, decision 6.

use std::collections::BTreeMap;

use coplan_world::{CellSearchPath, Pose, TwoArmScene, Validity, pose_from_language as p};

struct Fixture {
    task: &'static str,
    cell: &'static str,
    object: &'static str,
    /// object_from_tcp of Puma_1 and Puma_2 at t = 0
    grasps: [[f64; 6]; 2],
    start: [f64; 6],
    goal: Option<[f64; 6]>,
}

// thesis 6.8.1 / 6.8.2: Greifpunkt (-26, 0, 0, 90, 0, 90); Bearbeitung at t = 0 (26, 0, -1000, -90, 0, 90)
const STANGE_GRASPS: [[f64; 6]; 2] = [
    [-26.0, 0.0, 0.0, 90.0, 0.0, 90.0],
    [26.0, 0.0, -1000.0, -90.0, 0.0, 90.0],
];
const STANGE_START: [f64; 6] = [67.0, -356.0, 1062.0, 86.0, -157.0, 1.0];

const FIXTURES: [Fixture; 5] = [
    Fixture {
        task: "STANGE (6.8.1)",
        cell: "Zwei_Pumas",
        object: "Stange",
        grasps: STANGE_GRASPS,
        start: STANGE_START,
        goal: None,
    },
    Fixture {
        task: "STANGE_TISCH (6.8.2)",
        cell: "Zwei_Pumas_mit_Tisch",
        object: "Stange",
        grasps: STANGE_GRASPS,
        start: STANGE_START,
        goal: None,
    },
    // 6.8.3: Greifpunkt (0, 0, 0, 0, 0, 0); Bearbeitung starts at (400, 400, 10, -90, 0, 90)
    Fixture {
        task: "PLATTE (6.8.3)",
        cell: "Zwei_Pumas",
        object: "Platte",
        grasps: [[0.0; 6], [400.0, 400.0, 10.0, -90.0, 0.0, 90.0]],
        start: [-98.0, -103.0, 1115.0, -4.0, -179.0, -52.0],
        goal: None,
    },
    // 6.8.4
    Fixture {
        task: "TRANSPORT (6.8.4)",
        cell: "Zwei_Pumas_mit_Tisch",
        object: "Block",
        grasps: [
            [320.0, -5.0, 58.0, 174.0, 1.0, 22.0],
            [-255.0, 35.0, 60.0, 174.0, 1.0, 22.0],
        ],
        start: [94.0, -112.0, 1027.0, 0.0, 0.0, 0.0],
        goal: Some([94.0, 900.0, 1027.0, 0.0, 0.0, 0.0]),
    },
    // 6.8.5
    Fixture {
        task: "KISTE (6.8.5)",
        cell: "Zwei_Pumas_mit_Tisch_und_Kiste",
        object: "Block",
        grasps: [
            [320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
            [-320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
        ],
        start: [0.0, 880.0, 900.0, 0.0, 0.0, 0.0],
        goal: Some([94.0, -230.0, 995.0, 0.0, 0.0, 0.0]),
    },
];

fn scene(f: &Fixture) -> TwoArmScene {
    let cell = CellSearchPath::new().load(f.cell).unwrap();
    let grasps = [p(&f.grasps[0]), p(&f.grasps[1])];
    TwoArmScene::new(
        &cell,
        f.object,
        ["Puma_1", "Puma_2"],
        grasps,
        cell.guard_layer_m,
    )
    .unwrap()
}

/// The valid composite states, and a histogram of the reasons of the others.
fn valid_states(s: &TwoArmScene, pose: &Pose) -> (Vec<String>, BTreeMap<String, usize>) {
    let mut scratch = s.scratch();
    let mut out = Vec::new();
    s.check_all_states(&mut scratch, pose, &mut out);
    let mut valid = Vec::new();
    let mut why = BTreeMap::new();
    for (k, v) in out {
        match v {
            Validity::Valid { .. } => valid.push(format!("{} × {}", k[0], k[1])),
            Validity::Invalid(r) => *why.entry(r.to_string()).or_insert(0) += 1,
        }
    }
    (valid, why)
}

#[test]
fn start_and_goal_of_every_seed_task_are_valid_somewhere() {
    let mut failures = Vec::new();
    for f in &FIXTURES {
        let s = scene(f);
        for (what, pose) in [("START", Some(f.start)), ("GOAL", f.goal)] {
            let Some(pose) = pose else { continue };
            let (valid, why) = valid_states(&s, &p(&pose));
            println!(
                "{} {what}: {} valid composite states: {}",
                f.task,
                valid.len(),
                valid.join(", ")
            );
            if valid.is_empty() {
                failures.push(format!("{} {what}: {why:#?}", f.task));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn transport_direct_path_is_blocked_by_the_cube() {
    // 6.8.4: "Auf dem direkten Weg befindet sich ... ein würfelförmiges Hindernis"
    let f = &FIXTURES[3];
    let s = scene(f);
    let mut scratch = s.scratch();
    let mut hit_cube = false;
    for y in (-112..=900).step_by(20) {
        let pose = p(&[94.0, f64::from(y), 1027.0, 0.0, 0.0, 0.0]);
        for k in s.composite_states() {
            if let Validity::Invalid(coplan_world::Reason::Collision { a, b }) =
                s.check(&mut scratch, *k, &pose)
            {
                hit_cube |= &*a == "Würfel" || &*b == "Würfel";
            }
        }
    }
    assert!(hit_cube);
}
