//! The keywords of the language: sections, frame declarations, constraint
//! clauses, interpolations, operators, constants.

use super::{Keyword, KeywordKind};

const fn keyword(
    name: &'static str,
    aliases: &'static [&'static str],
    kind: KeywordKind,
    doc: &'static str,
    thesis: &'static str,
) -> Keyword {
    Keyword {
        name,
        aliases,
        kind,
        doc,
        thesis,
    }
}

/// Every keyword, sections first.
pub const KEYWORDS: &[Keyword] = {
    use KeywordKind::*;
    &[
        keyword(
            "TASK",
            &[],
            Section,
            "Names the task: one elementary operation A = (F, B, C, TB).",
            "4.2",
        ),
        keyword(
            "ENVIRONMENT",
            &[],
            Section,
            "Names the cell (geometric database): robots with their bases, obstacles, manipulated objects and their frames.",
            "5.1",
        ),
        keyword(
            "GRAPH",
            &[],
            Section,
            "The task structure: frames (EFFECTOR, OBJECT, FRAME) and relations `R : A -> B` (the pose of A in B's coordinates); cycles are closed kinematic chains.",
            "5.1",
        ),
        keyword(
            "RELATIONS",
            &[],
            Section,
            "Describes every GRAPH edge by constraints on its time-dependent transformation space.",
            "5.2",
        ),
        keyword(
            "GLOBAL_CONSTRAINT",
            &[],
            Section,
            "One constraint that ties several relations together; selectors are qualified (`R.TZ(t)`).",
            "5.2.2",
        ),
        keyword(
            "TERMINATION_CONDITIONS",
            &[],
            Section,
            "Named overall termination conditions over the single conditions; `T = 1` (result `OK`) is always implicit.",
            "4.4, 5.5.1",
        ),
        keyword(
            "EFFECTOR",
            &[],
            FrameDeclaration,
            "Declares effector (tool centre point) frames: manipulators of the ENVIRONMENT (thick rounded box).",
            "5.1",
        ),
        keyword(
            "OBJECT",
            &[],
            FrameDeclaration,
            "Declares origin frames of manipulated objects of the ENVIRONMENT (thin rounded box).",
            "5.1",
        ),
        keyword(
            "FRAME",
            &[],
            FrameDeclaration,
            "Declares auxiliary frames: the world, task frames, model frames, named frames of objects (rectangle).",
            "5.1",
        ),
        keyword(
            "FIXED",
            &[],
            RelationClause,
            "A constant transform for every t: `FIXED : (TX, TY, TZ, RX, RY, RZ)` in mm and degrees.",
            "5.3.1",
        ),
        keyword(
            "START",
            &[],
            RelationClause,
            "The transform at t = 0: `START : (TX, TY, TZ, RX, RY, RZ)`.",
            "5.3.2",
        ),
        keyword(
            "GOAL",
            &["ZIEL"],
            RelationClause,
            "The transform at t = 1: `GOAL : (TX, TY, TZ, RX, RY, RZ)` (alias `ZIEL`).",
            "5.3.2",
        ),
        keyword(
            "LINEAR_INTERPOLATED",
            &[],
            Interpolation,
            "A prescribed motion, linear between the given poses; closed by `END_INTERPOLATED`.",
            "5.3.3",
        ),
        keyword(
            "QUADRATIC_INTERPOLATED",
            &[],
            Interpolation,
            "A prescribed motion, quadratic through the given poses; closed by `END_INTERPOLATED`.",
            "5.3.3",
        ),
        keyword(
            "CUBIC_INTERPOLATED",
            &[],
            Interpolation,
            "A prescribed motion, cubic through the given poses; closed by `END_INTERPOLATED`.",
            "5.3.3",
        ),
        keyword(
            "SPLINE_INTERPOLATED",
            &[],
            Interpolation,
            "A prescribed motion, a spline through the given poses; closed by `END_INTERPOLATED`.",
            "5.3.3",
        ),
        keyword(
            "END_INTERPOLATED",
            &[
                "END_LINEAR_INTERPOLATED",
                "END_QUADRATIC_INTERPOLATED",
                "END_CUBIC_INTERPOLATED",
                "END_SPLINE_INTERPOLATED",
            ],
            Interpolation,
            "Closes an interpolation block (also `END_<TYPE>`).",
            "5.3.3",
        ),
        keyword(
            "TRACK",
            &[],
            RelationClause,
            "`TRACK(dof)`: the DOF follows the geometric model (compliant motion).",
            "5.5.2",
        ),
        keyword(
            "AND",
            &[],
            Operator,
            "Both constraints hold (binds tighter than `OR`).",
            "5.2",
        ),
        keyword(
            "OR",
            &[],
            Operator,
            "At least one constraint holds (weakest binding).",
            "5.2",
        ),
        keyword(
            "NOT",
            &[],
            Operator,
            "The constraint does not hold (binds tightest).",
            "5.2",
        ),
        keyword(
            "IN",
            &["∈"],
            Operator,
            "`value IN [lower, upper]`: a range constraint (alias `∈`).",
            "5.2.1",
        ),
        keyword(
            "TERMINATION",
            &[],
            RelationClause,
            "A relation's named single termination conditions (geometric, force/torque or real-time).",
            "5.5.1",
        ),
        keyword(
            "PI",
            &["π"],
            Constant,
            "The constant π (also `π`).",
            "5.2.1",
        ),
        keyword(
            "T",
            &[],
            EndOfTime,
            "`T = 1`: the end of formal time, always an overall termination condition (result `OK`).",
            "4.4",
        ),
    ]
};
