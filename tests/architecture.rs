//! The allowed crate edges of `docs/architecture.md`, checked with `cargo metadata`.

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

/// Internal crate → the internal crates it may depend on.
const ALLOWED: &[(&str, &[&str])] = &[
    ("coplan-values", &[]),
    ("tree-sitter-coplan", &[]),
    ("coplan-diagnostics", &["coplan-values"]),
    (
        "coplan-syntax",
        &["coplan-values", "tree-sitter-coplan", "coplan-diagnostics"],
    ),
    ("coplan-robot", &["coplan-values"]),
    ("coplan-plan", &["coplan-values"]),
    (
        "coplan-world",
        &["coplan-values", "coplan-robot", "coplan-plan"],
    ),
    (
        "coplan-sema",
        &["coplan-values", "coplan-syntax", "coplan-diagnostics"],
    ),
    ("coplan-time", &["coplan-values", "coplan-robot"]),
    ("coplan-codegen", &["coplan-values"]),
    (
        "coplan-driver",
        &[
            "coplan-values",
            "tree-sitter-coplan",
            "coplan-diagnostics",
            "coplan-syntax",
            "coplan-sema",
            "coplan-robot",
            "coplan-plan",
            "coplan-world",
            "coplan-time",
            "coplan-codegen",
        ],
    ),
    (
        "coplan-ide",
        &[
            "coplan-values",
            "coplan-diagnostics",
            "coplan-syntax",
            "coplan-sema",
            "coplan-world",
            "coplan-driver",
        ],
    ),
    (
        "coplan-lsp",
        &[
            "coplan-values",
            "coplan-driver",
            "coplan-ide",
            "coplan-view",
        ],
    ),
    ("coplan-view", &["coplan-driver", "coplan-robot"]),
    (
        "coplanc",
        &[
            "coplan-values",
            "coplan-driver",
            "coplan-lsp",
            "coplan-view",
        ],
    ),
];

/// External crates that only some crates may use.
const CONFINED: &[(&str, &[&str])] = &[
    ("lsp-types", &["coplan-lsp"]),
    ("tower-lsp", &["coplan-lsp"]),
    ("tower-lsp-server", &["coplan-lsp"]),
    ("parry3d-f64", &["coplan-world"]),
    ("urdf-rs", &["coplan-robot"]),
    ("tree-sitter", &["tree-sitter-coplan", "coplan-syntax"]),
    ("askama", &["coplan-codegen"]),
];

#[test]
fn crate_dependencies_follow_the_architecture() {
    let out = Command::new(env!("CARGO"))
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let allowed: BTreeMap<&str, BTreeSet<&str>> = ALLOWED
        .iter()
        .map(|(k, v)| (*k, v.iter().copied().collect()))
        .collect();
    let mut problems = Vec::new();
    let packages = meta["packages"].as_array().unwrap();
    let internal: BTreeSet<&str> = packages
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    for package in packages {
        let name = package["name"].as_str().unwrap();
        let Some(may) = allowed.get(name) else {
            problems.push(format!("`{name}` is not in the architecture table (tests/architecture.rs, docs/architecture.md)"));
            continue;
        };
        for dep in package["dependencies"].as_array().unwrap() {
            let dep_name = dep["name"].as_str().unwrap();
            let kind = dep["kind"].as_str().unwrap_or("normal");
            if kind == "dev" {
                continue;
            }
            if internal.contains(dep_name) && !may.contains(dep_name) {
                problems.push(format!("`{name}` depends on `{dep_name}`"));
            }
            if let Some((_, users)) = CONFINED.iter().find(|(c, _)| *c == dep_name) {
                if !users.contains(&name) {
                    problems.push(format!(
                        "`{name}` uses `{dep_name}`, which only {users:?} may use"
                    ));
                }
            }
        }
    }
    assert!(
        problems.is_empty(),
        "architecture violations:\n{}",
        problems.join("\n")
    );
}
