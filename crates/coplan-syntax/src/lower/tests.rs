//! The shortcuts of lowering checked against the general path, and the nesting limit.

use super::*;

/// Lowers `text` with and without the shortcuts; both must agree.
fn check(name: &str, text: &str) {
    let mut parser = tree_sitter::Parser::new();
    parser.set_language(&crate::language()).unwrap();
    let tree = parser.parse(text, None).unwrap();
    let root = tree.root_node();
    let mut fast = Lowerer::new(text, root);
    let fast_ast = fast.task(root);
    let mut general = Lowerer::new(text, root);
    general.fast = false;
    let general_ast = general.task(root);
    assert_eq!(
        fast_ast, general_ast,
        "{name}: the shortcuts change the AST"
    );
    assert_eq!(
        fast.diagnostics, general.diagnostics,
        "{name}: the shortcuts change the diagnostics"
    );
}

fn files(dir: &str, extension: &str) -> Vec<(String, String)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut out: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == extension))
        .map(|p| {
            (
                p.display().to_string(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

#[test]
fn shortcuts_agree_with_the_general_path_on_files() {
    let mut inputs = files("../../tasks", "coplan");
    inputs.extend(files("tests/broken", "coplan"));
    for (path, corpus) in files("../../tree-sitter-coplan/test/corpus", "txt") {
        // The input of a case runs from its header to the `---` line.
        for (i, case) in corpus.split("\n---").enumerate() {
            let input = case.rsplit("=\n").next().unwrap_or("");
            inputs.push((format!("{path} case {i}"), input.to_string()));
        }
    }
    for (name, text) in &inputs {
        check(name, text);
    }
}

#[test]
fn shortcuts_agree_with_the_general_path_on_edited_tasks() {
    // Every line removed, every word removed, truncated after every word:
    // syntax errors in all places, next to error-free constructs.
    for (name, text) in files("../../tasks", "coplan") {
        let lines: Vec<&str> = text.lines().collect();
        for k in 0..lines.len() {
            let mut edited = lines.clone();
            edited.remove(k);
            check(&format!("{name} without line {k}"), &edited.join("\n"));
        }
        let mut at = 0;
        for word in text.split_inclusive(char::is_whitespace) {
            let w = word.trim_end();
            if !w.is_empty() {
                let removed = format!("{}{}", &text[..at], &text[at + w.len()..]);
                check(&format!("{name} without the word at {at}"), &removed);
                check(
                    &format!("{name} cut at {}", at + w.len()),
                    &text[..at + w.len()],
                );
            }
            at += word.len();
        }
    }
}

#[test]
fn numeric_poses_read_from_the_text_match_the_tree() {
    let poses = [
        "(0, -450.5, 100, 0, 0, 90)",
        "(1., .5, 1e5, 1E+5, 2.5e-3, 7)",
        "( - 5 , + 6,\n\t-7\n)",
        "(1, 2)",
        "(1, 2, 3, 4, 5, 6, 7, 8)",
        "(1e999, 0, 0, 0, 0, 0)",
        "(1, 2 mm, 3, 0, 0, 0)",
        "(1, # note\n 2, 3, 0, 0, 0)",
        "(1 + 2, -x, (3), 0, 0, 0)",
        "(--1, 0, 0, 0, 0, 0)",
        "(1e, 0, 0, 0, 0, 0)",
        "(1,, 0, 0, 0, 0)",
        "(., 0, 0, 0, 0, 0)",
        "(١, 0, 0, 0, 0, 0)",
    ];
    for pose in poses {
        let text = format!(
            "TASK: T\nENVIRONMENT: E\nGRAPH:\n  R : A -> B\nRELATIONS:\n  R : START : {pose} AND\n    LINEAR_INTERPOLATED : {pose}, {pose} END_INTERPOLATED\n"
        );
        check(pose, &text);
    }
}

#[test]
fn shortcuts_agree_with_the_general_path_on_the_benchmark_task() {
    check("generated task", &super::bench_task::generated_task(300));
}

const HEAD: &str = "TASK: T\nENVIRONMENT: E\nGRAPH:\n  R : A -> B\nRELATIONS:\n";

fn deep_reports(text: &str) -> Vec<Diagnostic> {
    crate::parse(text)
        .diagnostics
        .into_iter()
        .filter(|d| d.code == codes::NESTING_TOO_DEEP.code)
        .collect()
}

#[test]
fn nesting_is_read_up_to_the_limit_and_reported_where_it_crosses_it() {
    // The overall condition is level 1, each parenthesis one more: 255
    // parentheses put `A` at level 256, 256 put it at 257.
    let condition = |n: usize| {
        format!(
            "{HEAD}  R : TZ = 1\n    TERMINATION:\n      A : TZ = 2\nTERMINATION_CONDITIONS:\n  E : {}A{}\n",
            "(".repeat(n),
            ")".repeat(n)
        )
    };
    assert!(deep_reports(&condition(MAX_NESTING - 1)).is_empty());
    let text = condition(MAX_NESTING);
    let reports = deep_reports(&text);
    assert_eq!(reports.len(), 1, "{reports:?}");
    let at = text.rfind('A').unwrap();
    assert_eq!(reports[0].span, Span::new(at, at + 1));
    assert_eq!(
        reports[0].message,
        "termination condition nested deeper than 256 levels"
    );
    check("at the limit", &condition(MAX_NESTING - 1));
    check("over the limit", &text);

    // What lies deeper is missing from the tree; the levels above are there.
    let parse = crate::parse(&text);
    let mut body = &parse.ast.termination_conditions.unwrap().items[0]
        .body
        .clone()
        .unwrap();
    let mut parentheses = 0;
    while let OverallKind::Paren(inner) = &body.kind {
        body = inner;
        parentheses += 1;
    }
    assert_eq!(parentheses, MAX_NESTING);
    assert_eq!(body.kind, OverallKind::Missing);

    // Expressions and constraints count together, from the relation.
    let mixed = format!(
        "{HEAD}  R : {}TZ = {}1{}{}\n",
        "NOT (".repeat(100),
        "-".repeat(200),
        "",
        ")".repeat(100)
    );
    let reports = deep_reports(&mixed);
    assert_eq!(reports.len(), 1, "{reports:?}");
    assert_eq!(
        reports[0].message,
        "expression nested deeper than 256 levels"
    );
}

#[test]
fn a_long_chain_is_one_node_however_long() {
    let relation = |body: String| {
        let parse = crate::parse(&format!("{HEAD}  R : TZ = 0 AND {body}\n"));
        assert!(
            parse.diagnostics.is_empty(),
            "{:?}",
            &parse.diagnostics[..1]
        );
        let body = parse.ast.relations.unwrap().items[0].body.clone().unwrap();
        let ConstraintKind::And(items) = body.kind else {
            panic!("not a conjunction");
        };
        items
    };
    let items = relation(format!("TX < {}", vec!["1"; 100_000].join(" + ")));
    let ConstraintKind::Compare(cmp) = &items[1].kind else {
        panic!()
    };
    let ExprKind::Binary { rest, .. } = &cmp.right.kind else {
        panic!()
    };
    assert_eq!(rest.len(), 99_999);
    assert_eq!(relation(vec!["TX < 1"; 50_000].join(" AND ")).len(), 50_001);
}

#[test]
fn chains_keep_the_order_of_their_operations() {
    let parse = crate::parse(&format!("{HEAD}  R : TZ = 1 + 2 - 3 * 4 / 5\n"));
    let body = parse.ast.relations.unwrap().items[0].body.clone().unwrap();
    let ConstraintKind::Compare(cmp) = body.kind else {
        panic!()
    };
    let ExprKind::Binary { first, rest } = &cmp.right.kind else {
        panic!()
    };
    assert!(matches!(first.kind, ExprKind::Number { value, .. } if value == 1.0));
    let ops: Vec<BinaryOp> = rest.iter().map(|s| s.op).collect();
    assert_eq!(ops, [BinaryOp::Add, BinaryOp::Sub]);
    // `3 * 4 / 5` is the right operand of `-`: a chain of its own.
    let ExprKind::Binary { rest: inner, .. } = &rest[1].right.kind else {
        panic!()
    };
    let ops: Vec<BinaryOp> = inner.iter().map(|s| s.op).collect();
    assert_eq!(ops, [BinaryOp::Mul, BinaryOp::Div]);
    // Each step spans the operation up to it, as a binary node would.
    let text = "1 + 2 - 3 * 4 / 5";
    let start = first.span.start;
    assert_eq!(rest[0].span, Span::new(start, start + "1 + 2".len()));
    assert_eq!(rest[1].span, Span::new(start, start + text.len()));
    assert_eq!(cmp.right.span, rest[1].span);
}

#[test]
fn junctions_nest_only_where_the_operator_changes() {
    let parse = crate::parse(&format!(
        "{HEAD}  R : TX < 1 AND TY < 1 OR TZ < 1 AND RX < 1 OR RY < 1\n"
    ));
    let body = parse.ast.relations.unwrap().items[0].body.clone().unwrap();
    let ConstraintKind::Or(items) = body.kind else {
        panic!("{:?}", body.kind)
    };
    assert_eq!(items.len(), 3);
    assert!(matches!(&items[0].kind, ConstraintKind::And(a) if a.len() == 2));
    assert!(matches!(&items[1].kind, ConstraintKind::And(a) if a.len() == 2));
    assert!(matches!(&items[2].kind, ConstraintKind::Compare(_)));
}

#[test]
fn a_cross_product_counts_a_level_per_product() {
    // `a × b × c` is formatted `CROSS(CROSS(a, b), c)`: as deep as that.
    let chain = |n: usize| format!("{HEAD}  R : TZ = {}\n", vec!["X_AXIS"; n].join(" × "));
    assert!(deep_reports(&chain(200)).is_empty());
    assert_eq!(deep_reports(&chain(400)).len(), 1);
    let text = chain(200);
    let formatted = crate::format::format_text(&text).unwrap();
    assert!(formatted.contains("CROSS(CROSS(CROSS("));
    assert!(crate::parse(&formatted).diagnostics.is_empty());
}
