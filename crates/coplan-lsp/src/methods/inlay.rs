//! `textDocument/inlayHint`: units of bare pose numbers, transforms of the
//! relations at t = 0 and t = 1, and the kinematic state the last plan of
//! this version chose at START.

use coplan_ide::InlayKind;
use tower_lsp::lsp_types as lsp;

use super::Answer;
use crate::{Backend, convert, lock};

impl Backend {
    /// `textDocument/inlayHint`.
    pub(crate) async fn inlays(&self, params: lsp::InlayHintParams) -> Answer<Vec<lsp::InlayHint>> {
        let uri = params.text_document.uri;
        let Some(doc) = self.document(&uri).await else {
            return Ok(None);
        };
        let start_state = {
            let docs = lock(&self.state.docs);
            docs.get(&uri).and_then(|d| {
                d.plan
                    .as_ref()
                    .filter(|p| p.version == d.version)
                    .and_then(|p| p.start_state.clone())
            })
        };
        let enc = self.encoding();
        let span = convert::span(&doc, enc, params.range);
        let hints = coplan_ide::inlay_hints(&doc, span, start_state.as_deref())
            .into_iter()
            .map(|h| lsp::InlayHint {
                // `0°` reads as written; `94 mm` and the longer hints need a space.
                padding_left: Some(h.label != "°"),
                position: convert::position(&doc, enc, h.offset),
                label: lsp::InlayHintLabel::String(h.label),
                kind: match h.kind {
                    InlayKind::Unit | InlayKind::Transform => Some(lsp::InlayHintKind::TYPE),
                    InlayKind::KinematicState => None,
                },
                text_edits: None,
                tooltip: None,
                padding_right: None,
                data: None,
            })
            .collect();
        Ok(Some(hints))
    }
}
