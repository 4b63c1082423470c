//! `check`: syntax, then semantics against the task's cell.
//!
//! Phases run in order and a later phase is skipped where an earlier one
//! has errors: with syntax errors, the semantic phase does not run (its
//! findings would repeat the syntax error in other words). The environment
//! catalogue of the semantic phase ([`coplan_sema::Environment`]) is filled
//! from the cell that `coplan-world` finds for the task's ENVIRONMENT; when
//! there is none, the task gets `CP1010 unknown-environment` at the
//! ENVIRONMENT name (a warning: everything that does not need the cell is
//! still checked), and a cell that exists but does not load gets
//! `CP4001 cell-error`.

use std::path::Path;

use coplan_diagnostics::{Code, CodeInfo, Diagnostic, Severity, Span};
use coplan_sema::{EnvObject, Environment, NamedFrame, TaskIr};
use coplan_syntax::Parse;
use coplan_world::{Cell, CellError, CellSearchPath};

/// The cell of the ENVIRONMENT exists but cannot be loaded.
pub const CELL_ERROR: CodeInfo = CodeInfo {
    code: Code {
        code: "CP4001",
        name: "cell-error",
    },
    severity: Severity::Error,
    summary: "The cell named by `ENVIRONMENT` was found but cannot be loaded.",
    why: "The cell file (or a robot it refers to) is invalid or unreadable; the task cannot be checked against it. The message gives the file, line and field (docs/cells.md describes the format).",
    example: "ENVIRONMENT: Meine_Zelle   # cells/Meine_Zelle.toml has an error",
    fix: "Correct the cell file at the place the message names.",
};

/// The codes of the driver itself.
pub const CODES: &[CodeInfo] = &[CELL_ERROR];

/// Everything known about one task file after checking it.
#[derive(Debug)]
pub struct Analysis {
    /// The parse (tree, AST, syntax diagnostics).
    pub parse: Parse,
    /// The checked task; `None` when the syntax phase had errors.
    pub ir: Option<TaskIr>,
    /// The catalogue the task was checked against (`None`: no cell found).
    pub environment: Option<Environment>,
    /// All diagnostics of every phase that ran, in source order.
    pub diagnostics: Vec<Diagnostic>,
}

impl Analysis {
    /// The place of a diagnostic about the whole task: its name, or the
    /// start of the file when it has none.
    pub fn task_span(&self) -> Span {
        self.parse
            .ast
            .name
            .as_ref()
            .map_or(Span::empty(0), |n| n.span)
    }

    /// True when any diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        coplan_diagnostics::has_errors(&self.diagnostics)
    }
}

/// Checks one task text against the shipped cells.
///
/// Never fails: every problem is a diagnostic.
pub fn check_source(text: &str) -> Analysis {
    check_source_at(text, None, &CellSearchPath::new())
}

/// Checks one task text. `task_path` (when known) adds the task's directory
/// and its `coplan.toml` to `search` for finding the ENVIRONMENT.
pub fn check_source_at(text: &str, task_path: Option<&Path>, search: &CellSearchPath) -> Analysis {
    let parse = coplan_syntax::parse(text);
    let mut diagnostics = parse.diagnostics.clone();
    if parse.has_errors() {
        return Analysis {
            parse,
            ir: None,
            environment: None,
            diagnostics,
        };
    }
    let mut environment = None;
    if let Some(env_name) = &parse.ast.environment {
        let search = match task_path.and_then(Path::parent) {
            Some(dir) => {
                let dir = if dir.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    dir
                };
                search.clone().discover_from(dir)
            }
            None => Ok(search.clone()),
        };
        match search.and_then(|s| s.load(&env_name.text)) {
            Ok(cell) => environment = Some(catalogue(&cell)),
            Err(CellError::NotFound { searched, .. }) => {
                let mut d = Diagnostic::new(
                    coplan_sema::codes::UNKNOWN_ENVIRONMENT.code,
                    coplan_sema::codes::UNKNOWN_ENVIRONMENT.severity,
                    env_name.span,
                    format!("no cell named `{}` in the cell search path", env_name.text),
                );
                let builtin = CellSearchPath::builtin_cells();
                if let Some(s) =
                    coplan_syntax::suggest::did_you_mean(&env_name.text, builtin.iter().copied())
                {
                    d = d.with_suggestion(format!("replace with `{s}`"), env_name.span, s);
                }
                if !searched.is_empty() {
                    d = d.with_note(format!("searched: {}", searched.join(", ")));
                }
                d = d.with_help(
                    "effectors, objects and named frames were not checked against a cell",
                );
                diagnostics.push(d);
            }
            Err(CellError::InvalidName { reason, .. }) => {
                diagnostics.push(
                    Diagnostic::new(
                        coplan_sema::codes::UNKNOWN_ENVIRONMENT.code,
                        coplan_sema::codes::UNKNOWN_ENVIRONMENT.severity,
                        env_name.span,
                        format!("`{}` cannot name a cell: {reason}", env_name.text),
                    )
                    .with_help(
                        "effectors, objects and named frames were not checked against a cell",
                    ),
                );
            }
            Err(e) => {
                diagnostics.push(Diagnostic::error(
                    CELL_ERROR.code,
                    env_name.span,
                    format!("the cell `{}` cannot be loaded: {e}", env_name.text),
                ));
            }
        }
    }
    let (ir, sema) = coplan_sema::analyze(&parse.ast, environment.as_ref());
    diagnostics.extend(sema);
    crate::build::describe_sources(&mut diagnostics, &ir, task_path, search);
    diagnostics.sort_by_key(|d| (d.span.start, d.span.end));
    Analysis {
        parse,
        ir: Some(ir),
        environment,
        diagnostics,
    }
}

/// The semantic phase's view of a cell.
pub fn catalogue(cell: &Cell) -> Environment {
    Environment {
        name: cell.name.clone(),
        manipulators: cell.robots.iter().map(|r| r.name.clone()).collect(),
        objects: cell
            .objects
            .iter()
            .map(|o| EnvObject {
                name: o.name.clone(),
                frames: o
                    .frames
                    .iter()
                    .map(|(name, pose)| NamedFrame {
                        name: name.clone(),
                        object_from_frame: *pose,
                    })
                    .collect(),
                world_from_object: None,
            })
            .collect(),
        obstacles: cell
            .obstacles
            .iter()
            .map(|o| EnvObject {
                name: o.name.clone(),
                frames: o
                    .frames
                    .iter()
                    .map(|(name, pose)| NamedFrame {
                        name: name.clone(),
                        object_from_frame: *pose,
                    })
                    .collect(),
                world_from_object: Some(o.world_from_obstacle),
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn docs_diagnostics_md_is_current() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/diagnostics.md");
        let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            on_disk == crate::diagnostics_markdown(),
            "docs/diagnostics.md is stale: run `cargo run -q -p coplanc -- explain --markdown > docs/diagnostics.md`"
        );
    }

    #[test]
    fn unknown_environment_is_a_warning_at_the_name() {
        let text = "TASK: T\nENVIRONMENT: Keine_Zelle\nGRAPH:\n  OBJECT A\n  Lage : A -> Welt\nRELATIONS:\n  Lage : START : (0, 0, 0, 0, 0, 0)\n";
        let a = check_source_at(text, None, &CellSearchPath::new().without_builtin());
        let d = a
            .diagnostics
            .iter()
            .find(|d| d.code.code == "CP1010")
            .expect("CP1010");
        assert_eq!(d.severity, Severity::Warning);
        assert_eq!(&text[d.span.start..d.span.end], "Keine_Zelle");
        assert!(!a.has_errors());
        assert!(a.ir.is_some());
    }

    #[test]
    fn syntax_errors_skip_semantics() {
        let a = check_source("TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  R : A ->\nRELATIONS:\n");
        assert!(a.has_errors());
        assert!(a.ir.is_none());
        assert!(a.diagnostics.iter().all(|d| d.code.code.starts_with("CP0")));
    }
}
