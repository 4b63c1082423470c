//! `coplanc lsp` hosts the same server as `coplan-lsp`: initialize,
//! formatting equal to `coplanc fmt`, shutdown.

#[path = "../crates/coplan-lsp/tests/common/mod.rs"]
mod common;

use serde_json::json;

#[test]
fn coplanc_lsp_formats_like_coplanc_fmt() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("untidy.coplan");
    let text =
        common::task("transport").replace("Greifpunkt_1 : FIXED :", "Greifpunkt_1 :   FIXED:");
    std::fs::write(&path, &text).unwrap();

    let mut c = common::Client::start(env!("CARGO_BIN_EXE_coplanc"), &["lsp"]);
    let r = c.initialize(json!({}), json!(null));
    assert_eq!(r["serverInfo"]["name"], "coplan-lsp");
    let uri = format!("file://{}", path.display());
    c.open(&uri, 1, &text);
    let edits = c.call(
        "textDocument/formatting",
        json!({"textDocument": {"uri": uri}, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_coplanc"))
        .args(["fmt"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let formatted = std::fs::read_to_string(&path).unwrap();
    assert_ne!(formatted, text);
    assert_eq!(edits[0]["newText"], formatted);
    assert!(c.shutdown().success());
}
