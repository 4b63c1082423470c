//! Prints forward kinematics of a URDF at a few joint vectors, one line per
//! (configuration, link): `q1..q6 link x y z qx qy qz qw`, for comparison
//! with other URDF tools (`robots/puma560/check_pybullet.py`).
//!
//! `cargo run -p coplan-robot --example fk_table [URDF]`

use std::f64::consts::FRAC_PI_2;
use std::path::PathBuf;

use coplan_robot::Robot;

/// Joint vectors compared (rad), inside the PUMA 560's limits.
const CONFIGURATIONS: [[f64; 6]; 5] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.0, FRAC_PI_2, -FRAC_PI_2, 0.0, 0.0, 0.0],
    [0.3, 0.7, -2.1, 0.4, 0.9, -0.5],
    [-1.2, 2.5, -0.4, 2.0, -1.1, 3.0],
    [2.0, -0.5, -3.5, -1.5, 1.6, -4.0],
];

fn main() {
    let path = std::env::args().nth(1).map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots/puma560/puma560.urdf"),
        PathBuf::from,
    );
    let robot = match Robot::from_urdf_file(&path) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    let mut poses = Vec::new();
    for q in &CONFIGURATIONS {
        robot.link_poses(q, &mut poses);
        for (link, pose) in robot.links().iter().zip(&poses) {
            let t = pose.translation.vector;
            let r = pose.rotation.coords; // x, y, z, w
            println!(
                "{} {} {:.15} {:.15} {:.15} {:.15} {:.15} {:.15} {:.15}",
                q.map(|v| format!("{v:.16}")).join(" "),
                link.name,
                t.x,
                t.y,
                t.z,
                r.x,
                r.y,
                r.z,
                r.w
            );
        }
    }
}
