//! `textDocument/definition`: inside the task, and into the cell file for
//! the ENVIRONMENT name and the frames the cell defines.

use coplan_ide::Target;
use tower_lsp::lsp_types as lsp;

use super::{Answer, cell_location};
use crate::{Backend, convert};

impl Backend {
    /// `textDocument/definition`.
    pub(crate) async fn definition(
        &self,
        params: lsp::GotoDefinitionParams,
    ) -> Answer<lsp::GotoDefinitionResponse> {
        let p = params.text_document_position_params;
        let uri = p.text_document.uri;
        let Some(doc) = self.document(&uri).await else {
            return Ok(None);
        };
        let enc = self.encoding();
        let offset = convert::offset(&doc, enc, p.position);
        let location = match coplan_ide::goto_definition(&doc, offset) {
            Some(Target::Task(span)) => Some(lsp::Location::new(
                uri.clone(),
                convert::range(&doc, enc, span),
            )),
            Some(Target::Cell { file, span }) => cell_location(&file, enc, span),
            None => None,
        };
        Ok(location.map(lsp::GotoDefinitionResponse::Scalar))
    }
}
