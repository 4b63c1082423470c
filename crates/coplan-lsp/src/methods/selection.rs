//! `textDocument/selectionRange`: the nested spans around each position,
//! from the concrete tree.

use tower_lsp::lsp_types as lsp;

use super::Answer;
use crate::{Backend, convert};

impl Backend {
    /// `textDocument/selectionRange`.
    pub(crate) async fn selections(
        &self,
        params: lsp::SelectionRangeParams,
    ) -> Answer<Vec<lsp::SelectionRange>> {
        let Some(doc) = self.document(&params.text_document.uri).await else {
            return Ok(None);
        };
        let enc = self.encoding();
        let offsets: Vec<usize> = params
            .positions
            .iter()
            .map(|p| convert::offset(&doc, enc, *p))
            .collect();
        let ranges = coplan_ide::selection_ranges(&doc, &offsets)
            .into_iter()
            .map(|chain| {
                // Built from the outside in: each range's parent is the next larger one.
                let mut parent: Option<Box<lsp::SelectionRange>> = None;
                for span in chain.into_iter().rev() {
                    parent = Some(Box::new(lsp::SelectionRange {
                        range: convert::range(&doc, enc, span),
                        parent,
                    }));
                }
                parent.map_or_else(
                    || lsp::SelectionRange {
                        range: lsp::Range::default(),
                        parent: None,
                    },
                    |b| *b,
                )
            })
            .collect();
        Ok(Some(ranges))
    }
}
