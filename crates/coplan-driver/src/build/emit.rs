//! Emission: the requested formats and plots of a program, in memory.

use coplan_codegen as cg;

use super::{BuildOptions, OutputFile};

/// Emits the requested formats (and plots) of a program.
pub fn emit(
    program: &cg::ControllerProgram,
    stem: &str,
    options: &BuildOptions,
) -> Result<Vec<OutputFile>, cg::CodegenError> {
    let csv = cg::CsvOptions {
        angle_unit: if options.degrees {
            cg::AngleUnit::Degrees
        } else {
            cg::AngleUnit::Radians
        },
    };
    let mut files = Vec::new();
    for f in cg::Format::ALL {
        if options.formats.contains(&f) {
            files.push(OutputFile {
                name: format!("{stem}.{}", f.extension()),
                contents: f.emit(program, &csv)?,
            });
        }
    }
    if options.plot {
        for (i, r) in program.robots.iter().enumerate() {
            files.push(OutputFile {
                name: format!("{stem}.{}.svg", r.name),
                contents: cg::emit_svg(program, i)?,
            });
        }
    }
    Ok(files)
}
