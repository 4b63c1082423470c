//! The task files the driver's tests run over: the shipped tasks of
//! `tasks/` and the invalid ones of `tasks/invalid/`.

use std::path::{Path, PathBuf};

/// The `*.coplan` files directly in `tasks/<dir>` (`""`: `tasks/` itself), sorted.
pub fn task_files(dir: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tasks")
        .join(dir);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "coplan"))
        .collect();
    files.sort();
    files
}

/// The files of `tasks/invalid/`, sorted.
#[allow(dead_code)] // not every test crate that includes this module uses it
pub fn invalid_files() -> Vec<PathBuf> {
    task_files("invalid")
}
