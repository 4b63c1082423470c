//! Incremental parsing for editors: the edits of a change as tree-sitter
//! edits, and a reparse that edits the previous tree instead of parsing the
//! new text from scratch. Lowering then runs on the new tree as after
//! [`parse`](crate::parse); the result equals a full parse of the new text.

use tree_sitter::{InputEdit, Point};

use crate::{Parse, parse_with_old_tree};

/// The tree-sitter edit that replaces `start..old_end` of `before` (byte
/// offsets on character boundaries, `start <= old_end <= before.len()`) by
/// `inserted`.
pub fn input_edit(before: &str, start: usize, old_end: usize, inserted: &str) -> InputEdit {
    let start_position = point(before, start);
    InputEdit {
        start_byte: start,
        old_end_byte: old_end,
        new_end_byte: start + inserted.len(),
        start_position,
        old_end_position: point(before, old_end),
        new_end_position: advance(start_position, inserted),
    }
}

/// The row and byte column of `offset` in `text`.
fn point(text: &str, offset: usize) -> Point {
    let before = &text.as_bytes()[..offset];
    match before.iter().rposition(|&b| b == b'\n') {
        Some(nl) => Point::new(bytecount(before, b'\n'), offset - nl - 1),
        None => Point::new(0, offset),
    }
}

fn bytecount(bytes: &[u8], byte: u8) -> usize {
    bytes.iter().filter(|&&b| b == byte).count()
}

/// The point after `inserted` written at `start`.
fn advance(start: Point, inserted: &str) -> Point {
    match inserted.rfind('\n') {
        Some(nl) => Point::new(
            start.row + bytecount(inserted.as_bytes(), b'\n'),
            inserted.len() - nl - 1,
        ),
        None => Point::new(start.row, start.column + inserted.len()),
    }
}

/// Parses `new_text`, the text of `previous` after `edits` (in the order
/// they were applied, each in the coordinates of the text before it), by
/// editing the previous tree and letting tree-sitter reuse what did not
/// change.
///
/// Where the new text has a syntax error, it is parsed from scratch: error
/// recovery over a reused tree can end in other parse states than a fresh
/// parse, and the syntax diagnostics (their "expected" lists) read those
/// states; a well-formed text gets the same tree either way.
pub fn reparse(previous: &Parse, edits: &[InputEdit], new_text: &str) -> Parse {
    let mut tree = previous.tree.clone();
    for edit in edits {
        tree.edit(edit);
    }
    let parse = parse_with_old_tree(new_text, Some(&tree));
    if parse.tree.root_node().has_error() {
        return crate::parse(new_text);
    }
    parse
}
