//! Writing a set of files as one transaction.
//!
//! 1. Every file is written to a temporary next to its destination
//!    (`.NAME.PID.N.tmp`) and synced; a destination that is a directory
//!    fails here, before anything visible changed.
//! 2. Every existing destination gets a backup (`.NAME.PID.N.bak`, a hard
//!    link, else a copy), then every temporary is renamed over its destination.
//! 3. On success the backups are removed. On any failure every temporary is
//!    removed, every renamed destination gets its backup back (or is removed
//!    when it did not exist), and directories the transaction created are
//!    removed again; what could not be restored is reported.
//!
//! Temporaries and backups of a process that no longer runs (a build that
//! was killed) are removed by the next transaction into the same directory.

use std::collections::BTreeSet;
use std::fs;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use super::WriteFailure;

/// A failed step: the file and the error.
type StepError = (PathBuf, std::io::Error);

/// One file of the transaction.
struct Staged {
    destination: PathBuf,
    temporary: PathBuf,
    backup: Option<PathBuf>,
    renamed: bool,
}

/// The state of a transaction, enough to roll it back.
#[derive(Default)]
struct Transaction {
    staged: Vec<Staged>,
    created_dirs: Vec<PathBuf>,
    cleaned_dirs: BTreeSet<PathBuf>,
}

/// Writes `files` all-or-nothing (see the module documentation);
/// `create_dirs` creates missing parent directories.
pub(super) fn write_files(
    files: &[(PathBuf, &[u8])],
    create_dirs: bool,
) -> Result<(), WriteFailure> {
    let mut tx = Transaction::default();
    let done = tx.stage_all(files, create_dirs).and_then(|()| tx.commit());
    match done {
        Ok(()) => {
            tx.remove_backups();
            Ok(())
        }
        Err((path, source)) => Err(WriteFailure {
            path,
            source,
            changed: tx.roll_back(),
        }),
    }
}

impl Transaction {
    /// Step 1: every file in its synced temporary.
    fn stage_all(
        &mut self,
        files: &[(PathBuf, &[u8])],
        create_dirs: bool,
    ) -> Result<(), StepError> {
        for (destination, bytes) in files {
            let dir = parent_dir(destination);
            if create_dirs {
                self.create_dir(&dir)?;
            }
            if self.cleaned_dirs.insert(dir.clone()) {
                remove_stale_files(&dir, files);
            }
            refuse_directory(destination)?;
            let temporary = write_temporary(destination, bytes)?;
            self.staged.push(Staged {
                destination: destination.clone(),
                temporary,
                backup: None,
                renamed: false,
            });
        }
        Ok(())
    }

    /// `dir` and its missing ancestors, each created one recorded for the roll-back.
    fn create_dir(&mut self, dir: &Path) -> Result<(), StepError> {
        let missing: Vec<&Path> = dir.ancestors().take_while(|d| !d.exists()).collect();
        for d in missing.into_iter().rev() {
            match fs::create_dir(d) {
                Ok(()) => self.created_dirs.push(d.to_path_buf()),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && d.is_dir() => {}
                Err(e) => return Err((d.to_path_buf(), e)),
            }
        }
        Ok(())
    }

    /// Step 2: backups of the old files, then every temporary renamed into place.
    fn commit(&mut self) -> Result<(), StepError> {
        // Again: a directory created for one output may be another's destination.
        for s in &self.staged {
            refuse_directory(&s.destination)?;
        }
        for s in &mut self.staged {
            s.backup = back_up(&s.destination)?;
        }
        for s in &mut self.staged {
            fs::rename(&s.temporary, &s.destination).map_err(|e| (s.destination.clone(), e))?;
            s.renamed = true;
        }
        let dirs: BTreeSet<PathBuf> = self
            .staged
            .iter()
            .map(|s| parent_dir(&s.destination))
            .collect();
        for dir in dirs {
            // Makes the renames durable; not every file system can sync a directory.
            let _ = fs::File::open(&dir).and_then(|d| d.sync_all());
        }
        Ok(())
    }

    fn remove_backups(&self) {
        for backup in self.staged.iter().filter_map(|s| s.backup.as_ref()) {
            let _ = fs::remove_file(backup);
        }
    }

    /// Step 3 after a failure: everything as before; returns the
    /// destinations that could not be restored.
    fn roll_back(&mut self) -> Vec<PathBuf> {
        let mut changed = Vec::new();
        for s in self.staged.iter().rev() {
            if !s.renamed {
                let _ = fs::remove_file(&s.temporary);
                if let Some(backup) = &s.backup {
                    let _ = fs::remove_file(backup);
                }
                continue;
            }
            let restored = match &s.backup {
                Some(backup) => fs::rename(backup, &s.destination),
                None => fs::remove_file(&s.destination),
            };
            if restored.is_err() {
                changed.push(s.destination.clone());
            }
        }
        for dir in self.created_dirs.iter().rev() {
            let _ = fs::remove_dir(dir);
        }
        changed.reverse();
        changed
    }
}

/// An error when `destination` is a directory, which no file may replace.
fn refuse_directory(destination: &Path) -> Result<(), StepError> {
    if fs::symlink_metadata(destination).is_ok_and(|m| m.is_dir()) {
        return Err((
            destination.to_path_buf(),
            std::io::Error::other("it is a directory"),
        ));
    }
    Ok(())
}

/// The directory a file is in (`.` for a bare name).
fn parent_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// The file name of `path` as text.
fn file_name(path: &Path) -> String {
    path.file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned())
}

/// The name of this process's `attempt`-th helper file of `path`:
/// `.NAME.PID.ATTEMPT.EXT` next to it.
fn helper_path(path: &Path, attempt: u32, ext: &str) -> PathBuf {
    parent_dir(path).join(format!(
        ".{}.{}.{attempt}.{ext}",
        file_name(path),
        std::process::id()
    ))
}

/// Creates a new helper file of `path` with `create` (which fails with
/// `AlreadyExists` when the name is taken), trying the next name then.
fn create_helper<T>(
    path: &Path,
    ext: &str,
    mut create: impl FnMut(&Path) -> std::io::Result<T>,
) -> Result<(PathBuf, T), StepError> {
    let mut attempt = 0u32;
    loop {
        let helper = helper_path(path, attempt, ext);
        match create(&helper) {
            Ok(made) => return Ok((helper, made)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && attempt < 100 => {
                attempt += 1;
            }
            Err(e) => return Err((path.to_path_buf(), e)),
        }
    }
}

/// The temporary of `destination` with `bytes`, synced, with the permissions
/// of the file it replaces.
fn write_temporary(destination: &Path, bytes: &[u8]) -> Result<PathBuf, StepError> {
    let (temporary, mut file) = create_helper(destination, "tmp", |p| {
        fs::OpenOptions::new().write(true).create_new(true).open(p)
    })?;
    let written = file.write_all(bytes).and_then(|()| file.sync_all());
    drop(file);
    if let Err(e) = written {
        let _ = fs::remove_file(&temporary);
        return Err((destination.to_path_buf(), e));
    }
    if let Ok(meta) = fs::metadata(destination) {
        let _ = fs::set_permissions(&temporary, meta.permissions());
    }
    Ok(temporary)
}

/// A backup of the existing `destination`: a hard link, else a synced copy;
/// `None` when there is no old file.
fn back_up(destination: &Path) -> Result<Option<PathBuf>, StepError> {
    if fs::symlink_metadata(destination).is_err() {
        return Ok(None);
    }
    let (backup, ()) = create_helper(destination, "bak", |p| {
        fs::hard_link(destination, p).or_else(|e| {
            if e.kind() == std::io::ErrorKind::AlreadyExists {
                return Err(e);
            }
            copy_new(destination, p)
        })
    })?;
    Ok(Some(backup))
}

/// Copies `from` to the new file `to` and syncs it.
fn copy_new(from: &Path, to: &Path) -> std::io::Result<()> {
    let mut source = fs::File::open(from)?;
    let mut copy = fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(to)?;
    let copied = std::io::copy(&mut source, &mut copy).and_then(|_| copy.sync_all());
    if copied.is_err() {
        let _ = fs::remove_file(to);
    }
    copied
}

/// Removes, in `dir`, the temporaries and backups of the files of `files`
/// in it that a process left behind which no longer runs.
fn remove_stale_files(dir: &Path, files: &[(PathBuf, &[u8])]) {
    let names: Vec<String> = files
        .iter()
        .filter(|(p, _)| parent_dir(p) == dir)
        .map(|(p, _)| file_name(p))
        .collect();
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let entry_name = entry.file_name().to_string_lossy().into_owned();
        let stale = names
            .iter()
            .filter_map(|name| helper_pid(&entry_name, name))
            .any(|pid| pid != std::process::id() && !process_runs(pid));
        if stale && entry.file_type().is_ok_and(|t| t.is_file()) {
            let _ = fs::remove_file(entry.path());
        }
    }
}

/// The process id in a helper file name of `name`: `.NAME.PID.tmp`,
/// `.NAME.PID.N.tmp` or the same with `.bak`.
fn helper_pid(entry: &str, name: &str) -> Option<u32> {
    let middle = entry
        .strip_prefix('.')?
        .strip_prefix(name)?
        .strip_prefix('.')?;
    let middle = middle
        .strip_suffix(".tmp")
        .or_else(|| middle.strip_suffix(".bak"))?;
    let (pid, attempt) = middle.split_once('.').unwrap_or((middle, "0"));
    if !attempt.bytes().all(|b| b.is_ascii_digit()) || attempt.is_empty() {
        return None;
    }
    pid.parse().ok()
}

/// Whether process `pid` runs; without `/proc` every process is taken to run
/// (nothing is removed that might still be written).
fn process_runs(pid: u32) -> bool {
    let proc = Path::new("/proc");
    !proc.join("self").exists() || proc.join(pid.to_string()).exists()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn helper_names_give_their_process() {
        assert_eq!(helper_pid(".a.rail.123.tmp", "a.rail"), Some(123));
        assert_eq!(helper_pid(".a.rail.123.4.bak", "a.rail"), Some(123));
        assert_eq!(helper_pid(".a.rail.123.x.tmp", "a.rail"), None);
        assert_eq!(helper_pid(".b.rail.123.tmp", "a.rail"), None);
        assert_eq!(helper_pid("a.rail", "a.rail"), None);
    }

    #[test]
    fn a_set_is_written_and_leaves_no_helper_files() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("out/a.txt");
        let b = dir.path().join("out/b.txt");
        write_files(&[(a.clone(), b"1"), (b.clone(), b"2")], true).unwrap();
        write_files(&[(a.clone(), b"3"), (b.clone(), b"4")], true).unwrap();
        assert_eq!(fs::read(&a).unwrap(), b"3");
        assert_eq!(names(&dir.path().join("out")), ["a.txt", "b.txt"]);
    }

    #[test]
    fn a_destination_below_a_file_changes_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let b = dir.path().join("out/b.txt");
        write_files(
            &[(dir.path().join("out/a.txt"), b"1"), (b.clone(), b"2")],
            true,
        )
        .unwrap();
        let blocked = dir.path().join("out/a.txt/c.txt");
        let failure = write_files(&[(b.clone(), b"new"), (blocked, b"3")], true).unwrap_err();
        assert!(failure.path.starts_with(dir.path()));
        assert!(failure.changed.is_empty());
        assert_eq!(fs::read(&b).unwrap(), b"2");
        assert_eq!(names(&dir.path().join("out")), ["a.txt", "b.txt"]);
    }

    #[test]
    fn a_destination_that_is_a_directory_changes_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.rail");
        fs::write(&a, "old").unwrap();
        fs::create_dir(dir.path().join("a.csv")).unwrap();
        let failure = write_files(
            &[
                (a.clone(), b"new"),
                (dir.path().join("a.csv"), b"x"),
                (dir.path().join("a.json"), b"y"),
            ],
            true,
        )
        .unwrap_err();
        assert!(failure.path.ends_with("a.csv"), "{failure}");
        assert_eq!(failure.changed_note(), "no output file was changed");
        assert_eq!(fs::read_to_string(&a).unwrap(), "old");
        assert_eq!(names(dir.path()), ["a.csv", "a.rail"]);
    }

    #[test]
    fn a_failed_rename_restores_the_files_already_renamed() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.rail");
        let b = dir.path().join("b.rail");
        fs::write(&a, "old").unwrap();
        let mut tx = Transaction::default();
        let files: [(PathBuf, &[u8]); 2] = [(a.clone(), b"new"), (b.clone(), b"new")];
        tx.stage_all(&files, true).unwrap();
        // The second temporary vanishes before the commit: its rename fails.
        fs::remove_file(&tx.staged[1].temporary).unwrap();
        assert!(tx.commit().is_err());
        assert_eq!(fs::read_to_string(&a).unwrap(), "new", "renamed");
        assert!(tx.roll_back().is_empty());
        assert_eq!(fs::read_to_string(&a).unwrap(), "old", "restored");
        assert_eq!(names(dir.path()), ["a.rail"]);
    }

    #[test]
    fn created_directories_are_removed_after_a_failure() {
        let dir = tempfile::tempdir().unwrap();
        let files: [(PathBuf, &[u8]); 2] = [
            (dir.path().join("x/y/a.txt"), b"1"),
            (dir.path().join("x/y/a.txt/b.txt"), b"2"),
        ];
        assert!(write_files(&files, true).is_err());
        assert!(names(dir.path()).is_empty());
    }

    #[test]
    fn helper_files_of_a_finished_process_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let live = std::process::id();
        for name in [
            format!(".a.rail.{dead}.tmp"),
            format!(".a.rail.{dead}.0.bak"),
            format!(".other.{dead}.tmp"),
            format!(".a.rail.{}.tmp", live),
        ] {
            fs::write(dir.path().join(name), "stale").unwrap();
        }
        write_files(&[(dir.path().join("a.rail"), b"1")], false).unwrap();
        let mut expected = vec![
            format!(".a.rail.{live}.tmp"),
            format!(".other.{dead}.tmp"),
            "a.rail".to_string(),
        ];
        expected.sort();
        assert_eq!(names(dir.path()), expected);
    }
}
