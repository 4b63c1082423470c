//! Benchmark harness: the time from `didChange` to `publishDiagnostics` on
//! every task in `tasks/`, and from `didSave` to the planning outcome on
//! TRANSPORT, measured against the real server binary over stdio.
//!
//! ```text
//! cargo build --release -p coplan-lsp --bin coplan-lsp --example latency
//! target/release/examples/latency [ROUNDS]
//! ```
//!
//! The debounce is set to 0 so that the figures are the server's own work
//! (check + conversion + protocol); an editor adds `debounceMs` (default 50).

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::{Duration, Instant};

use serde_json::json;

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(30);
    let exe = std::env::current_exe().expect("own path");
    let server = exe
        .parent()
        .and_then(|p| p.parent())
        .map(|p| p.join("coplan-lsp"))
        .expect("target dir");
    let mut c = common::Client::start(server.to_str().unwrap(), &[]);
    c.initialize(
        json!({"window": {"workDoneProgress": true}}),
        json!({"debounceMs": 0, "planOnSave": true}),
    );
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tasks");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "coplan"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    println!("| task | bytes | median ms | p95 ms | max ms |");
    println!("|---|---:|---:|---:|---:|");
    let mut worst = Duration::ZERO;
    for name in &names {
        let text = common::task(name);
        let uri = format!(
            "file:///bench/{}.coplan",
            name.replace(|c: char| !c.is_ascii_alphanumeric(), "_")
        );
        c.open(&uri, 1, &text);
        c.diagnostics(&uri, 1);
        let mut times = Vec::with_capacity(rounds);
        for r in 0..rounds {
            let v = r as i64 + 2;
            let edited = if r % 2 == 0 {
                format!("{text}\n")
            } else {
                text.clone()
            };
            let t = Instant::now();
            c.change(&uri, v, &edited);
            c.diagnostics(&uri, v);
            times.push(t.elapsed());
        }
        times.sort();
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        let p95 = times[(times.len() * 95 / 100).min(times.len() - 1)];
        worst = worst.max(*times.last().unwrap());
        println!(
            "| {name} | {} | {:.2} | {:.2} | {:.2} |",
            text.len(),
            ms(times[times.len() / 2]),
            ms(p95),
            ms(*times.last().unwrap())
        );
        c.notify(
            "textDocument/didClose",
            json!({"textDocument": {"uri": uri}}),
        );
    }
    println!(
        "\nworst didChange → publishDiagnostics: {:.2} ms",
        worst.as_secs_f64() * 1e3
    );

    // didSave → planning outcome on TRANSPORT.
    let uri = format!(
        "file://{}",
        dir.join("transport.coplan")
            .canonicalize()
            .unwrap()
            .display()
    );
    c.open(&uri, 1, &common::task("transport"));
    c.diagnostics(&uri, 1);
    let t = Instant::now();
    c.notify(
        "textDocument/didSave",
        json!({"textDocument": {"uri": uri}}),
    );
    let end = c.wait_for("progress end", |m| {
        m["method"] == "$/progress" && m["params"]["value"]["kind"] == "end"
    });
    println!(
        "didSave → planning outcome (TRANSPORT): {:.0} ms — {}",
        t.elapsed().as_secs_f64() * 1e3,
        end["params"]["value"]["message"]
    );
    let _ = c.shutdown();
}
