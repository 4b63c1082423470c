//! `coplanc graph` end to end, and `coplanc check` over the shipped tasks.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn coplanc(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_coplanc"))
        .args(args)
        .current_dir(root())
        .env("NO_COLOR", "1")
        .output()
        .expect("coplanc runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
    )
}

#[test]
fn graph_in_every_format() {
    let file = "tasks/glasplattentransport.coplan";
    let (code, dot) = coplanc(&["graph", file, "--format", "dot"]);
    assert_eq!(code, 0);
    assert!(dot.starts_with("digraph \"Glasplattentransport\""));
    assert!(dot.contains("\"Puma_1\" -> \"Glasplatte\" [label=\"Greifpunkt_1\""));
    let (code, mermaid) = coplanc(&["graph", file, "--format", "mermaid"]);
    assert_eq!(code, 0);
    assert!(mermaid.starts_with("flowchart BT"));
    let (code, svg) = coplanc(&["graph", file, "--format", "svg"]);
    assert_eq!(code, 0);
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("closed chain 2"));
    let (code, json) = coplanc(&["graph", file, "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["cycles"].as_array().unwrap().len(), 2);
}

#[test]
fn graph_writes_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("g.svg");
    let (code, stdout) = coplanc(&[
        "graph",
        "tasks/stange.coplan",
        "--format",
        "svg",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    assert!(stdout.is_empty());
    assert!(std::fs::read_to_string(out).unwrap().starts_with("<svg"));
}

#[test]
fn graph_of_a_file_with_syntax_errors_fails() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.coplan");
    std::fs::write(
        &bad,
        "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  R : A ->\nRELATIONS:\n",
    )
    .unwrap();
    let (code, _) = coplanc(&["graph", bad.to_str().unwrap()]);
    assert_eq!(code, 1);
}

#[test]
fn check_of_the_shipped_tasks_has_no_errors() {
    let mut files: Vec<String> = std::fs::read_dir(root().join("tasks"))
        .unwrap()
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "coplan"))
        .map(|p| format!("tasks/{}", p.file_name().unwrap().to_string_lossy()))
        .collect();
    files.sort();
    let mut args = vec!["check"];
    args.extend(files.iter().map(String::as_str));
    let (code, stdout) = coplanc(&args);
    assert_eq!(code, 0, "{stdout}");
    // Warnings (grips of the sensor-guided tasks, CP5030) leave the exit code 0.
    assert!(
        stdout.contains("checked 18 file(s): no errors")
            || stdout.contains("checked 18 file(s): 0 error(s)"),
        "{stdout}"
    );
}
