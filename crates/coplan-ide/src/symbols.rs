//! The name index of a document: the occurrences that semantic analysis
//! resolved ([`coplan_sema::occurrences`]), with lookups by offset and name.

use coplan_driver::Analysis;
pub use coplan_sema::occurrences::{NameKind, Occurrence};

/// All occurrences, in source order.
#[derive(Debug, Default)]
pub(crate) struct Index {
    pub(crate) occurrences: Vec<Occurrence>,
}

/// True for a built-in selector or function name, in any spelling.
pub(crate) fn is_selector(name: &str) -> bool {
    coplan_syntax::builtins::builtin_named(name).is_some()
}

/// True for the built-ins that semantic tokens show as functions (sensors,
/// real-time selectors, measures, functions, with their aliases).
pub(crate) fn is_function(name: &str) -> bool {
    coplan_syntax::builtins::builtin_named(name).is_some_and(|b| b.kind.is_function())
}

impl Index {
    pub(crate) fn build(analysis: &Analysis) -> Index {
        Index {
            occurrences: coplan_sema::occurrences::occurrences(
                &analysis.parse.ast,
                analysis.ir.as_ref(),
            ),
        }
    }

    /// The occurrence under `offset` (the end of a name counts, for cursors
    /// just after it).
    pub(crate) fn at(&self, offset: usize) -> Option<&Occurrence> {
        let inside = self
            .occurrences
            .iter()
            .find(|o| o.span.start <= offset && offset < o.span.end);
        inside.or_else(|| self.occurrences.iter().find(|o| o.span.end == offset))
    }

    /// Every occurrence of the same name and kind.
    pub(crate) fn all_of<'s>(
        &'s self,
        kind: NameKind,
        name: &'s str,
    ) -> impl Iterator<Item = &'s Occurrence> + 's {
        self.occurrences
            .iter()
            .filter(move |o| o.kind == kind && o.name == name)
    }
}
