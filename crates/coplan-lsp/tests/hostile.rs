//! Hostile documents through the real `coplan-lsp` over stdio: a long flat
//! sum in a pose (which once overflowed a tokio worker's stack and killed
//! the process) and nesting 100 000 levels deep get their diagnostics, every
//! request that walks their trees is answered, and the server is still
//! alive and shuts down cleanly afterwards.

mod common;

use common::Client;
use serde_json::{Value, json};

const HEAD: &str = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT   Block\n  FRAME    Welt\n  R : Block -> Welt\nRELATIONS:\n";

const DEPTH: usize = 100_000;

fn codes(diags: &[Value]) -> Vec<&str> {
    diags.iter().filter_map(|d| d["code"].as_str()).collect()
}

/// Every request that walks a document's trees, on `uri`; each must be
/// answered with a result (the graph of a document with syntax errors is
/// an error response: it has no checked graph).
fn walk_everything(c: &mut Client, uri: &str, line: u32, broken: bool) {
    let doc = json!({"uri": uri});
    let at = json!({"textDocument": doc, "position": {"line": line, "character": 20}});
    for (method, params) in [
        (
            "textDocument/semanticTokens/full",
            json!({"textDocument": doc}),
        ),
        ("textDocument/documentSymbol", json!({"textDocument": doc})),
        ("textDocument/foldingRange", json!({"textDocument": doc})),
        ("textDocument/codeLens", json!({"textDocument": doc})),
        (
            "textDocument/formatting",
            json!({"textDocument": doc, "options": {"tabSize": 2, "insertSpaces": true}}),
        ),
        (
            "textDocument/codeAction",
            json!({"textDocument": doc, "range": {"start": {"line": 0, "character": 0}, "end": {"line": line, "character": 0}}, "context": {"diagnostics": []}}),
        ),
        ("textDocument/hover", at.clone()),
        ("textDocument/completion", at.clone()),
        ("textDocument/definition", at.clone()),
        ("coplan/graph", json!({"textDocument": doc})),
    ] {
        let r = c.request(method, params);
        let refused = broken && method == "coplan/graph";
        assert_eq!(r.get("error").is_some(), refused, "{method} on {uri}: {r}");
    }
}

#[test]
fn a_long_flat_sum_and_deep_nesting_are_served() {
    let mut c = Client::server();
    c.initialize(json!({}), json!({"debounceMs": 10}));

    // 1 500 terms in a pose: one flat chain, no depth diagnostic.
    let flat_uri = "file:///tmp/coplan-lsp-flat-sum.coplan";
    let sum = vec!["1"; 1500].join(" + ");
    let flat = format!("{HEAD}  R : START : ({sum}, 0, 0, 0, 0, 0)\n");
    c.open(flat_uri, 1, &flat);
    let diags = c.diagnostics(flat_uri, 1);
    assert!(!codes(&diags).contains(&"CP0018"), "{diags:?}");
    assert!(
        diags.iter().all(|d| d["severity"] != 1),
        "a flat sum is no error: {diags:?}"
    );
    walk_everything(&mut c, flat_uri, 7, false);
    // Formatting it walks the whole chain and changes nothing.
    let edits = c.call(
        "textDocument/formatting",
        json!({"textDocument": {"uri": flat_uri}, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    assert_eq!(edits, json!([]), "the flat sum is formatted already");

    // 100 000 levels: expressions, constraints, termination conditions.
    for (name, body) in [
        (
            "parentheses",
            format!("  R : TZ = {}1{}\n", "(".repeat(DEPTH), ")".repeat(DEPTH)),
        ),
        (
            "unary-minus",
            format!("  R : TZ = {}1\n", "-".repeat(DEPTH)),
        ),
        (
            "calls",
            format!(
                "  R : TZ = {}1{}\n",
                "SQRT(".repeat(DEPTH),
                ")".repeat(DEPTH)
            ),
        ),
        ("not", format!("  R : {}TZ = 1\n", "NOT ".repeat(DEPTH))),
        (
            "conditions",
            format!(
                "  R : START : (0, 0, 0, 0, 0, 0)\n    TERMINATION:\n      STOP : FORCE(TZ) > 5 N\nTERMINATION_CONDITIONS:\n  ENDE : {}STOP{}\n",
                "(".repeat(DEPTH),
                ")".repeat(DEPTH)
            ),
        ),
    ] {
        let uri = format!("file:///tmp/coplan-lsp-deep-{name}.coplan");
        let text = format!("{HEAD}{body}");
        c.open(&uri, 1, &text);
        let diags = c.diagnostics(&uri, 1);
        let deep: Vec<&Value> = diags.iter().filter(|d| d["code"] == "CP0018").collect();
        assert_eq!(deep.len(), 1, "{name}: {diags:?}");
        assert_eq!(deep[0]["severity"], 1, "{name}");
        assert!(
            deep[0]["message"]
                .as_str()
                .unwrap()
                .contains("nested deeper than 256 levels"),
            "{name}: {}",
            deep[0]
        );
        walk_everything(&mut c, &uri, 7, true);
        // An edit that removes the nesting clears the diagnostic.
        c.change(&uri, 2, &format!("{HEAD}  R : TZ = 1\n"));
        let diags = c.diagnostics(&uri, 2);
        assert!(!codes(&diags).contains(&"CP0018"), "{name}: {diags:?}");
    }

    // Still alive: the flat document answers, and the session ends cleanly.
    let r = c.call(
        "textDocument/hover",
        json!({"textDocument": {"uri": flat_uri}, "position": {"line": 5, "character": 2}}),
    );
    assert!(
        r["contents"]["value"].as_str().unwrap().contains('R'),
        "{r}"
    );
    assert!(c.shutdown().success());
}
