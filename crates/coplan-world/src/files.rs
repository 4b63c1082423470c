//! Reading the files a task names — tasks, cells, URDFs, meshes — with the
//! limits that keep hostile input from hanging or exhausting coplan: only
//! regular files are opened (a FIFO or a device would block or never end),
//! each kind has a size limit, and a file found in a search directory must
//! stay inside it once symbolic links are resolved.

use std::io::{self, Read};
use std::path::Path;

/// The largest task file read (bytes).
pub const MAX_TASK_BYTES: u64 = 32 * 1024 * 1024;

/// The largest cell, URDF or mesh file read (bytes).
pub const MAX_MODEL_BYTES: u64 = 16 * 1024 * 1024;

fn refuse(message: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, message)
}

/// The bytes of `path` when it is a regular file of at most `limit` bytes;
/// `Ok(None)` when it does not exist.
pub fn read_regular_file(path: &Path, limit: u64) -> io::Result<Option<Vec<u8>>> {
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e),
    };
    if !meta.is_file() {
        let what = if meta.is_dir() {
            "a directory"
        } else {
            "not a regular file (a pipe, socket or device)"
        };
        return Err(refuse(format!("{} is {what}", path.display())));
    }
    if meta.len() > limit {
        return Err(too_large(path, limit));
    }
    let file = std::fs::File::open(path)?;
    // Checked again on the open file: the path may have changed in between.
    if !file.metadata()?.is_file() {
        return Err(refuse(format!("{} is not a regular file", path.display())));
    }
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(path, limit));
    }
    Ok(Some(bytes))
}

fn too_large(path: &Path, limit: u64) -> io::Error {
    refuse(format!(
        "{} is larger than {} MiB, the largest file of its kind coplan reads",
        path.display(),
        limit / (1024 * 1024)
    ))
}

/// An error when `path`, with its symbolic links resolved, lies outside
/// `dir` (also resolved). A path that does not exist is not outside.
pub fn check_inside(dir: &Path, path: &Path) -> io::Result<()> {
    let Ok(real) = std::fs::canonicalize(path) else {
        return Ok(());
    };
    let root = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    if real.starts_with(&root) {
        return Ok(());
    }
    Err(io::Error::new(
        io::ErrorKind::PermissionDenied,
        format!(
            "{} leads to {}, outside the search directory {}; coplan reads cells and robots only inside the directories it searches (list another directory in coplan.toml to use it)",
            path.display(),
            real.display(),
            dir.display()
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regular_files_are_read_and_others_refused() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("a.toml");
        std::fs::write(&f, "x = 1").unwrap();
        assert_eq!(read_regular_file(&f, 100).unwrap().unwrap(), b"x = 1");
        assert!(
            read_regular_file(&dir.path().join("none"), 100)
                .unwrap()
                .is_none()
        );
        assert!(read_regular_file(dir.path(), 100).is_err());
        let e = read_regular_file(&f, 3).unwrap_err();
        assert!(e.to_string().contains("larger than"), "{e}");
        let e = read_regular_file(Path::new("/dev/zero"), 100).unwrap_err();
        assert!(e.to_string().contains("not a regular file"), "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn a_link_out_of_the_search_directory_is_refused() {
        let outside = tempfile::tempdir().unwrap();
        let inside = tempfile::tempdir().unwrap();
        let target = outside.path().join("secret.toml");
        std::fs::write(&target, "x = 1").unwrap();
        let link = inside.path().join("cell.toml");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        let e = check_inside(inside.path(), &link).unwrap_err();
        assert!(
            e.to_string().contains("outside the search directory"),
            "{e}"
        );
        let local = inside.path().join("local.toml");
        std::fs::write(&local, "x = 1").unwrap();
        let link2 = inside.path().join("alias.toml");
        std::os::unix::fs::symlink(&local, &link2).unwrap();
        check_inside(inside.path(), &link2).unwrap();
    }
}
