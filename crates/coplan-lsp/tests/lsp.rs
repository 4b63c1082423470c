//! End-to-end tests: the real `coplan-lsp` binary over stdio.

mod common;

use std::time::Duration;

use common::{Client, pos, task, task_uri};
use serde_json::{Value, json};

fn caps() -> Value {
    json!({
        "window": {"workDoneProgress": true},
        "textDocument": {"hover": {"contentFormat": ["markdown"]}}
    })
}

fn started() -> Client {
    let mut c = Client::server();
    c.initialize(caps(), json!({"debounceMs": 10}));
    c
}

fn errors(diags: &[Value]) -> Vec<&Value> {
    diags.iter().filter(|d| d["severity"] == 1).collect()
}

#[test]
fn initialize_announces_every_capability() {
    let mut c = Client::server();
    let r = c.initialize(json!({}), Value::Null);
    let caps = &r["capabilities"];
    assert_eq!(caps["positionEncoding"], "utf-16");
    for key in [
        "hoverProvider",
        "definitionProvider",
        "referencesProvider",
        "renameProvider",
        "completionProvider",
        "documentSymbolProvider",
        "foldingRangeProvider",
        "semanticTokensProvider",
        "documentFormattingProvider",
        "codeActionProvider",
        "codeLensProvider",
    ] {
        assert!(!caps[key].is_null(), "{key} missing: {caps}");
    }
    assert_eq!(caps["textDocumentSync"]["change"], 2, "incremental sync");
    assert_eq!(caps["experimental"]["coplanGraph"], "coplan/graph");
    assert_eq!(caps["experimental"]["coplanView"], "coplan/view");
    assert_eq!(r["serverInfo"]["name"], "coplan-lsp");
    assert!(c.shutdown().success());

    let mut c = Client::server();
    let r = c.initialize(
        json!({"general": {"positionEncodings": ["utf-8", "utf-16"]}}),
        Value::Null,
    );
    assert_eq!(r["capabilities"]["positionEncoding"], "utf-8");
}

#[test]
fn a_misspelt_environment_is_an_error_with_the_cell_to_use() {
    let c = started();
    let uri = task_uri("transport");
    let good = task("transport");
    let broken = good.replace("ENVIRONMENT: Zwei_Pumas", "ENVIRONMENT: Zwie_Pumas");
    assert_ne!(broken, good);
    c.open(&uri, 1, &broken);
    let diags = c.diagnostics(&uri, 1);
    let d = errors(&diags)
        .into_iter()
        .find(|d| d["code"] == "CP1010")
        .unwrap_or_else(|| panic!("CP1010 as an error expected: {diags:?}"));
    let line = broken[..broken.find("Zwie_Pumas").unwrap()]
        .matches('\n')
        .count();
    assert_eq!(d["range"]["start"]["line"], line);
    assert!(
        d["message"].as_str().unwrap().contains("Zwie_Pumas"),
        "{d:?}"
    );
    c.change(&uri, 2, &good);
    let diags = c.diagnostics(&uri, 2);
    assert!(errors(&diags).is_empty(), "{diags:?}");
}

#[test]
fn diagnostics_on_open_and_cleared_by_a_fixing_change() {
    let c = started();
    let uri = task_uri("transport");
    let good = task("transport");
    let broken = good.replace("Greifpunkt_1 : FIXED", "Greifpunkt_l : FIXED");
    c.open(&uri, 1, &broken);
    let diags = c.diagnostics(&uri, 1);
    let errs = errors(&diags);
    assert!(
        errs.iter().any(|d| d["code"] == "CP1003"),
        "relation-not-an-edge expected: {diags:?}"
    );
    let d = errs.iter().find(|d| d["code"] == "CP1003").unwrap();
    let line = good[..good.find("Greifpunkt_1 : FIXED").unwrap()]
        .matches('\n')
        .count();
    assert_eq!(d["range"]["start"]["line"], line);
    c.change(&uri, 2, &good);
    let diags = c.diagnostics(&uri, 2);
    assert!(errors(&diags).is_empty(), "{diags:?}");
}

#[test]
fn hover_on_selector_frame_and_relation() {
    let mut c = started();
    let uri = task_uri("transport");
    let text = task("transport");
    c.open(&uri, 1, &text);
    let hover = |c: &mut Client, p: Value| -> String {
        let r = c.call(
            "textDocument/hover",
            json!({"textDocument": {"uri": uri}, "position": p}),
        );
        r["contents"]["value"]
            .as_str()
            .unwrap_or_default()
            .to_string()
    };
    let h = hover(&mut c, pos(&text, "TZ = 1027", 0));
    assert!(h.contains("TZ") && h.contains("mm"), "{h}");
    let h = hover(&mut c, pos(&text, "Puma_1", 0));
    assert!(h.contains("EFFECTOR") && h.contains("line"), "{h}");
    let h = hover(&mut c, pos(&text, "Transport :", 0));
    assert!(
        h.contains("Welt") && h.contains("t = 1: `(94, 900, 1027, 0, 0, 0)`"),
        "{h}"
    );
    assert!(h.contains("Closed chains"), "{h}");
    let h = hover(&mut c, pos(&text, "FIXED", 0));
    assert!(h.contains("thesis 5.3.1"), "{h}");
}

#[test]
fn definition_and_references_across_graph_and_relations() {
    let mut c = started();
    let uri = task_uri("transport");
    let text = task("transport");
    c.open(&uri, 1, &text);
    let at_relations = pos(&text, "Greifpunkt_2 : FIXED", 0);
    let at_graph = pos(&text, "Greifpunkt_2 : Puma_2", 0);
    let r = c.call(
        "textDocument/definition",
        json!({"textDocument": {"uri": uri}, "position": at_relations}),
    );
    assert_eq!(r["range"]["start"], at_graph, "{r}");
    let r = c.call(
        "textDocument/references",
        json!({"textDocument": {"uri": uri}, "position": at_graph, "context": {"includeDeclaration": true}}),
    );
    let starts: Vec<&Value> = r
        .as_array()
        .unwrap()
        .iter()
        .map(|l| &l["range"]["start"])
        .collect();
    assert_eq!(starts, [&at_graph, &at_relations]);
    let r = c.call(
        "textDocument/rename",
        json!({"textDocument": {"uri": uri}, "position": at_graph, "newName": "Griff_2"}),
    );
    assert_eq!(r["changes"][&uri].as_array().unwrap().len(), 2);
    let r = c.request(
        "textDocument/rename",
        json!({"textDocument": {"uri": uri}, "position": at_graph, "newName": "Greifpunkt_1"}),
    );
    assert!(r.get("error").is_some(), "{r}");
}

#[test]
fn completion_inside_torque_offers_only_rotations() {
    let mut c = started();
    let uri = "file:///tmp/coplan-lsp-completion.coplan";
    let text = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT Block\n  FRAME Welt\n  Transport : Block -> Welt\nRELATIONS:\n  Transport : TORQUE(\n";
    c.open(uri, 1, text);
    let r = c.call(
        "textDocument/completion",
        json!({"textDocument": {"uri": uri}, "position": {"line": 7, "character": 21}}),
    );
    let labels: Vec<&str> = r
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels, ["RX", "RY", "RZ"]);
    let text2 = text.replace("TORQUE(", "FORCE(");
    c.change(uri, 2, &text2);
    let r = c.call(
        "textDocument/completion",
        json!({"textDocument": {"uri": uri}, "position": {"line": 7, "character": 20}}),
    );
    let labels: Vec<&str> = r
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels, ["TX", "TY", "TZ"]);
}

#[test]
fn formatting_equals_the_fmt_engine() {
    let mut c = started();
    let uri = "file:///tmp/coplan-lsp-format.coplan";
    let text = task("transport").replace("Greifpunkt_1 : FIXED :", "Greifpunkt_1 :   FIXED:");
    c.open(uri, 1, &text);
    let r = c.call(
        "textDocument/formatting",
        json!({"textDocument": {"uri": uri}, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    let edits = r.as_array().unwrap();
    assert_eq!(edits.len(), 1);
    assert_eq!(
        edits[0]["range"]["start"],
        json!({"line": 0, "character": 0})
    );
    let expected = coplan_driver::format_source(&text).unwrap();
    assert_eq!(edits[0]["newText"], expected);
}

#[test]
fn view_request_returns_the_task_page_with_the_cell() {
    let mut c = started();
    let uri = task_uri("transport");
    c.open(&uri, 1, &task("transport"));
    let r = c.call("coplan/view", json!({"textDocument": {"uri": uri}}));
    assert_eq!(r["version"], 1);
    let html = r["html"].as_str().unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"), "{html:.200}");
    let data = coplan_view::embedded_data(html).expect("the page holds its data");
    assert_eq!(data["kind"], "task");
    assert_eq!(data["cell"], "Zwei_Pumas_mit_Tisch");
    let names = |v: &Value| -> Vec<String> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|b| b["name"].as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(names(&data["robots"]), ["Puma_1", "Puma_2"]);
    let obstacles = names(&data["obstacles"]);
    assert!(obstacles.iter().any(|o| o == "Tisch"), "{obstacles:?}");
    assert_eq!(data["object"]["name"], "Block");
    assert!(
        data["start"].is_array(),
        "START is shown: {}",
        data["start"]
    );

    let unopened = c.request(
        "coplan/view",
        json!({"textDocument": {"uri": "file:///tmp/not-open.coplan"}}),
    );
    assert!(unopened.get("error").is_some(), "{unopened}");
}

#[test]
fn graph_request_returns_dot_svg_json_and_cycles() {
    let mut c = started();
    let uri = task_uri("transport");
    c.open(&uri, 1, &task("transport"));
    let r = c.call("coplan/graph", json!({"textDocument": {"uri": uri}}));
    assert!(r["dot"].as_str().unwrap().starts_with("digraph"), "{r}");
    assert!(r["svg"].as_str().unwrap().contains("<svg"));
    assert!(!r["json"]["cycles"].as_array().unwrap().is_empty());
    assert!(r["cycles"][0].as_str().unwrap().contains("Block"));
    let lenses = c.resolved_lenses(uri.as_str());
    assert!(
        lenses[0]["command"]["title"]
            .as_str()
            .unwrap()
            .contains("closed chain"),
        "{lenses}"
    );
}

/// A planning-phase diagnostic: the outcome (`CP5100`) or a failure (`CP5002`–`CP5099`).
fn is_plan_diagnostic(d: &Value) -> bool {
    d["code"]
        .as_str()
        .is_some_and(|c| c.starts_with("CP5") && c != "CP5001")
}

fn has_plan_diagnostic(m: &Value) -> bool {
    m["method"] == "textDocument/publishDiagnostics"
        && m["params"]["diagnostics"]
            .as_array()
            .is_some_and(|d| d.iter().any(is_plan_diagnostic))
}

#[test]
fn save_plans_with_progress_and_publishes_the_outcome() {
    let mut c = Client::server();
    c.initialize(caps(), json!({"debounceMs": 10, "planTimeBudgetMs": 1500}));
    let uri = task_uri("transport");
    let text = task("transport");
    c.open(&uri, 1, &text);
    c.diagnostics(&uri, 1);
    c.notify(
        "textDocument/didSave",
        json!({"textDocument": {"uri": uri}}),
    );
    let begin = c.wait_for("progress begin", |m| {
        m["method"] == "$/progress" && m["params"]["value"]["kind"] == "begin"
    });
    assert!(
        begin["params"]["value"]["title"]
            .as_str()
            .unwrap()
            .contains("transport")
    );
    let token = begin["params"]["token"].clone();
    // Other requests are answered while the planner runs.
    let r = c.call(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": uri}}),
    );
    assert!(r.is_array());
    let end = c.wait_for("progress end", |m| {
        m["method"] == "$/progress"
            && m["params"]["token"] == token
            && m["params"]["value"]["kind"] == "end"
    });
    let outcome = c.wait_for("plan outcome", has_plan_diagnostic);
    assert_eq!(outcome["params"]["version"], 1);
    let d = outcome["params"]["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| is_plan_diagnostic(d))
        .unwrap()
        .clone();
    // Reported at the object relation `Transport` (its edge or its description).
    let line_of = |needle: &str| text[..text.find(needle).unwrap()].matches('\n').count() as u64;
    let at = d["range"]["start"]["line"].as_u64().unwrap();
    assert!(
        at == line_of("Transport    : Block") || at >= line_of("  Transport :\n"),
        "{d}"
    );
    assert!(
        !end["params"]["value"]["message"]
            .as_str()
            .unwrap()
            .is_empty()
    );
    let lenses = c.call(
        "textDocument/codeLens",
        json!({"textDocument": {"uri": uri}}),
    );
    assert_eq!(
        lenses.as_array().unwrap().len(),
        2,
        "graph and plan lens: {lenses}"
    );
}

#[test]
fn a_change_during_planning_cancels_it_and_the_stale_outcome_is_never_published() {
    let c = Client::server();
    let mut c = c;
    c.initialize(caps(), json!({"debounceMs": 10, "planTimeBudgetMs": 60000}));
    let uri = task_uri("transport");
    let text = task("transport");
    c.open(&uri, 1, &text);
    c.diagnostics(&uri, 1);
    c.notify(
        "textDocument/didSave",
        json!({"textDocument": {"uri": uri}}),
    );
    let begin = c.wait_for("progress begin", |m| {
        m["method"] == "$/progress" && m["params"]["value"]["kind"] == "begin"
    });
    let token = begin["params"]["token"].clone();
    c.change(&uri, 2, &format!("{text}\n"));
    let end = c.wait_for("progress end", |m| {
        m["method"] == "$/progress"
            && m["params"]["token"] == token
            && m["params"]["value"]["kind"] == "end"
    });
    assert!(
        end["params"]["value"]["message"]
            .as_str()
            .unwrap()
            .contains("cancelled"),
        "{end}"
    );
    let diags = c.diagnostics(&uri, 2);
    assert!(!diags.iter().any(is_plan_diagnostic), "{diags:?}");
    std::thread::sleep(Duration::from_millis(300));
    assert!(
        !c.messages().iter().any(has_plan_diagnostic),
        "a stale outcome was published"
    );
    let _ = c.call(
        "textDocument/hover",
        json!({"textDocument": {"uri": uri}, "position": {"line": 0, "character": 0}}),
    );
}

#[test]
fn planning_can_be_turned_off_by_configuration() {
    let c = started();
    c.notify(
        "workspace/didChangeConfiguration",
        json!({"settings": {"coplan": {"planOnSave": false}}}),
    );
    let uri = task_uri("transport");
    c.open(&uri, 1, &task("transport"));
    c.diagnostics(&uri, 1);
    c.notify(
        "textDocument/didSave",
        json!({"textDocument": {"uri": uri}}),
    );
    let begin = c.wait_for_within("progress", Duration::from_millis(500), |m| {
        m["method"] == "$/progress"
    });
    assert!(begin.is_none());
}

#[test]
fn symbols_folds_tokens_and_code_actions() {
    let mut c = started();
    let uri = "file:///tmp/coplan-lsp-actions.coplan";
    let text = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT Block\n  FRAME Welt\n  Transport : Block -> Welt\nRELATIONS:\n  Transport : START : (0, 0, 0, 0, 0, 0) AND TZZ = 0\n";
    c.open(uri, 1, text);
    let doc = json!({"textDocument": {"uri": uri}});
    let symbols = c.call("textDocument/documentSymbol", doc.clone());
    assert!(
        symbols
            .as_array()
            .unwrap()
            .iter()
            .any(|s| s["name"] == "GRAPH")
    );
    let folds = c.call("textDocument/foldingRange", doc.clone());
    assert!(!folds.as_array().unwrap().is_empty());
    let tokens = c.call("textDocument/semanticTokens/full", doc.clone());
    assert!(tokens["data"].as_array().unwrap().len() > 20);
    let actions = c.call(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": uri}, "range": {"start": {"line": 7, "character": 0}, "end": {"line": 7, "character": 60}}, "context": {"diagnostics": []}}),
    );
    let fix = actions
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["edit"]["changes"][uri][0]["newText"] == "TZ")
        .unwrap_or_else(|| panic!("{actions}"));
    assert_eq!(fix["kind"], "quickfix");
}

#[test]
fn malformed_messages_unknown_methods_and_unopened_documents() {
    let mut c = started();
    // Not JSON at all, then JSON that is no JSON-RPC message.
    c.send_raw(b"Content-Length: 9\r\n\r\n{not json");
    c.send_raw(b"Content-Length: 2\r\n\r\n[]");
    let r = c.request("coplan/unknownMethod", json!({}));
    assert_eq!(r["error"]["code"], -32601, "{r}");
    c.notify("coplan/unknownNotification", json!({}));
    let nowhere = json!({"textDocument": {"uri": "file:///nowhere.coplan"}, "position": {"line": 0, "character": 0}});
    assert!(c.call("textDocument/hover", nowhere.clone()).is_null());
    assert!(c.call("textDocument/definition", nowhere).is_null());
    let r = c.request(
        "coplan/graph",
        json!({"textDocument": {"uri": "file:///nowhere.coplan"}}),
    );
    assert!(r.get("error").is_some(), "{r}");
    let r = c.request("coplan/graph", json!({"bad": 1}));
    assert!(r.get("error").is_some(), "{r}");
    // Positions far outside the text are clamped.
    let uri = task_uri("transport");
    c.open(&uri, 1, &task("transport"));
    let r = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": uri}, "position": {"line": 99999, "character": 99999}}),
    );
    assert!(r.get("error").is_none(), "{r}");
    // Still serving.
    let r = c.call(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": uri}}),
    );
    assert!(r.is_array());
    assert!(c.shutdown().success());
}

#[test]
fn a_one_megabyte_task_is_served() {
    let mut c = started();
    let uri = "file:///tmp/coplan-lsp-big.coplan";
    let mut text = String::from(
        "TASK: Gross\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT Block\n  FRAME Welt\n",
    );
    let mut relations = String::from("RELATIONS:\n");
    let mut i = 0;
    while text.len() + relations.len() < 1_000_000 {
        text.push_str(&format!("  R{i} : Block -> Welt\n"));
        relations.push_str(&format!(
            "  R{i} : START : (0, 0, {i}, 0, 0, 0) AND TZ(1) = {i} AND SPEED < 20 mm/s\n"
        ));
        i += 1;
    }
    text.push_str(&relations);
    assert!(text.len() >= 1_000_000);
    c.open(uri, 1, &text);
    let _ = c.diagnostics(uri, 1);
    let r = c.call(
        "textDocument/hover",
        json!({"textDocument": {"uri": uri}, "position": {"line": 5, "character": 3}}),
    );
    assert!(
        r["contents"]["value"].as_str().unwrap().contains("R0"),
        "{r}"
    );
    assert!(c.shutdown().success());
}

#[test]
fn two_hundred_rapid_changes_end_with_the_newest_diagnostics() {
    let mut c = started();
    let uri = task_uri("transport");
    let good = task("transport");
    let broken = good.replace("Greifpunkt_1 : FIXED", "Greifpunkt_l : FIXED");
    c.open(&uri, 1, &good);
    for v in 2..=201 {
        c.change(&uri, v, if v % 2 == 0 { &broken } else { &good });
    }
    // Version 201 is the good text.
    let diags = c.diagnostics(&uri, 201);
    assert!(errors(&diags).is_empty(), "{diags:?}");
    // Reordered or repeated old versions are ignored.
    c.change(&uri, 150, &broken);
    std::thread::sleep(Duration::from_millis(200));
    let versions: Vec<i64> = c
        .messages()
        .iter()
        .filter(|m| {
            m["method"] == "textDocument/publishDiagnostics" && m["params"]["uri"] == uri.as_str()
        })
        .filter_map(|m| m["params"]["version"].as_i64())
        .collect();
    assert!(
        versions.windows(2).all(|w| w[0] < w[1]),
        "published out of order: {versions:?}"
    );
    assert_eq!(versions.last(), Some(&201));
    let r = c.call(
        "textDocument/hover",
        json!({"textDocument": {"uri": uri}, "position": pos(&good, "Puma_1", 0)}),
    );
    assert!(!r.is_null());
    assert!(c.shutdown().success());
}
