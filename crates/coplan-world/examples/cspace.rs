//! The seed's free-space measurement (6.8) for the five planning tasks on the
//! shipped cells: random object poses in the cell's workspace cube (uniform
//! orientations; TRANSPORT with its value constraints TZ = 1027, RX = RY = 0),
//! random formal time for the interpolated tool of STANGE and PLATTE, every
//! composite kinematic state.
//!
//! `cargo run --release -p coplan-world --example cspace [SETS SAMPLES]`

use coplan_world::{
    CellSearchPath, FreeSpaceParams, OrientationSampling, Pose, TwoArmScene, free_space_fraction,
    pose_from_language as p,
};

struct Task {
    name: &'static str,
    cell: &'static str,
    object: &'static str,
    /// Grasp waypoints (Puma_1, Puma_2) over formal time; one entry = constant.
    grasps: Vec<[[f64; 6]; 2]>,
    transport_constraints: bool,
    seed_percent: (f64, f64),
}

fn tasks() -> Vec<Task> {
    let stange = vec![
        [
            [-26.0, 0.0, 0.0, 90.0, 0.0, 90.0],
            [26.0, 0.0, -1000.0, -90.0, 0.0, 90.0],
        ],
        [
            [-26.0, 0.0, 0.0, 90.0, 0.0, 90.0],
            [26.0, 0.0, 1000.0, -90.0, 0.0, 90.0],
        ],
    ];
    let platte: Vec<[[f64; 6]; 2]> = [
        [400.0, 400.0, 10.0, -90.0, 0.0, 90.0],
        [400.0, -400.0, 10.0, -90.0, 0.0, 90.0],
        [400.0, -400.0, 10.0, -90.0, 0.0, 0.0],
        [-400.0, -400.0, 10.0, -90.0, 0.0, 0.0],
        [-400.0, -400.0, 10.0, -90.0, 0.0, -90.0],
        [-400.0, 400.0, 10.0, -90.0, 0.0, -90.0],
        [-400.0, 400.0, 10.0, -90.0, 0.0, -180.0],
        [400.0, 400.0, 10.0, -90.0, 0.0, -180.0],
    ]
    .iter()
    .map(|tool| [[0.0; 6], *tool])
    .collect();
    vec![
        Task {
            name: "TRANSPORT",
            cell: "Zwei_Pumas_mit_Tisch",
            object: "Block",
            grasps: vec![[
                [320.0, -5.0, 58.0, 174.0, 1.0, 22.0],
                [-255.0, 35.0, 60.0, 174.0, 1.0, 22.0],
            ]],
            transport_constraints: true,
            seed_percent: (0.14, 0.016),
        },
        Task {
            name: "KISTE",
            cell: "Zwei_Pumas_mit_Tisch_und_Kiste",
            object: "Block",
            grasps: vec![[
                [320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
                [-320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
            ]],
            transport_constraints: false,
            seed_percent: (0.07, 0.007),
        },
        Task {
            name: "STANGE",
            cell: "Zwei_Pumas",
            object: "Stange",
            grasps: stange.clone(),
            transport_constraints: false,
            seed_percent: (0.17, 0.03),
        },
        Task {
            name: "STANGE_TISCH",
            cell: "Zwei_Pumas_mit_Tisch",
            object: "Stange",
            grasps: stange,
            transport_constraints: false,
            seed_percent: (0.1, 0.016),
        },
        Task {
            name: "PLATTE",
            cell: "Zwei_Pumas",
            object: "Platte",
            grasps: platte,
            transport_constraints: false,
            seed_percent: (0.18, 0.013),
        },
    ]
}

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let (sets, samples) = match args.as_slice() {
        [s, n, ..] => (*s, *n),
        _ => (10, 50_000),
    };
    println!(
        "| task | cell | free poses (≥ 1 state) mean % (var) | free configurations mean % (var) | seed % (var) |"
    );
    println!("|---|---|---|---|---|");
    for t in tasks() {
        let cell = CellSearchPath::new().load(t.cell).expect("shipped cell");
        let waypoints: Vec<[Pose; 2]> = t.grasps.iter().map(|g| [p(&g[0]), p(&g[1])]).collect();
        let scene = TwoArmScene::new(
            &cell,
            t.object,
            ["Puma_1", "Puma_2"],
            waypoints[0],
            cell.guard_layer_m,
        )
        .expect("scene");
        let mut params = FreeSpaceParams::seed_protocol(cell.workspace.expect("workspace"));
        params.sets = sets;
        params.samples_per_set = samples;
        if t.transport_constraints {
            params.fixed_z_m = Some(1.027);
            params.orientation = OrientationSampling::YawOnly;
        }
        if waypoints.len() > 1 {
            params.grasp_waypoints = Some(waypoints);
        }
        let f = free_space_fraction(&scene, &params);
        println!(
            "| {} | {} | {:.3} ({:.4}) | {:.4} ({:.5}) | {} ({}) |",
            t.name,
            t.cell,
            100.0 * f.mean,
            100.0 * 100.0 * f.variance,
            100.0 * f.mean_configurations,
            100.0 * 100.0 * f.variance_configurations,
            t.seed_percent.0,
            t.seed_percent.1
        );
    }
}
