//! What real clients send and expect, over stdio: watched cell files,
//! commands, code-lens refresh, `null` params, exit codes, one analysis per
//! version, ranged changes, invalid UTF-8, hover and rename of cell-bound
//! names.

mod common;

use std::path::Path;

use common::{Client, pos, task, task_uri};
use serde_json::{Value, json};

fn caps() -> Value {
    json!({
        "window": {"workDoneProgress": true},
        "workspace": {
            "codeLens": {"refreshSupport": true},
            "didChangeWatchedFiles": {"dynamicRegistration": true}
        },
        "textDocument": {"hover": {"contentFormat": ["markdown"]}}
    })
}

fn started() -> Client {
    let mut c = Client::server();
    c.initialize(caps(), json!({"debounceMs": 10, "planTimeBudgetMs": 20000}));
    c
}

fn codes(diags: &[Value]) -> Vec<String> {
    diags
        .iter()
        .filter_map(|d| d["code"].as_str().map(str::to_string))
        .collect()
}

fn file_uri(path: &Path) -> String {
    format!("file://{}", path.display())
}

fn shipped_cell(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../robots/cells/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
fn editing_a_cell_rechecks_the_open_tasks_that_use_it() {
    let dir = tempfile::tempdir().unwrap();
    let cell_path = dir.path().join("Zwei_Pumas_mit_Tisch.toml");
    let cell = shipped_cell("Zwei_Pumas_mit_Tisch");
    std::fs::write(&cell_path, &cell).unwrap();
    let task_path = dir.path().join("transport.coplan");
    std::fs::write(&task_path, task("transport")).unwrap();
    let uri = file_uri(&task_path);

    let c = started();
    let registration = c.wait_for("the watcher registration", |m| {
        m["method"] == "client/registerCapability"
    });
    let reg = &registration["params"]["registrations"][0];
    assert_eq!(reg["method"], "workspace/didChangeWatchedFiles");
    let globs: Vec<&str> = reg["registerOptions"]["watchers"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|w| w["globPattern"].as_str())
        .collect();
    assert!(globs.contains(&"**/*.toml"), "{globs:?}");

    c.open(&uri, 1, &task("transport"));
    let before = c.diagnostics(&uri, 1);
    assert!(
        !codes(&before).contains(&"CP1012".to_string()),
        "{before:?}"
    );

    // The cell next to the task loses the task's object.
    std::fs::write(
        &cell_path,
        cell.replace("name = \"Block\"", "name = \"Klotz\""),
    )
    .unwrap();
    c.notify(
        "workspace/didChangeWatchedFiles",
        json!({"changes": [{"uri": file_uri(&cell_path), "type": 2}]}),
    );
    let after = c.wait_for("diagnostics after the cell changed", |m| {
        m["method"] == "textDocument/publishDiagnostics"
            && m["params"]["uri"] == uri.as_str()
            && m["params"]["diagnostics"]
                .as_array()
                .is_some_and(|d| codes(d).contains(&"CP1012".to_string()))
    });
    assert_eq!(after["params"]["version"], 1);
}

#[test]
fn commands_plan_show_the_plan_and_the_graph_and_lenses_refresh() {
    let mut c = Client::server();
    let init = c.initialize(caps(), json!({"debounceMs": 10, "planTimeBudgetMs": 20000}));
    let commands = init["capabilities"]["executeCommandProvider"]["commands"].clone();
    for name in ["coplan.showGraph", "coplan.showPlan", "coplan.planNow"] {
        assert!(
            commands.as_array().unwrap().iter().any(|x| x == name),
            "{name} missing: {commands}"
        );
    }
    let uri = task_uri("stange");
    c.open(&uri, 1, &task("stange"));
    c.diagnostics(&uri, 1);

    let none = c.call(
        "workspace/executeCommand",
        json!({"command": "coplan.showPlan", "arguments": [uri]}),
    );
    assert!(none.is_null(), "no plan yet: {none}");

    let graph = c.call(
        "workspace/executeCommand",
        json!({"command": "coplan.showGraph", "arguments": [uri]}),
    );
    assert!(graph["svg"].as_str().unwrap().contains("<svg"), "{graph}");
    assert_eq!(graph["task"], "Stange");

    let planned = c.call(
        "workspace/executeCommand",
        json!({"command": "coplan.planNow", "arguments": [uri]}),
    );
    assert_eq!(planned["state"], "done", "{planned}");
    assert_eq!(planned["ok"], true, "{planned}");
    assert_eq!(planned["version"], 1);
    let summary = planned["summary"].as_str().unwrap().to_string();
    assert!(summary.starts_with("planned in "), "{summary}");

    let started = c.wait_for("planStatus planning", |m| {
        m["method"] == "coplan/planStatus" && m["params"]["state"] == "planning"
    });
    assert_eq!(started["params"]["uri"], uri.as_str());
    let done = c.wait_for("planStatus done", |m| {
        m["method"] == "coplan/planStatus" && m["params"]["state"] == "done"
    });
    assert_eq!(done["params"]["summary"], summary.as_str());
    c.wait_for("a code-lens refresh", |m| {
        m["method"] == "workspace/codeLens/refresh"
    });

    let shown = c.call(
        "workspace/executeCommand",
        json!({"command": "coplan.showPlan", "arguments": [uri]}),
    );
    assert_eq!(shown["summary"], summary.as_str());
    c.wait_for("the outcome as a message", |m| {
        m["method"] == "window/showMessage" && m["params"]["message"] == summary.as_str()
    });
    let lenses = c.resolved_lenses(uri.as_str());
    assert!(
        lenses
            .as_array()
            .unwrap()
            .iter()
            .any(|l| l["command"]["command"] == "coplan.showPlan"
                && l["command"]["title"] == summary.as_str()),
        "{lenses}"
    );

    let bad = c.request(
        "workspace/executeCommand",
        json!({"command": "coplan.nothing", "arguments": [uri]}),
    );
    assert_eq!(bad["error"]["code"], -32602, "{bad}");
    let bad = c.request(
        "workspace/executeCommand",
        json!({"command": "coplan.showGraph", "arguments": []}),
    );
    assert_eq!(bad["error"]["code"], -32602, "{bad}");
}

#[test]
fn shutdown_with_null_params_is_accepted_and_exit_codes_follow_the_protocol() {
    let mut c = Client::server();
    c.initialize(json!({}), Value::Null);
    c.send(&json!({"jsonrpc": "2.0", "id": 99, "method": "shutdown", "params": null}));
    let r = c.wait_for("the shutdown response", |m| m["id"] == 99);
    assert!(r.get("error").is_none(), "{r}");
    assert_eq!(c.exit().code(), Some(0));

    let mut c = Client::server();
    c.initialize(json!({}), Value::Null);
    assert_eq!(c.exit().code(), Some(1), "exit without shutdown");
}

#[test]
fn the_requests_an_editor_sends_on_open_share_one_analysis() {
    let mut c = Client::server();
    let _ = c.call(
        "initialize",
        json!({"processId": null, "rootUri": null, "capabilities": caps(), "trace": "verbose",
               "initializationOptions": {"debounceMs": 0}}),
    );
    c.notify("initialized", json!({}));
    // About half a megabyte: the shipped task with many comment lines.
    let mut text = task("transport");
    let filler = "# a comment line that makes the task large enough to take time to analyse\n";
    while text.len() < 500_000 {
        text.push_str(filler);
    }
    let uri = task_uri("transport");
    c.open(&uri, 1, &text);
    let mut ids = Vec::new();
    for method in [
        "textDocument/semanticTokens/full",
        "textDocument/documentSymbol",
        "textDocument/foldingRange",
        "textDocument/codeLens",
    ] {
        c.send(
            &json!({"jsonrpc": "2.0", "id": 1000 + ids.len(), "method": method,
                       "params": {"textDocument": {"uri": uri}}}),
        );
        ids.push(1000 + ids.len());
    }
    for id in ids {
        let r = c.wait_for("a response", |m| m["id"] == id);
        assert!(r.get("error").is_none(), "{r}");
    }
    c.diagnostics(&uri, 1);
    let analyses = c
        .messages()
        .iter()
        .filter(|m| {
            m["method"] == "$/logTrace"
                && m["params"]["message"]
                    .as_str()
                    .is_some_and(|s| s.starts_with("analysed ") && s.contains(" v1 "))
        })
        .count();
    assert_eq!(analyses, 1, "one analysis of version 1");
}

#[test]
fn a_ranged_change_edits_the_text_instead_of_replacing_it() {
    let c = started();
    let uri = task_uri("transport");
    let text = task("transport");
    c.open(&uri, 1, &text);
    assert!(c.diagnostics(&uri, 1).iter().all(|d| d["severity"] != 1));
    // Replace the `1` of `Greifpunkt_1 : FIXED` by `l`.
    let mut at = pos(&text, "Greifpunkt_1 : FIXED", 0);
    at["character"] = json!(at["character"].as_u64().unwrap() + 11);
    let end = json!({"line": at["line"], "character": at["character"].as_u64().unwrap() + 1});
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": uri, "version": 2},
               "contentChanges": [{"range": {"start": at, "end": end}, "text": "l"}]}),
    );
    let diags = c.diagnostics(&uri, 2);
    let cs = codes(&diags);
    assert!(cs.contains(&"CP1003".to_string()), "{diags:?}");
    assert!(
        cs.iter().all(|code| !code.starts_with("CP0")),
        "no syntax error: the text was edited, not replaced: {diags:?}"
    );
    let d = diags.iter().find(|d| d["code"] == "CP1003").unwrap();
    assert_eq!(d["range"]["start"]["line"], at["line"]);
}

#[test]
fn a_document_with_invalid_utf8_opens_with_replacement_characters_and_a_warning() {
    let c = started();
    let uri = task_uri("transport");
    let text = task("transport").replacen("# ", "# \u{1}BAD ", 1);
    let open = json!({"jsonrpc": "2.0", "method": "textDocument/didOpen",
        "params": {"textDocument": {"uri": uri, "languageId": "coplan", "version": 1, "text": text}}})
    .to_string();
    // Two bytes that are no UTF-8 where the marker is.
    let body = open.replace("\\u0001BAD", "\u{1}BAD").into_bytes();
    let marker = body.windows(4).position(|w| w == b"\x01BAD").unwrap();
    let mut body = body;
    body.splice(marker..marker + 1, [0xff, 0xfe]);
    let mut framed = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
    framed.extend_from_slice(&body);
    c.send_raw(&framed);
    let diags = c.diagnostics(&uri, 1);
    assert!(
        diags.iter().all(|d| d["severity"] != 1),
        "the bytes were in a comment: {diags:?}"
    );
    c.wait_for("a warning about UTF-8", |m| {
        m["method"] == "window/showMessage"
            && m["params"]["message"]
                .as_str()
                .is_some_and(|s| s.contains("textDocument/didOpen") && s.contains("UTF-8"))
    });
}

#[test]
fn hover_and_rename_respect_what_the_cell_binds() {
    let mut c = started();
    let uri = task_uri("transport");
    let text = task("transport")
        .replace("OBJECT   Block", "OBJECT   Klotz")
        .replace("-> Block", "-> Klotz")
        .replace("Transport    : Block", "Transport    : Klotz");
    c.open(&uri, 1, &text);
    assert!(codes(&c.diagnostics(&uri, 1)).contains(&"CP1012".to_string()));
    let h = c.call(
        "textDocument/hover",
        json!({"textDocument": {"uri": uri}, "position": pos(&text, "Klotz", 0)}),
    );
    let md = h["contents"]["value"].as_str().unwrap();
    assert!(md.contains("is not an object of the environment"), "{md}");
    assert!(!md.contains("origin frame of cell object"), "{md}");

    let r = c.request(
        "textDocument/rename",
        json!({"textDocument": {"uri": uri}, "position": pos(&text, "Puma_1", 0), "newName": "Arm"}),
    );
    let msg = r["error"]["message"].as_str().unwrap_or_default();
    assert!(msg.contains("manipulator") && msg.contains("cell"), "{r}");
    // Renaming the unknown object to the cell's object is the fix.
    let r = c.call(
        "textDocument/rename",
        json!({"textDocument": {"uri": uri}, "position": pos(&text, "Klotz", 0), "newName": "Block"}),
    );
    assert_eq!(
        r["changes"][uri.as_str()].as_array().unwrap().len(),
        4,
        "{r}"
    );
}

#[test]
fn a_client_that_never_accepts_a_progress_token_still_gets_the_outcome() {
    let mut c = Client::server_never_answering();
    c.initialize(caps(), json!({"debounceMs": 10, "planTimeBudgetMs": 20000}));
    let uri = task_uri("stange");
    c.open(&uri, 1, &task("stange"));
    c.diagnostics(&uri, 1);
    c.notify(
        "textDocument/didSave",
        json!({"textDocument": {"uri": uri}}),
    );
    c.wait_for("the progress token request", |m| {
        m["method"] == "window/workDoneProgress/create"
    });
    let done = c.wait_for("planStatus done", |m| {
        m["method"] == "coplan/planStatus" && m["params"]["state"] == "done"
    });
    assert_eq!(done["params"]["ok"], true, "{done}");
    c.wait_for("the outcome diagnostic", |m| {
        m["method"] == "textDocument/publishDiagnostics"
            && m["params"]["diagnostics"]
                .as_array()
                .is_some_and(|d| codes(d).contains(&"CP5100".to_string()))
    });
    assert!(
        !c.messages().iter().any(|m| m["method"] == "$/progress"),
        "no progress on a token the client never accepted"
    );
}

#[test]
fn broken_frames_are_answered_and_the_server_reads_on() {
    let broken: [&[u8]; 6] = [
        b"Content-Length: abc\r\n\r\n{\"jsonrpc\":\"2.0\",\"id\":50,\"method\":\"shutdown\"}",
        b"Content-Length: 99999999999999999999999\r\n\r\n{}",
        b"Content-Type: application/vscode-jsonrpc\r\n\r\n{}",
        // Shorter than its body.
        b"Content-Length: 5\r\n\r\n{\"jsonrpc\":\"2.0\",\"method\":\"initialized\"}",
        // Longer than its body: the next frame follows.
        b"Content-Length: 400\r\n\r\n{\"jsonrpc\":\"2.0\",\"id\":51,\"method\":\"coplan/unknown\"}",
        // A huge length, and then the client waits for an answer.
        b"Content-Length: 200000000\r\n\r\n{\"jsonrpc\":\"2.0\",\"id\":52,\"method\":\"coplan/unknown\"}",
    ];
    for (i, bytes) in broken.iter().enumerate() {
        let mut c = Client::server();
        c.initialize(json!({}), Value::Null);
        c.send_raw(bytes);
        if i == 5 {
            // Nothing follows: the body is taken as it is once the client is quiet.
            let r = c.wait_for("the answer to the long-announced request", |m| {
                m["id"] == 52
            });
            assert_eq!(r["error"]["code"], -32601, "{r}");
        }
        let r = c.request("coplan/unknownMethod", json!({}));
        assert_eq!(r["error"]["code"], -32601, "frame {i}: {r}");
        if i == 4 {
            let r = c.wait_for("the answer to the long-framed request", |m| m["id"] == 51);
            assert_eq!(r["error"]["code"], -32601, "{r}");
        }
        assert!(
            c.messages().iter().any(|m| m["error"]["code"] == -32700) || i >= 4,
            "frame {i} is answered with a parse error"
        );
        assert_eq!(c.shutdown().code(), Some(0), "frame {i}: exit still works");
    }
}

/// STANGE with its START height as the real variable `z0`, and a project
/// file that gives it `z0`, in a directory of its own.
fn stange_with_project_value(z0: &str) -> (tempfile::TempDir, String, String) {
    let dir = tempfile::tempdir().unwrap();
    let text = task("stange").replace(
        "(67, -356, 1062, 86, -157, 1)",
        "(67, -356, z0, 86, -157, 1)",
    );
    let path = dir.path().join("stange_var.coplan");
    std::fs::write(&path, &text).unwrap();
    std::fs::write(
        dir.path().join("coplan.toml"),
        format!("[variables]\nz0 = \"{z0}\"\n"),
    )
    .unwrap();
    let uri = format!("file://{}", path.canonicalize().unwrap().display());
    (dir, uri, text)
}

#[test]
fn planning_takes_the_projects_values_and_reports_at_the_documents_places() {
    let mut c = Client::server();
    c.initialize(caps(), json!({"debounceMs": 10, "planTimeBudgetMs": 20000}));
    let (_dir, uri, text) = stange_with_project_value("1062 mm");
    c.open(&uri, 1, &text);
    c.diagnostics(&uri, 1);
    let planned = c.call(
        "workspace/executeCommand",
        json!({"command": "coplan.planNow", "arguments": [uri]}),
    );
    assert_eq!(planned["ok"], true, "z0 from coplan.toml: {planned}");

    // Out of reach: the planner's diagnostic is placed on the START the
    // document writes with `z0`, not at the offsets of the substituted text.
    let (_far, far_uri, far_text) = stange_with_project_value("3000 mm");
    c.open(&far_uri, 1, &far_text);
    c.diagnostics(&far_uri, 1);
    let failed = c.call(
        "workspace/executeCommand",
        json!({"command": "coplan.planNow", "arguments": [far_uri]}),
    );
    assert_eq!(failed["ok"], false, "{failed}");
    let published = c.wait_for("the plan's diagnostics", |m| {
        m["method"] == "textDocument/publishDiagnostics"
            && m["params"]["uri"] == far_uri.as_str()
            && m["params"]["diagnostics"].as_array().is_some_and(|d| {
                d.iter()
                    .any(|d| d["code"].as_str().is_some_and(|c| c.starts_with("CP500")))
            })
    });
    let start = pos(&far_text, "(67, -356, z0", 0);
    let at_start = published["params"]["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|d| d["code"].as_str().is_some_and(|c| c.starts_with("CP500")))
        .any(|d| {
            let written = "(67, -356, z0, 86, -157, 1)".len() as u64;
            d["range"]["start"] == start
                && d["range"]["end"]["line"] == start["line"]
                && d["range"]["end"]["character"].as_u64()
                    == start["character"].as_u64().map(|c| c + written)
        });
    assert!(
        at_start,
        "a plan diagnostic on the START written {start}: {published}"
    );
}
