//! Loading what a program is checked against: the cell on the search path
//! whose robots, obstacles and object are the program's.

use coplan_codegen as cg;
use coplan_world::{Cell, CellSearchPath, Pose, PoseError};

use super::VerifyError;

/// A pose of the program as an isometry (the program's Paul RPY in SI).
pub fn iso(p: &cg::Pose) -> Pose {
    coplan_values::pose::pose_from_dofs(&p.to_array())
}

/// True when the program's pose `a` is the cell's `b` (to 1 µm and 1 µrad).
fn close(a: &cg::Pose, b: &Pose) -> bool {
    PoseError::between(&iso(a), b).within(1e-6, 1e-6)
}

/// The first cell of the search path whose robots (names, bases, tools,
/// joint counts), object and obstacles (names, poses) are the program's.
pub fn find_cell(
    program: &cg::ControllerProgram,
    search: &CellSearchPath,
) -> Result<Cell, VerifyError> {
    search
        .find_cell(|cell| is_the_programs_cell(program, cell))
        .ok_or_else(|| VerifyError::NoCell {
            robots: program
                .robots
                .iter()
                .map(|r| format!("`{}`", r.name))
                .collect::<Vec<_>>()
                .join(", "),
        })
}

fn is_the_programs_cell(program: &cg::ControllerProgram, cell: &Cell) -> bool {
    let robots_match = program.robots.iter().all(|r| {
        cell.robot(&r.name).is_some_and(|c| {
            close(&r.world_from_base, &c.world_from_base)
                && close(&r.flange_from_tool, &c.flange_from_tcp)
                && c.robot.dof() == r.joints.len()
        })
    });
    let obstacles_match = cell.obstacles.len() == program.obstacles.len()
        && program.obstacles.iter().all(|o| {
            cell.obstacle(&o.name)
                .is_some_and(|c| close(&o.world_from_obstacle, &c.world_from_obstacle))
        });
    let objects_match = program
        .objects
        .iter()
        .all(|o| cell.object(&o.name).is_some());
    robots_match && obstacles_match && objects_match
}
