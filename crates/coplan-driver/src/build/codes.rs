//! The diagnostics of `coplanc build`: `CP6xxx` timing, `CP7xxx` code generation.

use coplan_diagnostics::{Code, CodeInfo, Severity};

/// A real variable has no value.
pub const UNSET_VARIABLE: CodeInfo = CodeInfo {
    code: Code {
        code: "CP7001",
        name: "real-variable-without-value",
    },
    severity: Severity::Error,
    summary: "A real variable of the task has no value, so no program can be generated.",
    why: "A controller program is a list of numbers: every free parameter of the task must be fixed before planning. The project's `coplan.toml` gives values once (`[variables]`, `v = \"5 mm/s\"`, or a table per task file, `[variables.lackieren]`); `coplanc build --set NAME=VALUE` gives or overrides one for a build. A bare number takes the unit the language gives its place (mm for lengths, degrees for angles, N for forces); a value with a unit is converted. The error also stands for a project value that is not a number, has an unknown unit or a unit of another dimension than the variable's use.",
    example: "Startposition : START : (67, -356, h, 86, -157, 1)   # h has no value",
    fix: "Add `h = \"1062 mm\"` under `[variables]` in the project's coplan.toml, pass `--set h=1062` (one `--set` per variable), or write the number into the task.",
};

/// `--set` names something that is not a real variable of the task.
pub const UNKNOWN_VARIABLE: CodeInfo = CodeInfo {
    code: Code {
        code: "CP7002",
        name: "unknown-set-variable",
    },
    severity: Severity::Error,
    summary: "`--set` gives a value to a name that is not a real variable of the task.",
    why: "A value for a name the task does not use is most likely a typing error; building anyway would silently ignore it.",
    example: "coplanc build tasks/stange.coplan --set hight=1062",
    fix: "Spell the variable as the task does, or drop the `--set`.",
};

/// An output file cannot be written.
pub const OUTPUT_NOT_WRITABLE: CodeInfo = CodeInfo {
    code: Code {
        code: "CP7003",
        name: "output-not-writable",
    },
    severity: Severity::Error,
    summary: "An output file of `coplanc build` cannot be written; no output file was changed.",
    why: "All outputs of a build are written to temporary files first and renamed only when every one of them was written, so a failure leaves no partial or mixed set of programs behind.",
    example: "coplanc build tasks/stange.coplan -o /proc/no-such-dir",
    fix: "Choose an output directory (`-o DIR`) that can be created and written.",
};

/// The program could not be emitted.
pub const PROGRAM_NOT_EMITTED: CodeInfo = CodeInfo {
    code: Code {
        code: "CP7004",
        name: "program-not-emitted",
    },
    severity: Severity::Error,
    summary: "The controller program could not be emitted (a name is not an identifier, a number is not finite).",
    why: "The emitters check the program before printing it so that every output parses back; names of the task, its robots, joints, relations and conditions must be identifiers of the output grammar.",
    example: "TASK: Transport   # with a robot joint named `joint-1` in its URDF",
    fix: "Rename what the message names (in the task, the cell or the URDF).",
};

/// The time scaling failed.
pub const SCALING_FAILED: CodeInfo = CodeInfo {
    code: Code {
        code: "CP6001",
        name: "time-scaling-failed",
    },
    severity: Severity::Error,
    summary: "The planned path cannot be timed under the joint limits and the task's real-time constraints.",
    why: "Time scaling (thesis 4.3, `skal`) gives both arms one time law, as fast as the joint velocity and acceleration limits and `SPEED`, `ACCELERATION` and `DURATION` allow. It fails when the constraints contradict each other (a `DURATION` shorter than the fastest motion, a minimum `SPEED` the path cannot keep).",
    example: "Transport : START : (94, -112, 1027, 0, 0, 0) AND GOAL : (94, 900, 1027, 0, 0, 0) AND DURATION <= 0.1 s",
    fix: "Relax the constraint the message names; the note gives the fastest duration and what limits it.",
};

/// A joint limit the time scaling needs is missing.
pub const MISSING_LIMIT: CodeInfo = CodeInfo {
    code: Code {
        code: "CP6002",
        name: "missing-acceleration-limit",
    },
    severity: Severity::Error,
    summary: "A joint of a robot has no acceleration limit, which the time scaling needs.",
    why: "URDF before 1.2 has no place for acceleration limits; a cell gives them with `limits = { acceleration_deg_s2 = [...] }` on the robot.",
    example: "[[robot]]\nname = \"Puma_1\"\nurdf = \"puma560\"   # no limits.acceleration_deg_s2",
    fix: "Add `limits = { acceleration_deg_s2 = [...] }` to the robot in the cell (docs/cells.md).",
};

/// A real-time constraint the time scaling cannot take.
pub const UNSUPPORTED_REAL_TIME: CodeInfo = CodeInfo {
    code: Code {
        code: "CP6003",
        name: "unsupported-real-time-constraint",
    },
    severity: Severity::Error,
    summary: "A real-time constraint is on a relation or in a form the time scaling does not take.",
    why: "`SPEED` and `ACCELERATION` bound the motion of the planned object in the world (the object–world relation); minimum speeds per DOF and `<>` have no time-optimal meaning. `DURATION` may stand on any relation: it bounds the whole motion.",
    example: "Greifpunkt_1 : FIXED : (320, -5, 58, 174, 1, 22) AND SPEED <= 100 mm/s",
    fix: "Put `SPEED`/`ACCELERATION` on the object–world relation, with `<=`, `<` (or `>=`, `=` without a DOF).",
};

/// The program would have more samples than a build writes.
pub const TOO_MANY_SAMPLES: CodeInfo = CodeInfo {
    code: Code {
        code: "CP6004",
        name: "too-many-samples",
    },
    severity: Severity::Error,
    summary: "The program would have more controller samples (rate × duration) than a build writes.",
    why: "A program holds one sample per controller period; a very slow motion (a tiny `SPEED` or `ACCELERATION` bound) or a very high `--rate` makes millions of them, which takes minutes and gigabytes to compute and write. The build refuses beyond a fixed bound (docs/security.md) before sampling.",
    example: "Transport : START : (94, -112, 1027, 0, 0, 0) AND GOAL : (94, 900, 1027, 0, 0, 0) AND ACCELERATION < 0.0001 mm/s^2",
    fix: "Relax the `SPEED`/`ACCELERATION` bound or lower `--rate`; the message gives the duration, the rate and the bound.",
};

/// The controller rate is too coarse for a program.
pub const RATE_TOO_COARSE: CodeInfo = CodeInfo {
    code: Code {
        code: "CP6005",
        name: "rate-too-coarse",
    },
    severity: Severity::Error,
    summary: "The controller rate (`--rate`) is below the lowest rate a build samples at.",
    why: "A controller follows its samples and interpolates nothing in between: at a fraction of a hertz a motion of seconds is two or three samples, far apart, which `verify` then rightly rejects. The build refuses rates below 1 Hz.",
    example: "coplanc build tasks/transport.coplan --rate 0.000000001",
    fix: "Pass a rate of at least 1 Hz (the default is 250 Hz).",
};

/// The time-scaling grid would be too large.
pub const GRID_TOO_LARGE: CodeInfo = CodeInfo {
    code: Code {
        code: "CP6006",
        name: "time-grid-too-large",
    },
    severity: Severity::Error,
    summary: "The planned path has so many samples that the time-scaling grid would exceed its bound.",
    why: "The time scaling splits every interval between path samples into grid segments; its work grows with the grid. A path of hundreds of thousands of samples (a huge planning budget on a long task) is refused rather than scaled for minutes.",
    example: "coplanc build tasks/platte.coplan   # with a path of a million samples",
    fix: "Plan with a smaller budget or split the task into shorter motions.",
};

/// The samples come closer than the guard layer.
pub const GUARD_LAYER_NOT_KEPT: CodeInfo = CodeInfo {
    code: Code {
        code: "CP6007",
        name: "guard-layer-not-kept",
    },
    severity: Severity::Warning,
    summary: "Some samples of the program bring two bodies closer than the guard layer the planner keeps.",
    why: "The planner keeps every configuration of its path a guard layer (`d_schutz`) away from everything; the samples in between come from smoothing and time scaling and can cut into it by a fraction of a millimetre. The build measures the smallest clearance of its samples (the JSON's `clearance`) and warns when it is below the guard layer.",
    example: "coplanc build tasks/transport.coplan   # the block 9.6 mm from the cube, guard layer 10 mm",
    fix: "Usually nothing: the bodies do not touch. Where the full guard layer matters, plan with a larger guard layer in the cell.",
};

/// The codes of `coplanc build`.
pub const CODES: &[CodeInfo] = &[
    SCALING_FAILED,
    MISSING_LIMIT,
    UNSUPPORTED_REAL_TIME,
    TOO_MANY_SAMPLES,
    RATE_TOO_COARSE,
    GRID_TOO_LARGE,
    GUARD_LAYER_NOT_KEPT,
    UNSET_VARIABLE,
    UNKNOWN_VARIABLE,
    OUTPUT_NOT_WRITABLE,
    PROGRAM_NOT_EMITTED,
];
