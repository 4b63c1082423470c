//! The codes of the planning phase (`CP5xxx`) that the bridge reports.

use coplan_diagnostics::{Code, CodeInfo, Severity};

/// START is invalid in every composite kinematic state.
pub const START_INVALID: CodeInfo = CodeInfo {
    code: Code {
        code: "CP5002",
        name: "start-invalid",
    },
    severity: Severity::Error,
    summary: "The object's START pose is not a free configuration in any composite kinematic state of the two arms.",
    why: "The planner starts from START: in some kinematic state of each arm both inverse kinematics must exist, every joint must lie inside its limits and no two bodies may come closer than the guard layer `d_schutz`. When an arm reaches the pose in none of its kinematic states, the message names the arm and how far its wrist centre lies beyond the wrist centres it reaches (joint limits aside); otherwise the diagnostic lists, per kinematic state (`Puma_1 right/above/noflip × Puma_2 …`), why it is not free: the joint at its limit or the colliding pair. `coplanc check` reports this with the planner's own validation, as `coplanc plan` does.",
    example: "Transport : START : (94, -112, 1800, 0, 0, 0)   # out of reach of Puma_2 by 48 mm",
    fix: "Move START (or the grasps of the effector relations named in the labels) so that both arms reach it without a collision: towards the arm that is out of reach, by at least the distance the message gives.",
};

/// GOAL is invalid in every kinematic state in which START is valid.
pub const GOAL_INVALID: CodeInfo = CodeInfo {
    code: Code {
        code: "CP5003",
        name: "goal-invalid",
    },
    severity: Severity::Error,
    summary: "The object's GOAL pose is not a free configuration in any composite kinematic state in which START is free.",
    why: "A path never changes the kinematic states of the arms (thesis 6.7.3), so GOAL must be free in one of the states START is free in. When an arm reaches GOAL in none of its kinematic states, the message names the arm and the distance (as for `CP5002`); otherwise the diagnostic lists, per such state, why GOAL is not free. `coplanc check` reports this as `coplanc plan` does.",
    example: "Transport : START : (94, -112, 1027, 0, 0, 0) AND GOAL : (94, 1400, 1027, 0, 0, 0)   # out of reach of both arms",
    fix: "Move GOAL, or the grasps named in the labels; for a GOAL out of reach, towards the arm by at least the distance the message gives.",
};

/// The budget ran out before a path was found.
pub const NO_PATH: CodeInfo = CodeInfo {
    code: Code {
        code: "CP5004",
        name: "no-path-within-budget",
    },
    severity: Severity::Error,
    summary: "The planner found no path from START to the goal within its budget.",
    why: "The planner is probabilistically complete, not complete: it cannot prove that no path exists. The message says how close it came (the smallest distance to the goal space of a configuration reached from START), how many intermediate goal spaces and validity checks it spent.",
    example: "Transport : START : (94, -112, 1027, 0, 0, 0) AND GOAL : (94, 900, 1027, 0, 0, 0)   # with --budget-ms 1",
    fix: "Raise the budget (`--budget-ms`, and `--max-checks` where one was given), try another `--seed`, or relax the constraints of the object relation (value and range constraints narrow the free space).",
};

/// A constraint the planning problem cannot express.
pub const UNSUPPORTED: CodeInfo = CodeInfo {
    code: Code {
        code: "CP5005",
        name: "unsupported-for-planning",
    },
    severity: Severity::Error,
    summary: "A constraint of a plannable task cannot be turned into the planning problem.",
    why: "The bridge evaluates effector relations as functions of the formal time `t` and object-relation constraints as value and range constraints on the object pose. Expressions with real variables or other relations' DOF, range constraints on quantities other than the relation's own DOF (`DIST`, `ANGLE`), at one instant (`TZ(1)`) or with a bound that is not a constant, and value constraints on a relation written `Welt -> Obj` are outside that. The message names the DOF or the quantity; `coplanc check` builds the planning problem with the same code and reports it too.",
    example: "Bearbeitung : TX = a * t AND TY = 0 AND TZ = 0 AND RX = 0 AND RY = 0 AND RZ = 0   # `a` is a real variable",
    fix: "Give the constraint with constants and `t` only, or write the object relation as `Obj -> Welt`.",
};

/// The planning world or problem could not be built.
pub const SETUP_ERROR: CodeInfo = CodeInfo {
    code: Code {
        code: "CP5006",
        name: "planning-setup-error",
    },
    severity: Severity::Error,
    summary: "The collision world or the planning problem of the task could not be built.",
    why: "The task names robots and an object of the cell; the bridge builds the two-arm collision scene from them and a planning problem from START and GOAL. A cell whose object has no geometry, or a problem the planner refuses (a non-finite START, a GOAL before START), ends here.",
    example: "Transport : START : (94, -112, 1027, 0, 0, 0) AND GOAL : (94, 900, 1027, 0, 0, 0)   # Block missing in the cell",
    fix: "Correct the cell or the relation the message names.",
};

/// The codes of the bridge.
pub const CODES: &[CodeInfo] = &[
    START_INVALID,
    GOAL_INVALID,
    NO_PATH,
    UNSUPPORTED,
    SETUP_ERROR,
];
