//! CSV joint stream: `time_s,<robot>.<joint>,…`, one row per controller
//! sample; a program with phases adds `phase,guard`.

use askama::Template;

use crate::{CodegenError, ControllerProgram, fmt_number, render_error};

/// The angle unit of the CSV columns.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum AngleUnit {
    /// Radians (the default; SI).
    #[default]
    Radians,
    /// Degrees.
    Degrees,
}

/// Options of [`emit_csv`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CsvOptions {
    /// Unit of the joint columns; the header is the same for both.
    pub angle_unit: AngleUnit,
}

#[derive(Template)]
#[template(path = "csv/joints.csv", escape = "none")]
struct CsvView {
    header: String,
    rows: Vec<String>,
}

/// The joint stream: a header `time_s,<robot>.<joint>,…` (robots in program
/// order, joints in robot order), then one row per sample with the time (s)
/// and the joint positions (rad, or degrees), [`crate::DECIMALS`] decimals, `\n` line ends.
/// A program with phases has two more columns, `phase` (the index of the
/// sample's phase in [`ControllerProgram::phases`]) and `guard` (`1` in a
/// guarded move, else `0`).
pub fn emit_csv(program: &ControllerProgram, options: &CsvOptions) -> Result<String, CodegenError> {
    program.validate()?;
    let mut header = String::from("time_s");
    for r in &program.robots {
        for j in &r.joints {
            header.push(',');
            header.push_str(&r.name);
            header.push('.');
            header.push_str(&j.name);
        }
    }
    let phased = !program.phases.is_empty();
    if phased {
        header.push_str(",phase,guard");
    }
    let factor = match options.angle_unit {
        AngleUnit::Radians => 1.0,
        AngleUnit::Degrees => 180.0 / std::f64::consts::PI,
    };
    let rows = program
        .trajectory
        .samples
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let mut row = fmt_number(s.time_s);
            for q in s.positions_rad.iter().flatten() {
                row.push(',');
                row.push_str(&fmt_number(q * factor));
            }
            if phased {
                row.push_str(&phase_columns(program, k));
            }
            row
        })
        .collect();
    CsvView { header, rows }
        .render()
        .map_err(render_error("CSV"))
}

/// The `,phase,guard` cells of sample `k`.
fn phase_columns(program: &ControllerProgram, k: usize) -> String {
    let phase = program.phase_of_sample(k).unwrap_or(0);
    let guard = program.phases.get(phase).is_some_and(|p| p.is_guarded());
    format!(",{phase},{}", u8::from(guard))
}
