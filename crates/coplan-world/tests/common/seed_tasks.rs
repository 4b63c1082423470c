//! The five planning tasks of thesis 6.8 (= tasks/stange, stange_tisch,
//! platte, transport, transport_aus_kiste) as two-arm scenes with their grasp
//! curves, and random configurations of them: object poses around START,
//! GOAL and in the cell's sampling box, a formal time, a composite state.
//! Shared by the broad-phase tests and the validity benchmark.

#![allow(dead_code)]

use coplan_world::{
    CellSearchPath, KinematicState, Pose, TwoArmScene, interpolate_grasps, pose_from_language as p,
    random_rotation,
};
use nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;

/// One task: its cell, object, grasp waypoints (mm, deg) and START / GOAL.
pub struct SeedTask {
    pub name: &'static str,
    pub cell: &'static str,
    pub object: &'static str,
    /// Per formal-time waypoint, `object_from_tcp` of Puma_1 and Puma_2.
    pub grasps: &'static [[[f64; 6]; 2]],
    pub start: [f64; 6],
    pub goal: Option<[f64; 6]>,
}

const STANGE_GRASPS: &[[[f64; 6]; 2]] = &[
    [
        [-26.0, 0.0, 0.0, 90.0, 0.0, 90.0],
        [26.0, 0.0, -1000.0, -90.0, 0.0, 90.0],
    ],
    [
        [-26.0, 0.0, 0.0, 90.0, 0.0, 90.0],
        [26.0, 0.0, 1000.0, -90.0, 0.0, 90.0],
    ],
];
const STANGE_START: [f64; 6] = [67.0, -356.0, 1062.0, 86.0, -157.0, 1.0];
const PLATTE_RIM: [[f64; 6]; 8] = [
    [400.0, 400.0, 10.0, -90.0, 0.0, 90.0],
    [400.0, -400.0, 10.0, -90.0, 0.0, 90.0],
    [400.0, -400.0, 10.0, -90.0, 0.0, 0.0],
    [-400.0, -400.0, 10.0, -90.0, 0.0, 0.0],
    [-400.0, -400.0, 10.0, -90.0, 0.0, -90.0],
    [-400.0, 400.0, 10.0, -90.0, 0.0, -90.0],
    [-400.0, 400.0, 10.0, -90.0, 0.0, -180.0],
    [400.0, 400.0, 10.0, -90.0, 0.0, -180.0],
];
const PLATTE_GRASPS: &[[[f64; 6]; 2]] = &[
    [[0.0; 6], PLATTE_RIM[0]],
    [[0.0; 6], PLATTE_RIM[1]],
    [[0.0; 6], PLATTE_RIM[2]],
    [[0.0; 6], PLATTE_RIM[3]],
    [[0.0; 6], PLATTE_RIM[4]],
    [[0.0; 6], PLATTE_RIM[5]],
    [[0.0; 6], PLATTE_RIM[6]],
    [[0.0; 6], PLATTE_RIM[7]],
];

pub const SEED_TASKS: [SeedTask; 5] = [
    SeedTask {
        name: "stange",
        cell: "Zwei_Pumas",
        object: "Stange",
        grasps: STANGE_GRASPS,
        start: STANGE_START,
        goal: None,
    },
    SeedTask {
        name: "stange_tisch",
        cell: "Zwei_Pumas_mit_Tisch",
        object: "Stange",
        grasps: STANGE_GRASPS,
        start: STANGE_START,
        goal: None,
    },
    SeedTask {
        name: "platte",
        cell: "Zwei_Pumas",
        object: "Platte",
        grasps: PLATTE_GRASPS,
        start: [-98.0, -103.0, 1115.0, -4.0, -179.0, -52.0],
        goal: None,
    },
    SeedTask {
        name: "transport",
        cell: "Zwei_Pumas_mit_Tisch",
        object: "Block",
        grasps: &[[
            [320.0, -5.0, 58.0, 174.0, 1.0, 22.0],
            [-255.0, 35.0, 60.0, 174.0, 1.0, 22.0],
        ]],
        start: [94.0, -112.0, 1027.0, 0.0, 0.0, 0.0],
        goal: Some([94.0, 900.0, 1027.0, 0.0, 0.0, 0.0]),
    },
    SeedTask {
        name: "transport_aus_kiste",
        cell: "Zwei_Pumas_mit_Tisch_und_Kiste",
        object: "Block",
        grasps: &[[
            [320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
            [-320.0, -5.0, 65.0, 174.0, 1.0, 22.0],
        ]],
        start: [0.0, 880.0, 900.0, 0.0, 0.0, 0.0],
        goal: Some([94.0, -230.0, 995.0, 0.0, 0.0, 0.0]),
    },
];

/// A task's scene, its grasp waypoints and its sampling box.
pub struct TaskWorld {
    pub task: &'static SeedTask,
    pub scene: TwoArmScene,
    pub waypoints: Vec<[Pose; 2]>,
    pub box_min_m: Point3<f64>,
    pub box_max_m: Point3<f64>,
}

/// One configuration of a task: object pose, grasps at its formal time, composite state.
#[derive(Debug, Clone, Copy)]
pub struct Configuration {
    pub world_from_object: Pose,
    pub grasps: [Pose; 2],
    pub states: [KinematicState; 2],
}

impl TaskWorld {
    pub fn load(task: &'static SeedTask) -> Self {
        let cell = CellSearchPath::new().load(task.cell).expect("shipped cell");
        let waypoints: Vec<[Pose; 2]> = task.grasps.iter().map(|g| [p(&g[0]), p(&g[1])]).collect();
        let scene = TwoArmScene::new(
            &cell,
            task.object,
            ["Puma_1", "Puma_2"],
            waypoints[0],
            cell.guard_layer_m,
        )
        .expect("scene");
        // The cell's workspace where it has one, else a box around the tasks' poses.
        let (box_min_m, box_max_m) = match &cell.workspace {
            Some(w) => (w.min_m, w.max_m),
            None => (Point3::new(-0.5, -0.6, 0.8), Point3::new(0.5, 1.0, 1.5)),
        };
        TaskWorld {
            task,
            scene,
            waypoints,
            box_min_m,
            box_max_m,
        }
    }

    /// START and (where given) GOAL.
    pub fn anchors(&self) -> Vec<Pose> {
        std::iter::once(self.task.start)
            .chain(self.task.goal)
            .map(|a| p(&a))
            .collect()
    }

    /// A random configuration: in a third of the draws near START or GOAL
    /// (within 150 mm and 30°), in a third turned freely there, else
    /// anywhere in the sampling box with a random orientation.
    pub fn random_configuration<R: Rng + ?Sized>(&self, rng: &mut R) -> Configuration {
        let anchors = self.anchors();
        let anchor = anchors[rng.random_range(0..anchors.len())];
        let world_from_object = match rng.random_range(0..3) {
            0 => {
                let offset = Vector3::new(
                    rng.random_range(-0.15..0.15),
                    rng.random_range(-0.15..0.15),
                    rng.random_range(-0.15..0.15),
                );
                let axis = Vector3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                );
                let turn = UnitQuaternion::new(axis.normalize() * rng.random_range(0.0..0.5));
                Pose::from_parts(
                    Translation3::from(anchor.translation.vector + offset),
                    turn * anchor.rotation,
                )
            }
            1 => Pose::from_parts(anchor.translation, random_rotation(rng)),
            _ => {
                let lerp = |lo: f64, hi: f64, u: f64| lo + (hi - lo) * u;
                let (lo, hi) = (self.box_min_m, self.box_max_m);
                let position = Vector3::new(
                    lerp(lo.x, hi.x, rng.random()),
                    lerp(lo.y, hi.y, rng.random()),
                    lerp(lo.z, hi.z, rng.random()),
                );
                Pose::from_parts(Translation3::from(position), random_rotation(rng))
            }
        };
        let states = self.scene.composite_states();
        Configuration {
            world_from_object,
            grasps: interpolate_grasps(&self.waypoints, rng.random()),
            states: states[rng.random_range(0..states.len())],
        }
    }

    /// A configuration between `a` and `b` (same states and grasps as `a`).
    pub fn between(a: &Configuration, b: &Configuration, u: f64) -> Configuration {
        Configuration {
            world_from_object: a.world_from_object.lerp_slerp(&b.world_from_object, u),
            ..*a
        }
    }
}

/// Every seed task loaded.
pub fn all_tasks() -> Vec<TaskWorld> {
    SEED_TASKS.iter().map(TaskWorld::load).collect()
}
