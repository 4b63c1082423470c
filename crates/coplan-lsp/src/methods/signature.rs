//! `textDocument/signatureHelp`: the parameters of the built-in call around
//! the cursor and the active one.

use tower_lsp::lsp_types as lsp;

use super::Answer;
use crate::convert::Encoding;
use crate::{Backend, convert};

impl Backend {
    /// `textDocument/signatureHelp`.
    pub(crate) async fn signature(
        &self,
        params: lsp::SignatureHelpParams,
    ) -> Answer<lsp::SignatureHelp> {
        let p = params.text_document_position_params;
        let Some(doc) = self.document(&p.text_document.uri).await else {
            return Ok(None);
        };
        let enc = self.encoding();
        let offset = convert::offset(&doc, enc, p.position);
        let Some(help) = coplan_ide::signature_help(&doc, offset) else {
            return Ok(None);
        };
        let units = |bytes: usize| match enc {
            Encoding::Utf16 => help.label[..bytes].encode_utf16().count() as u32,
            Encoding::Utf8 => bytes as u32,
        };
        let parameters = help
            .parameters
            .iter()
            .map(|p| lsp::ParameterInformation {
                label: lsp::ParameterLabel::LabelOffsets([units(p.range.0), units(p.range.1)]),
                documentation: Some(lsp::Documentation::String(p.doc.clone())),
            })
            .collect();
        let signature = lsp::SignatureInformation {
            label: help.label.clone(),
            documentation: Some(lsp::Documentation::MarkupContent(lsp::MarkupContent {
                kind: lsp::MarkupKind::Markdown,
                value: help.doc.clone(),
            })),
            parameters: Some(parameters),
            active_parameter: Some(help.active_parameter as u32),
        };
        Ok(Some(lsp::SignatureHelp {
            signatures: vec![signature],
            active_signature: Some(0),
            active_parameter: Some(help.active_parameter as u32),
        }))
    }
}
