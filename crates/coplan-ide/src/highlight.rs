//! Document highlight: every occurrence of the frame, relation, termination
//! condition or real variable under the cursor, the declaration marked as a
//! write and the uses as reads.

use coplan_diagnostics::Span;

use super::Document;

/// How an occurrence uses its name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HighlightKind {
    /// The declaration (a GRAPH declaration or edge, a termination entry,
    /// the first use of a real variable).
    Write,
    /// A use.
    Read,
}

/// One highlighted occurrence.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Highlight {
    /// Where.
    pub span: Span,
    /// Declaration or use.
    pub kind: HighlightKind,
}

/// The occurrences of the name at `offset`, in source order; empty on
/// anything else (keywords, selectors, numbers).
pub fn document_highlights(doc: &Document, offset: usize) -> Vec<Highlight> {
    let Some(occ) = doc
        .index
        .at(doc.clamp(offset))
        .filter(|o| o.kind.is_navigable())
    else {
        return Vec::new();
    };
    doc.index
        .all_of(occ.kind, &occ.name)
        .map(|o| Highlight {
            span: o.span,
            kind: if o.is_definition {
                HighlightKind::Write
            } else {
                HighlightKind::Read
            },
        })
        .collect()
}
