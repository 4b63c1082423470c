//! End-to-end tests of navigating and reading a task over stdio against the
//! real binary: document links, definition into the cell file, workspace
//! symbols, document highlight, signature help, inlay hints and selection
//! ranges.

mod common;

use common::{Client, pos, task, task_uri};
use serde_json::{Value, json};

fn started() -> Client {
    let mut c = Client::server();
    c.initialize(json!({}), json!({"debounceMs": 10, "planOnSave": false}));
    c
}

/// The zero-based position of the first `needle` in `text` (UTF-16 columns).
fn pos_in(text: &str, needle: &str) -> Value {
    let offset = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle} not in the text"));
    let before = &text[..offset];
    let line = before.matches('\n').count();
    let col = before[before.rfind('\n').map_or(0, |i| i + 1)..]
        .encode_utf16()
        .count();
    json!({"line": line, "character": col})
}

/// The range of the first `needle` in `text`.
fn range_in(text: &str, needle: &str) -> Value {
    let start = pos_in(text, needle);
    let end = json!({"line": start["line"], "character": start["character"].as_u64().unwrap() + needle.encode_utf16().count() as u64});
    json!({"start": start, "end": end})
}

/// The range of the `nth` `needle` after `TASK:`.
fn range_of(text: &str, needle: &str, nth: usize) -> Value {
    let start = pos(text, needle, nth);
    let end = json!({"line": start["line"], "character": start["character"].as_u64().unwrap() + needle.encode_utf16().count() as u64});
    json!({"start": start, "end": end})
}

fn file_uri(path: &std::path::Path) -> String {
    let path = path.canonicalize().unwrap();
    format!("file://{}", path.display())
}

const CELL: &str = r#"# A cell of the tests.
[[robot]]
name = "Puma_1"
urdf = "puma560"
base = [600, 300, 650, 0, 0, 180]

[[robot]]
name = "Puma_2"
urdf = "puma560"
base = [-600, 300, 650, 0, 0, 0]

[[object]]
name = "Block"
shape = [{ kind = "box", size_mm = [700, 150, 120] }]
frames = { Greifpunkt_1 = [320, -5, 58, 174, 1, 22], Griff = [0, 0, 60, 0, 0, 0] }
"#;

/// A directory with the transport task on the cell `Testzelle` next to it.
fn project() -> (tempfile::TempDir, String, String, String) {
    let dir = tempfile::tempdir().unwrap();
    let text = task("transport").replace("Zwei_Pumas_mit_Tisch", "Testzelle");
    std::fs::write(dir.path().join("transport.coplan"), &text).unwrap();
    std::fs::write(dir.path().join("Testzelle.toml"), CELL).unwrap();
    let uri = file_uri(&dir.path().join("transport.coplan"));
    let cell_uri = file_uri(&dir.path().join("Testzelle.toml"));
    (dir, text, uri, cell_uri)
}

#[test]
fn initialize_announces_the_navigation_capabilities() {
    let mut c = Client::server();
    let caps = c.initialize(json!({}), Value::Null)["capabilities"].clone();
    assert_eq!(
        caps["documentLinkProvider"]["resolveProvider"], false,
        "{caps}"
    );
    assert_eq!(caps["workspaceSymbolProvider"], true);
    assert_eq!(caps["documentHighlightProvider"], true);
    assert_eq!(
        caps["signatureHelpProvider"]["triggerCharacters"],
        json!(["(", ","])
    );
    assert_eq!(caps["inlayHintProvider"], true);
    assert_eq!(caps["selectionRangeProvider"], true);
    assert_eq!(caps["definitionProvider"], true);
}

#[test]
fn the_environment_links_to_the_cell_file_found_on_the_search_path() {
    let (_dir, text, uri, cell_uri) = project();
    let mut c = started();
    c.open(&uri, 1, &text);
    let links = c.call(
        "textDocument/documentLink",
        json!({"textDocument": {"uri": uri}}),
    );
    assert_eq!(links.as_array().unwrap().len(), 1, "{links}");
    assert_eq!(links[0]["target"], cell_uri.as_str());
    assert_eq!(links[0]["range"], range_of(&text, "Testzelle", 0));
    assert!(
        links[0]["tooltip"]
            .as_str()
            .unwrap()
            .contains("Testzelle.toml")
    );

    // A shipped cell (no file of its own) links to a copy of its text.
    let shipped = task("transport");
    c.open("untitled:Transport", 1, &shipped);
    let links = c.call(
        "textDocument/documentLink",
        json!({"textDocument": {"uri": "untitled:Transport"}}),
    );
    let target = links[0]["target"].as_str().unwrap();
    assert!(
        target.ends_with("/coplan-cells/Zwei_Pumas_mit_Tisch.toml"),
        "{target}"
    );
    let copy = std::fs::read_to_string(target.strip_prefix("file://").unwrap()).unwrap();
    assert!(copy.contains("name = \"Puma_1\""));
}

#[test]
fn definition_leads_into_the_cell_file() {
    let (_dir, text, uri, cell_uri) = project();
    let mut c = started();
    c.open(&uri, 1, &text);
    let def = |c: &mut Client, at: Value| {
        c.call(
            "textDocument/definition",
            json!({"textDocument": {"uri": uri}, "position": at}),
        )
    };
    let env = def(&mut c, pos(&text, "Testzelle", 0));
    assert_eq!(env["uri"], cell_uri.as_str());
    assert_eq!(env["range"]["start"], json!({"line": 0, "character": 0}));
    // The declaration of a manipulator and of an object: their cell entries.
    let puma = def(&mut c, pos(&text, "Puma_2", 0));
    assert_eq!(puma["uri"], cell_uri.as_str());
    assert_eq!(puma["range"], range_in(CELL, "\"Puma_2\""));
    let block = def(&mut c, pos(&text, "Block", 0));
    assert_eq!(block["range"], range_in(CELL, "\"Block\""));
    // A use still goes to the declaration in the task.
    let local = def(&mut c, pos(&text, "Puma_1 ->", 0));
    assert_eq!(local["uri"], uri.as_str());
    assert_eq!(local["range"], range_of(&text, "Puma_1", 0));

    // A named frame of a cell object (declared as a FRAME): its pose in the cell.
    let named = text
        .replace("FRAME    Welt", "FRAME    Welt, Griff")
        .replace(
            "  Transport    : Block -> Welt",
            "  Transport    : Block -> Welt\n  Anfahrt      : Puma_1 -> Griff",
        )
        .replace("RELATIONS:\n", "RELATIONS:\n  Anfahrt :\n");
    c.change(&uri, 2, &named);
    let griff = def(&mut c, pos(&named, "Griff", 0));
    assert_eq!(griff["uri"], cell_uri.as_str(), "{griff}");
    assert_eq!(griff["range"], range_in(CELL, "[0, 0, 60, 0, 0, 0]"));
}

#[test]
fn workspace_symbols_cover_the_folder_and_the_open_documents() {
    let (dir, text, uri, cell_uri) = project();
    let other = dir.path().join("sub");
    std::fs::create_dir(&other).unwrap();
    std::fs::write(other.join("stange.coplan"), task("stange")).unwrap();
    let mut c = Client::server();
    let root = format!("file://{}", dir.path().canonicalize().unwrap().display());
    c.call(
        "initialize",
        json!({"processId": null, "rootUri": root, "capabilities": {}, "workspaceFolders": [{"uri": root, "name": "w"}]}),
    );
    c.notify("initialized", json!({}));
    // The open version wins over the file: a relation only it has.
    let edited = text
        .replace("Transport    :", "Transport_neu :")
        .replace("  Transport :", "  Transport_neu :");
    c.open(&uri, 1, &edited);
    let found = c.call("workspace/symbol", json!({"query": "trnsneu"}));
    assert_eq!(found.as_array().unwrap().len(), 1, "{found}");
    assert_eq!(found[0]["name"], "Transport_neu");
    assert_eq!(found[0]["location"]["uri"], uri.as_str());
    assert_eq!(
        found[0]["location"]["range"],
        range_of(&edited, "Transport_neu", 0)
    );
    assert_eq!(found[0]["containerName"], "Transport");
    assert_eq!(found[0]["kind"], 11, "interface: a relation");

    // The file of the open document is not read: its old relation is gone.
    let found = c.call("workspace/symbol", json!({"query": "Transport"}));
    let names: Vec<&str> = found
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["Transport", "Transport_neu"], "{found}");

    let found = c.call("workspace/symbol", json!({"query": "Griff"}));
    let f = found.as_array().unwrap();
    assert_eq!(f.len(), 1, "{found}");
    assert_eq!(f[0]["location"]["uri"], cell_uri.as_str());
    assert_eq!(
        f[0]["location"]["range"],
        range_in(CELL, "[0, 0, 60, 0, 0, 0]")
    );
    assert_eq!(f[0]["containerName"], "Block");

    let found = c.call("workspace/symbol", json!({"query": "Stange"}));
    let names: Vec<&str> = found
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert!(
        names.contains(&"Stange"),
        "the task in a subfolder: {names:?}"
    );
    let stange_uri = file_uri(&other.join("stange.coplan"));
    assert!(
        found
            .as_array()
            .unwrap()
            .iter()
            .all(|s| s["location"]["uri"] == stange_uri.as_str())
    );
    let all = c.call("workspace/symbol", json!({"query": ""}));
    assert!(all.as_array().unwrap().len() <= 500);
}

#[test]
fn highlight_marks_the_declaration_as_write_and_the_uses_as_read() {
    let mut c = started();
    let uri = task_uri("transport");
    let text = task("transport");
    c.open(&uri, 1, &text);
    let hs = c.call(
        "textDocument/documentHighlight",
        json!({"textDocument": {"uri": uri}, "position": pos(&text, "Block ->", 0)}),
    );
    let hs = hs.as_array().unwrap();
    let kinds: Vec<u64> = hs.iter().map(|h| h["kind"].as_u64().unwrap()).collect();
    assert_eq!(kinds, [3, 2, 2, 2], "write, then three reads");
    assert_eq!(hs[0]["range"], range_of(&text, "Block", 0));
    assert_eq!(hs[3]["range"], range_of(&text, "Block", 3));
    let none = c.call(
        "textDocument/documentHighlight",
        json!({"textDocument": {"uri": uri}, "position": pos(&text, "GOAL", 0)}),
    );
    assert_eq!(none, json!([]));
}

#[test]
fn signature_help_in_an_unfinished_call() {
    let mut c = started();
    let uri = "untitled:signature";
    let text = "TASK: T\nRELATIONS:\n  R :\n    TORQUE(RX) < 5 Nm AND DIST(R.ORIGIN, ";
    c.open(uri, 1, text);
    let end = json!({"line": 3, "character": text.lines().nth(3).unwrap().len()});
    let h = c.call(
        "textDocument/signatureHelp",
        json!({"textDocument": {"uri": uri}, "position": end}),
    );
    let s = &h["signatures"][0];
    assert_eq!(s["label"], "DIST(a, b) → Real, mm");
    assert_eq!(s["parameters"][0]["label"], json!([5, 6]));
    assert_eq!(s["parameters"][1]["label"], json!([8, 9]));
    assert_eq!(h["activeParameter"], 1);
    let inside = json!({"line": 3, "character": "    TORQUE(".len()});
    let h = c.call(
        "textDocument/signatureHelp",
        json!({"textDocument": {"uri": uri}, "position": inside}),
    );
    assert_eq!(
        h["signatures"][0]["label"],
        "TORQUE(RX | RY | RZ) → Real, Nm"
    );
    assert_eq!(h["signatures"][0]["parameters"][0]["label"], json!([7, 19]));
    assert_eq!(h["activeParameter"], 0);
    let outside = json!({"line": 3, "character": 2});
    let h = c.call(
        "textDocument/signatureHelp",
        json!({"textDocument": {"uri": uri}, "position": outside}),
    );
    assert!(h.is_null(), "{h}");
}

fn hints(c: &mut Client, uri: &str, range: Value) -> Vec<Value> {
    c.call(
        "textDocument/inlayHint",
        json!({"textDocument": {"uri": uri}, "range": range}),
    )
    .as_array()
    .unwrap()
    .clone()
}

fn end_of(text: &str, needle: &str) -> Value {
    let p = pos(text, needle, 0);
    json!({"line": p["line"], "character": p["character"].as_u64().unwrap() + needle.encode_utf16().count() as u64})
}

#[test]
fn inlay_hints_show_units_transforms_and_the_planned_start_state() {
    let mut c = started();
    let uri = task_uri("stange");
    let text = task("stange");
    c.open(&uri, 1, &text);
    let whole =
        json!({"start": {"line": 0, "character": 0}, "end": {"line": 10000, "character": 0}});
    let all = hints(&mut c, &uri, whole.clone());
    let start_pose = "START : (67, -356, 1062, 86, -157, 1)";
    let labels_at = |all: &[Value], at: Value| -> Vec<String> {
        all.iter()
            .filter(|h| h["position"] == at)
            .map(|h| h["label"].as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(labels_at(&all, end_of(&text, "START : (67")), ["mm"]);
    assert_eq!(
        labels_at(&all, end_of(&text, "START : (67, -356, 1062, 86")),
        ["°"]
    );
    assert_eq!(
        labels_at(&all, end_of(&text, "START : (67, -356, 1062, 86, -157, 1")),
        ["°"]
    );
    assert!(
        labels_at(&all, end_of(&text, start_pose)).is_empty(),
        "no plan yet"
    );
    let transform = all
        .iter()
        .find(|h| {
            h["label"]
                .as_str()
                .unwrap()
                .starts_with("t = 0: (67, -356, 1062, 86, -157, 1)")
        })
        .unwrap_or_else(|| panic!("no transform hint: {all:?}"));
    assert_eq!(transform["kind"], 1);
    // Only the requested range.
    let line = pos(&text, start_pose, 0)["line"].clone();
    let one_line =
        json!({"start": {"line": line, "character": 0}, "end": {"line": line, "character": 200}});
    let some = hints(&mut c, &uri, one_line.clone());
    assert!(some.len() >= 6 && some.len() < all.len(), "{some:?}");
    assert!(some.iter().all(|h| h["position"]["line"] == line));
    assert!(
        !all.iter()
            .any(|h| h["label"].as_str().unwrap().starts_with("planned"))
    );

    // A bare number compared with a selector: the selector's unit.
    let transport = task("transport");
    let t_uri = task_uri("transport");
    c.open(&t_uri, 1, &transport);
    let t_hints = hints(&mut c, &t_uri, whole);
    assert_eq!(labels_at(&t_hints, end_of(&transport, "TZ = 1027")), ["mm"]);
    assert_eq!(labels_at(&t_hints, end_of(&transport, "RX = 0")), ["°"]);

    // After a plan: the kinematic state it chose at START.
    let planned = c.call(
        "workspace/executeCommand",
        json!({"command": "coplan.planNow", "arguments": [uri]}),
    );
    assert_eq!(planned["ok"], true, "{planned}");
    let summary = planned["summary"].as_str().unwrap();
    let states = summary.split("kinematic states ").nth(1).unwrap();
    let first = states.split(" → ").next().unwrap();
    let after = hints(&mut c, &uri, one_line);
    assert_eq!(
        labels_at(&after, end_of(&text, start_pose))
            .into_iter()
            .filter(|l| l.starts_with("planned"))
            .collect::<Vec<_>>(),
        [format!("planned START: {first}")]
    );
}

#[test]
fn selection_grows_from_the_token_to_the_file() {
    let mut c = started();
    let uri = task_uri("transport");
    let text = task("transport");
    c.open(&uri, 1, &text);
    let r = c.call(
        "textDocument/selectionRange",
        json!({"textDocument": {"uri": uri}, "positions": [pos(&text, "TZ = 1027", 0)]}),
    );
    let mut ranges = Vec::new();
    let mut node = &r[0];
    while !node.is_null() {
        ranges.push(node["range"].clone());
        node = &node["parent"];
    }
    assert_eq!(ranges[0], range_of(&text, "TZ", 0));
    assert!(
        ranges.contains(&range_of(&text, "TZ = 1027", 0)),
        "{ranges:?}"
    );
    let relation_start = pos(&text, "Transport :\n", 0);
    let relation_end = end_of(&text, "RY = 0");
    assert!(
        ranges.contains(&json!({"start": relation_start, "end": relation_end})),
        "the relation: {ranges:?}"
    );
    let relations = pos(&text, "RELATIONS:", 0);
    assert!(
        ranges.iter().any(|r| r["start"] == relations),
        "the section: {ranges:?}"
    );
    let last = ranges.last().unwrap();
    assert_eq!(last["start"], json!({"line": 0, "character": 0}));
}
