//! The syntax diagnostics (`CP0xxx`), one constant each with its documentation.
//! `docs/diagnostics.md` is generated from these (see `coplanc explain`).

use coplan_diagnostics::{Code, CodeInfo, Severity};

macro_rules! code {
    ($NAME:ident, $code:literal, $name:literal, $summary:literal, why: $why:literal, example: $example:literal, fix: $fix:literal) => {
        #[doc = $summary]
        pub const $NAME: CodeInfo = CodeInfo {
            code: Code {
                code: $code,
                name: $name,
            },
            severity: Severity::Error,
            summary: $summary,
            why: $why,
            example: $example,
            fix: $fix,
        };
    };
}

code!(SYNTAX_ERROR, "CP0001", "syntax-error",
    "The parser found text that does not fit the grammar at this place.",
    why: "The task cannot be understood beyond this point; the parser skips the text and resumes at the next section, relation or line it recognises.",
    example: "RELATIONS:\n  Greifpunkt_1 : START : (0, 0, 0, 0, 0, 0) ) AND",
    fix: "Remove or correct the text; the `help:` line lists what the parser expected.");
code!(MISSING_TOKEN, "CP0002", "missing-token",
    "A token the grammar requires here is missing (a `:`, `->`, `,`, …).",
    why: "Without it the construct is incomplete; the parser assumed it to go on.",
    example: "GRAPH:\n  Greifpunkt_1 : Puma_1 Glasplatte",
    fix: "Insert the expected token (`Greifpunkt_1 : Puma_1 -> Glasplatte`).");
code!(UNCLOSED_INTERPOLATION, "CP0003", "unclosed-interpolation",
    "An interpolation block is not closed by `END_INTERPOLATED` (or `END_<TYPE>`).",
    why: "Seed 5.3.3: an interpolation lists support poses up to its closing keyword; without it the rest of the file would be read as poses.",
    example: "Bahn:\n    LINEAR_INTERPOLATED\n      (0, 0, 0, 0, 0, 0),\n      (10, 0, 0, 0, 0, 0)\n  Next: (0, 0, 0, 0, 0, 0)",
    fix: "Add `END_INTERPOLATED` after the last pose.");
code!(UNCLOSED_DELIMITER, "CP0004", "unclosed-delimiter",
    "A `(` or `[` is never closed.",
    why: "Everything after it would belong to the parenthesis.",
    example: "Transport : START : (100, -450, 100, 0, 0, 0",
    fix: "Close it with `)` or `]`.");
code!(HYPHEN_IN_NAME, "CP0005", "hyphen-in-name",
    "A name contains a hyphen (`Greif-punkt`).",
    why: "The thesis's grammar allows `-` in names, but then `a-b` in an expression would be ambiguous; coplan names are Unicode identifiers with `_` (LANGUAGE.md §2).",
    example: "GRAPH:\n  Greif-punkt : Puma_1 -> Platte",
    fix: "Write `Greif_punkt`; put spaces around `-` for a subtraction.");
code!(UNKNOWN_SECTION, "CP0006", "unknown-section",
    "A line looks like a section header but names no section.",
    why: "Only TASK, ENVIRONMENT, GRAPH, RELATIONS, GLOBAL_CONSTRAINT and TERMINATION_CONDITIONS exist.",
    example: "RELATION:\n  Transport : START : (0, 0, 0, 0, 0, 0)",
    fix: "Use the suggested section keyword.");
code!(SECTION_OUT_OF_ORDER, "CP0007", "section-out-of-order",
    "A section comes after a section that must follow it.",
    why: "LANGUAGE.md §2 fixes the order TASK, ENVIRONMENT, GRAPH, RELATIONS, GLOBAL_CONSTRAINT, TERMINATION_CONDITIONS, so that every task reads the same way.",
    example: "TASK: T\nGRAPH:\nENVIRONMENT: Zwei_Pumas",
    fix: "Move the section to its place.");
code!(DUPLICATE_SECTION, "CP0008", "duplicate-section",
    "A section appears twice.",
    why: "A task has one of each section; the second is ignored.",
    example: "RELATIONS:\n  A : (0, 0, 0, 0, 0, 0)\nRELATIONS:\n  B : (0, 0, 0, 0, 0, 0)",
    fix: "Merge the sections.");
code!(MISSING_SECTION, "CP0009", "missing-section",
    "A required section (TASK, ENVIRONMENT, GRAPH or RELATIONS) is missing.",
    why: "A task is `A = (F, B, C, TB)` (seed ch. 4): without a graph or relations there is nothing to plan.",
    example: "TASK: T\nENVIRONMENT: Zwei_Pumas\nRELATIONS:",
    fix: "Add the section.");
code!(POSE_ARITY, "CP0010", "pose-arity",
    "A pose does not have exactly six values.",
    why: "A pose is `(TX, TY, TZ, RX, RY, RZ)`: translation in mm and roll-pitch-yaw in degrees.",
    example: "Greifpunkt_1 : (0, 0, -40, 0, 0)",
    fix: "Give all six values.");
code!(VECTOR_ARITY, "CP0011", "vector-arity",
    "A vector constant does not have exactly three components.",
    why: "Vectors are three-dimensional (thesis 5.2.2).",
    example: "(1, 0) * Z_VECTOR > 0",
    fix: "Write `(x, y, z)`.");
code!(INTERPOLATION_END_MISMATCH, "CP0012", "interpolation-end-mismatch",
    "An interpolation is closed by the `END_<TYPE>` keyword of another type.",
    why: "`END_LINEAR_INTERPOLATED` closing a `CUBIC_INTERPOLATED` block is almost certainly an edit that changed one keyword and not the other.",
    example: "CUBIC_INTERPOLATED\n  (0, 0, 0, 0, 0, 0), (1, 0, 0, 0, 0, 0)\nEND_LINEAR_INTERPOLATED",
    fix: "Close with `END_INTERPOLATED` or the matching `END_<TYPE>`.");
code!(INTERPOLATION_TOO_SHORT, "CP0013", "interpolation-too-short",
    "An interpolation has fewer than two support poses.",
    why: "Appendix A: `STELLUNG {, STELLUNG}+`; one pose is a constant transform, not a motion.",
    example: "LINEAR_INTERPOLATED (0, 0, 0, 0, 0, 0) END_INTERPOLATED",
    fix: "Add poses, or write the pose alone (a FIXED transform).");
code!(NUMBER_OUT_OF_RANGE, "CP0014", "number-out-of-range",
    "A number literal is too large to represent.",
    why: "Numbers are 64-bit floating point values.",
    example: "TZ = 1e999",
    fix: "Write a finite number.");
code!(EMPTY_TERMINATION, "CP0015", "empty-termination",
    "`TERMINATION:` is followed by no entry.",
    why: "The entries of a TERMINATION list must be indented further than the relation's name (the layout rule of LANGUAGE.md §2.2); an entry at the relation's column starts the next relation instead.",
    example: "  Einsetzen : SPEED(TZ) = v mm/s\n  TERMINATION :\n  STEHT_AN : FORCE(TZ) < -F N",
    fix: "Indent the entries further than the relation's name, or remove `TERMINATION:`.");
code!(END_CONDITION_NOT_ONE, "CP0016", "end-condition-not-one",
    "An overall termination condition compares `T` with something other than 1.",
    why: "`T = 1` is the implicit end of formal time (thesis 4.4); formal time has no other named moments in overall conditions.",
    example: "TERMINATION_CONDITIONS:\n  HALB : T = 0.5",
    fix: "Write `T = 1`, or give a single condition in a relation's TERMINATION list.");
code!(KEYWORD_AS_NAME, "CP0017", "keyword-as-name",
    "A keyword is used where a name is expected.",
    why: "Keywords (`AND`, `START`, `GOAL`, section names, …) structure the task; as names they make it unreadable and may change its meaning.",
    example: "TERMINATION_CONDITIONS:\n  ENDE : AND",
    fix: "Choose another name.");
code!(NESTING_TOO_DEEP, "CP0018", "nesting-too-deep",
    "An expression, constraint or termination condition is nested deeper than 256 levels.",
    why: "Every phase walks nested constructs recursively; the limit keeps a generated or hostile file from exhausting the stack of `coplanc` or the language server. Real tasks nest a few levels, and a flat chain (`1 + 1 + … + 1`, `a AND b AND …`) is one level however long it is; only a cross product counts a level per product (`a × b × c` is `CROSS(CROSS(a, b), c)`). What lies deeper is not read.",
    example: "RELATIONS:\n  R : TZ = SQRT(SQRT(SQRT(…)))  # 300 calls deep",
    fix: "Write the expression with fewer levels: a sum or conjunction without parentheses, or intermediate relations and conditions.");

/// Every syntax code, in order.
pub const ALL: &[CodeInfo] = &[
    SYNTAX_ERROR,
    MISSING_TOKEN,
    UNCLOSED_INTERPOLATION,
    UNCLOSED_DELIMITER,
    HYPHEN_IN_NAME,
    UNKNOWN_SECTION,
    SECTION_OUT_OF_ORDER,
    DUPLICATE_SECTION,
    MISSING_SECTION,
    POSE_ARITY,
    VECTOR_ARITY,
    INTERPOLATION_END_MISMATCH,
    INTERPOLATION_TOO_SHORT,
    NUMBER_OUT_OF_RANGE,
    EMPTY_TERMINATION,
    END_CONDITION_NOT_ONE,
    KEYWORD_AS_NAME,
    NESTING_TOO_DEEP,
];
