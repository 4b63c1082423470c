//! Runs `test/corpus/*.txt` through the compiled parser, like `tree-sitter test`,
//! so that `cargo test` checks the corpus on machines without the tree-sitter CLI.

use std::path::Path;

struct Case {
    file: String,
    title: String,
    input: String,
    expected: String,
}

fn is_rule(line: &str, c: char) -> bool {
    line.len() >= 3 && line.chars().all(|x| x == c)
}

fn read_cases(path: &Path) -> Vec<Case> {
    let text = std::fs::read_to_string(path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut cases = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        if !is_rule(lines[i], '=') {
            i += 1;
            continue;
        }
        let title = lines.get(i + 1).copied().unwrap_or("").trim().to_string();
        i += 3; // rule, title, rule
        let mut input = Vec::new();
        while i < lines.len() && !is_rule(lines[i], '-') {
            input.push(lines[i]);
            i += 1;
        }
        i += 1;
        let mut expected = Vec::new();
        while i < lines.len()
            && !(is_rule(lines[i], '=') && lines.get(i + 2).is_some_and(|l| is_rule(l, '=')))
        {
            expected.push(lines[i]);
            i += 1;
        }
        let mut input = input.join("\n");
        // tree-sitter strips the blank line after the header and before the divider.
        input = input.trim_matches('\n').to_string();
        input.push('\n');
        cases.push(Case {
            file: path.file_name().unwrap().to_string_lossy().into_owned(),
            title,
            input,
            expected: expected.join("\n"),
        });
    }
    cases
}

fn normalise(sexp: &str) -> String {
    let collapsed = sexp.split_whitespace().collect::<Vec<_>>().join(" ");
    collapsed.replace(" )", ")").replace("( ", "(")
}

#[test]
fn corpus_matches_compiled_parser() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("test/corpus");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    let mut parser = tree_sitter::Parser::new();
    parser
        .set_language(&tree_sitter_coplan::LANGUAGE.into())
        .unwrap();
    let mut failures = Vec::new();
    let mut count = 0;
    for file in files
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "txt"))
    {
        for case in read_cases(file) {
            count += 1;
            let tree = parser.parse(&case.input, None).unwrap();
            let actual = normalise(&tree.root_node().to_sexp());
            let expected = normalise(&case.expected);
            if actual != expected {
                failures.push(format!(
                    "{}: {}\n  expected: {expected}\n    actual: {actual}",
                    case.file, case.title
                ));
            }
        }
    }
    assert!(count >= 50, "only {count} corpus cases found");
    assert!(
        failures.is_empty(),
        "{} of {count} corpus cases differ:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn every_named_node_type_appears_in_the_corpus() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let types: serde_json::Value = serde_json::from_str(tree_sitter_coplan::NODE_TYPES).unwrap();
    let mut expected_text = String::new();
    for entry in std::fs::read_dir(root.join("test/corpus")).unwrap() {
        let path = entry.unwrap().path();
        for case in read_cases(&path) {
            expected_text.push_str(&case.expected);
            expected_text.push(' ');
        }
    }
    let mut missing = Vec::new();
    for node in types.as_array().unwrap() {
        let named = node["named"].as_bool().unwrap_or(false);
        let is_supertype = node.get("subtypes").is_some();
        let name = node["type"].as_str().unwrap();
        if named && !is_supertype && !expected_text.contains(&format!("({name}")) {
            missing.push(name.to_string());
        }
    }
    assert!(
        missing.is_empty(),
        "named node types in no corpus case: {missing:?}"
    );
}
