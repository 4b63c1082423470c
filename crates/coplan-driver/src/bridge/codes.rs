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
    why: "The bridge evaluates effector relations as functions of the formal time `t` and object-relation constraints at the object pose: value constraints, ranges of any form over the relation's DOF, `t`, determined relations and placed frames (`DIST`, `ANGLE`, decision 0014) and dependent DOF. Expressions with real variables, sensor or real-time values, DOF at one instant (`TZ(1)`) in a range, frames that neither the cell nor a determined relation places, equations that each need another first, and value constraints on a relation written `Welt -> Obj` are outside that. The message names the DOF or the quantity; `coplanc check` builds the planning problem with the same code and reports it too.",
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

/// A prescribed motion that no single kinematic state follows.
pub const NOT_FOLLOWABLE: CodeInfo = CodeInfo {
    code: Code {
        code: "CP5010",
        name: "motion-not-followable",
    },
    severity: Severity::Error,
    summary: "The object's prescribed motion leaves every composite kinematic state it starts in: following it would need a switch of kinematic state, or it leaves the free space.",
    why: "An object relation that gives the object's pose for every t (an interpolation, or all six DOF as values and functions of t) is not searched but followed: the formal time is sampled so that no point moves more than the guard layer between samples, and every sample must be free (both inverse kinematics, joint limits, no collision, the relation's ranges) in one composite kinematic state for the whole motion, since a path never switches states (thesis 6.7.3). The message gives the formal time and the pose where the state that follows the motion farthest stops, why it stops, and whether another state is free there (a switch would be needed) or none is.",
    example: "Transport : LINEAR_INTERPOLATED : (94, -112, 1027, 0, 0, 0), (94, 1400, 1027, 0, 0, 0) END_INTERPOLATED   # leaves the arms' reach",
    fix: "Move the support pose the label names (or the grasps) so that one kinematic state reaches the whole motion, or split the task at that pose into two tasks.",
};

/// A sensor-guided relation without a START to begin its nominal path at.
pub const GUARDED_START_MISSING: CodeInfo = CodeInfo {
    code: Code {
        code: "CP5011",
        name: "guarded-start-missing",
    },
    severity: Severity::Error,
    summary: "A sensor-guided relation has no START, and its two frames have no poses in the cell to start from.",
    why: "The nominal path of a sensor-guided relation (DOF held under FORCE/TORQUE set-points, `TRACK` or zero speed, DOF advanced by `SPEED(dof) = v`) begins at its START: held DOF keep their START values, advanced ones move from there over the guard length. Without a START the bridge takes the relative pose of the relation's two frames in the cell; a frame that the cell does not place (an object carried by an arm, an auxiliary frame) leaves the beginning unknown.",
    example: "Einsetzen : SPEED(TZ) = 3 mm/s   # Bolzen -> Passung: both objects are carried, neither has a cell pose",
    fix: "Write the pose the motion begins at as the relation's START, `R : START : (x, y, z, rx, ry, rz) AND …`.",
};

/// A DOF that the global constraint should give, but no alternative solves.
pub const DEPENDENT_UNSOLVED: CodeInfo = CodeInfo {
    code: Code {
        code: "CP5012",
        name: "dependent-dof-unsolved",
    },
    severity: Severity::Error,
    summary: "A DOF left open in its relation is not solved by the global constraint: no alternative has an equation linear in it whose other conditions hold.",
    why: "A DOF that its relation leaves open may be fixed by an equation of the GLOBAL_CONSTRAINT (`Haltepunkt.TZ(t) - Einführen.TZ(t) = sa`): per formal time the bridge takes the alternatives of a disjunction in order and uses the first one with an equation linear in the DOF (one explicit equation per DOF) whose other comparisons hold with the solved value. The message names the DOF and the formal time at which no alternative works, or says that no equation mentions the DOF linearly.",
    example: "GLOBAL_CONSTRAINT: Haltepunkt.TZ(t) * Haltepunkt.TZ(t) = 4   # not linear in TZ",
    fix: "Give the DOF in its relation, or write an equation of the global constraint that is linear in it and holds with the other alternatives' conditions at every t.",
};

/// The region of a relation without START is empty at t = 0.
pub const REGION_EMPTY_AT_START: CodeInfo = CodeInfo {
    code: Code {
        code: "CP5020",
        name: "region-empty-at-start",
    },
    severity: Severity::Error,
    summary: "No pose of the planned relation satisfies its constraints together at t = 0.",
    why: "A relation without START starts inside the region its range constraints bound at t = 0 (thesis 6.9, decision 0014): the bridge searches that region from the pose the cell gives the moving frame, descending the constraints' shortfalls. When the search ends outside, the constraints cannot hold together there (or the region lies out of the search's reach); the diagnostic stands at the constraint the search ended farthest outside of.",
    example: "Anfahren : DIST(Puma_1.ORIGIN, Werkstück.ORIGIN) < 10 cm AND DIST(Puma_1.ORIGIN, Werkstück.ORIGIN) > 20 cm * (1 - t)",
    fix: "Widen the bounds the message names, or give the relation a START inside them.",
};

/// The region of a relation without GOAL is empty at t = 1.
pub const REGION_EMPTY_AT_GOAL: CodeInfo = CodeInfo {
    code: Code {
        code: "CP5021",
        name: "region-empty-at-goal",
    },
    severity: Severity::Error,
    summary: "No pose of the planned relation satisfies its constraints together at t = 1.",
    why: "Without GOAL the goal is the region the constraints bound at t = 1 (thesis 6.9, decision 0014). Bounds that depend on `t` can close it: `DIST(…) > 1000 mm * t AND DIST(…) < 500 mm` holds at t = 0 and for no pose at t = 1. A strict bound that closes to nothing at t = 1 (`< 20 cm * (1 - t)`) is reached there at the limit and does not empty the region. The diagnostic stands at the constraint the search for a goal ended farthest outside of.",
    example: "Transport : START : (94, -112, 1027, 0, 0, 0) AND DIST(Block.ORIGIN, Welt.ORIGIN) > 1000 mm * t AND DIST(Block.ORIGIN, Welt.ORIGIN) < 1500 mm AND TZ < 1100",
    fix: "Change the bounds so that some pose satisfies all of them at t = 1, or give the relation a GOAL.",
};

/// A DOF of the planned relation without START, reference pose or range.
pub const OPEN_DOF: CodeInfo = CodeInfo {
    code: Code {
        code: "CP5022",
        name: "open-dof-without-range",
    },
    severity: Severity::Error,
    summary: "A DOF of the planned relation is left open: nothing gives it a value or a range to choose from.",
    why: "A relation without START starts at a pose of its region at t = 0, found from the pose the cell gives its moving frame (a resting object, an arm's tool centre point). When the cell gives none, each DOF must be bounded by a constraint; a DOF that no value, range or measure constrains has nothing to choose its start from.",
    example: "Anfahren : SQRT(TX(t) * TX(t) + TY(t) * TY(t)) < 20 * (1 - t) cm AND RX(t) = 180 AND RY(t) = 0 AND RZ(t) = 0   # TZ open, moving frame not placed by the cell",
    fix: "Give the relation a START, a value for the DOF (`TZ = …`) or a range (`TZ IN […]`).",
};

/// The codes of the bridge.
pub const CODES: &[CodeInfo] = &[
    START_INVALID,
    GOAL_INVALID,
    NO_PATH,
    UNSUPPORTED,
    SETUP_ERROR,
    NOT_FOLLOWABLE,
    GUARDED_START_MISSING,
    DEPENDENT_UNSOLVED,
    REGION_EMPTY_AT_START,
    REGION_EMPTY_AT_GOAL,
    OPEN_DOF,
];
