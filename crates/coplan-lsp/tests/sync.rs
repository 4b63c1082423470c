//! End-to-end tests of incremental sync, pull diagnostics, semantic-token
//! deltas and ranges, range formatting (and formatting around syntax
//! errors) and code-lens resolve: the real `coplan-lsp` binary over stdio.

mod common;

use std::path::Path;
use std::time::Duration;

use common::{Client, task};
use serde_json::{Value, json};

fn started(capabilities: Value) -> Client {
    let mut c = Client::server();
    c.initialize(capabilities, json!({"debounceMs": 0, "planOnSave": false}));
    c
}

/// A byte offset from an LSP position (UTF-16 columns).
fn offset(text: &str, pos: &Value) -> usize {
    let line = pos["line"].as_u64().unwrap() as usize;
    let character = pos["character"].as_u64().unwrap() as usize;
    let start: usize = text.split_inclusive('\n').take(line).map(str::len).sum();
    let mut units = 0;
    for (i, ch) in text[start..].char_indices() {
        if units >= character || ch == '\n' {
            return start + i;
        }
        units += ch.len_utf16();
    }
    text.len()
}

/// The LSP position of a byte offset (UTF-16 columns).
fn position(text: &str, offset: usize) -> Value {
    let before = &text[..offset];
    let line = before.matches('\n').count();
    let column = before[before.rfind('\n').map_or(0, |i| i + 1)..]
        .encode_utf16()
        .count();
    json!({"line": line, "character": column})
}

fn apply_edits(text: &str, edits: &Value) -> String {
    let mut spans: Vec<(usize, usize, String)> = edits
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            (
                offset(text, &e["range"]["start"]),
                offset(text, &e["range"]["end"]),
                e["newText"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    spans.sort_by_key(|s| std::cmp::Reverse(s.0));
    let mut out = text.to_string();
    for (start, end, new) in spans {
        out.replace_range(start..end, &new);
    }
    out
}

/// A small deterministic random source (the test must not depend on a seed file).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self, bound: usize) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 33) as usize) % bound.max(1)
    }
}

const INSERTS: &[&str] = &[
    "",
    "x",
    "1",
    " ",
    "\n",
    "AND ",
    ":",
    "->",
    "(",
    ")",
    "°",
    "Greifpunkt_1",
    "# c\n",
];

fn boundary(text: &str, mut at: usize) -> usize {
    at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

fn diagnostics_without_uri(diags: Vec<Value>, uri: &str) -> String {
    Value::Array(diags).to_string().replace(uri, "URI")
}

#[test]
fn incremental_edits_give_the_text_and_diagnostics_of_a_full_sync() {
    let mut c = started(json!({}));
    let (a, b) = (
        "file:///tmp/coplan-sync-a.coplan",
        "file:///tmp/coplan-sync-b.coplan",
    );
    let mut text = task("transport");
    c.open(a, 1, &text);
    c.open(b, 1, &text);
    let mut rng = Lcg(25);
    for version in 2..40 {
        // One to three ranged changes per notification, each in the text
        // after the ones before it; now and then one past the end (clamped).
        let mut changes = Vec::new();
        for _ in 0..1 + rng.next(3) {
            let start = boundary(&text, rng.next(text.len() + 1));
            let end = boundary(&text, start + rng.next(8)).max(start);
            let inserted = INSERTS[rng.next(INSERTS.len())];
            let (from, to) = if rng.next(10) == 0 {
                (
                    json!({"line": 9999, "character": 0}),
                    json!({"line": 9999, "character": 5}),
                )
            } else {
                (position(&text, start), position(&text, end))
            };
            let (start, end) = (
                offset(&text, &from).min(text.len()),
                offset(&text, &to).min(text.len()),
            );
            text.replace_range(start..end.max(start), inserted);
            changes.push(json!({"range": {"start": from, "end": to}, "text": inserted}));
        }
        c.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": a, "version": version}, "contentChanges": changes}),
        );
        c.change(b, version, &text);
        let (da, db) = (c.diagnostics(a, version), c.diagnostics(b, version));
        assert_eq!(
            diagnostics_without_uri(da, a),
            diagnostics_without_uri(db, b),
            "v{version}: {text}"
        );
        let tokens = |c: &mut Client, uri: &str| {
            c.call(
                "textDocument/semanticTokens/full",
                json!({"textDocument": {"uri": uri}}),
            )["data"]
                .clone()
        };
        assert_eq!(
            tokens(&mut c, a),
            tokens(&mut c, b),
            "v{version}: the texts differ"
        );
        let fold = |c: &mut Client, uri: &str| {
            c.call(
                "textDocument/foldingRange",
                json!({"textDocument": {"uri": uri}}),
            )
        };
        assert_eq!(fold(&mut c, a), fold(&mut c, b), "v{version}");
    }
}

#[test]
fn initialize_announces_the_new_capabilities() {
    let mut c = Client::server();
    let caps = c.initialize(json!({}), Value::Null)["capabilities"].clone();
    assert_eq!(caps["textDocumentSync"]["change"], 2);
    assert_eq!(caps["semanticTokensProvider"]["full"]["delta"], true);
    assert_eq!(caps["semanticTokensProvider"]["range"], true);
    assert_eq!(caps["documentRangeFormattingProvider"], true);
    assert_eq!(caps["codeLensProvider"]["resolveProvider"], true);
    assert!(caps["diagnosticProvider"].is_null(), "push client: {caps}");
    let mut c = Client::server();
    let caps = c.initialize(pull_caps(), Value::Null)["capabilities"].clone();
    assert_eq!(caps["diagnosticProvider"]["workspaceDiagnostics"], true);
    assert_eq!(caps["diagnosticProvider"]["interFileDependencies"], true);
    // Pull support without refresh support: pushed diagnostics, no pulls offered.
    let mut c = Client::server();
    let caps =
        c.initialize(json!({"textDocument": {"diagnostic": {}}}), Value::Null)["capabilities"]
            .clone();
    assert!(caps["diagnosticProvider"].is_null(), "{caps}");
}

fn pull_caps() -> Value {
    json!({
        "textDocument": {"diagnostic": {"dynamicRegistration": false}},
        "workspace": {"diagnostics": {"refreshSupport": true}, "didChangeWatchedFiles": {"dynamicRegistration": true}}
    })
}

fn codes(items: &Value) -> Vec<String> {
    items
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["code"].as_str().unwrap_or("").to_string())
        .collect()
}

#[test]
fn pull_diagnostics_report_unchanged_until_the_version_changes_and_nothing_is_pushed() {
    let mut c = started(pull_caps());
    let uri = "file:///tmp/coplan-sync-pull.coplan";
    let broken = task("transport").replace("Greifpunkt_1 : FIXED", "Greifpunkt_l : FIXED");
    c.open(uri, 1, &broken);
    let pull = |c: &mut Client, previous: Value| {
        c.call(
            "textDocument/diagnostic",
            json!({"textDocument": {"uri": uri}, "previousResultId": previous}),
        )
    };
    let first = pull(&mut c, Value::Null);
    assert_eq!(first["kind"], "full", "{first}");
    assert!(
        codes(&first["items"]).contains(&"CP1003".to_string()),
        "{first}"
    );
    let id = first["resultId"].clone();
    assert!(id.is_string());
    let again = pull(&mut c, id.clone());
    assert_eq!(again, json!({"kind": "unchanged", "resultId": id}));
    c.change(uri, 2, &task("transport"));
    let fixed = pull(&mut c, id.clone());
    assert_eq!(fixed["kind"], "full");
    assert_ne!(fixed["resultId"], id);
    assert!(
        !codes(&fixed["items"]).contains(&"CP1003".to_string()),
        "{fixed}"
    );
    // A client that pulls gets no pushed diagnostics.
    std::thread::sleep(Duration::from_millis(300));
    assert!(
        c.messages()
            .iter()
            .all(|m| m["method"] != "textDocument/publishDiagnostics"),
        "pushed although the client pulls"
    );
}

fn file_uri(path: &Path) -> String {
    format!("file://{}", path.display())
}

#[test]
fn a_changed_cell_makes_the_workspace_report_again_the_tasks_that_use_it() {
    let dir = tempfile::tempdir().unwrap();
    let cell_path = dir.path().join("Zwei_Pumas_mit_Tisch.toml");
    let cell = std::fs::read_to_string(format!(
        "{}/../../robots/cells/Zwei_Pumas_mit_Tisch.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    std::fs::write(&cell_path, &cell).unwrap();
    let transport = dir.path().join("transport.coplan");
    let other = dir.path().join("glasplattentransport.coplan");
    std::fs::write(&transport, task("transport")).unwrap();
    std::fs::write(&other, task("glasplattentransport")).unwrap();
    let (t_uri, o_uri) = (file_uri(&transport), file_uri(&other));

    let mut c = started(pull_caps());
    c.open(&t_uri, 1, &task("transport"));
    c.open(&o_uri, 1, &task("glasplattentransport"));
    let pull = |c: &mut Client, previous: &Value| {
        c.call(
            "workspace/diagnostic",
            json!({"previousResultIds": previous}),
        )["items"]
            .as_array()
            .unwrap()
            .clone()
    };
    let first = pull(&mut c, &json!([]));
    assert_eq!(first.len(), 2, "{first:?}");
    assert!(
        first
            .iter()
            .all(|r| r["kind"] == "full" && r["version"] == 1)
    );
    let ids: Value = first
        .iter()
        .map(|r| json!({"uri": r["uri"], "value": r["resultId"]}))
        .collect();
    let again = pull(&mut c, &ids);
    assert!(again.iter().all(|r| r["kind"] == "unchanged"), "{again:?}");

    std::fs::write(
        &cell_path,
        cell.replace("name = \"Block\"", "name = \"Klotz\""),
    )
    .unwrap();
    c.notify(
        "workspace/didChangeWatchedFiles",
        json!({"changes": [{"uri": file_uri(&cell_path), "type": 2}]}),
    );
    c.wait_for("a diagnostic refresh", |m| {
        m["method"] == "workspace/diagnostic/refresh"
    });
    let after = pull(&mut c, &ids);
    let report = |uri: &str| after.iter().find(|r| r["uri"] == uri).unwrap().clone();
    let t = report(&t_uri);
    assert_eq!(t["kind"], "full", "{t}");
    assert!(codes(&t["items"]).contains(&"CP1012".to_string()), "{t}");
    assert_eq!(
        report(&o_uri)["kind"],
        "unchanged",
        "the other task uses another cell"
    );
}

/// Absolute (line, start, length, type, modifiers) of LSP's relative tokens.
fn absolute(data: &Value) -> Vec<[u64; 5]> {
    let data: Vec<u64> = data
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    let (mut line, mut start) = (0, 0);
    data.chunks(5)
        .map(|t| {
            if t[0] > 0 {
                start = 0;
            }
            line += t[0];
            start += t[1];
            [line, start, t[2], t[3], t[4]]
        })
        .collect()
}

#[test]
fn a_semantic_token_delta_turns_the_old_tokens_into_the_new_and_a_range_is_a_slice() {
    let mut c = started(json!({}));
    let uri = "file:///tmp/coplan-sync-tokens.coplan";
    let text = task("transport");
    c.open(uri, 1, &text);
    let full = c.call(
        "textDocument/semanticTokens/full",
        json!({"textDocument": {"uri": uri}}),
    );
    let id = full["resultId"].as_str().unwrap().to_string();
    let mut old: Vec<u64> = full["data"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();

    let edited = text.replace("TZ = 1027 AND", "TZ = 1027 mm AND\n    RZ = 0 AND");
    c.change(uri, 2, &edited);
    let delta = c.call(
        "textDocument/semanticTokens/full/delta",
        json!({"textDocument": {"uri": uri}, "previousResultId": id}),
    );
    assert_ne!(delta["resultId"].as_str().unwrap(), id);
    let edits = delta["edits"].as_array().expect("a delta, not full tokens");
    assert!(!edits.is_empty());
    for e in edits.iter().rev() {
        let start = e["start"].as_u64().unwrap() as usize;
        let count = e["deleteCount"].as_u64().unwrap() as usize;
        let data: Vec<u64> = e["data"].as_array().map_or(Vec::new(), |d| {
            d.iter().map(|v| v.as_u64().unwrap()).collect()
        });
        old.splice(start..start + count, data);
    }
    let new_full = c.call(
        "textDocument/semanticTokens/full",
        json!({"textDocument": {"uri": uri}}),
    );
    assert_eq!(json!(old), new_full["data"]);

    // An id that is not the last one sent gets the full tokens.
    let stale = c.call(
        "textDocument/semanticTokens/full/delta",
        json!({"textDocument": {"uri": uri}, "previousResultId": id}),
    );
    assert_eq!(stale["data"], new_full["data"]);

    let range = json!({"start": {"line": 30, "character": 0}, "end": {"line": 41, "character": 0}});
    let part = c.call(
        "textDocument/semanticTokens/range",
        json!({"textDocument": {"uri": uri}, "range": range}),
    );
    let expected: Vec<[u64; 5]> = absolute(&new_full["data"])
        .into_iter()
        .filter(|t| (30..41).contains(&t[0]))
        .collect();
    assert!(!expected.is_empty());
    assert_eq!(absolute(&part["data"]), expected);
}

#[test]
fn range_formatting_touches_only_the_range() {
    let mut c = started(json!({}));
    let uri = "file:///tmp/coplan-sync-range.coplan";
    let text = task("transport")
        .replace("Greifpunkt_1 : FIXED :", "Greifpunkt_1 :   FIXED:")
        .replace("Greifpunkt_2 : FIXED :", "Greifpunkt_2 :FIXED  :");
    c.open(uri, 1, &text);
    let line = |needle: &str| text[..text.find(needle).unwrap()].matches('\n').count();
    let (first, second) = (line("Greifpunkt_1 :   FIXED"), line("Greifpunkt_2 :FIXED"));
    let range =
        json!({"start": {"line": first, "character": 0}, "end": {"line": first, "character": 5}});
    let edits = c.call(
        "textDocument/rangeFormatting",
        json!({"textDocument": {"uri": uri}, "range": range, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    for e in edits.as_array().unwrap() {
        assert_eq!(e["range"]["start"]["line"], first, "{e}");
        assert!(
            e["range"]["end"]["line"].as_u64().unwrap() <= first as u64 + 1,
            "{e}"
        );
    }
    let formatted = apply_edits(&text, &edits);
    let lines: Vec<&str> = formatted.lines().collect();
    assert_eq!(
        lines[first],
        "  Greifpunkt_1 : FIXED : (320, -5, 58, 174, 1, 22)"
    );
    assert_eq!(
        lines[second],
        text.lines().nth(second).unwrap(),
        "outside the range"
    );
    let whole = c.call(
        "textDocument/rangeFormatting",
        json!({"textDocument": {"uri": uri}, "range": {"start": {"line": 0, "character": 0}, "end": {"line": 9999, "character": 0}}, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    assert_eq!(
        apply_edits(&text, &whole),
        coplan_driver::format_source(&text).unwrap()
    );
}

#[test]
fn formatting_a_file_with_syntax_errors_formats_the_sections_around_them() {
    let mut c = started(json!({}));
    let uri = "file:///tmp/coplan-sync-broken.coplan";
    let text = task("transport")
        .replace("Greifpunkt_1 : FIXED :", "Greifpunkt_1 :   FIXED:")
        .replace("Transport    : Block -> Welt", "Transport    : Block -> ((");
    c.open(uri, 1, &text);
    let edits = c.call(
        "textDocument/formatting",
        json!({"textDocument": {"uri": uri}, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    let formatted = apply_edits(&text, &edits);
    let graph = |t: &str| t[t.find("GRAPH:").unwrap()..t.find("RELATIONS:").unwrap()].to_string();
    assert_eq!(
        graph(&formatted),
        graph(&text),
        "the broken section stays byte for byte"
    );
    assert!(
        formatted.contains("  Greifpunkt_1 : FIXED : (320"),
        "{formatted}"
    );

    // Nothing well-formed to format around: an error the client shows.
    let only_broken = "TASK: ((\n";
    c.open("file:///tmp/coplan-sync-hopeless.coplan", 1, only_broken);
    let r = c.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": "file:///tmp/coplan-sync-hopeless.coplan"}, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    let message = r["error"]["message"].as_str().expect("an error response");
    assert!(message.contains("syntax error"), "{message}");
}

#[test]
fn code_lenses_come_without_command_and_resolve_to_one() {
    let mut c = started(json!({}));
    let uri = "file:///tmp/coplan-sync-lens.coplan";
    c.open(uri, 1, &task("transport"));
    let lenses = c.call(
        "textDocument/codeLens",
        json!({"textDocument": {"uri": uri}}),
    );
    let lens = lenses[0].clone();
    assert!(lens["command"].is_null(), "{lens}");
    assert!(!lens["data"].is_null(), "{lens}");
    let resolved = c.call("codeLens/resolve", lens.clone());
    assert_eq!(resolved["range"], lens["range"]);
    assert_eq!(resolved["command"]["command"], "coplan.showGraph");
    assert!(
        resolved["command"]["title"]
            .as_str()
            .unwrap()
            .contains("closed chain"),
        "{resolved}"
    );
    assert_eq!(resolved["command"]["arguments"][0], uri);
    let bad = c.request("codeLens/resolve", json!({"range": lens["range"]}));
    assert!(bad.get("error").is_some(), "{bad}");
}

#[path = "common/generate.rs"]
mod generate;

/// The sync benchmark's task must stay free of errors (its figures are for a
/// document the server analyses to the end, the planner's verdict included).
#[test]
fn the_generated_benchmark_task_checks_without_errors() {
    let text = generate::large_task(20_000);
    assert!(text.len() >= 20_000);
    let analysis = coplan_driver::check_source(&text);
    let errors: Vec<String> = analysis
        .diagnostics
        .iter()
        .filter(|d| d.severity == coplan_driver::diagnostics::Severity::Error)
        .map(|d| format!("{} {}", d.code.code, d.message))
        .collect();
    assert!(errors.is_empty(), "{errors:?}");
}
