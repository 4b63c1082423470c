//! The cell file of a task's ENVIRONMENT, found through the same cell search
//! path as `check` (the task's directory and its `coplan.toml`, then the
//! shipped cells), with the places of its entries: what document links and
//! go-to-definition into the cell read.

use std::path::{Path, PathBuf};

use coplan_diagnostics::Span;
use coplan_sema::ir::FrameRole;
use coplan_world::{CellEntryKind, CellEntrySpan, CellSearchPath};

use super::Document;

/// The search path `check` uses for a task at `path`: `search` extended by
/// the task's directory (or its `coplan.toml`); `search` itself when the
/// task has no path or its project file is broken.
pub(crate) fn task_search_path(path: Option<&Path>, search: &CellSearchPath) -> CellSearchPath {
    let Some(dir) = path.and_then(Path::parent) else {
        return search.clone();
    };
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    search
        .clone()
        .discover_from(dir)
        .unwrap_or_else(|_| search.clone())
}

/// A task's cell file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CellFile {
    /// The ENVIRONMENT name.
    pub name: String,
    /// The file; `None` for a cell shipped inside coplan (its text is here,
    /// a client needs a copy to show it).
    pub path: Option<PathBuf>,
    /// The file's text.
    pub text: String,
    entries: Vec<CellEntrySpan>,
}

impl CellFile {
    /// The span of the cell's entry for a task frame of role `role` named
    /// `frame`: a robot's or object's name, a named frame's pose.
    pub(crate) fn entry_of(&self, frame: &str, role: &FrameRole) -> Option<Span> {
        let found = match role {
            FrameRole::Effector { manipulator } => {
                self.find(CellEntryKind::Robot, manipulator, None)
            }
            FrameRole::Object { cell_object } => {
                self.find(CellEntryKind::Object, cell_object, None)
            }
            FrameRole::NamedFrame { object, .. } => {
                self.find(CellEntryKind::NamedFrame, frame, object.as_deref())
            }
            FrameRole::World | FrameRole::Auxiliary => None,
        }?;
        Some(Span::new(found.span.start, found.span.end))
    }

    fn find(&self, kind: CellEntryKind, name: &str, owner: Option<&str>) -> Option<&CellEntrySpan> {
        self.entries.iter().find(|e| {
            e.kind == kind && e.name == name && (owner.is_none() || e.owner.as_deref() == owner)
        })
    }
}

/// The cell file the document's ENVIRONMENT names; `None` without an
/// ENVIRONMENT or when the search path has no such cell.
pub fn cell_file(doc: &Document) -> Option<CellFile> {
    let name = &doc.analysis.parse.ast.environment.as_ref()?.text;
    let found = doc.search.locate(name)?;
    Some(CellFile {
        name: name.clone(),
        entries: coplan_world::cell_entry_spans(&found.text),
        path: found.path,
        text: found.text,
    })
}
