//! One line of documentation for every keyword and selector, with the seed
//! section it comes from (hover, completion details).

/// The documentation of a keyword or selector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KeywordDoc {
    /// The keyword as written.
    pub keyword: &'static str,
    /// For selectors: the type and unit (`Real, mm`); empty for keywords.
    pub signature: &'static str,
    /// One line: what it means.
    pub summary: &'static str,
    /// Where the seed introduces it.
    pub seed: &'static str,
}

const fn k(
    keyword: &'static str,
    signature: &'static str,
    summary: &'static str,
    seed: &'static str,
) -> KeywordDoc {
    KeywordDoc {
        keyword,
        signature,
        summary,
        seed,
    }
}

/// Section and constraint keywords.
pub(crate) const KEYWORDS: &[KeywordDoc] = &[
    k(
        "TASK",
        "",
        "Names the task: one elementary operation A = (F, B, C, TB).",
        "seed 4.2",
    ),
    k(
        "ENVIRONMENT",
        "",
        "Names the cell (geometric database): robots with their bases, obstacles, manipulated objects and their frames.",
        "seed 5.1",
    ),
    k(
        "GRAPH",
        "",
        "The task structure: frames (EFFECTOR, OBJECT, FRAME) and relations `R : A -> B` (the pose of A in B's coordinates); cycles are closed kinematic chains.",
        "seed 5.1",
    ),
    k(
        "RELATIONS",
        "",
        "Describes every GRAPH edge by constraints on its time-dependent transformation space.",
        "seed 5.2",
    ),
    k(
        "GLOBAL_CONSTRAINT",
        "",
        "One constraint that ties several relations together; selectors are qualified (`R.TZ(t)`).",
        "seed 5.2.2",
    ),
    k(
        "TERMINATION_CONDITIONS",
        "",
        "Named overall termination conditions over the single conditions; `T = 1` (result `OK`) is always implicit.",
        "seed 4.4, 5.5.1",
    ),
    k(
        "TERMINATION",
        "",
        "A relation's named single termination conditions (geometric, force/torque or real-time).",
        "seed 5.5.1",
    ),
    k(
        "EFFECTOR",
        "",
        "Declares effector (tool centre point) frames: manipulators of the ENVIRONMENT (thick rounded box).",
        "seed 5.1",
    ),
    k(
        "OBJECT",
        "",
        "Declares origin frames of manipulated objects of the ENVIRONMENT (thin rounded box).",
        "seed 5.1",
    ),
    k(
        "FRAME",
        "",
        "Declares auxiliary frames: the world, task frames, model frames, named frames of objects (rectangle).",
        "seed 5.1",
    ),
    k(
        "FIXED",
        "",
        "A constant transform for every t: `FIXED : (TX, TY, TZ, RX, RY, RZ)` in mm and degrees.",
        "seed 5.3.1",
    ),
    k(
        "START",
        "",
        "The transform at t = 0: `START : (TX, TY, TZ, RX, RY, RZ)`.",
        "seed 5.3.2",
    ),
    k(
        "GOAL",
        "",
        "The transform at t = 1: `GOAL : (TX, TY, TZ, RX, RY, RZ)` (alias `ZIEL`).",
        "seed 5.3.2",
    ),
    k(
        "ZIEL",
        "",
        "Alias of `GOAL`: the transform at t = 1.",
        "seed 5.3.2",
    ),
    k(
        "LINEAR_INTERPOLATED",
        "",
        "A prescribed motion, linear between the given poses; closed by `END_INTERPOLATED`.",
        "seed 5.3.3",
    ),
    k(
        "QUADRATIC_INTERPOLATED",
        "",
        "A prescribed motion, quadratic through the given poses; closed by `END_INTERPOLATED`.",
        "seed 5.3.3",
    ),
    k(
        "CUBIC_INTERPOLATED",
        "",
        "A prescribed motion, cubic through the given poses; closed by `END_INTERPOLATED`.",
        "seed 5.3.3",
    ),
    k(
        "SPLINE_INTERPOLATED",
        "",
        "A prescribed motion, a spline through the given poses; closed by `END_INTERPOLATED`.",
        "seed 5.3.3",
    ),
    k(
        "END_INTERPOLATED",
        "",
        "Closes an interpolation block (also `END_<TYPE>`).",
        "seed 5.3.3",
    ),
    k(
        "TRACK",
        "",
        "`TRACK(dof)`: the DOF follows the geometric model (compliant motion).",
        "seed 5.5.2",
    ),
    k(
        "AND",
        "",
        "Both constraints hold (binds tighter than `OR`).",
        "seed 5.2",
    ),
    k(
        "OR",
        "",
        "At least one constraint holds (weakest binding).",
        "seed 5.2",
    ),
    k(
        "NOT",
        "",
        "The constraint does not hold (binds tightest).",
        "seed 5.2",
    ),
    k(
        "IN",
        "",
        "`value IN [lower, upper]`: a range constraint (alias `∈`).",
        "seed 5.2.1",
    ),
    k("PI", "", "The constant π (also `π`).", "seed 5.2.1"),
    k(
        "T",
        "",
        "`T = 1`: the end of formal time, always an overall termination condition (result `OK`).",
        "seed 4.4",
    ),
];

/// Selectors and functions.
pub(crate) const SELECTOR_DOCS: &[KeywordDoc] = &[
    k(
        "TX",
        "Real, mm",
        "Translation along X of the relation's transform (in the reference frame); `TX(t)`, `TX(0)`, `TX(1)`.",
        "seed 5.2.1",
    ),
    k(
        "TY",
        "Real, mm",
        "Translation along Y of the relation's transform; `TY(t)`, `TY(0)`, `TY(1)`.",
        "seed 5.2.1",
    ),
    k(
        "TZ",
        "Real, mm",
        "Translation along Z of the relation's transform; `TZ(t)`, `TZ(0)`, `TZ(1)`.",
        "seed 5.2.1",
    ),
    k(
        "RX",
        "Real, degrees",
        "Roll: rotation about X (Paul's roll-pitch-yaw); `RX(t)`, `RX(0)`, `RX(1)`.",
        "seed 5.2.1",
    ),
    k(
        "RY",
        "Real, degrees",
        "Pitch: rotation about Y (Paul's roll-pitch-yaw); `RY(t)`, `RY(0)`, `RY(1)`.",
        "seed 5.2.1",
    ),
    k(
        "RZ",
        "Real, degrees",
        "Yaw: rotation about Z (Paul's roll-pitch-yaw); `RZ(t)`, `RZ(0)`, `RZ(1)`.",
        "seed 5.2.1",
    ),
    k(
        "FORCE",
        "Real, N",
        "`FORCE(TX|TY|TZ)`: the measured force along an axis of the relation's frame (set-point with `=`, bound otherwise).",
        "seed 5.5",
    ),
    k(
        "TORQUE",
        "Real, Nm",
        "`TORQUE(RX|RY|RZ)`: the measured torque about an axis of the relation's frame (set-point with `=`, bound otherwise).",
        "seed 5.5",
    ),
    k(
        "SPEED",
        "Real, mm/s or deg/s",
        "`SPEED[(dof)]`: speed of one DOF, or without a DOF the speed of the moving frame's origin.",
        "seed 5.4",
    ),
    k(
        "ACCELERATION",
        "Real, mm/s² or deg/s²",
        "`ACCELERATION[(dof)]`: acceleration of one DOF, or of the moving frame's origin.",
        "seed 5.4",
    ),
    k(
        "DURATION",
        "Real, s",
        "The real time the task takes (after time scaling).",
        "seed 5.4",
    ),
    k(
        "DIST",
        "Real, mm",
        "`DIST(a, b)`: distance between two frame components (points, axes, planes; appendix B). Alias `DISTANCE`.",
        "seed 5.2.2, appendix B",
    ),
    k(
        "DISTANCE",
        "Real, mm",
        "Alias of `DIST(a, b)`: distance between two frame components.",
        "seed 5.2.2, appendix B",
    ),
    k(
        "ANGLE",
        "Real, degrees",
        "`ANGLE(a, b)`: angle between two axes or planes (a point has no angle).",
        "seed 5.2.2, appendix B",
    ),
    k(
        "CROSS",
        "Vector",
        "`CROSS(a, b)`: the cross product (also `a × b`).",
        "seed 5.2.2",
    ),
    k(
        "ORIGIN",
        "Point / Vector, mm",
        "`F.ORIGIN`: the frame's origin (in world coordinates; for a relation, in its reference frame).",
        "seed 5.2.2",
    ),
    k(
        "X_VECTOR",
        "Vector, unitless",
        "`F.X_VECTOR`: the frame's X unit vector.",
        "seed 5.2.2",
    ),
    k(
        "Y_VECTOR",
        "Vector, unitless",
        "`F.Y_VECTOR`: the frame's Y unit vector.",
        "seed 5.2.2",
    ),
    k(
        "Z_VECTOR",
        "Vector, unitless",
        "`F.Z_VECTOR`: the frame's Z unit vector.",
        "seed 5.2.2",
    ),
    k(
        "X_AXIS",
        "Axis",
        "`F.X_AXIS`: the line through the origin along X.",
        "seed 5.2.2",
    ),
    k(
        "Y_AXIS",
        "Axis",
        "`F.Y_AXIS`: the line through the origin along Y.",
        "seed 5.2.2",
    ),
    k(
        "Z_AXIS",
        "Axis",
        "`F.Z_AXIS`: the line through the origin along Z.",
        "seed 5.2.2",
    ),
    k(
        "XY_PLANE",
        "Plane",
        "`F.XY_PLANE`: the plane through the origin with normal Z.",
        "seed 5.2.2",
    ),
    k(
        "XZ_PLANE",
        "Plane",
        "`F.XZ_PLANE`: the plane through the origin with normal Y.",
        "seed 5.2.2",
    ),
    k(
        "YZ_PLANE",
        "Plane",
        "`F.YZ_PLANE`: the plane through the origin with normal X.",
        "seed 5.2.2",
    ),
    k(
        "EXP",
        "Real → Real",
        "The exponential function.",
        "seed 5.2.1",
    ),
    k("SQRT", "Real → Real", "The square root.", "seed 5.2.1"),
    k(
        "SIN",
        "angle → Real",
        "Sine; a unitless argument is radians, an angle argument is converted.",
        "seed 5.2.1",
    ),
    k(
        "COS",
        "angle → Real",
        "Cosine; a unitless argument is radians, an angle argument is converted.",
        "seed 5.2.1",
    ),
    k(
        "TAN",
        "angle → Real",
        "Tangent; a unitless argument is radians, an angle argument is converted.",
        "seed 5.2.1",
    ),
    k(
        "ACOS",
        "Real → angle",
        "Arc cosine; returns an angle.",
        "seed 5.2.1",
    ),
    k(
        "ASIN",
        "Real → angle",
        "Arc sine; returns an angle.",
        "seed 5.2.1",
    ),
    k(
        "ATAN",
        "Real → angle",
        "Arc tangent; returns an angle.",
        "seed 5.2.1",
    ),
    k("LOG", "Real → Real", "The natural logarithm.", "seed 5.2.1"),
];

/// The documentation of a section or constraint keyword.
pub fn keyword_doc(keyword: &str) -> Option<&'static KeywordDoc> {
    let keyword = match keyword {
        k if k.starts_with("END_") => "END_INTERPOLATED",
        "∈" => "IN",
        "π" => "PI",
        k => k,
    };
    KEYWORDS.iter().find(|d| d.keyword == keyword)
}

/// The documentation of a selector or function (`sin` is `SIN`).
pub fn selector_doc(name: &str) -> Option<&'static KeywordDoc> {
    let upper = coplan_syntax::ast::canonical_function(name);
    SELECTOR_DOCS.iter().find(|d| d.keyword == upper)
}
