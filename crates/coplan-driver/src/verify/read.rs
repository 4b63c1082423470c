//! Reading the program files back: the JSON replay file (the program model),
//! the CSV joint stream (with its `phase,guard` columns checked against the
//! program's phases) and the RAIL program, each into [`PositionSample`]s.

use coplan_codegen as cg;

use super::VerifyError;

/// One sample: time and positions per robot.
#[derive(Clone, Debug, PartialEq)]
pub struct PositionSample {
    /// Time (s).
    pub time_s: f64,
    /// Positions per robot (rad).
    pub positions_rad: Vec<Vec<f64>>,
}

/// Reads a JSON replay file.
pub fn read_program_json(text: &str) -> Result<cg::ControllerProgram, VerifyError> {
    let v: serde_json::Value =
        serde_json::from_str(text).map_err(|e| VerifyError::Json(e.to_string()))?;
    if v.get("format").and_then(|f| f.as_str()) != Some(cg::JSON_FORMAT) {
        return Err(VerifyError::Json(format!(
            "the `format` field is not `{}`",
            cg::JSON_FORMAT
        )));
    }
    let p = v
        .get("program")
        .ok_or_else(|| VerifyError::Json("no `program` field".into()))?;
    serde_json::from_value(p.clone()).map_err(|e| VerifyError::Json(e.to_string()))
}

/// Reads a CSV joint stream of `program` (columns must be its joints).
pub fn read_csv(
    text: &str,
    program: &cg::ControllerProgram,
    degrees: bool,
) -> Result<Vec<PositionSample>, VerifyError> {
    let mut lines = text.lines();
    let header = lines.next().ok_or(VerifyError::Csv {
        line: 1,
        message: "empty file".into(),
    })?;
    let mut expected = vec!["time_s".to_string()];
    for r in &program.robots {
        for j in &r.joints {
            expected.push(format!("{}.{}", r.name, j.name));
        }
    }
    let phased = !program.phases.is_empty();
    if phased {
        expected.extend(["phase".to_string(), "guard".to_string()]);
    }
    let got: Vec<&str> = header.split(',').collect();
    if got != expected {
        return Err(VerifyError::Csv {
            line: 1,
            message: format!("the header is not the program's `{}`", expected.join(",")),
        });
    }
    let scale = if degrees {
        std::f64::consts::PI / 180.0
    } else {
        1.0
    };
    if !text.ends_with('\n') {
        return Err(VerifyError::Csv {
            line: text.lines().count(),
            message: "the file ends inside a row (every row ends with a line end): it is cut short"
                .into(),
        });
    }
    let mut out = Vec::new();
    for (k, l) in lines.enumerate() {
        if l.trim().is_empty() {
            continue;
        }
        let values: Result<Vec<f64>, _> = l.split(',').map(|x| x.trim().parse::<f64>()).collect();
        let values = values.map_err(|e| VerifyError::Csv {
            line: k + 2,
            message: format!("not a number: {e}"),
        })?;
        if values.len() != expected.len() || values.iter().any(|v| !v.is_finite()) {
            return Err(VerifyError::Csv {
                line: k + 2,
                message: format!("expected {} finite numbers", expected.len()),
            });
        }
        if phased {
            check_phase_columns(program, out.len(), &values[values.len() - 2..], k + 2)?;
        }
        let mut positions = Vec::new();
        let mut i = 1;
        for r in &program.robots {
            positions.push(
                values[i..i + r.joints.len()]
                    .iter()
                    .map(|v| v * scale)
                    .collect(),
            );
            i += r.joints.len();
        }
        out.push(PositionSample {
            time_s: values[0],
            positions_rad: positions,
        });
    }
    Ok(out)
}

/// The `phase,guard` cells of the row of sample `k` (at `line`) must be the
/// program's: the index of the sample's phase, and `1` in a guarded one.
fn check_phase_columns(
    program: &cg::ControllerProgram,
    k: usize,
    cells: &[f64],
    line: usize,
) -> Result<(), VerifyError> {
    let phase = program.phase_of_sample(k);
    let guard = phase.is_some_and(|i| program.phases[i].is_guarded());
    let want = [phase.map_or(-1.0, |i| i as f64), f64::from(u8::from(guard))];
    if cells != want {
        return Err(VerifyError::Csv {
            line,
            message: format!(
                "phase {}, guard {}: the JSON's sample {k} is in phase {}, guard {}",
                cells[0], cells[1], want[0], want[1]
            ),
        });
    }
    Ok(())
}

/// The samples of the program itself.
pub fn program_samples(program: &cg::ControllerProgram) -> Vec<PositionSample> {
    program
        .trajectory
        .samples
        .iter()
        .map(|s| PositionSample {
            time_s: s.time_s,
            positions_rad: s.positions_rad.clone(),
        })
        .collect()
}

/// Parses a RAIL program back (`coplan_codegen::rail::parse`) and compares
/// its paths point by point with the CSV joint stream of the same program
/// (radians): the same times and positions, robot `i` in group `i + 1`.
/// Returns the number of samples compared.
pub fn rail_matches_csv(
    rail: &str,
    csv: &str,
    program: &cg::ControllerProgram,
) -> Result<usize, String> {
    let parsed =
        cg::rail::parse(rail).map_err(|e| format!("the RAIL program does not parse: {e}"))?;
    let rows = read_csv(csv, program, false).map_err(|e| e.to_string())?;
    for (i, _) in program.robots.iter().enumerate() {
        let path = parsed
            .paths
            .iter()
            .find(|p| p.group == i + 1)
            .ok_or_else(|| format!("no path in group {}", i + 1))?;
        if path.points.len() != rows.len() {
            return Err(format!(
                "group {}: {} points, the CSV has {} rows",
                i + 1,
                path.points.len(),
                rows.len()
            ));
        }
        for (k, (p, r)) in path.points.iter().zip(&rows).enumerate() {
            if p.time_s != r.time_s || p.positions_rad != r.positions_rad[i] {
                return Err(format!(
                    "group {}: point {k} differs from CSV row {}",
                    i + 1,
                    k + 2
                ));
            }
        }
    }
    Ok(rows.len())
}
