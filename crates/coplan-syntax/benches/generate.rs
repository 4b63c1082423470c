//! The generated task of the parser benchmark.

/// A task of at least `lines` lines: a graph of auxiliary frames and, per
/// edge, a relation with START, a few value and range constraints, an
/// interpolation and a termination list.
#[allow(dead_code)]
pub fn generated_task(lines: usize) -> String {
    let relations = lines / 13 + 1;
    let mut out = String::from(
        "# generated for the parser benchmark\nTASK: Gross\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  EFFECTOR Puma_1, Puma_2\n  OBJECT   Platte\n",
    );
    for i in 0..relations {
        out.push_str(&format!("  R_{i} : F_{i} -> Platte\n"));
    }
    out.push_str("RELATIONS:\n");
    for i in 0..relations {
        out.push_str(&format!(
            "  R_{i} :\n    START : ({i}, -450.5, 100, 0, 0, 90) AND\n    TZ = 1027 + {i} * 2 AND\n    RX IN [-10, 10] AND\n    DIST(F_{i}.ORIGIN, Welt.XY_PLANE) > 20 cm AND\n    SPEED(TZ) <= v mm/s AND\n    LINEAR_INTERPOLATED :\n      (0, 10, 30, 0, 0, 0),\n      (60, 10, 30, 0, -90, 0)\n    END_INTERPOLATED\n    TERMINATION:\n      STOP_{i} : FORCE(TZ) < -F N\n"
        ));
    }
    out.push_str("TERMINATION_CONDITIONS:\n  FERTIG : STOP_0 OR (T = 1)\n");
    out
}
