//! Whether a program belongs to the task it is checked against: the task's
//! name and the SHA-256 of the task text the program was built from, both
//! recorded in the program.

use std::path::Path;

use coplan_codegen as cg;
use coplan_world::CellSearchPath;
use sha2::{Digest, Sha256};

use super::VerifyError;

/// The hex SHA-256 of a task's text, as the build records it in
/// `task_sha256`.
pub fn task_sha256(text: &str) -> String {
    Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// What identifies a task: its name (the TASK's, or the file stem when it
/// has none, as the build names the program) and the hash of its text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TaskIdentity {
    /// The task's name.
    pub name: String,
    /// [`task_sha256`] of its text.
    pub sha256: String,
}

impl TaskIdentity {
    /// The identity of the task `text` read from `path`.
    pub fn of(text: &str, path: Option<&Path>, search: &CellSearchPath) -> TaskIdentity {
        let analysis = crate::check_source_at(text, path, search);
        let stem = path
            .and_then(|p| p.file_stem())
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        TaskIdentity {
            name: analysis.ir.and_then(|ir| ir.name).unwrap_or(stem),
            sha256: task_sha256(text),
        }
    }
}

/// An error unless `program` was built from `task`: the same name and the
/// same task text (a program from before the hash was recorded is refused
/// too, since it cannot show which text it came from).
pub fn check_belongs(
    program: &cg::ControllerProgram,
    task: &TaskIdentity,
) -> Result<(), VerifyError> {
    if program.task != task.name {
        return Err(VerifyError::OtherTask(format!(
            "the program is of the task `{}`, the task file names `{}`",
            program.task, task.name
        )));
    }
    if program.task_sha256.is_empty() {
        return Err(VerifyError::OtherTask(
            "the program records no task hash (`task_sha256`), so it cannot show it was built from this task".into(),
        ));
    }
    if program.task_sha256 != task.sha256 {
        return Err(VerifyError::OtherTask(format!(
            "the program was built from another text of the task `{}` (its task_sha256 is {}, the task file's is {}): the task was edited, or the program is another task's",
            task.name,
            short(&program.task_sha256),
            short(&task.sha256)
        )));
    }
    Ok(())
}

/// The first 12 hex digits, enough to tell two hashes apart in a message.
fn short(hex: &str) -> &str {
    hex.get(..12).unwrap_or(hex)
}
