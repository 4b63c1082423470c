//! `textDocument/documentLink`: the ENVIRONMENT name to its cell file.

use tower_lsp::lsp_types as lsp;

use super::{Answer, cell_uri};
use crate::{Backend, convert};

impl Backend {
    /// `textDocument/documentLink`.
    pub(crate) async fn links(
        &self,
        params: lsp::DocumentLinkParams,
    ) -> Answer<Vec<lsp::DocumentLink>> {
        let Some(doc) = self.document(&params.text_document.uri).await else {
            return Ok(None);
        };
        let enc = self.encoding();
        let links = coplan_ide::document_links(&doc)
            .into_iter()
            .filter_map(|l| {
                Some(lsp::DocumentLink {
                    range: convert::range(&doc, enc, l.span),
                    target: Some(cell_uri(&l.target)?),
                    tooltip: Some(l.tooltip),
                    data: None,
                })
            })
            .collect();
        Ok(Some(links))
    }
}
