//! `reparse` (the editor's incremental parse) gives exactly what a full
//! `parse` of the new text gives: the same concrete tree, AST and
//! diagnostics, after any sequence of random edits of the shipped tasks
//! (`cargo test -p coplan-syntax --test incremental`).

use std::path::Path;

use proptest::prelude::*;

fn corpus() -> &'static [String] {
    static CORPUS: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();
    CORPUS.get_or_init(|| {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tasks");
        let mut files: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "coplan"))
            .collect();
        files.sort();
        files
            .iter()
            .map(|p| std::fs::read_to_string(p).unwrap())
            .collect()
    })
}

const INSERTS: &[&str] = &[
    "",
    "x",
    "1",
    " ",
    "\n",
    "AND",
    " OR ",
    ":",
    "->",
    "(",
    ")",
    ",",
    "°",
    "RELATIONS:\n",
    "  R : A -> B\n",
    "TZ = 5 mm",
    "# comment\n",
    "END_INTERPOLATED",
    "[",
    "]",
];

/// One edit: where (a fraction of the text), how many bytes to remove, what to insert.
#[derive(Clone, Debug)]
struct RandomEdit {
    at: f64,
    remove: usize,
    insert: usize,
}

fn random_edit() -> impl Strategy<Value = RandomEdit> {
    (0.0..1.0f64, 0usize..12, 0..INSERTS.len()).prop_map(|(at, remove, insert)| RandomEdit {
        at,
        remove,
        insert,
    })
}

fn boundary(text: &str, mut offset: usize) -> usize {
    offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    offset
}

/// Applies `e` to `text`; returns the new text and the tree-sitter edit.
fn apply(text: &str, e: &RandomEdit) -> (String, coplan_syntax::tree_sitter::InputEdit) {
    let start = boundary(text, (e.at * text.len() as f64) as usize);
    let end = boundary(text, start + e.remove).max(start);
    let inserted = INSERTS[e.insert];
    let edit = coplan_syntax::input_edit(text, start, end, inserted);
    let mut new = text.to_string();
    new.replace_range(start..end, inserted);
    (new, edit)
}

fn same(incremental: &coplan_syntax::Parse, text: &str) {
    let full = coplan_syntax::parse(text);
    assert_eq!(
        incremental.tree.root_node().to_sexp(),
        full.tree.root_node().to_sexp(),
        "tree of {text:?}"
    );
    assert_eq!(
        coplan_syntax::ast_json(&incremental.ast),
        coplan_syntax::ast_json(&full.ast),
        "AST of {text:?}"
    );
    assert_eq!(
        format!("{:?}", incremental.diagnostics),
        format!("{:?}", full.diagnostics),
        "diagnostics of {text:?}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(64),
        failure_persistence: None,
        .. ProptestConfig::default()
    })]

    /// Each step reparses from the previous step's parse, one edit at a time.
    #[test]
    fn stepwise_reparse_equals_a_full_parse(
        task in 0usize..64,
        edits in prop::collection::vec(random_edit(), 1..8),
    ) {
        let corpus = corpus();
        let mut text = corpus[task % corpus.len()].clone();
        let mut parse = coplan_syntax::parse(&text);
        for e in &edits {
            let (new, edit) = apply(&text, e);
            parse = coplan_syntax::reparse(&parse, &[edit], &new);
            text = new;
            same(&parse, &text);
        }
    }

    /// Several edits at once (one `didChange` with several changes, or
    /// versions skipped by the debounce) reparse from the first parse.
    #[test]
    fn batched_reparse_equals_a_full_parse(
        task in 0usize..64,
        edits in prop::collection::vec(random_edit(), 1..8),
    ) {
        let corpus = corpus();
        let first = corpus[task % corpus.len()].clone();
        let base = coplan_syntax::parse(&first);
        let mut text = first;
        let mut input_edits = Vec::new();
        for e in &edits {
            let (new, edit) = apply(&text, e);
            input_edits.push(edit);
            text = new;
        }
        same(&coplan_syntax::reparse(&base, &input_edits, &text), &text);
    }
}

#[test]
fn input_edit_counts_rows_and_byte_columns() {
    let e = coplan_syntax::input_edit("ab\n°cd\n", 5, 6, "x\nyz");
    assert_eq!((e.start_position.row, e.start_position.column), (1, 2));
    assert_eq!((e.old_end_position.row, e.old_end_position.column), (1, 3));
    assert_eq!((e.new_end_position.row, e.new_end_position.column), (2, 2));
    assert_eq!((e.start_byte, e.old_end_byte, e.new_end_byte), (5, 6, 9));
}
