//! A generated large task for the sync benchmark and tests: a star of
//! auxiliary frames around the world, each with a relation that has START,
//! value and range constraints, an interpolation and a termination list;
//! the object relation is TRANSPORT's, whose START and GOAL the planner accepts.

/// A task of at least `bytes` bytes that checks without errors against
/// `Zwei_Pumas`.
pub fn large_task(bytes: usize) -> String {
    let mut out = String::from(
        "# generated for the sync benchmark\nTASK: Gross\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  EFFECTOR Puma_1, Puma_2\n  OBJECT   Block\n  FRAME    Welt\n  Griff_1 : Puma_1 -> Block\n  Griff_2 : Puma_2 -> Block\n  Weg : Block -> Welt\n",
    );
    let relation = |i: usize| {
        format!(
            "  R_{i} :\n    START : ({i}, 10.5, 30, 0, 0, 0) AND\n    TZ = 30 AND\n    RX IN [-10, 10] AND\n    LINEAR_INTERPOLATED :\n      ({i}, 10.5, 30, 0, 0, 0),\n      (60, 10, 30, 0, -90, 0)\n    END_INTERPOLATED\n"
        )
    };
    let per = relation(0).len() + 38;
    let count = bytes / per + 1;
    for i in 0..count {
        out.push_str(&format!("  FRAME F_{i}\n"));
    }
    for i in 0..count {
        out.push_str(&format!("  R_{i} : F_{i} -> Welt\n"));
    }
    out.push_str("RELATIONS:\n  Griff_1 : FIXED : (320, -5, 58, 174, 1, 22)\n  Griff_2 : FIXED : (-255, 35, 60, 174, 1, 22)\n  Weg :\n    START : (94, -112, 1027, 0, 0, 0) AND\n    GOAL : (94, 900, 1027, 0, 0, 0)\n");
    for i in 0..count {
        out.push_str(&relation(i));
    }
    out
}
