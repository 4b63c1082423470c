//! The indent query read as nvim-treesitter reads it: every line of the
//! shipped tasks (in the canonical layout of `coplanc fmt`) gets the indent
//! it has, and a new line typed after the last line of a file gets the
//! indent of the relation or section it continues.
//!
//! [`indent_of`] follows nvim-treesitter's rules for `@indent.begin`,
//! `@indent.branch`, `@indent.end`, `@indent.dedent`, `@indent.auto` and
//! `@indent.zero` with the `indent.immediate` and
//! `indent.start_at_same_line` settings: an empty line is indented from the
//! last node of the line above (or, when that node ends an indented block,
//! from the node at the line itself); the indent is one step for every
//! enclosing `@indent.begin` node that spans lines and does not start on the
//! line, counted once per starting row.

use std::collections::{HashMap, HashSet};

use tree_sitter::{Node, Parser, Point, Query, QueryCursor, StreamingIterator, Tree};

const STEP: usize = 2;

struct Captures {
    by_kind: HashMap<String, HashSet<usize>>,
    immediate: HashSet<usize>,
    same_line: HashSet<usize>,
}

fn captures(tree: &Tree, text: &str) -> Captures {
    let language = tree_sitter_coplan::LANGUAGE.into();
    let query = Query::new(&language, tree_sitter_coplan::INDENTS_QUERY).unwrap();
    let mut cursor = QueryCursor::new();
    let mut by_kind: HashMap<String, HashSet<usize>> = HashMap::new();
    let (mut immediate, mut same_line) = (HashSet::new(), HashSet::new());
    let mut matches = cursor.matches(&query, tree.root_node(), text.as_bytes());
    while let Some(m) = matches.next() {
        let settings = query.property_settings(m.pattern_index);
        let is_set = |key: &str| settings.iter().any(|p| &*p.key == key);
        for c in m.captures {
            let name = query.capture_names()[c.index as usize];
            if name.starts_with('_') {
                continue;
            }
            let id = c.node.id();
            by_kind.entry(name.to_string()).or_default().insert(id);
            if name == "indent.begin" && is_set("indent.immediate") {
                immediate.insert(id);
            }
            if name == "indent.begin" && is_set("indent.start_at_same_line") {
                same_line.insert(id);
            }
        }
    }
    Captures {
        by_kind,
        immediate,
        same_line,
    }
}

impl Captures {
    fn has(&self, kind: &str, node: Node) -> bool {
        self.by_kind
            .get(kind)
            .is_some_and(|ids| ids.contains(&node.id()))
    }
}

fn leading_spaces(line: &str) -> usize {
    line.len() - line.trim_start().len()
}

fn node_at<'t>(tree: &'t Tree, row: usize, column: usize) -> Node<'t> {
    let p = Point { row, column };
    tree.root_node().descendant_for_point_range(p, p).unwrap()
}

/// The indent of line `row` of `text`, as nvim-treesitter computes it.
fn indent_of(text: &str, row: usize) -> usize {
    let mut parser = Parser::new();
    parser
        .set_language(&tree_sitter_coplan::LANGUAGE.into())
        .unwrap();
    let tree = parser.parse(text, None).unwrap();
    let q = captures(&tree, text);
    let lines: Vec<&str> = text.split('\n').collect();
    let line = lines[row];
    let mut node = if line.trim().is_empty() {
        let Some(prev) = (0..row).rev().find(|&r| !lines[r].trim().is_empty()) else {
            return 0;
        };
        let last = node_at(&tree, prev, lines[prev].len().saturating_sub(1));
        if q.has("indent.end", last) {
            node_at(&tree, row, 0)
        } else {
            last
        }
    } else {
        node_at(&tree, row, leading_spaces(line))
    };
    if q.has("indent.zero", node) {
        return 0;
    }
    let mut indent: isize = 0;
    let mut processed_rows = HashSet::new();
    loop {
        let (srow, erow) = (node.start_position().row, node.end_position().row);
        let begin = q.has("indent.begin", node);
        if !begin && q.has("indent.auto", node) && srow < row && row <= erow {
            // Keep the indent of the line above.
            return leading_spaces(lines[row.saturating_sub(1)]);
        }
        let mut processed = false;
        if !processed_rows.contains(&srow)
            && ((q.has("indent.branch", node) && srow == row)
                || (q.has("indent.dedent", node) && srow != row))
        {
            indent -= STEP as isize;
            processed = true;
        }
        let in_error = node.parent().is_some_and(|p| p.has_error());
        if !processed_rows.contains(&srow)
            && begin
            && (srow != erow || in_error || q.immediate.contains(&node.id()))
            && (srow != row || q.same_line.contains(&node.id()))
        {
            indent += STEP as isize;
            processed = true;
        }
        if processed {
            processed_rows.insert(srow);
        }
        match node.parent() {
            Some(p) => node = p,
            None => break,
        }
    }
    indent.max(0) as usize
}

fn shipped_tasks() -> Vec<(String, String)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../tasks");
    let mut tasks: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| {
            let path = e.ok()?.path();
            (path.extension()? == "coplan").then(|| {
                let text = std::fs::read_to_string(&path).unwrap();
                (path.display().to_string(), text)
            })
        })
        .collect();
    tasks.sort();
    assert!(tasks.len() >= 15, "the shipped tasks");
    tasks
}

/// The text with an empty line inserted after line `row` (as `o` in an
/// editor makes it), and the new line's row.
fn with_new_line_after(text: &str, row: usize) -> (String, usize) {
    let mut lines: Vec<&str> = text.split('\n').collect();
    lines.insert(row + 1, "");
    (lines.join("\n"), row + 1)
}

#[test]
fn every_line_of_the_shipped_tasks_gets_its_canonical_indent() {
    let mut wrong = Vec::new();
    for (path, text) in shipped_tasks() {
        for (row, line) in text.split('\n').enumerate() {
            if line.trim().is_empty() || line.trim_start().starts_with('#') {
                continue; // comments keep the indent they are given
            }
            let got = indent_of(&text, row);
            if got != leading_spaces(line) {
                wrong.push(format!("{path}:{}: {got} for `{line}`", row + 1));
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// The last line that is not blank.
fn last_line(text: &str) -> usize {
    text.split('\n')
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(r, _)| r)
        .last()
        .unwrap()
}

#[test]
fn a_new_line_at_the_end_of_the_file_continues_what_is_above_it() {
    let head = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  EFFECTOR Puma_1\n  OBJECT Block\n  FRAME Welt\n  G : Puma_1 -> Block\n  T : Block -> Welt\nRELATIONS:\n";
    let cases = [
        // After a one-line relation ending in a pose: the next relation.
        ("  G : FIXED : (0, 0, 0, 0, 0, 0)\n", 2),
        // After a constraint of a multi-line relation: its next constraint.
        ("  T :\n    START : (0, 0, 0, 0, 0, 0) AND\n    TZ = 1\n", 4),
        // The same when the last constraint ends in a pose.
        (
            "  T :\n    START : (0, 0, 0, 0, 0, 0) AND\n    GOAL : (1, 0, 0, 0, 0, 0)\n",
            4,
        ),
        // After an AND whose right side is not typed yet: at the end of the
        // file the parser cannot attach the AND to the relation (it is an
        // ERROR of the file), so the query gives the section's level, not 0.
        (
            "  T :\n    START : (0, 0, 0, 0, 0, 0) AND\n    TZ = 1 AND\n",
            2,
        ),
    ];
    for (body, want) in cases {
        let text = format!("{head}{body}");
        let (edited, row) = with_new_line_after(&text, last_line(&text));
        assert_eq!(indent_of(&edited, row), want, "after:\n{body}");
    }
    // The shipped tasks end with a constraint: a new line after it stays
    // inside the relation or the section, never at column 0.
    for (path, text) in shipped_tasks() {
        let last = last_line(&text);
        let (edited, row) = with_new_line_after(&text, last);
        let got = indent_of(&edited, row);
        let above = leading_spaces(text.split('\n').nth(last).unwrap());
        assert!(
            got > 0 && got <= above.max(STEP),
            "{path}: {got} after line {}",
            last + 1
        );
    }
}

#[test]
fn an_and_in_the_middle_of_a_relation_continues_one_level_in() {
    let text = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT Block\n  FRAME Welt\n  T : Block -> Welt\nRELATIONS:\n  T :\n    START : (0, 0, 0, 0, 0, 0) AND\n    TZ = 1 AND\n  U : FIXED : (0, 0, 0, 0, 0, 0)\n";
    let (edited, row) = with_new_line_after(text, 9);
    assert_eq!(indent_of(&edited, row), 4);
}
