//! Diagnostics for every phase of coplan.
//!
//! A [`Diagnostic`] has a stable [`Code`] (`CP0xxx` syntax, `CP1xxx` names and
//! graph, `CP2xxx` types and units, `CP3xxx` constraint consistency, `CP4xxx`
//! world, `CP5xxx` planning, `CP6xxx` timing, `CP7xxx` code generation), a
//! [`Severity`], a short lowercase message, one primary [`Span`], secondary
//! [`Label`]s, `help:`/`note:` lines and optional machine-applicable
//! [`Suggestion`]s (the language server turns them into code actions).
//!
//! The renderers in [`render`] turn diagnostics into rustc/ruff-style text
//! ([`render::human`]) and JSON ([`render::json`]).

mod code;
mod diagnostic;
pub mod render;
mod span;

pub use code::{Code, CodeInfo};
pub use diagnostic::{Diagnostic, Label, Severity, Suggestion};
pub use span::{LineCol, LineIndex, Span};

/// True when any diagnostic in `diagnostics` is an error.
pub fn has_errors(diagnostics: &[Diagnostic]) -> bool {
    diagnostics.iter().any(|d| d.severity == Severity::Error)
}
