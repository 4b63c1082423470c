//! Time from `didChange` of one small edit to the `publishDiagnostics` of
//! that version, for a generated task of about 1 MB, against the real
//! server binary over stdio
//! (`cargo bench -p coplan-lsp --bench sync`; the figures are
//! in `docs/benchmarks.md`).
//!
//! `full_text_change` sends the whole new text (full sync), `ranged_change`
//! the one edited range (incremental sync). The debounce is 0 so that the
//! figure is the server's work, not its quiet time.

use std::time::{Duration, Instant};

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use serde_json::json;

#[path = "../tests/common/mod.rs"]
mod common;
#[path = "../tests/common/generate.rs"]
mod generate;

use common::Client;

const URI: &str = "file:///bench/large.coplan";

/// An open 1 MB task and the position of the one digit every edit toggles.
struct Session {
    client: Client,
    text: String,
    digit: usize,
    version: i64,
}

impl Session {
    fn start() -> Session {
        let mut client = Client::server();
        client.initialize(json!({}), json!({"debounceMs": 0, "planOnSave": false}));
        let text = generate::large_task(1 << 20);
        client.open(URI, 1, &text);
        let diags = client.diagnostics(URI, 1);
        assert!(diags.iter().all(|d| d["severity"] != 1), "{diags:?}");
        let anchor = text.find("  R_2000 :\n").expect("relation R_2000");
        let digit = anchor + text[anchor..].find("RX IN [-10, 10]").unwrap() + 13;
        Session {
            client,
            text,
            digit,
            version: 1,
        }
    }

    /// The next edit: toggles the last digit of one range bound.
    fn edit(&mut self) -> &'static str {
        let new = if &self.text[self.digit..=self.digit] == "0" {
            "1"
        } else {
            "0"
        };
        self.text.replace_range(self.digit..=self.digit, new);
        self.version += 1;
        new
    }

    fn wait(&self) {
        let diags = self.client.diagnostics(URI, self.version);
        assert!(diags.iter().all(|d| d["severity"] != 1), "{diags:?}");
    }

    fn full_text_change(&mut self) -> Duration {
        self.edit();
        let started = Instant::now();
        self.client.change(URI, self.version, &self.text);
        self.wait();
        started.elapsed()
    }

    fn ranged_change(&mut self) -> Duration {
        let new = self.edit();
        let before = &self.text[..self.digit];
        let line = before.matches('\n').count();
        let character = self.digit - before.rfind('\n').map_or(0, |i| i + 1);
        let range = json!({"start": {"line": line, "character": character}, "end": {"line": line, "character": character + 1}});
        let started = Instant::now();
        self.client.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": URI, "version": self.version}, "contentChanges": [{"range": range, "text": new}]}),
        );
        self.wait();
        started.elapsed()
    }
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("sync_1mb");
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(20));
    let mut session = Session::start();
    group.bench_function("full_text_change", |b| {
        b.iter_custom(|n| (0..n).map(|_| session.full_text_change()).sum())
    });
    group.bench_function("ranged_change", |b| {
        b.iter_custom(|n| (0..n).map(|_| session.ranged_change()).sum())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
