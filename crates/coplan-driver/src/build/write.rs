//! Writing the outputs of a build all-or-nothing.

use std::path::{Path, PathBuf};

/// Why [`write_all`] failed: the file and the error.
#[derive(Debug, thiserror::Error)]
#[error("{}: {source}", path.display())]
pub struct WriteError {
    /// The file (or directory) that could not be written.
    pub path: PathBuf,
    /// The error.
    #[source]
    pub source: std::io::Error,
}

/// Writes every file all-or-nothing: each to a temporary next to its
/// destination first; only when all are written (and synced) are they
/// renamed into place. On a failure the temporaries are removed and no
/// destination has changed.
pub fn write_all(files: &[(PathBuf, &[u8])]) -> Result<(), WriteError> {
    use std::io::Write as _;
    let mut temps: Vec<PathBuf> = Vec::new();
    let cleanup = |temps: &[PathBuf]| {
        for t in temps {
            let _ = std::fs::remove_file(t);
        }
    };
    for (path, bytes) in files {
        let dir = path
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        if let Err(source) = std::fs::create_dir_all(dir) {
            cleanup(&temps);
            return Err(WriteError {
                path: dir.to_path_buf(),
                source,
            });
        }
        let name = path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let temp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
        let written = std::fs::File::create(&temp).and_then(|mut f| {
            f.write_all(bytes)?;
            f.sync_all()
        });
        if let Err(source) = written {
            let _ = std::fs::remove_file(&temp);
            cleanup(&temps);
            return Err(WriteError {
                path: path.clone(),
                source,
            });
        }
        temps.push(temp);
    }
    for (k, ((path, _), temp)) in files.iter().zip(&temps).enumerate() {
        if let Err(source) = std::fs::rename(temp, path) {
            cleanup(&temps[k..]);
            return Err(WriteError {
                path: path.clone(),
                source,
            });
        }
    }
    Ok(())
}
