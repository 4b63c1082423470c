//! Selection ranges: from the token at the cursor outwards through every
//! enclosing node of the concrete tree (expression, constraint, relation,
//! section) to the whole file, for "expand selection".

use coplan_diagnostics::Span;

use super::Document;

/// For each offset, the nested spans around it, innermost first, each
/// strictly larger than the one before, ending with the whole text.
pub fn selection_ranges(doc: &Document, offsets: &[usize]) -> Vec<Vec<Span>> {
    offsets
        .iter()
        .map(|&o| chain_at(doc, doc.clamp(o)))
        .collect()
}

fn chain_at(doc: &Document, offset: usize) -> Vec<Span> {
    let mut out: Vec<Span> = Vec::new();
    let root = doc.analysis.parse.tree.root_node();
    let mut node = root.descendant_for_byte_range(offset, offset);
    while let Some(n) = node {
        let span = Span::new(n.start_byte(), n.end_byte().min(doc.text().len()));
        if out.last().is_none_or(|last| span.len() > last.len()) && span.contains(offset) {
            out.push(span);
        }
        node = n.parent();
    }
    let whole = Span::new(0, doc.text().len());
    if out.last() != Some(&whole) {
        out.push(whole);
    }
    out
}
