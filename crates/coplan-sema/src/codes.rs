//! The semantic diagnostics (`CP1xxx` names and graph, `CP2xxx` types and
//! units, `CP3xxx` consistency, `CP5001` plannability), one constant each with
//! its documentation. `docs/diagnostics.md` is generated from these
//! (`coplanc explain --markdown`).
//!
//! The checks that emit them live in one module per phase: [`crate::names`]
//! (CP10xx), [`crate::graph`] (CP11xx), [`crate::types`] (CP20xx),
//! [`crate::constraints`] (CP30xx) and [`crate::plannability`] (CP5001); each
//! diagnostic kind is this one constant, so its name, severity and text are
//! defined in exactly one place.

use coplan_diagnostics::{Code, CodeInfo, Severity};

macro_rules! code {
    ($NAME:ident, $code:literal, $name:literal, $sev:ident, $summary:literal, why: $why:literal, example: $example:literal, fix: $fix:literal) => {
        #[doc = $summary]
        pub const $NAME: CodeInfo = CodeInfo {
            code: Code {
                code: $code,
                name: $name,
            },
            severity: Severity::$sev,
            summary: $summary,
            why: $why,
            example: $example,
            fix: $fix,
        };
    };
}

// ---- CP10xx names -------------------------------------------------------------

code!(UNDEFINED_FRAME, "CP1001", "undefined-frame", Error,
    "A name is used as a frame (or relation) but is declared nowhere.",
    why: "Every frame of an edge must be declared by `EFFECTOR`, `OBJECT` or `FRAME` (the world `Welt`/`World` always exists); a qualifier such as `Kamera.ORIGIN` must name a frame or a relation. An undeclared name is usually a typo.",
    example: "GRAPH:\n  EFFECTOR Puma_1\n  Greifpunkt : Puma_1 -> Glasplate",
    fix: "Declare the frame (`OBJECT Glasplatte`) or correct the name; the `help:` line suggests the closest declared name.");
code!(DUPLICATE_FRAME, "CP1002", "duplicate-frame", Error,
    "A frame is declared twice.",
    why: "A frame has one kind (effector, object or auxiliary); two declarations are either redundant or contradictory.",
    example: "GRAPH:\n  EFFECTOR Puma_1\n  FRAME Puma_1",
    fix: "Remove one declaration.");
code!(RELATION_NOT_AN_EDGE, "CP1003", "relation-not-an-edge", Error,
    "A relation is described in `RELATIONS` but is no edge of the graph.",
    why: "LANGUAGE.md §2.1: every relation is an edge `R : A -> B`; without the edge it is unknown which frames it connects.",
    example: "GRAPH:\n  Transport : Glasplatte -> Welt\nRELATIONS:\n  Transprot : START : (0, 0, 0, 0, 0, 0)",
    fix: "Add the edge to the graph or correct the name.");
code!(DUPLICATE_RELATION, "CP1004", "duplicate-relation", Error,
    "A relation name is used for two edges, or a relation is described twice.",
    why: "A relation is one edge with one description; the second would silently replace or extend the first.",
    example: "RELATIONS:\n  Transport : START : (0, 0, 0, 0, 0, 0)\n  Transport : GOAL : (1, 0, 0, 0, 0, 0)",
    fix: "Merge the descriptions with `AND`, or rename one relation.");
code!(EDGE_NOT_DESCRIBED, "CP1005", "edge-not-described", Error,
    "An edge of the graph has no entry in `RELATIONS`.",
    why: "LANGUAGE.md §2.1: every edge must be described; an unconstrained relation is written with an empty description (`Ueberwachung :`).",
    example: "GRAPH:\n  Transport : Glasplatte -> Welt\nRELATIONS:",
    fix: "Describe the relation, or write `Transport :` to leave it unconstrained.");
code!(UNDEFINED_TERMINATION, "CP1006", "undefined-termination", Error,
    "An overall termination condition names a single condition that no relation defines.",
    why: "Overall conditions combine the single conditions of the relations' `TERMINATION:` lists (thesis 4.4); an unknown name can never fire.",
    example: "TERMINATION_CONDITIONS:\n  FERTIG : STEHT_AM",
    fix: "Correct the name (the `help:` line suggests the closest single condition) or define it in a relation.");
code!(DUPLICATE_TERMINATION, "CP1007", "duplicate-termination", Error,
    "Two single termination conditions have the same name.",
    why: "An overall condition refers to single conditions by name; two with one name make the reference ambiguous.",
    example: "  Greifpunkt : FIXED : (0, 0, 0, 0, 0, 0)\n    TERMINATION:\n      Blockiert : FORCE(TZ) < -10 N\n  Haltepunkt :\n    TERMINATION:\n      Blockiert : FORCE(TZ) < -10 N",
    fix: "Give each single condition its own name (`Blockiert_1`, `Blockiert_2`).");
code!(DUPLICATE_OVERALL, "CP1008", "duplicate-overall-termination", Error,
    "Two overall termination conditions have the same result name.",
    why: "The result name is what the program reports when the task ends (thesis 4.5: `RES = (tb, T, si)`); two conditions with one name cannot be told apart.",
    example: "TERMINATION_CONDITIONS:\n  FERTIG : T = 1\n  FERTIG : STEHT_AN",
    fix: "Rename one, or combine them with `OR`.");
code!(REAL_VARIABLE, "CP1009", "real-variable", Info,
    "A name in an expression is a real variable: a fixed value that the task leaves open.",
    why: "Seed 5.2.1: any other name inside an expression is a free real parameter (`v`, `F`, `sa`). A build needs a value for each, given once in the project's `coplan.toml` (`[variables]`, `v = \"5 mm/s\"`) or per build (`coplanc build --set v=20`); the checker lists them with their uses and where their values come from.",
    example: "Einsetzen : SPEED(TZ) = v mm/s",
    fix: "Nothing to fix; give the value when building. If the name was meant as a selector, correct its spelling.");
code!(UNKNOWN_ENVIRONMENT, "CP1010", "unknown-environment", Error,
    "The `ENVIRONMENT` names no cell in the cell search path.",
    why: "Effectors, objects and named frames are checked against the cell, and nothing can be planned without it: a misspelt cell name would otherwise leave the task unchecked without anyone noticing. `coplanc check --allow-unknown-environment` makes it a warning, for checking tasks whose cells are not at hand (the rest of the task is checked either way).",
    example: "ENVIRONMENT: Zwei_Pumas_mit_Tish",
    fix: "Correct the name (the `help:` line names the closest cell on the search path), or add the cell's directory to the search path (`--cell-path DIR`, or `coplan.toml` with `[cells] path = [...]`).");
code!(UNKNOWN_MANIPULATOR, "CP1011", "unknown-manipulator", Error,
    "An `EFFECTOR` is not a manipulator of the environment.",
    why: "Effector frames are the tool centre points of the cell's manipulators (LANGUAGE.md §2.1); an unknown name cannot be moved.",
    example: "ENVIRONMENT: Zwei_Pumas\nGRAPH:\n  EFFECTOR Puma_3",
    fix: "Use a manipulator of the cell (the `help:` line lists them).");
code!(UNKNOWN_OBJECT, "CP1012", "unknown-object", Error,
    "An `OBJECT` is not an object of the environment.",
    why: "A manipulated object needs its geometry and origin frame from the cell (thesis 5.1).",
    example: "ENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT Glasscheibe",
    fix: "Use an object of the cell, or add the object to the cell.");
code!(UNKNOWN_NAMED_FRAME, "CP1013", "unknown-named-frame", Error,
    "An auxiliary frame that no relation positions is not a named frame of any object of the environment.",
    why: "A `FRAME` that is never the tail of an edge gets its pose from nowhere in the task, so it must be a named frame of a cell object (`Tisch.Tischkante`, `Werkstück.Blickpunkt`; tasks/README.md).",
    example: "GRAPH:\n  FRAME Kamera, Blickpunktt\n  Kameraposition : Kamera -> Blickpunktt",
    fix: "Correct the name, add the named frame to the cell object, or position the frame by a relation.");
code!(WORLD_DECLARED_AS, "CP1014", "world-not-auxiliary", Error,
    "The world frame `Welt`/`World` is declared as an effector or object.",
    why: "The world is the fixed reference of the cell; it is an auxiliary frame and may only be listed with `FRAME`.",
    example: "GRAPH:\n  OBJECT Welt",
    fix: "Write `FRAME Welt`, or leave it out.");
// CP1015-CP1019: names of the wrong kind.
code!(NAME_OF_ANOTHER_KIND, "CP1015", "name-of-another-kind", Error,
    "A name is used where another kind of name is needed: a relation where a frame is expected, a frame where a relation is expected, a termination condition where a frame is expected …",
    why: "Frames, relations and termination conditions have names of one syntax, and each place takes one kind (an edge connects frames, RELATIONS describes relations, an overall condition combines single conditions). Saying the name is undeclared would send one looking for a declaration that exists.",
    example: "GRAPH:\n  OBJECT Block\n  Transport : Block -> Welt\n  Ablage : Block -> Transport",
    fix: "Use a name of the kind the place needs (the `help:` line says which).");

// ---- CP11xx graph -------------------------------------------------------------

code!(SELF_LOOP, "CP1101", "self-loop", Error,
    "An edge connects a frame with itself.",
    why: "A relation is the pose of one frame in another (`ᴮT_A`); the pose of a frame in itself is always the identity.",
    example: "GRAPH:\n  Transport : Glasplatte -> Glasplatte",
    fix: "Point the edge at the reference frame (`Glasplatte -> Welt`).");
code!(DUPLICATE_EDGE, "CP1102", "duplicate-edge", Warning,
    "Two relations connect the same two frames.",
    why: "Both describe the same transform (one of them inverted); their constraints must then hold together, which is better written as one relation joined with `AND`.",
    example: "GRAPH:\n  Start : Block -> Welt\n  Ziel  : Block -> Welt",
    fix: "Merge the two relations.");
code!(FRAME_NOT_CONNECTED, "CP1103", "frame-not-connected", Error,
    "A frame is connected neither to the world nor to anything the cell places.",
    why: "Its pose can never be computed: no chain of relations leads to the world, an effector (fixed robot base), an object (placed by the cell) or a named frame of the cell.",
    example: "GRAPH:\n  FRAME A, B\n  R1 : A -> B\n  R2 : B -> A",
    fix: "Connect the frames to the world or to an object by a relation.");
code!(CLOSED_CHAIN, "CP1104", "closed-chain", Info,
    "The graph has a cycle: a closed kinematic chain.",
    why: "Cycles are legal and expected in cooperation (thesis 4.2, Abb. 17): the transforms around a cycle must compose to the identity at every t, which is what the planner keeps true. The world-fixed base of each manipulator closes chains through `Welt` (the arm is an implicit edge `Welt -> effector`).",
    example: "GRAPH:\n  EFFECTOR Puma_1, Puma_2\n  OBJECT Glasplatte\n  Greifpunkt_1 : Puma_1 -> Glasplatte\n  Greifpunkt_2 : Puma_2 -> Glasplatte\n  Transport : Glasplatte -> Welt",
    fix: "Nothing to fix; `coplanc graph` draws each chain in its own colour.");
code!(UNUSED_FRAME, "CP1105", "unused-frame", Warning,
    "A declared frame takes part in no relation.",
    why: "A frame that no edge touches plays no role in the task; it is usually left over from an edit.",
    example: "GRAPH:\n  EFFECTOR Puma_1, Puma_2\n  OBJECT Stange\n  Greifpunkt : Puma_1 -> Stange",
    fix: "Remove the declaration or add the missing relation.");

// ---- CP20xx types and units ---------------------------------------------------

code!(ANGLE_WITH_POINT, "CP2001", "angle-with-point", Error,
    "`ANGLE` is applied to a point (an `ORIGIN`).",
    why: "Seed 5.2.2: angles are defined between axes and planes only; an angle with a point \"has no meaning\" (appendix B).",
    example: "ANGLE(Kamera.ORIGIN, Blickpunkt.Z_AXIS) < 10 deg",
    fix: "Use an axis or a plane (`Kamera.Z_AXIS`), or `DIST` for a point.");
code!(TORQUE_ON_TRANSLATION, "CP2002", "torque-on-translation", Error,
    "`TORQUE` is applied to a translational DOF (`TX`, `TY`, `TZ`).",
    why: "Torques act about the rotational axes; along `TX TY TZ` there are forces (LANGUAGE.md §2.3).",
    example: "Greifpunkt : TORQUE(TX) = 0 Nm",
    fix: "Write `FORCE(TX)` for a force, or `TORQUE(RX)` for the torque about X.");
code!(FORCE_ON_ROTATION, "CP2003", "force-on-rotation", Error,
    "`FORCE` is applied to a rotational DOF (`RX`, `RY`, `RZ`).",
    why: "About the rotational axes there are torques, not forces (LANGUAGE.md §2.3).",
    example: "Greifpunkt : FORCE(RZ) = 0 N",
    fix: "Write `TORQUE(RZ)`, or `FORCE(TZ)` for the force along Z.");
code!(UNIT_MISMATCH, "CP2004", "unit-mismatch", Error,
    "A unit does not fit the quantity it is attached to.",
    why: "An `Nm` on a force, `cm/s` on a rotational speed or `deg` on a distance is always a mistake: the value would be converted into the wrong quantity.",
    example: "Greifpunkt : FORCE(TX) = 0 Nm",
    fix: "Use a unit of the quantity (`N` for forces, `Nm` for torques, `deg/s` for rotational speeds, `mm` for lengths).");
code!(DIMENSION_MISMATCH, "CP2005", "dimension-mismatch", Error,
    "Two quantities of different dimensions are compared or added (a length with an angle, a speed with a force).",
    why: "Such a comparison has no meaning in any unit.",
    example: "Anfahren : TX(t) < RZ(t)",
    fix: "Compare like with like, or convert explicitly.");
code!(VECTOR_COMPARED_WITH_REAL, "CP2006", "vector-compared-with-real", Error,
    "A vector is compared with a real number.",
    why: "Comparisons relate reals (LANGUAGE.md §2.3); a vector has three components. The thesis's vector constraints compare dot products (`A.Z_VECTOR · B.Z_VECTOR = -1`).",
    example: "Lage : Z_VECTOR = 1",
    fix: "Compare a component or a dot product (`Z_VECTOR * (0, 0, 1) = 1`).");
code!(BAD_TIME_ARGUMENT, "CP2007", "bad-time-argument", Error,
    "A DOF selector has a time argument other than `t`, `0` or `1`.",
    why: "Formal time is only named as `t` (all times), `0` (start) and `1` (end); other moments are not part of the language (thesis 5.2.1).",
    example: "Transport : TZ(0.5) = 100",
    fix: "Write `TZ(t)`, `TZ(0)` or `TZ(1)`.");
code!(UNQUALIFIED_IN_GLOBAL, "CP2008", "unqualified-selector-in-global", Error,
    "A DOF or relation selector in the `GLOBAL_CONSTRAINT` has no relation or frame.",
    why: "The global constraint ties several relations together; an unqualified `TZ` would not say which one is meant (LANGUAGE.md §2.3).",
    example: "GLOBAL_CONSTRAINT:\n  TZ(t) > 100",
    fix: "Qualify it: `Haltepunkt.TZ(t)`.");
code!(QUALIFIED_IN_RELATION, "CP2009", "qualified-selector-where-meaningless", Error,
    "A selector is qualified by a relation or frame where the qualifier means nothing.",
    why: "Inside a relation, `TX … RZ`, `FORCE`, `SPEED` and `DURATION` refer to that relation; a qualified DOF selector of another relation belongs in the `GLOBAL_CONSTRAINT`, and sensor or real-time selectors take no qualifier at all.",
    example: "Haltepunkt : Einführen.TZ(t) = 0",
    fix: "Drop the qualifier, or move the constraint to `GLOBAL_CONSTRAINT`.");
code!(UNKNOWN_SELECTOR, "CP2010", "unknown-selector", Error,
    "A selector, member or function name is not part of the language.",
    why: "Only the selectors and functions of LANGUAGE.md §2.3 exist (`TX … RZ`, `ORIGIN`, `X_AXIS`, `XY_PLANE`, `DIST`, `ANGLE`, `SQRT`, …); the thesis's print `Kamera.Z_KOORD` is an example.",
    example: "Kameraposition : Kamera.Z_KOORD > 0",
    fix: "Use the suggested selector.");
code!(TRACK_WITHOUT_MODEL, "CP2011", "track-without-model", Error,
    "`TRACK` is used in a relation that is not attached to a model path.",
    why: "`TRACK(dof)` makes a DOF follow the geometric model (thesis 5.5.2): the relation's reference (or its positioned frame) must be a model frame, i.e. the frame of an interpolated or time-dependent relation.",
    example: "GRAPH:\n  Entgraten : Taskframe -> Werkstück\nRELATIONS:\n  Entgraten : TRACK(TY)",
    fix: "Add a model frame with its path (`Entgratbahn : Modellframe -> Werkstück` interpolated) and relate the task frame to it.");
code!(TYPE_MISMATCH, "CP2012", "type-mismatch", Error,
    "An operand has the wrong type for its operator or function.",
    why: "LANGUAGE.md §2.3 types every expression: `DIST` takes points, axes or planes, `SQRT` a real, `×` two vectors, … .",
    example: "Kameraposition : DIST(Kamera.ORIGIN, 5) < 30 cm",
    fix: "Use an operand of the expected type (the message names it).");
code!(WRONG_ARGUMENT_COUNT, "CP2013", "wrong-argument-count", Error,
    "A function or selector has the wrong number of arguments.",
    why: "`DIST` and `ANGLE` take two frame components, `SQRT` and the other functions one real, `FORCE`/`TORQUE` one DOF.",
    example: "Kameraposition : DIST(Kamera.ORIGIN) < 30 cm",
    fix: "Give the expected arguments.");
code!(MOTION_IN_CONDITION, "CP2014", "motion-in-condition", Error,
    "A pose, interpolation or `TRACK` appears in a termination condition or the global constraint.",
    why: "Single termination conditions are geometric, force/torque or real-time conditions (LANGUAGE.md §2.4), and the global constraint relates selectors of several relations; a START/GOAL/FIXED pose, an interpolation or TRACK describes a relation's motion and belongs to the relation itself.",
    example: "    TERMINATION:\n      Angekommen : GOAL : (0, 0, 0, 0, 0, 0)",
    fix: "Compare selectors instead (`TZ(t) < 1`), or move the pose into the relation's constraint.");
code!(SELECTOR_AS_VALUE, "CP2015", "frame-used-as-value", Error,
    "A frame or relation name is used as a number.",
    why: "Frames and relations are not reals; their components are selected with `.ORIGIN`, `.Z_AXIS`, `.TZ(t)`, … .",
    example: "Transport : TZ > Glasplatte",
    fix: "Select a component (`Glasplatte.ORIGIN * (0, 0, 1)`).");

// ---- CP30xx consistency -------------------------------------------------------

code!(VALUE_CONTRADICTS_START, "CP3001", "value-contradicts-start", Error,
    "A value or range constraint of a DOF contradicts the relation's START pose.",
    why: "Seed 6.6.6: a value constraint fixes the DOF for every t, including t = 0; if START says otherwise the task is inconsistent and no start configuration exists.",
    example: "Transport :\n    START : (94, -112, 1000, 0, 0, 0) AND\n    TZ = 1027",
    fix: "Make START agree with the constraint (or the constraint with START).");
code!(VALUE_CONTRADICTS_GOAL, "CP3002", "value-contradicts-goal", Error,
    "A value or range constraint of a DOF contradicts the relation's GOAL pose.",
    why: "Seed 6.6.6: the goal must satisfy every value constraint; otherwise the goal space is empty.",
    example: "Transport :\n    START : (94, -112, 1027, 0, 0, 0) AND\n    GOAL : (94, 900, 900, 0, 0, 0) AND\n    TZ = 1027",
    fix: "Make GOAL agree with the constraint.");
code!(CONTRADICTORY_VALUES, "CP3003", "contradictory-values", Error,
    "The same quantity is given two different values in one conjunction.",
    why: "`TZ = 5 AND TZ = 6` can never hold.",
    example: "Transport : TZ = 1027 AND TZ(t) = 1000",
    fix: "Remove one of them.");
code!(EMPTY_RANGE, "CP3004", "empty-range", Error,
    "The constraints on a quantity leave no value (an empty interval).",
    why: "Interval reasoning across `AND`: `DIST(…) > 30 AND DIST(…) < 20`, `TX IN [5, 3]` can never hold, so the relation has no admissible transform (or the termination condition never fires). Bounds that only a quantity's domain (a distance ≥ 0, an `ANGLE` in 0°–180°) makes empty are CP3015.",
    example: "Kameraposition : DIST(Kamera.ORIGIN, Blickpunkt.ORIGIN) > 30 cm AND DIST(Kamera.ORIGIN, Blickpunkt.ORIGIN) < 20 cm",
    fix: "Correct the bounds.");
code!(CONFLICTING_CONTROL, "CP3005", "conflicting-control", Error,
    "One DOF is both force-controlled and velocity-controlled, or also tracked.",
    why: "In De Schutter's compliance frame (thesis 3.3, 5.5.2) each DOF is controlled in one way: by a force/torque set-point, by a speed, or by following the model (`TRACK`).",
    example: "Einsetzen : FORCE(TZ) = 2 N AND SPEED(TZ) = v mm/s",
    fix: "Choose one control mode per DOF.");
code!(DUPLICATE_START, "CP3006", "duplicate-start", Error,
    "A relation has two START poses.",
    why: "A relation has exactly one transform at t = 0.",
    example: "Transport : START : (0, 0, 0, 0, 0, 0) AND START : (1, 0, 0, 0, 0, 0)",
    fix: "Remove one.");
code!(DUPLICATE_GOAL, "CP3007", "duplicate-goal", Error,
    "A relation has two GOAL poses.",
    why: "A relation has exactly one transform at t = 1.",
    example: "Transport : GOAL : (0, 0, 0, 0, 0, 0) AND GOAL : (1, 0, 0, 0, 0, 0)",
    fix: "Remove one.");
code!(FIXED_WITH_START_OR_GOAL, "CP3008", "fixed-with-start-or-goal", Error,
    "A FIXED transform is combined with START, GOAL, an interpolation or a second FIXED.",
    why: "FIXED already gives the transform for every t (thesis 5.3.1); a START or GOAL is either redundant or contradicts it.",
    example: "Greifpunkt : FIXED : (0, 0, 0, 0, 0, 0) AND START : (0, 0, 0, 0, 0, 0)",
    fix: "Keep FIXED alone, or replace it by START/GOAL.");
code!(INTERPOLATION_START_MISMATCH, "CP3009", "interpolation-start-mismatch", Error,
    "The first pose of an interpolation differs from the relation's START (or a second interpolation is given).",
    why: "The interpolation prescribes the transform from t = 0; a different START contradicts it.",
    example: "Bahn :\n    START : (0, 0, 0, 0, 0, 0) AND\n    LINEAR_INTERPOLATED (10, 0, 0, 0, 0, 0), (20, 0, 0, 0, 0, 0) END_INTERPOLATED",
    fix: "Start the interpolation at the START pose, or drop START.");
code!(FIXED_CYCLE_NOT_CLOSED, "CP3010", "fixed-cycle-not-closed", Error,
    "A cycle of fixed transforms does not compose to the identity.",
    why: "Around a closed chain of FIXED relations (and the cell's fixed named frames) the transforms must multiply to the identity; beyond 0.01 mm / 0.001° the chain cannot be closed by any motion.",
    example: "GRAPH:\n  A : Taskframe -> Bolzen\n  B : Taskframe -> Bolzen_Kopf\n  C : Bolzen_Kopf -> Bolzen",
    fix: "Correct one of the transforms (the message gives the residual).");
code!(OVERALL_NEVER_TRUE, "CP3011", "termination-never-true", Warning,
    "An overall termination condition can never be true.",
    why: "It is a contradiction of its single conditions (`A AND NOT A`); the task can never end with this result.",
    example: "TERMINATION_CONDITIONS:\n  FEHLER : STEHT_AN AND NOT STEHT_AN",
    fix: "Correct the formula.");
code!(OVERALL_ALWAYS_TRUE, "CP3012", "termination-always-true", Error,
    "An overall termination condition is always true.",
    why: "A tautology (`A OR NOT A`) fires at t = 0: the task would end before it starts.",
    example: "TERMINATION_CONDITIONS:\n  FERTIG : STEHT_AN OR NOT STEHT_AN",
    fix: "Correct the formula.");
code!(UNUSED_TERMINATION, "CP3013", "unused-termination", Warning,
    "A single termination condition is used by no overall condition.",
    why: "LANGUAGE.md §2.4: single conditions only end the task through an overall condition; an unused one is monitored for nothing.",
    example: "    TERMINATION:\n      STEHT_AN : FORCE(TZ) < -F N\nTERMINATION_CONDITIONS:\n  FERTIG : T = 1",
    fix: "Use it in an overall condition (`FERTIG : STEHT_AN OR (T = 1)`) or remove it.");
code!(VALUE_CONTRADICTS_FIXED, "CP3014", "value-contradicts-fixed", Error,
    "A value or range constraint of a DOF contradicts the relation's FIXED transform.",
    why: "FIXED gives the transform for every t; a value constraint on the same DOF must agree with it.",
    example: "Greifpunkt : FIXED : (0, 0, 0, 0, 0, 0) AND TZ = 5",
    fix: "Remove the value constraint or correct the transform.");

// CP3015–CP3021: domains of magnitudes, poses against the constraints at
// their time, one transform defined twice.

code!(OUTSIDE_DOMAIN, "CP3015", "outside-domain", Error,
    "A magnitude is compared with values outside its domain.",
    why: "Some quantities cannot take every real value: `DURATION` is positive; `SPEED` and `ACCELERATION` without a DOF are magnitudes (≥ 0; with a DOF they are signed); `DIST` and `SQRT` are ≥ 0; `ANGLE` lies in 0°–180° between two axes and in 0°–90° when a plane is involved (appendix B). A constraint that only the domain makes empty can never hold.",
    example: "Transport : START : (0, 0, 0, 0, 0, 0) AND DURATION < 0 s",
    fix: "Correct the bound (the message names the domain), or compare the signed quantity (`SPEED(TX)`) instead of the magnitude.");
code!(SPEED_ZERO_BUT_MOVING, "CP3016", "speed-zero-but-moving", Error,
    "The speed of a relation's origin is held at 0 although its poses (or a function of t) put the origin at different places.",
    why: "`SPEED` without a DOF is the magnitude of the origin's velocity; `SPEED = 0` (or `<= 0`) keeps the origin still for every t, so it cannot get from the START position to the GOAL, through the support poses, or along a translational DOF that is a function of t.",
    example: "Transport :\n    START : (0, 0, 0, 0, 0, 0) AND\n    GOAL : (500, 0, 0, 0, 0, 0) AND\n    SPEED = 0 mm/s",
    fix: "Give a positive speed, or make the poses share their position.");
code!(CONSTRAINT_CONTRADICTS_SUPPORT, "CP3017", "constraint-contradicts-support-pose", Error,
    "A support pose of an interpolation violates a constraint of its relation at its time.",
    why: "The support poses of an interpolation are reached at t = i / (n − 1); a constraint of the relation holds at every t (a function of t evaluated at that t), so each support pose must satisfy it.",
    example: "Bahn :\n    LINEAR_INTERPOLATED (0, 0, 0, 0, 0, 0), (100, 0, 50, 0, 0, 0) END_INTERPOLATED AND\n    TZ(t) = 0",
    fix: "Move the support pose onto the constraint, or relax the constraint.");
code!(GLOBAL_CONTRADICTS_POSE, "CP3018", "global-contradicts-pose", Error,
    "A pose that the task fixes at some t violates the global constraint at that t.",
    why: "The global constraint holds at every t. START (t = 0), GOAL (t = 1), FIXED (every t) and the support poses of an interpolation (t = i / (n − 1)) fix the selectors `R.TZ(t)` of their relation, and a chain of such transforms from the world fixes `F.TX`–`F.TZ` of a frame; evaluated there the constraint must hold.",
    example: "Transport : START : (0, 0, 100, 0, 0, 0)\nGLOBAL_CONSTRAINT:\n  Transport.TZ(t) >= 200",
    fix: "Change the pose or the global constraint so that they agree at that t.");
code!(TRANSFORM_DEFINED_TWICE, "CP3019", "transform-defined-twice", Error,
    "Two relations, or two paths through the graph, fix the same transform at t = 0 or t = 1 with different values.",
    why: "Parallel relations and closed chains of determined transforms (FIXED, START at t = 0, GOAL at t = 1, support poses, six value constraints) each give the pose of one frame in another; around a cycle they must compose to the identity. Beyond 0.01 mm / 0.001° the two definitions contradict each other (cycles of FIXED transforms alone are CP3010).",
    example: "GRAPH:\n  Transport : Glasplatte -> Welt\n  Ablage : Glasplatte -> Welt\nRELATIONS:\n  Transport : START : (0, 0, 100, 0, 0, 0)\n  Ablage : START : (0, 0, 150, 0, 0, 0)",
    fix: "Make the definitions agree (the message gives the difference), or drop one of them.");
code!(INTERPOLATION_GOAL_MISMATCH, "CP3020", "interpolation-goal-mismatch", Error,
    "The last pose of an interpolation differs from the relation's GOAL.",
    why: "The interpolation reaches its last support pose at t = 1, where GOAL also gives the transform; two different values contradict each other.",
    example: "Bahn :\n    GOAL : (20, 0, 0, 0, 0, 0) AND\n    LINEAR_INTERPOLATED (0, 0, 0, 0, 0, 0), (10, 0, 0, 0, 0, 0) END_INTERPOLATED",
    fix: "End the interpolation at the GOAL pose, or drop GOAL.");
code!(CONSTRAINT_CONTRADICTS_CHAIN, "CP3021", "constraint-contradicts-chain", Error,
    "A relation's constraint fails for the transform that a chain of other relations gives it at t = 0 or t = 1.",
    why: "A relation without a pose of its own at t = 0 (or t = 1) is still fixed there when its two frames are joined by a chain of transforms the task determines (FIXED, START, GOAL, support poses, the cell's named frames); its constraints hold at every t, so that transform must satisfy them. Only the translational DOF of a composed transform are compared.",
    example: "GRAPH:\n  Transport : Glasplatte -> Welt\n  Hoehe : Glasplatte -> Welt\nRELATIONS:\n  Transport : START : (0, 0, 100, 0, 0, 0)\n  Hoehe : TZ >= 500",
    fix: "Correct the poses of the chain or the relation's constraint.");

// ---- CP5001 plannability ------------------------------------------------------

code!(NOT_PLANNABLE, "CP5001", "not-plannable", Info,
    "The task is outside the class the planner plans (LANGUAGE.md §3).",
    why: "The planner of thesis chapter 6 needs one or two manipulators as effectors (a manipulator of the cell the task does not name is idle), one object with exactly one START relative to the world (and no other object that moves against the world, which the planner would leave where it is), and effector chains that are determined for every t (fully, or held at a START by force set-points). Each reason points at the constraint that breaks the class and names its DOF. This is the structural verdict; for a task inside the class `coplanc check` then builds the planning problem as `coplanc plan` does (`CP5005`, `CP5002`, `CP5003`). The task is still valid (it can be executed as a program); this becomes an error only when a plan is asked for (`coplanc build`).",
    example: "GRAPH:\n  EFFECTOR Puma_1\n  OBJECT Objekt\n  Kante : Puma_1 -> Objekt",
    fix: "Nothing to fix for checking. To plan the task, meet the requirement named in the message.");

/// Every semantic code, in order.
pub const ALL: &[CodeInfo] = &[
    UNDEFINED_FRAME,
    DUPLICATE_FRAME,
    RELATION_NOT_AN_EDGE,
    DUPLICATE_RELATION,
    EDGE_NOT_DESCRIBED,
    UNDEFINED_TERMINATION,
    DUPLICATE_TERMINATION,
    DUPLICATE_OVERALL,
    REAL_VARIABLE,
    UNKNOWN_ENVIRONMENT,
    UNKNOWN_MANIPULATOR,
    UNKNOWN_OBJECT,
    UNKNOWN_NAMED_FRAME,
    WORLD_DECLARED_AS,
    NAME_OF_ANOTHER_KIND,
    SELF_LOOP,
    DUPLICATE_EDGE,
    FRAME_NOT_CONNECTED,
    CLOSED_CHAIN,
    UNUSED_FRAME,
    ANGLE_WITH_POINT,
    TORQUE_ON_TRANSLATION,
    FORCE_ON_ROTATION,
    UNIT_MISMATCH,
    DIMENSION_MISMATCH,
    VECTOR_COMPARED_WITH_REAL,
    BAD_TIME_ARGUMENT,
    UNQUALIFIED_IN_GLOBAL,
    QUALIFIED_IN_RELATION,
    UNKNOWN_SELECTOR,
    TRACK_WITHOUT_MODEL,
    TYPE_MISMATCH,
    WRONG_ARGUMENT_COUNT,
    MOTION_IN_CONDITION,
    SELECTOR_AS_VALUE,
    VALUE_CONTRADICTS_START,
    VALUE_CONTRADICTS_GOAL,
    CONTRADICTORY_VALUES,
    EMPTY_RANGE,
    CONFLICTING_CONTROL,
    DUPLICATE_START,
    DUPLICATE_GOAL,
    FIXED_WITH_START_OR_GOAL,
    INTERPOLATION_START_MISMATCH,
    FIXED_CYCLE_NOT_CLOSED,
    OVERALL_NEVER_TRUE,
    OVERALL_ALWAYS_TRUE,
    UNUSED_TERMINATION,
    VALUE_CONTRADICTS_FIXED,
    OUTSIDE_DOMAIN,
    SPEED_ZERO_BUT_MOVING,
    CONSTRAINT_CONTRADICTS_SUPPORT,
    GLOBAL_CONTRADICTS_POSE,
    TRANSFORM_DEFINED_TWICE,
    INTERPOLATION_GOAL_MISMATCH,
    CONSTRAINT_CONTRADICTS_CHAIN,
    NOT_PLANNABLE,
];

/// A diagnostic of `info` with its documented severity.
pub(crate) fn diag(
    info: &CodeInfo,
    span: coplan_diagnostics::Span,
    message: impl Into<String>,
) -> coplan_diagnostics::Diagnostic {
    coplan_diagnostics::Diagnostic::new(info.code, info.severity, span, message)
}
