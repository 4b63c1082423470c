//! `textDocument/documentHighlight`: the occurrences of the name under the
//! cursor, the declaration as a write, the uses as reads.

use coplan_ide::HighlightKind;
use tower_lsp::lsp_types as lsp;

use super::Answer;
use crate::{Backend, convert};

impl Backend {
    /// `textDocument/documentHighlight`.
    pub(crate) async fn highlights(
        &self,
        params: lsp::DocumentHighlightParams,
    ) -> Answer<Vec<lsp::DocumentHighlight>> {
        let p = params.text_document_position_params;
        let Some(doc) = self.document(&p.text_document.uri).await else {
            return Ok(None);
        };
        let enc = self.encoding();
        let offset = convert::offset(&doc, enc, p.position);
        let highlights = coplan_ide::document_highlights(&doc, offset)
            .into_iter()
            .map(|h| lsp::DocumentHighlight {
                range: convert::range(&doc, enc, h.span),
                kind: Some(match h.kind {
                    HighlightKind::Write => lsp::DocumentHighlightKind::WRITE,
                    HighlightKind::Read => lsp::DocumentHighlightKind::READ,
                }),
            })
            .collect();
        Ok(Some(highlights))
    }
}
