//! Hostile input through the real binary: deeply nested and very long
//! expressions, constraints and conditions, generated, through `coplanc
//! check`, `coplanc fmt --check`, `coplanc parse --ast` and `--tree` as processes.
//!
//! Every run must end by itself with exit code 0, 1 or 2 (never a signal:
//! a stack overflow aborts), within a time bound per megabyte; nesting deeper
//! than `MAX_NESTING` is reported as `nesting-too-deep` (CP0018), and a long
//! flat chain (a sum, a conjunction, a tuple) is read in full without it.
//! The bound is generous (a debug build on a shared two-core machine is
//! about 1-2 s/MB here); quadratic work at these sizes takes minutes.
//!
//! The durations are printed (`-- --nocapture`); `COPLAN_HOSTILE_BYTES` sets
//! the size of the flat shapes (default 1 MB, a tenth of it for `parse
//! --ast`, whose JSON is a hundred times the input). The figures of
//! `docs/benchmarks.md` come from
//! `COPLAN_HOSTILE_BYTES=10000000 cargo test --release -p coplanc --test hostile -- --nocapture --test-threads 1`.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Seconds a run may take, plus this many per megabyte of input.
const BASE_S: f64 = 10.0;
const PER_MB_S: f64 = 30.0;

/// How deep the nested shapes go.
const DEPTH: usize = 100_000;

const HEAD: &str = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT   Block\n  FRAME    Welt\n  R : Block -> Welt\nRELATIONS:\n";

struct Run {
    code: i32,
    stdout: String,
    took: Duration,
}

/// Runs `coplanc args… file` with its output in a file (a pipe could fill
/// up), killing it when it takes longer than the bound for `bytes` of input.
fn coplanc(args: &[&str], file: &Path, bytes: usize) -> Run {
    let bound = Duration::from_secs_f64(BASE_S + PER_MB_S * bytes as f64 / 1e6);
    let out_path = file.with_extension(format!("{}.out", args.join("_").replace('-', "")));
    let out = std::fs::File::create(&out_path).unwrap();
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_coplanc"))
        .args(args)
        .arg(file)
        .env("NO_COLOR", "1")
        .stdout(Stdio::from(out))
        .stderr(Stdio::null())
        .spawn()
        .expect("coplanc runs");
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > bound {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "coplanc {args:?} on {} ({bytes} bytes) took longer than {bound:?}",
                file.display()
            );
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let took = start.elapsed();
    let code = status.code().unwrap_or_else(|| {
        panic!(
            "coplanc {args:?} on {} ({bytes} bytes) ended by a signal: {status:?}",
            file.display()
        )
    });
    assert!(
        matches!(code, 0..=2),
        "coplanc {args:?} on {}: exit code {code}",
        file.display()
    );
    let stdout = String::from_utf8_lossy(&std::fs::read(&out_path).unwrap()).into_owned();
    Run { code, stdout, took }
}

/// A generated task and what `check` must say about it.
struct Shape {
    name: &'static str,
    text: String,
    /// Nested too deep: CP0018 and exit code 1 everywhere.
    deep: bool,
    /// The diagnostic `check` reports for a flat shape (`None`: it is clean,
    /// in the canonical layout, and `fmt --check` passes).
    flat_error: Option<&'static str>,
}

/// A relation with `body`, in the canonical layout.
fn relation(body: &str) -> String {
    format!("{HEAD}  R :\n    START : (0, 0, 0, 0, 0, 0) AND\n    {body}\n")
}

fn nested(name: &'static str, open: &str, core: &str, close: &str) -> Shape {
    Shape {
        name,
        text: relation(&format!(
            "TX < {}{core}{}",
            open.repeat(DEPTH),
            close.repeat(DEPTH)
        )),
        deep: true,
        flat_error: None,
    }
}

/// `pieces` joined by `separator`, as many as fit in about `bytes`.
fn chain(piece: impl Fn(usize) -> String, separator: &str, bytes: usize) -> String {
    let mut out = piece(0);
    let mut i = 1;
    while out.len() < bytes {
        out.push_str(separator);
        out.push_str(&piece(i));
        i += 1;
    }
    out
}

/// The shapes; flat ones of about `flat_bytes`.
fn shapes(flat_bytes: usize) -> Vec<Shape> {
    vec![
        nested("unary minus", "-", "1", ""),
        nested("parentheses", "(", "1", ")"),
        nested("nested sums", "1 + (", "1", ")"),
        nested("nested SQRT", "SQRT(", "1", ")"),
        nested("nested SIN", "SIN(", "1", ")"),
        Shape {
            name: "unclosed SIN",
            text: relation(&format!("TX < {}1", "SIN(".repeat(DEPTH))),
            deep: false,
            flat_error: Some("CP0004"),
        },
        Shape {
            name: "NOT NOT",
            text: relation(&format!("{}TX < 1", "NOT ".repeat(DEPTH))),
            deep: true,
            flat_error: None,
        },
        Shape {
            name: "nested termination conditions",
            text: format!(
                "{HEAD}  R : START : (0, 0, 0, 0, 0, 0)\n    TERMINATION:\n      STOP : FORCE(TZ) > 5 N\nTERMINATION_CONDITIONS:\n  ENDE : {}STOP{}\n",
                "(".repeat(DEPTH),
                ")".repeat(DEPTH)
            ),
            deep: true,
            flat_error: None,
        },
        Shape {
            name: "flat sum",
            text: relation(&format!(
                "TX < {}",
                chain(|_| "1".into(), " + ", flat_bytes)
            )),
            deep: false,
            flat_error: None,
        },
        Shape {
            name: "flat AND",
            // The canonical layout: one conjunct per line.
            text: relation(&chain(
                |i| format!("TX < {}", i + 1),
                " AND\n    ",
                flat_bytes,
            )),
            deep: false,
            flat_error: None,
        },
        Shape {
            name: "flat OR of termination conditions",
            text: format!(
                "{HEAD}  R : START : (0, 0, 0, 0, 0, 0)\n    TERMINATION:\n      STOP : FORCE(TZ) > 5 N\nTERMINATION_CONDITIONS:\n  ENDE : {}\n",
                chain(|_| "STOP".into(), " OR ", flat_bytes)
            ),
            deep: false,
            flat_error: None,
        },
        Shape {
            name: "large tuple",
            text: relation(&format!(
                "TX < ({})",
                chain(|i| (i % 10).to_string(), ", ", flat_bytes)
            )),
            deep: false,
            flat_error: Some("CP0011"),
        },
    ]
}

fn exercise(shape: &Shape, dir: &Path, commands: &[&[&str]]) -> Vec<(String, usize, Duration)> {
    let file = dir.join(format!("{}.coplan", shape.name.replace(' ', "_")));
    std::fs::write(&file, &shape.text).unwrap();
    let bytes = shape.text.len();
    let mut took = Vec::new();
    for args in commands {
        let run = coplanc(args, &file, bytes);
        let what = format!(
            "coplanc {} on {} ({bytes} bytes)",
            args.join(" "),
            shape.name
        );
        match args[0] {
            "check" => {
                let reported = run.stdout.contains("error[CP0018]");
                assert_eq!(
                    reported,
                    shape.deep,
                    "{what}: CP0018 {reported}\n{}",
                    head(&run.stdout)
                );
                match (shape.deep, shape.flat_error) {
                    (true, _) => assert_eq!(run.code, 1, "{what}"),
                    (false, None) => assert_eq!(run.code, 0, "{what}\n{}", head(&run.stdout)),
                    (false, Some(code)) => {
                        assert_eq!(run.code, 1, "{what}");
                        assert!(
                            run.stdout.contains(&format!("error[{code}]")),
                            "{what}\n{}",
                            head(&run.stdout)
                        );
                    }
                }
                // A long line is shown as a window, not once per diagnostic.
                assert!(
                    run.stdout.len() < 100_000,
                    "{what}: {} bytes of output",
                    run.stdout.len()
                );
            }
            "fmt" => {
                let clean = !shape.deep && shape.flat_error.is_none();
                assert_eq!(run.code, if clean { 0 } else { 1 }, "{what}");
            }
            "parse" if args.contains(&"--tree") => {
                let clean = !shape.deep && shape.flat_error.is_none();
                assert_eq!(run.code, if clean { 0 } else { 1 }, "{what}");
                let root = run.stdout.split(' ').next().unwrap_or("");
                assert!(
                    root == "source_file" || root == "ERROR",
                    "{what}: {}",
                    head(&run.stdout)
                );
                // Indentation stops growing: the tree is linear in the input.
                assert!(
                    run.stdout.len() < 400 * bytes,
                    "{what}: {} bytes of tree",
                    run.stdout.len()
                );
            }
            _ => {
                // The AST as JSON: a whole document, whatever the nesting.
                let clean = !shape.deep && shape.flat_error.is_none();
                assert_eq!(run.code, if clean { 0 } else { 1 }, "{what}");
                let json = run.stdout.trim_end();
                assert!(
                    json.starts_with('{') && json.ends_with('}'),
                    "{what}: {}",
                    head(json)
                );
                if !shape.deep {
                    let ast: serde_json::Value = serde_json::from_str(json).unwrap();
                    assert!(ast.get("relations").is_some(), "{what}");
                    if clean {
                        assert_eq!(
                            ast["relations"]["items"].as_array().map(Vec::len),
                            Some(1),
                            "{what}"
                        );
                    }
                }
            }
        }
        took.push((what, bytes, run.took));
    }
    took
}

fn head(s: &str) -> &str {
    &s[..s.len().min(2000)]
}

/// Runs every shape through `commands`, two at a time (the machine has two
/// cores); prints the durations.
fn run_all(flat_bytes: usize, commands: &[&[&str]]) {
    let dir = tempfile::tempdir().unwrap();
    let shapes = shapes(flat_bytes);
    let (left, right) = shapes.split_at(shapes.len() / 2);
    let took = std::thread::scope(|s| {
        let a = s.spawn(|| {
            left.iter()
                .flat_map(|sh| exercise(sh, dir.path(), commands))
                .collect::<Vec<_>>()
        });
        let b = s.spawn(|| {
            right
                .iter()
                .flat_map(|sh| exercise(sh, dir.path(), commands))
                .collect::<Vec<_>>()
        });
        let mut took = a.join().unwrap();
        took.extend(b.join().unwrap());
        took
    });
    for (what, bytes, t) in took {
        let mb = bytes as f64 / 1e6;
        eprintln!(
            "{:>8.3} s {mb:>6.2} MB {:>7.3} s/MB  {what}",
            t.as_secs_f64(),
            t.as_secs_f64() / mb
        );
    }
}

/// The size of the flat shapes.
fn flat_bytes() -> usize {
    std::env::var("COPLAN_HOSTILE_BYTES")
        .ok()
        .and_then(|b| b.parse().ok())
        .unwrap_or(1_000_000)
}

#[test]
fn deep_and_long_input_through_check_and_fmt() {
    run_all(flat_bytes(), &[&["check"], &["fmt", "--check"]]);
}

#[test]
fn deep_and_long_input_through_parse_ast() {
    // The AST of a flat megabyte is over 100 MB of JSON: a smaller flat input.
    run_all(flat_bytes() / 10, &[&["parse", "--ast"]]);
}

#[test]
fn deep_and_long_input_through_parse_tree() {
    // One line per node: a smaller flat input, as for the AST.
    run_all(flat_bytes() / 10, &[&["parse", "--tree"]]);
}
