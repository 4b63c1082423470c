//! `textDocument/semanticTokens/full` with a `resultId`,
//! `textDocument/semanticTokens/full/delta` (the edit from the tokens of
//! that id to the current ones) and `textDocument/semanticTokens/range`.

use std::collections::HashMap;
use std::sync::Mutex;

use coplan_driver::diagnostics::Span;
use coplan_ide as ide;
use tower_lsp::jsonrpc::Result;
use tower_lsp::lsp_types as lsp;

use crate::{Backend, convert, lock};

/// The last full tokens sent per document, under their `resultId`.
#[derive(Debug, Default)]
pub struct TokenCache {
    sent: Mutex<HashMap<lsp::Url, (String, Vec<lsp::SemanticToken>)>>,
}

/// The one edit that turns `old` into `new`: the tokens between their
/// common prefix and common suffix (indices count integers, five a token).
pub fn delta(
    old: &[lsp::SemanticToken],
    new: &[lsp::SemanticToken],
) -> Vec<lsp::SemanticTokensEdit> {
    let prefix = old.iter().zip(new).take_while(|(a, b)| a == b).count();
    let rest = (old.len() - prefix).min(new.len() - prefix);
    let suffix = old[prefix..]
        .iter()
        .rev()
        .zip(new[prefix..].iter().rev())
        .take(rest)
        .take_while(|(a, b)| a == b)
        .count();
    let deleted = old.len() - prefix - suffix;
    let inserted = &new[prefix..new.len() - suffix];
    if deleted == 0 && inserted.is_empty() {
        return Vec::new();
    }
    vec![lsp::SemanticTokensEdit {
        start: (prefix * 5) as u32,
        delete_count: (deleted * 5) as u32,
        data: Some(inserted.to_vec()),
    }]
}

impl Backend {
    async fn current_tokens(&self, uri: &lsp::Url) -> Option<Vec<lsp::SemanticToken>> {
        let doc = self.document(uri).await?;
        let enc = self.encoding();
        Some(convert::semantic_tokens(
            &doc,
            enc,
            &ide::semantic_tokens(&doc),
        ))
    }

    /// Remembers `data` as the tokens sent for `uri`; returns their id.
    fn remember_tokens(&self, uri: &lsp::Url, data: &[lsp::SemanticToken]) -> String {
        let id = self.state.methods.result_id();
        lock(&self.state.methods.tokens.sent).insert(uri.clone(), (id.clone(), data.to_vec()));
        id
    }

    /// `textDocument/semanticTokens/full`.
    pub(crate) async fn tokens_full(
        &self,
        params: lsp::SemanticTokensParams,
    ) -> Result<Option<lsp::SemanticTokensResult>> {
        let uri = params.text_document.uri;
        let Some(data) = self.current_tokens(&uri).await else {
            return Ok(None);
        };
        let result_id = Some(self.remember_tokens(&uri, &data));
        Ok(Some(lsp::SemanticTokensResult::Tokens(
            lsp::SemanticTokens { result_id, data },
        )))
    }

    /// `textDocument/semanticTokens/full/delta`: an edit against the
    /// tokens of `previousResultId`, or the full tokens when that id is not
    /// the last one sent.
    pub(crate) async fn tokens_delta(
        &self,
        params: lsp::SemanticTokensDeltaParams,
    ) -> Result<Option<lsp::SemanticTokensFullDeltaResult>> {
        let uri = params.text_document.uri;
        let Some(data) = self.current_tokens(&uri).await else {
            return Ok(None);
        };
        let previous = lock(&self.state.methods.tokens.sent)
            .get(&uri)
            .filter(|(id, _)| *id == params.previous_result_id)
            .map(|(_, old)| old.clone());
        let result_id = Some(self.remember_tokens(&uri, &data));
        Ok(Some(match previous {
            Some(old) => {
                lsp::SemanticTokensFullDeltaResult::TokensDelta(lsp::SemanticTokensDelta {
                    result_id,
                    edits: delta(&old, &data),
                })
            }
            None => {
                lsp::SemanticTokensFullDeltaResult::Tokens(lsp::SemanticTokens { result_id, data })
            }
        }))
    }

    /// `textDocument/semanticTokens/range`: the tokens that overlap the range.
    pub(crate) async fn tokens_range(
        &self,
        params: lsp::SemanticTokensRangeParams,
    ) -> Result<Option<lsp::SemanticTokensRangeResult>> {
        let Some(doc) = self.document(&params.text_document.uri).await else {
            return Ok(None);
        };
        let enc = self.encoding();
        let range: Span = convert::span(&doc, enc, params.range);
        let tokens: Vec<ide::SemanticToken> = ide::semantic_tokens(&doc)
            .into_iter()
            .filter(|t| t.span.end > range.start && t.span.start < range.end)
            .collect();
        Ok(Some(lsp::SemanticTokensRangeResult::Tokens(
            lsp::SemanticTokens {
                result_id: None,
                data: convert::semantic_tokens(&doc, enc, &tokens),
            },
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(delta_line: u32, delta_start: u32) -> lsp::SemanticToken {
        lsp::SemanticToken {
            delta_line,
            delta_start,
            length: 1,
            token_type: 0,
            token_modifiers_bitset: 0,
        }
    }

    fn apply(
        old: &[lsp::SemanticToken],
        edits: &[lsp::SemanticTokensEdit],
    ) -> Vec<lsp::SemanticToken> {
        let mut out = old.to_vec();
        for e in edits.iter().rev() {
            let start = e.start as usize / 5;
            let end = start + e.delete_count as usize / 5;
            out.splice(start..end, e.data.clone().unwrap_or_default());
        }
        out
    }

    #[test]
    fn a_delta_turns_the_old_tokens_into_the_new() {
        let cases: [(&[lsp::SemanticToken], &[lsp::SemanticToken]); 5] = [
            (&[t(0, 1), t(1, 0), t(0, 2)], &[t(0, 1), t(2, 0), t(0, 2)]),
            (&[t(0, 1)], &[t(0, 1), t(0, 1)]),
            (&[t(0, 1), t(0, 1)], &[t(0, 1)]),
            (&[], &[t(3, 3)]),
            (&[t(1, 1)], &[t(1, 1)]),
        ];
        for (old, new) in cases {
            assert_eq!(apply(old, &delta(old, new)), new);
        }
        assert!(delta(&[t(1, 1)], &[t(1, 1)]).is_empty());
    }
}
