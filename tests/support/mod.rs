//! What the end-to-end tests of `build` and `verify` share: the repository
//! root and the `coplanc` binary run there without colour.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `coplanc args…` in the repository root, without colour.
pub fn coplanc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_coplanc"))
        .args(args)
        .current_dir(root())
        .env("NO_COLOR", "1")
        .output()
        .expect("coplanc runs")
}

/// A run's standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}
