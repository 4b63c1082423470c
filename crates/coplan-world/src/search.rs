//! The cell search path: where ENVIRONMENT names and robot references resolve.
//!
//! Lookup order: the user's directories in the order added, then the robots
//! and cells shipped inside the library. A directory `D` is laid out like the
//! repository's `robots/`:
//!
//! ```text
//! D/<Environment>.toml  or  D/cells/<Environment>.toml   a cell
//! D/<robot>/<robot>.urdf                                 a robot (`urdf = "<robot>"`)
//! ```
//!
//! A robot reference is looked up first in the directory its cell came from
//! (and that directory's parent, so `robots/cells/X.toml` finds
//! `robots/puma560/puma560.urdf`), then in the other directories, then in the
//! shipped set. Names that try to leave the search path (`..`, `/`, `\`,
//! absolute paths) are refused.
//!
//! File access goes through [`CellIo`], so a driver can route it through its
//! own IO layer; [`StdIo`] reads the real file system.

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Deserialize;

use crate::cell::{Cell, CellError, CellErrorKind, Resolve, Resolved, check_reference, load_cell};
use crate::project::ProjectVariables;

mod embedded {
    include!(concat!(env!("OUT_DIR"), "/embedded.rs"));
}

/// Read access to files, so that the caller decides where bytes come from.
pub trait CellIo: Send + Sync {
    /// The file's text, `Ok(None)` when it does not exist.
    fn read(&self, path: &Path) -> std::io::Result<Option<String>>;

    /// The text of `path`, found by searching `dir`: like [`read`](Self::read),
    /// for file systems where a path can lead out of `dir` (symbolic links)
    /// an error when it does.
    fn read_in(&self, dir: &Path, path: &Path) -> std::io::Result<Option<String>> {
        let _ = dir;
        self.read(path)
    }

    /// The files directly in `dir`, for listing the cells of a search
    /// directory; empty when `dir` does not exist. An IO that cannot list
    /// (the default) lists nothing, so only cells named explicitly are found.
    fn list(&self, dir: &Path) -> std::io::Result<Vec<PathBuf>> {
        let _ = dir;
        Ok(Vec::new())
    }
}

/// [`CellIo`] on the real file system.
#[derive(Debug, Clone, Copy, Default)]
pub struct StdIo;

impl CellIo for StdIo {
    /// Regular files of at most [`MAX_MODEL_BYTES`](crate::files::MAX_MODEL_BYTES) only.
    fn read(&self, path: &Path) -> std::io::Result<Option<String>> {
        let Some(bytes) = crate::files::read_regular_file(path, crate::files::MAX_MODEL_BYTES)?
        else {
            return Ok(None);
        };
        String::from_utf8(bytes).map(Some).map_err(|e| {
            std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("not UTF-8 text (at byte {})", e.utf8_error().valid_up_to()),
            )
        })
    }

    fn read_in(&self, dir: &Path, path: &Path) -> std::io::Result<Option<String>> {
        crate::files::check_inside(dir, path)?;
        self.read(path)
    }

    fn list(&self, dir: &Path) -> std::io::Result<Vec<PathBuf>> {
        match std::fs::read_dir(dir) {
            Ok(entries) => entries.map(|e| e.map(|e| e.path())).collect(),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(Vec::new()),
            Err(e) => Err(e),
        }
    }
}

/// Where cells and robots are looked up; see the module documentation.
#[derive(Clone)]
pub struct CellSearchPath {
    dirs: Vec<PathBuf>,
    embedded: bool,
    io: Arc<dyn CellIo>,
    variables: Option<Arc<ProjectVariables>>,
}

impl fmt::Debug for CellSearchPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("CellSearchPath")
            .field("dirs", &self.dirs)
            .field("embedded", &self.embedded)
            .finish_non_exhaustive()
    }
}

impl Default for CellSearchPath {
    fn default() -> Self {
        Self::new()
    }
}

/// The name of the project file [`CellSearchPath::discover`] looks for.
pub const PROJECT_FILE: &str = "coplan.toml";

#[derive(Deserialize)]
struct ProjectFile {
    #[serde(default)]
    cells: Option<ProjectCells>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ProjectCells {
    #[serde(default)]
    path: Vec<toml::Spanned<String>>,
    /// `false` hides the shipped cells (default `true`).
    #[serde(default)]
    builtin: Option<bool>,
}

impl CellSearchPath {
    /// Only the shipped robots and cells.
    pub fn new() -> Self {
        CellSearchPath {
            dirs: Vec::new(),
            embedded: true,
            io: Arc::new(StdIo),
            variables: None,
        }
    }

    /// Adds a directory, searched after those added before and before the
    /// shipped set (a directory already on the path stays where it is).
    pub fn with_dir(mut self, dir: impl Into<PathBuf>) -> Self {
        self.push_dir(dir.into());
        self
    }

    fn push_dir(&mut self, dir: PathBuf) {
        if !self.dirs.contains(&dir) {
            self.dirs.push(dir);
        }
    }

    /// Leaves the shipped cells and robots out (tests, sealed projects).
    pub fn without_builtin(mut self) -> Self {
        self.embedded = false;
        self
    }

    /// Routes file access through `io`.
    pub fn with_io(mut self, io: Arc<dyn CellIo>) -> Self {
        self.io = io;
        self
    }

    /// Uses `variables` as the project's `[variables]` (tests, callers without a project file).
    pub fn with_variables(mut self, variables: ProjectVariables) -> Self {
        self.variables = Some(Arc::new(variables));
        self
    }

    /// The `[variables]` of the project file [`discover`](Self::discover) found.
    pub fn project_variables(&self) -> Option<&ProjectVariables> {
        self.variables.as_deref()
    }

    /// The user directories, in search order.
    pub fn dirs(&self) -> &[PathBuf] {
        &self.dirs
    }

    /// The search path for tasks in `task_dir`: the directories listed in the
    /// nearest `coplan.toml` found in `task_dir` or one of its ancestors,
    /// `[cells] path = ["cells", "../shared/robots"]` (relative to that file),
    /// followed by the shipped set (unless `builtin = false`). Without a
    /// project file, `task_dir` itself is searched, then the shipped set.
    pub fn discover(task_dir: &Path) -> Result<Self, CellError> {
        Self::new().discover_from(task_dir)
    }

    /// [`discover`](Self::discover) with this search path's IO, appending to its directories.
    pub fn discover_from(mut self, task_dir: &Path) -> Result<Self, CellError> {
        let mut dir = Some(task_dir);
        while let Some(d) = dir {
            let file = d.join(PROJECT_FILE);
            let label = file.display().to_string();
            let text = self.io.read(&file).map_err(|e| CellError::Io {
                file: label.clone(),
                message: e.to_string(),
            })?;
            if let Some(text) = text {
                let project: ProjectFile = toml::from_str(&text).map_err(|e| {
                    let span = e.span().unwrap_or(0..0);
                    let before = text.get(..span.start).unwrap_or("");
                    let line = before.matches('\n').count() + 1;
                    let column = before
                        .rsplit('\n')
                        .next()
                        .map_or(1, |s| s.chars().count() + 1);
                    CellError::Invalid {
                        file: label.clone(),
                        line,
                        column,
                        field: "cells".to_owned(),
                        kind: CellErrorKind::BadValue,
                        message: e.message().to_owned(),
                    }
                })?;
                self.variables = ProjectVariables::parse(file.clone(), &text)?.map(Arc::new);
                if let Some(cells) = project.cells {
                    for p in cells.path {
                        self.push_dir(d.join(p.get_ref()));
                    }
                    if cells.builtin == Some(false) {
                        self.embedded = false;
                    }
                }
                return Ok(self);
            }
            dir = d.parent();
        }
        self.push_dir(task_dir.to_path_buf());
        Ok(self)
    }

    /// Loads the cell named by an ENVIRONMENT.
    pub fn load(&self, name: &str) -> Result<Cell, CellError> {
        if let Err(reason) = check_reference(name) {
            return Err(CellError::InvalidName {
                name: name.to_owned(),
                reason,
            });
        }
        if name.contains('/') || name.contains('\\') {
            return Err(CellError::InvalidName {
                name: name.to_owned(),
                reason: "an environment name must not contain `/` or `\\`",
            });
        }
        let mut searched = Vec::new();
        for (i, d, candidate) in self.candidates(name) {
            let label = candidate.display().to_string();
            searched.push(label.clone());
            let text = self.io.read_in(d, &candidate).map_err(|e| CellError::Io {
                file: label.clone(),
                message: e.to_string(),
            })?;
            if let Some(text) = text {
                let cell_dir = candidate
                    .parent()
                    .map(Path::to_path_buf)
                    .unwrap_or_default();
                let r = Resolver {
                    path: self,
                    cell_dir: Some(cell_dir),
                    first_dir: i,
                };
                return load_cell(name, &label, &text, &r);
            }
        }
        if self.embedded {
            let key = format!("cells/{name}.toml");
            searched.push("<shipped cells>".to_owned());
            if let Some(text) = embedded_file(&key) {
                let r = Resolver {
                    path: self,
                    cell_dir: None,
                    first_dir: usize::MAX,
                };
                return load_cell(name, &format!("robots/{key}"), text, &r);
            }
        }
        Err(CellError::NotFound {
            name: name.to_owned(),
            searched,
        })
    }

    /// The files a cell named `name` is looked for in, in search order, with
    /// the index of the directory each belongs to.
    fn candidates<'s>(
        &'s self,
        name: &'s str,
    ) -> impl Iterator<Item = (usize, &'s PathBuf, PathBuf)> + 's {
        self.dirs.iter().enumerate().flat_map(move |(i, d)| {
            [
                d.join(format!("{name}.toml")),
                d.join("cells").join(format!("{name}.toml")),
            ]
            .map(|c| (i, d, c))
        })
    }

    /// The text of the cell an ENVIRONMENT names, from where
    /// [`load`](Self::load) would read it (without checking it); `None`
    /// when no file has that name or the name cannot name a cell.
    pub fn locate(&self, name: &str) -> Option<CellText> {
        if check_reference(name).is_err() || name.contains('/') || name.contains('\\') {
            return None;
        }
        for (_, d, candidate) in self.candidates(name) {
            if let Ok(Some(text)) = self.io.read_in(d, &candidate) {
                return Some(CellText {
                    path: Some(candidate),
                    text,
                });
            }
        }
        let key = format!("cells/{name}.toml");
        self.embedded
            .then(|| embedded_file(&key))
            .flatten()
            .map(|text| CellText {
                path: None,
                text: text.to_owned(),
            })
    }

    /// Loads a cell from text, resolving its robots on this search path
    /// (relative files next to `file` when `file` is a real path).
    pub fn load_str(&self, name: &str, file: &str, text: &str) -> Result<Cell, CellError> {
        let cell_dir = Path::new(file).parent().map(Path::to_path_buf);
        let r = Resolver {
            path: self,
            cell_dir,
            first_dir: usize::MAX,
        };
        load_cell(name, file, text, &r)
    }

    /// The names of every cell on the path, in search order: each user
    /// directory's `*.toml` and `cells/*.toml` (sorted by name), then the
    /// shipped cells. A name appears once, where [`load`](Self::load) finds it;
    /// a directory that cannot be listed contributes nothing.
    pub fn cell_names(&self) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        for d in &self.dirs {
            for dir in [d.clone(), d.join("cells")] {
                let mut found: Vec<String> = self
                    .io
                    .list(&dir)
                    .unwrap_or_default()
                    .iter()
                    .filter(|p| p.extension().and_then(|x| x.to_str()) == Some("toml"))
                    .filter_map(|p| p.file_stem().and_then(|s| s.to_str()).map(str::to_owned))
                    .filter(|n| n != "coplan")
                    .collect();
                found.sort();
                names.extend(found);
            }
        }
        if self.embedded {
            names.extend(Self::builtin_cells().into_iter().map(str::to_owned));
        }
        let mut seen = std::collections::HashSet::new();
        names.retain(|n| seen.insert(n.clone()));
        names
    }

    /// The first cell of [`cell_names`](Self::cell_names) that loads and
    /// satisfies `wanted` (cells that do not load are passed over).
    pub fn find_cell(&self, mut wanted: impl FnMut(&Cell) -> bool) -> Option<Cell> {
        self.cell_names()
            .iter()
            .filter_map(|name| self.load(name).ok())
            .find(|cell| wanted(cell))
    }

    /// Names of the shipped cells.
    pub fn builtin_cells() -> Vec<&'static str> {
        embedded::EMBEDDED
            .iter()
            .filter_map(|(p, _)| {
                p.strip_prefix("cells/")
                    .and_then(|n| n.strip_suffix(".toml"))
            })
            .collect()
    }

    /// Text of a shipped robot URDF (`puma560`).
    pub fn builtin_urdf(reference: &str) -> Option<&'static str> {
        embedded_file(&format!("{reference}/{reference}.urdf"))
    }
}

/// A cell file's text and where it lies ([`CellSearchPath::locate`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CellText {
    /// The file; `None` for a cell shipped inside the library.
    pub path: Option<PathBuf>,
    /// Its text.
    pub text: String,
}

fn embedded_file(rel: &str) -> Option<&'static str> {
    embedded::EMBEDDED
        .iter()
        .find(|(p, _)| *p == rel)
        .map(|(_, t)| *t)
}

struct Resolver<'a> {
    path: &'a CellSearchPath,
    cell_dir: Option<PathBuf>,
    first_dir: usize,
}

impl Resolver<'_> {
    /// `p`, found by searching `dir`.
    fn read(&self, dir: &Path, p: &Path) -> Result<Option<Resolved>, String> {
        match self.path.io.read_in(dir, p) {
            Ok(Some(text)) => Ok(Some(Resolved {
                label: p.display().to_string(),
                text,
            })),
            Ok(None) => Ok(None),
            Err(e) => Err(format!("{}: {e}", p.display())),
        }
    }
}

impl Resolve for Resolver<'_> {
    fn robot(&self, reference: &str) -> Result<Option<Resolved>, String> {
        let rel = Path::new(reference).join(format!("{reference}.urdf"));
        let mut dirs: Vec<PathBuf> = Vec::new();
        if let Some(c) = &self.cell_dir {
            dirs.push(c.clone());
            if let Some(p) = c.parent() {
                dirs.push(p.to_path_buf());
            }
        }
        if let Some(d) = self.path.dirs.get(self.first_dir) {
            dirs.push(d.clone());
        }
        dirs.extend(self.path.dirs.iter().cloned());
        for d in &dirs {
            if let Some(r) = self.read(d, &d.join(&rel))? {
                return Ok(Some(r));
            }
        }
        if self.path.embedded {
            let key = format!("{reference}/{reference}.urdf");
            return Ok(embedded_file(&key).map(|t| Resolved {
                label: format!("robots/{key}"),
                text: t.to_owned(),
            }));
        }
        Ok(None)
    }

    fn relative(&self, path: &str) -> Result<Option<Resolved>, String> {
        match &self.cell_dir {
            Some(c) => self.read(c, &c.join(path)),
            None => {
                let key = format!("cells/{path}");
                Ok(embedded_file(&key).map(|t| Resolved {
                    label: format!("robots/{key}"),
                    text: t.to_owned(),
                }))
            }
        }
    }
}

#[cfg(test)]
mod listing_tests {
    use super::*;

    #[test]
    fn cell_names_lists_each_directory_then_the_shipped_cells_once() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("cells")).unwrap();
        for f in [
            "Zelle.toml",
            "cells/Andere.toml",
            "coplan.toml",
            "notes.txt",
        ] {
            std::fs::write(dir.path().join(f), "").unwrap();
        }
        let shipped = CellSearchPath::builtin_cells();
        std::fs::write(dir.path().join(format!("{}.toml", shipped[0])), "").unwrap();
        let names = CellSearchPath::new().with_dir(dir.path()).cell_names();
        let mut expected = vec![shipped[0].to_owned(), "Zelle".to_owned()];
        expected.sort();
        expected.push("Andere".to_owned());
        assert_eq!(names[..3], expected[..], "{names:?}");
        assert_eq!(names.len(), 3 + shipped.len() - 1, "{names:?}");
        let without = CellSearchPath::new()
            .without_builtin()
            .with_dir(dir.path())
            .cell_names();
        assert_eq!(without, expected);
    }
}
