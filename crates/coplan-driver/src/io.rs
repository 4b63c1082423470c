//! The file-system seam: only the front ends touch files, through this trait.

use std::path::{Path, PathBuf};

mod commit;

/// A file could not be read or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IoError {
    /// Reading failed.
    #[error("cannot read `{path}`: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not UTF-8.
    #[error("cannot read `{path}`: not UTF-8 text (byte {offset})")]
    NotUtf8 {
        /// The file.
        path: PathBuf,
        /// The first invalid byte.
        offset: usize,
    },
    /// Writing failed; the old file, if any, is unchanged.
    #[error("cannot write `{path}`: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// A set of files could not be written. Every file of the set was restored
/// to its previous content or removed again, except those in `changed`.
#[derive(Debug, thiserror::Error)]
#[error("cannot write `{}`: {source}", path.display())]
pub struct WriteFailure {
    /// The file (or directory) that could not be written.
    pub path: PathBuf,
    /// Why.
    #[source]
    pub source: std::io::Error,
    /// Destinations left changed because restoring them failed too (normally none).
    pub changed: Vec<PathBuf>,
}

impl WriteFailure {
    /// What the failure changed, in a sentence: `no output file was changed`
    /// or the files it left changed.
    pub fn changed_note(&self) -> String {
        if self.changed.is_empty() {
            "no output file was changed".into()
        } else {
            let names: Vec<String> = self
                .changed
                .iter()
                .map(|p| format!("`{}`", p.display()))
                .collect();
            format!(
                "these files were changed and could not be restored: {}",
                names.join(", ")
            )
        }
    }
}

/// Reading and writing files.
pub trait Io {
    /// Reads a UTF-8 text file.
    fn read_text(&self, path: &Path) -> Result<String, IoError>;
    /// Writes a set of files as one transaction, creating missing
    /// directories: either every file has its new content or every file
    /// (and directory) is as before, except those the failure names.
    fn write_all(&self, files: &[(PathBuf, &[u8])]) -> Result<(), WriteFailure>;
    /// Writes one file atomically into an existing directory: after a
    /// failure the old content is untouched.
    fn write_atomic(&self, path: &Path, bytes: &[u8]) -> Result<(), IoError>;
}

/// The real file system.
#[derive(Debug, Default, Clone, Copy)]
pub struct FsIo;

impl Io for FsIo {
    /// Regular files of at most [`MAX_TASK_BYTES`](coplan_world::files::MAX_TASK_BYTES) only.
    fn read_text(&self, path: &Path) -> Result<String, IoError> {
        let read_error = |source| IoError::Read {
            path: path.to_path_buf(),
            source,
        };
        let bytes =
            coplan_world::files::read_regular_file(path, coplan_world::files::MAX_TASK_BYTES)
                .map_err(read_error)?
                .ok_or_else(|| {
                    read_error(std::io::Error::new(
                        std::io::ErrorKind::NotFound,
                        "No such file or directory",
                    ))
                })?;
        String::from_utf8(bytes).map_err(|e| IoError::NotUtf8 {
            path: path.to_path_buf(),
            offset: e.utf8_error().valid_up_to(),
        })
    }

    fn write_all(&self, files: &[(PathBuf, &[u8])]) -> Result<(), WriteFailure> {
        commit::write_files(files, true)
    }

    fn write_atomic(&self, path: &Path, bytes: &[u8]) -> Result<(), IoError> {
        commit::write_files(&[(path.to_path_buf(), bytes)], false).map_err(|f| IoError::Write {
            path: f.path,
            source: f.source,
        })
    }
}

/// The cell search path for a task. An ENVIRONMENT name is looked up in
/// `extra_dirs` (the CLI's `--cell-path`), then in the directories named by the
/// `coplan.toml` files found from the task's directory upwards, then among the
/// shipped cells; the first match wins (see docs/cells.md).
pub fn cell_search_path(
    task_path: Option<&Path>,
    extra_dirs: &[PathBuf],
) -> Result<coplan_world::CellSearchPath, coplan_world::CellError> {
    let mut search = coplan_world::CellSearchPath::new();
    for dir in extra_dirs {
        search = search.with_dir(dir.clone());
    }
    if let Some(dir) = task_path.and_then(Path::parent) {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        search = search.discover_from(dir)?;
    }
    Ok(search)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_repositorys_own_tasks_read_its_cells_from_disk() {
        let task = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tasks/transport.coplan");
        let search = cell_search_path(Some(&task), &[]).unwrap();
        assert!(
            search.dirs().iter().any(|d| d.ends_with("robots/cells")),
            "{:?}",
            search.dirs()
        );
        let cell = search.load("Zwei_Pumas_mit_Tisch").unwrap();
        assert!(
            Path::new(&cell.file).is_file(),
            "from the file on disk, not the built-in copy: {}",
            cell.file
        );
    }

    #[test]
    fn atomic_write_replaces_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.txt");
        FsIo.write_atomic(&path, b"one").unwrap();
        FsIo.write_atomic(&path, b"two").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "two");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn failed_write_keeps_nothing_partial() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("missing-dir").join("a.txt");
        assert!(matches!(
            FsIo.write_atomic(&path, b"x"),
            Err(IoError::Write { .. })
        ));
    }

    #[test]
    fn non_utf8_is_an_error_naming_the_byte() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("b.coplan");
        std::fs::write(&path, b"TASK: \xff").unwrap();
        assert!(matches!(
            FsIo.read_text(&path),
            Err(IoError::NotUtf8 { offset: 6, .. })
        ));
    }
}
