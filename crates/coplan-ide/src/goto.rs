//! Go to definition across files: inside the task (as
//! [`definition`](crate::definition)), and into the cell file for the
//! ENVIRONMENT name and for frames the cell defines (a manipulator, an
//! object, a named frame of a cell body).

use coplan_diagnostics::Span;

use super::cell_file::{CellFile, cell_file};
use super::{Document, NameKind};

/// Where a definition is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Target {
    /// In the document itself.
    Task(Span),
    /// In the task's cell file (`span` in the file's text).
    Cell {
        /// The cell file.
        file: CellFile,
        /// The entry (empty at the start for the ENVIRONMENT name).
        span: Span,
    },
}

/// The definition of the name at `offset`. The ENVIRONMENT name goes to its
/// cell file; a frame's use goes to its declaration in the task, and the
/// declaration itself (or a use of a frame the task does not declare, such
/// as a named frame) to the frame's entry in the cell; every other name as
/// [`definition`](crate::definition).
pub fn goto_definition(doc: &Document, offset: usize) -> Option<Target> {
    let occ = doc.index.at(doc.clamp(offset))?;
    match occ.kind {
        NameKind::Environment => cell_file(doc).map(|file| Target::Cell {
            file,
            span: Span::empty(0),
        }),
        NameKind::Frame if occ.definition.is_none_or(|d| d == occ.span) => {
            cell_entry(doc, &occ.name).or(occ.definition.map(Target::Task))
        }
        _ => super::definition(doc, offset).map(Target::Task),
    }
}

/// The cell entry of the task frame `name`.
fn cell_entry(doc: &Document, name: &str) -> Option<Target> {
    let ir = doc.analysis.ir.as_ref()?;
    let role = &ir.frames[ir.frame_id(name)?].role;
    let file = cell_file(doc)?;
    let span = file.entry_of(name, role)?;
    Some(Target::Cell { file, span })
}
