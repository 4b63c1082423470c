//! coplan-sema: the semantic phase. It turns the typed syntax tree of a task
//! ([`coplan_syntax::ast::Task`]) into a checked task IR ([`ir::TaskIr`]:
//! frames, relations with their constraint IR, global constraint,
//! termination conditions, real variables, the graph with its closed chains,
//! and the plannability verdict) plus diagnostics with stable codes
//! ([`codes`]).
//!
//! ```
//! let parse = coplan_syntax::parse(
//!     "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT Block\n  FRAME Welt\n  \
//!      Transport : Block -> Welt\nRELATIONS:\n  Transport : START : (0, 0, 1000, 0, 0, 0) AND TZ = 900\n",
//! );
//! let (ir, diagnostics) = coplan_sema::analyze(&parse.ast, None);
//! assert_eq!(ir.relations[0].constraints.values[0].value_si, 0.9);
//! assert!(diagnostics.iter().any(|d| d.code.name == "value-contradicts-start"));
//! ```
//!
//! Analysis never fails and never panics: every problem is a diagnostic. The
//! checks are grouped by phase, one module each: [`names`] (CP10xx),
//! [`graph`] (CP11xx, cycles), [`types`] (CP20xx, the typed expression IR),
//! [`constraints`] (the constraint IR and the CP30xx consistency checks),
//! [`termination`] (overall conditions) and [`plannability`] (CP5001). Every
//! code is defined once, with its documentation, in [`codes`]. The graph
//! pictures of `coplanc graph` are in [`render`]. [`occurrences`] lists every
//! name use with the definition it resolves to, for the IDE.
//!
//! The environment (cell) is passed in as an [`Environment`] catalogue that the
//! driver fills from `coplan-world`; `None` skips the checks against the cell.

pub mod codes;
pub mod constraints;
mod env;
pub mod graph;
pub mod ir;
pub mod names;
pub mod occurrences;
pub mod plannability;
pub mod render;
pub mod termination;
pub mod types;

use std::collections::HashMap;

use coplan_diagnostics::{Diagnostic, Span};
use coplan_syntax::ast;

pub use env::{EnvObject, Environment, NamedFrame};
pub use ir::TaskIr;

/// Checks a task against an optional environment catalogue.
///
/// Returns the IR (as complete as the task allows) and the diagnostics of
/// the semantic phase, sorted by position.
pub fn analyze(task: &ast::Task, env: Option<&Environment>) -> (TaskIr, Vec<Diagnostic>) {
    let mut checker = Checker::new(task, env);
    checker.run();
    let Checker {
        ir,
        mut diagnostics,
        ..
    } = checker;
    diagnostics.sort_by_key(|d| (d.span.start, d.span.end, d.code.code));
    (ir, diagnostics)
}

/// Where an expression stands: what unqualified selectors refer to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Place {
    /// In the constraint of a relation.
    Relation(ir::RelationId),
    /// In a single termination condition of a relation.
    Termination(ir::RelationId),
    /// In the global constraint.
    Global,
}

/// The state of one analysis.
pub(crate) struct Checker<'a> {
    pub(crate) ast: &'a ast::Task,
    pub(crate) env: Option<&'a Environment>,
    pub(crate) diagnostics: Vec<Diagnostic>,
    pub(crate) ir: TaskIr,
    pub(crate) frame_names: HashMap<String, ir::FrameId>,
    pub(crate) relation_names: HashMap<String, ir::RelationId>,
    pub(crate) variables: HashMap<String, usize>,
    /// Index into `ir.single_terminations` by name.
    pub(crate) single_names: HashMap<String, usize>,
    /// Edges that were dropped (undefined frame, self-loop): their
    /// descriptions are not reported again as `relation-not-an-edge`.
    pub(crate) dropped_edges: std::collections::HashSet<String>,
    /// The name span of each relation's edge (for messages).
    pub(crate) relation_name_spans: Vec<Span>,
    /// Every name the task declares, by kind (built on first use).
    pub(crate) declared: std::cell::OnceCell<names::Declared>,
}

impl<'a> Checker<'a> {
    fn new(ast: &'a ast::Task, env: Option<&'a Environment>) -> Self {
        Checker {
            ast,
            env,
            diagnostics: Vec::new(),
            ir: TaskIr {
                name: ast.name.as_ref().map(|n| n.text.clone()),
                environment: ast.environment.as_ref().map(|n| n.text.clone()),
                ..TaskIr::default()
            },
            frame_names: HashMap::new(),
            relation_names: HashMap::new(),
            variables: HashMap::new(),
            single_names: HashMap::new(),
            dropped_edges: std::collections::HashSet::new(),
            relation_name_spans: Vec::new(),
            declared: std::cell::OnceCell::new(),
        }
    }

    fn run(&mut self) {
        self.declare_frames();
        self.declare_edges();
        self.attach_descriptions();
        self.classify_named_frames();
        self.build_graph();
        self.lower_relations();
        self.lower_global();
        self.check_track();
        self.check_fixed_cycles();
        self.lower_overall();
        self.report_variables();
        self.classify_plannability();
    }

    pub(crate) fn emit(&mut self, d: Diagnostic) {
        self.diagnostics.push(d);
    }

    pub(crate) fn is_world_name(name: &str) -> bool {
        name == "Welt" || name == "World"
    }
}
