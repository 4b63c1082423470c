//! Document links: the references of a task to other files. The language
//! has one, the ENVIRONMENT name, which names a cell file on the cell search
//! path; it links there.

use coplan_diagnostics::Span;

use super::Document;
use super::cell_file::{CellFile, cell_file};

/// A link from a span of the document to a file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DocumentLink {
    /// The linked text.
    pub span: Span,
    /// The file it leads to.
    pub target: CellFile,
    /// What the link is (`cell Zwei_Pumas (robots/cells/Zwei_Pumas.toml)`).
    pub tooltip: String,
}

/// The document's links: the ENVIRONMENT name to its cell file, when the
/// search path has that cell.
pub fn document_links(doc: &Document) -> Vec<DocumentLink> {
    let Some(env) = &doc.analysis.parse.ast.environment else {
        return Vec::new();
    };
    let Some(target) = cell_file(doc) else {
        return Vec::new();
    };
    let place = match &target.path {
        Some(p) => p.display().to_string(),
        None => "shipped with coplan".to_string(),
    };
    vec![DocumentLink {
        span: env.span,
        tooltip: format!("cell `{}` ({place})", env.text),
        target,
    }]
}
