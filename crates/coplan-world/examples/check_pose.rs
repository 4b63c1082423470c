//! The crate in one screen: load a shipped cell, build the two-arm scene of
//! TRANSPORT (thesis 6.8.4: both PUMAs hold the block) and check object poses
//! in every composite kinematic state.
//!
//! `cargo run -p coplan-world --example check_pose`

use coplan_world::{CellSearchPath, TwoArmScene, Validity, pose_from_language};

fn main() {
    let cell = CellSearchPath::new()
        .load("Zwei_Pumas_mit_Tisch")
        .expect("a shipped cell");
    // The grasps of tasks/transport.coplan: each arm's TCP in block
    // coordinates (mm and degrees, Paul RPY, as in the task language).
    let grasps = [
        pose_from_language(&[320.0, -5.0, 58.0, 174.0, 1.0, 22.0]),
        pose_from_language(&[-255.0, 35.0, 60.0, 174.0, 1.0, 22.0]),
    ];
    let scene = TwoArmScene::new(
        &cell,
        "Block",
        ["Puma_1", "Puma_2"],
        grasps,
        cell.guard_layer_m,
    )
    .expect("the block and both robots are in the cell");
    let mut scratch = scene.scratch();
    for (name, pose) in [
        ("START", [94.0, -112.0, 1027.0, 0.0, 0.0, 0.0]),
        ("inside the cube", [94.0, 150.0, 1000.0, 0.0, 0.0, 0.0]),
    ] {
        let world_from_object = pose_from_language(&pose);
        let mut valid = Vec::new();
        let mut first_reason = None;
        for &states in scene.composite_states() {
            match scene.check(&mut scratch, states, &world_from_object) {
                Validity::Valid { .. } => valid.push(format!("{} × {}", states[0], states[1])),
                Validity::Invalid(reason) => {
                    first_reason.get_or_insert(reason);
                }
            }
        }
        println!(
            "{name}: valid in {} of {} composite states",
            valid.len(),
            scene.composite_states().len()
        );
        if let Some(states) = valid.first() {
            println!("  e.g. {states}");
        } else if let Some(reason) = first_reason {
            println!("  e.g. {reason:?}");
        }
    }
}
