//! Splits the parse time of a large generated task into tree-sitter and lowering.
//! `cargo run --release -p coplan-syntax --example parse_timing [RUNS]`
//! (15 runs by default; `1` for a profile under callgrind).
use std::time::Instant;

#[path = "../benches/generate.rs"]
mod generate;

fn main() {
    let text = generate::generated_task(10_000);
    let mut parser = tree_sitter::Parser::new();
    parser.set_language(&coplan_syntax::language()).unwrap();
    let mut ts = Vec::new();
    let mut all = Vec::new();
    let runs: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .filter(|&n| n > 0)
        .unwrap_or(15);
    for _ in 0..runs {
        let t = Instant::now();
        let tree = parser.parse(&text, None).unwrap();
        ts.push(t.elapsed().as_secs_f64() * 1e3);
        drop(tree);
        let t = Instant::now();
        let p = coplan_syntax::parse(&text);
        all.push(t.elapsed().as_secs_f64() * 1e3);
        assert!(p.diagnostics.is_empty());
    }
    ts.sort_by(f64::total_cmp);
    all.sort_by(f64::total_cmp);
    println!(
        "lines {}  bytes {}  tree-sitter median {:.1} ms  parse+lower median {:.1} ms",
        text.lines().count(),
        text.len(),
        ts[runs / 2],
        all[runs / 2]
    );
}
