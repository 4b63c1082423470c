//! `check`: syntax, then semantics against the task's cell.
//!
//! Phases run in order and a later phase is skipped where an earlier one
//! has errors: with syntax errors, the semantic phase does not run (its
//! findings would repeat the syntax error in other words). The environment
//! catalogue of the semantic phase ([`coplan_sema::Environment`]) is filled
//! from the cell that `coplan-world` finds for the task's ENVIRONMENT; when
//! there is none, the task gets `CP1010 unknown-environment` at the
//! ENVIRONMENT name (an error, a warning with
//! [`CheckOptions::allow_unknown_environment`]; everything that does not need
//! the cell is still checked), and a cell that exists but does not load gets
//! `CP4001 cell-error`. Against the cell, every FIXED grip's fingers must
//! touch the object they hold (`CP5030`). At most [`MAX_PER_CODE`] diagnostics of one code
//! are returned.

mod cap;
mod environment;
mod grip;

use std::path::Path;

use coplan_diagnostics::{Code, CodeInfo, Diagnostic, Severity, Span};
use coplan_sema::{EnvObject, Environment, NamedFrame, TaskIr};
use coplan_syntax::Parse;
use coplan_world::{Cell, CellSearchPath};

pub use cap::MAX_PER_CODE;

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
pub const CODES: &[CodeInfo] = &[CELL_ERROR, grip::GRIP_NOT_TOUCHING];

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
    check_source_with(text, task_path, search, CheckOptions::default())
}

/// What `check` lets pass that it would otherwise report as an error.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CheckOptions {
    /// An ENVIRONMENT that names no cell is a warning, not an error: for
    /// checking tasks whose cells are not at hand.
    pub allow_unknown_environment: bool,
}

impl CheckOptions {
    fn unknown_environment_severity(self) -> Severity {
        if self.allow_unknown_environment {
            Severity::Warning
        } else {
            Severity::Error
        }
    }
}

/// [`check_source_at`] with [`CheckOptions`].
pub fn check_source_with(
    text: &str,
    task_path: Option<&Path>,
    search: &CellSearchPath,
    options: CheckOptions,
) -> Analysis {
    check_parse_with(coplan_syntax::parse(text), task_path, search, options)
}

/// Checks a task that is parsed already (an editor's incremental
/// [`coplan_syntax::reparse`]), as [`check_source_at`] does.
pub fn check_parse_at(parse: Parse, task_path: Option<&Path>, search: &CellSearchPath) -> Analysis {
    check_parse_with(parse, task_path, search, CheckOptions::default())
}

/// [`check_parse_at`] with [`CheckOptions`].
pub fn check_parse_with(
    parse: Parse,
    task_path: Option<&Path>,
    search: &CellSearchPath,
    options: CheckOptions,
) -> Analysis {
    let mut diagnostics = parse.diagnostics.clone();
    if parse.has_errors() {
        return Analysis {
            parse,
            ir: None,
            environment: None,
            diagnostics: cap::cap_per_code(diagnostics),
        };
    }
    let mut environment = None;
    let mut cell = None;
    if let Some(env_name) = &parse.ast.environment {
        let unknown = options.unknown_environment_severity();
        match environment::find_cell(env_name, task_path, search, unknown) {
            Ok(loaded) => {
                environment = Some(catalogue(&loaded));
                cell = Some(loaded);
            }
            Err(d) => diagnostics.push(*d),
        }
    }
    let (ir, sema) = coplan_sema::analyze(&parse.ast, environment.as_ref());
    diagnostics.extend(sema);
    crate::build::describe_sources(&mut diagnostics, &ir, task_path, search);
    if let Some(cell) = &cell {
        diagnostics.extend(grip::grip_warnings(&ir, cell));
    }
    // The planner's own verdict, where the structural one leaves the task in its class.
    if let Some(cell) = cell.filter(|_| !coplan_diagnostics::has_errors(&diagnostics)) {
        diagnostics.extend(crate::bridge::planning_verdict(&ir, cell));
    }
    diagnostics.sort_by_key(|d| (d.span.start, d.span.end));
    let mut diagnostics = cap::cap_per_code(diagnostics);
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

    const NO_CELL: &str = "TASK: T\nENVIRONMENT: Keine_Zelle\nGRAPH:\n  OBJECT A\n  Lage : A -> Welt\nRELATIONS:\n  Lage : START : (0, 0, 0, 0, 0, 0)\n";

    fn unknown_environment(options: CheckOptions) -> (Analysis, Diagnostic) {
        let search = CellSearchPath::new().without_builtin();
        let a = check_source_with(NO_CELL, None, &search, options);
        let d = a
            .diagnostics
            .iter()
            .find(|d| d.code.code == "CP1010")
            .expect("CP1010")
            .clone();
        assert_eq!(&NO_CELL[d.span.start..d.span.end], "Keine_Zelle");
        assert!(a.ir.is_some(), "the rest of the task is still checked");
        (a, d)
    }

    #[test]
    fn unknown_environment_is_an_error_at_the_name() {
        let (a, d) = unknown_environment(CheckOptions::default());
        assert_eq!(d.severity, Severity::Error);
        assert!(a.has_errors());
    }

    #[test]
    fn allow_unknown_environment_makes_it_a_warning() {
        let options = CheckOptions {
            allow_unknown_environment: true,
        };
        let (a, d) = unknown_environment(options);
        assert_eq!(d.severity, Severity::Warning);
        assert!(!a.has_errors());
    }

    #[test]
    fn a_misspelt_environment_is_corrected_to_a_cell_on_the_path() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("Meine_Zelle.toml"), "").unwrap();
        let search = CellSearchPath::new().with_dir(dir.path());
        for (written, meant) in [
            ("meine_zelle", "Meine_Zelle"),
            ("Meine_Zlele", "Meine_Zelle"),
            ("Zwie_Pumas", "Zwei_Pumas"),
            ("zwei_pumas_mit_tisch", "Zwei_Pumas_mit_Tisch"),
        ] {
            let text = NO_CELL.replace("Keine_Zelle", written);
            let a = check_source_at(&text, None, &search);
            let d = a.diagnostics.iter().find(|d| d.code.code == "CP1010");
            let fix = d.and_then(|d| d.suggestions.first());
            assert_eq!(
                fix.map(|s| s.replacement.as_str()),
                Some(meant),
                "{written}"
            );
        }
    }

    #[test]
    fn syntax_errors_skip_semantics() {
        let a = check_source("TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  R : A ->\nRELATIONS:\n");
        assert!(a.has_errors());
        assert!(a.ir.is_none());
        assert!(a.diagnostics.iter().all(|d| d.code.code.starts_with("CP0")));
    }
}
