//! Robustness: mutated task files (byte and token mutations) go through
//! parsing, lowering and both renderers without a panic; those that still
//! parse cleanly format idempotently without changing their AST.
//!
//! 10 000 cases in the default test run (`cargo test -p coplan-syntax --test mutations`);
//! `PROPTEST_CASES=100000` runs more. The same inputs are fuzzed by
//! `fuzz/fuzz_targets/parse.rs` (`cargo fuzz run parse`, see docs/testing.md).
//!
//! Generated input adds what mutations of real tasks never reach: nesting
//! hundreds or thousands of levels deep (reported as `nesting-too-deep`
//! beyond `MAX_NESTING`, on the test thread's stack) and chains of thousands
//! of terms (read without it), in expressions, constraints and termination
//! conditions, clean and then mutated.

use std::path::Path;

use coplan_diagnostics::render::{self, Source};
use proptest::prelude::*;

mod tasks_support {
    include!("support.rs");
}

fn corpus() -> &'static [String] {
    static CORPUS: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();
    CORPUS.get_or_init(|| {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tasks");
        let mut files: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        files.sort();
        files
            .iter()
            .filter(|p| p.extension().is_some_and(|e| e == "coplan"))
            .map(|p| std::fs::read_to_string(p).unwrap())
            .collect()
    })
}

/// Interesting tokens to insert: every keyword, operator and delimiter of the language.
const TOKENS: &[&str] = &[
    "TASK:",
    "ENVIRONMENT:",
    "GRAPH:",
    "RELATIONS:",
    "GLOBAL_CONSTRAINT:",
    "TERMINATION_CONDITIONS:",
    "TERMINATION",
    ":",
    "EFFECTOR",
    "OBJECT",
    "FRAME",
    "->",
    "→",
    "AND",
    "OR",
    "NOT",
    "START",
    "GOAL",
    "ZIEL",
    "FIXED",
    "TRACK(",
    "IN",
    "∈",
    "[",
    "]",
    "(",
    ")",
    ",",
    "LINEAR_INTERPOLATED",
    "END_INTERPOLATED",
    "END_CUBIC_INTERPOLATED",
    "=",
    "<",
    ">=",
    "≤",
    "≠",
    "+",
    "-",
    "*",
    "·",
    "×",
    "/",
    "^T",
    "ᵀ",
    "π",
    "PI",
    "1e999",
    "0.5",
    "-",
    "mm/s",
    "°",
    "Nm",
    "N",
    "grad/s²",
    "#",
    "\n",
    "  ",
    "\t",
    "T = 1",
    "x.ORIGIN",
    "Greif-punkt",
    "Peilöffnung",
    "\u{0}",
    "\r\n",
    "𝔸",
    ".",
];

#[derive(Debug, Clone)]
enum Mutation {
    DeleteBytes { at: usize, len: usize },
    InsertByte { at: usize, byte: u8 },
    ReplaceByte { at: usize, byte: u8 },
    InsertToken { at: usize, token: usize },
    DeleteToken { at: usize },
    DuplicateLine { at: usize },
    SwapLines { a: usize, b: usize },
    Truncate { at: usize },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1usize..12).prop_map(|(at, len)| Mutation::DeleteBytes { at, len }),
        (any::<usize>(), any::<u8>()).prop_map(|(at, byte)| Mutation::InsertByte { at, byte }),
        (any::<usize>(), any::<u8>()).prop_map(|(at, byte)| Mutation::ReplaceByte { at, byte }),
        (any::<usize>(), 0..TOKENS.len())
            .prop_map(|(at, token)| Mutation::InsertToken { at, token }),
        any::<usize>().prop_map(|at| Mutation::DeleteToken { at }),
        any::<usize>().prop_map(|at| Mutation::DuplicateLine { at }),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines { a, b }),
        any::<usize>().prop_map(|at| Mutation::Truncate { at }),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    let mut bytes = text.as_bytes().to_vec();
    let n = bytes.len().max(1);
    match *m {
        Mutation::DeleteBytes { at, len } => {
            let at = at % n;
            let end = (at + len).min(bytes.len());
            bytes.drain(at.min(bytes.len())..end);
        }
        Mutation::InsertByte { at, byte } => bytes.insert(at % (bytes.len() + 1), byte),
        Mutation::ReplaceByte { at, byte } => {
            if !bytes.is_empty() {
                let i = at % bytes.len();
                bytes[i] = byte;
            }
        }
        Mutation::InsertToken { at, token } => {
            let at = at % (bytes.len() + 1);
            let t = TOKENS[token].as_bytes();
            bytes.splice(at..at, t.iter().copied());
        }
        Mutation::DeleteToken { at } => {
            // Delete the whitespace-separated word around a position.
            let at = at % n;
            let start = bytes[..at.min(bytes.len())]
                .iter()
                .rposition(|b| b.is_ascii_whitespace())
                .map_or(0, |p| p + 1);
            let end = bytes[at.min(bytes.len())..]
                .iter()
                .position(|b| b.is_ascii_whitespace())
                .map_or(bytes.len(), |p| at + p);
            bytes.drain(start..end.max(start));
        }
        Mutation::DuplicateLine { at } => {
            let lines: Vec<&str> = text.split_inclusive('\n').collect();
            if !lines.is_empty() {
                let i = at % lines.len();
                let mut out: Vec<&str> = lines.clone();
                out.insert(i, lines[i]);
                return out.concat();
            }
        }
        Mutation::SwapLines { a, b } => {
            let mut lines: Vec<&str> = text.split_inclusive('\n').collect();
            if !lines.is_empty() {
                let (a, b) = (a % lines.len(), b % lines.len());
                lines.swap(a, b);
                return lines.concat();
            }
        }
        Mutation::Truncate { at } => bytes.truncate(at % n),
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Parse, lower, render; and for clean parses, format.
fn exercise(text: &str) -> coplan_syntax::Parse {
    let parse = coplan_syntax::parse(text);
    let source = Source {
        path: "mutated.coplan",
        text,
    };
    let human = render::human::render_all(
        source,
        &parse.diagnostics,
        render::human::Options { color: true },
    );
    let json = render::json::render_files(&[(source, parse.diagnostics.as_slice())]);
    assert!(serde_json::from_str::<serde_json::Value>(&json).is_ok());
    for d in &parse.diagnostics {
        assert!(
            d.span.start <= d.span.end && d.span.end <= text.len(),
            "span out of the text: {d:?}"
        );
        assert!(!d.message.is_empty());
        assert!(human.contains(d.code.code));
    }
    if parse.tree.root_node().has_error() {
        assert!(
            !parse.diagnostics.is_empty(),
            "a tree with errors gave no diagnostic"
        );
    }
    if !parse.has_errors() {
        let formatted = coplan_syntax::format::format(text, &parse).expect("clean parse formats");
        let again = coplan_syntax::format::format_text(&formatted).expect("formatted text parses");
        assert_eq!(formatted, again, "formatting is not idempotent");
        assert_eq!(
            tasks_support::ast_without_spans(text),
            tasks_support::ast_without_spans(&formatted),
            "formatting changed the AST"
        );
    }
    parse
}

/// Nested constructs: the text before and after the core, and how many
/// levels one repetition adds. `{c}` in a task template is replaced by the
/// nesting; the core is a constraint or an expression as the template needs.
const NESTINGS: &[(&str, &str, usize, Where)] = &[
    ("(", ")", 1, Where::Expression),
    ("-", "", 1, Where::Expression),
    ("+ ", "", 1, Where::Expression),
    ("1 + (", ")", 2, Where::Expression),
    ("SQRT(", ")", 1, Where::Expression),
    ("sin(", ")", 1, Where::Expression),
    ("CROSS(", ", y)", 1, Where::Expression),
    ("(1, 2, ", ")", 1, Where::Expression),
    ("R.TZ * (", ")", 2, Where::Expression),
    ("NOT ", "", 1, Where::Constraint),
    ("(", ")", 1, Where::Constraint),
    ("NOT (", ")", 2, Where::Constraint),
    ("TX < 1 AND (", ")", 2, Where::Constraint),
    ("NOT ", "", 1, Where::Condition),
    ("(", ")", 1, Where::Condition),
    ("A OR (", ")", 2, Where::Condition),
];

/// Where a generated construct stands.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Where {
    Expression,
    Constraint,
    Condition,
}

/// Elements and operators of flat chains (a chain of cross products counts
/// a level per product: it is formatted `CROSS(CROSS(a, b), c)`).
const CHAINS: &[(&str, &str, Where)] = &[
    ("1", " + ", Where::Expression),
    ("x", " - ", Where::Expression),
    ("2", " * ", Where::Expression),
    ("t", " / ", Where::Expression),
    ("Z_VECTOR", " × ", Where::Expression),
    ("X_AXIS", " · ", Where::Expression),
    ("1", "+", Where::Expression),
    ("TX < 1", " AND ", Where::Constraint),
    ("TZ = 0", " OR ", Where::Constraint),
    ("TX < 1", " AND\n    ", Where::Constraint),
    ("A", " AND ", Where::Condition),
    ("A", " OR ", Where::Condition),
];

/// A task with `construct` where the template puts one.
fn generated_task(construct: &str, place: Where, template: usize) -> String {
    let head = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT Block\n  FRAME Welt\n  R : Block -> Welt\nRELATIONS:\n";
    match (place, template % 3) {
        (Where::Expression, 0) => format!("{head}  R : TZ = {construct}\n"),
        (Where::Expression, 1) => format!("{head}  R : START : ({construct}, 0, 0, 0, 0, 0)\n"),
        (Where::Expression, _) => {
            format!(
                "{head}  R : START : (0, 0, 0, 0, 0, 0)\nGLOBAL_CONSTRAINT:\n  R.TX IN [0, {construct}]\n"
            )
        }
        (Where::Constraint, 0) => format!("{head}  R : {construct}\n"),
        (Where::Constraint, 1) => {
            format!("{head}  R :\n    START : (0, 0, 0, 0, 0, 0) AND\n    {construct}\n")
        }
        (Where::Constraint, _) => format!(
            "{head}  R : START : (0, 0, 0, 0, 0, 0)\n    TERMINATION:\n      A : {construct}\nTERMINATION_CONDITIONS:\n  E : A\n"
        ),
        (Where::Condition, _) => format!(
            "{head}  R : START : (0, 0, 0, 0, 0, 0)\n    TERMINATION:\n      A : FORCE(TZ) > 5 N\nTERMINATION_CONDITIONS:\n  E : {construct}\n"
        ),
    }
}

/// The core a nesting of `place` wraps.
fn core(place: Where) -> &'static str {
    match place {
        Where::Expression => "1",
        Where::Constraint => "TX < 1",
        Where::Condition => "A",
    }
}

/// Checks a generated task: the properties of [`exercise`], and whether the
/// depth is reported. `levels` is the nesting (`None`: a flat chain).
fn exercise_generated(text: &str, levels: Option<usize>, mutated: bool) {
    let parse = exercise(text);
    let reported = parse
        .diagnostics
        .iter()
        .any(|d| d.code == coplan_syntax::codes::NESTING_TOO_DEEP.code);
    let max = coplan_syntax::ast::MAX_NESTING;
    if mutated {
        return;
    }
    match levels {
        // The task's own levels (relation constraint, comparison, …) come
        // on top of the generated ones: a margin of a few.
        Some(levels) if levels + 4 <= max => assert!(!reported, "{levels} levels reported"),
        Some(levels) if levels > max => assert!(reported, "{levels} levels not reported"),
        Some(_) => {}
        None => assert!(!reported, "a flat chain reported as too deep"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse::<u32>().ok()).map_or(64, |c| (c / 100).max(64)),
        failure_persistence: None,
        .. ProptestConfig::default()
    })]

    #[test]
    fn deep_nesting_is_cut_at_the_limit(
        nesting in 0..NESTINGS.len(),
        repeats in prop_oneof![0usize..300, 240usize..280, 300usize..3000],
        template in 0usize..3,
        mutations in prop::collection::vec(mutation(), 0..3),
    ) {
        let (open, close, per, place) = NESTINGS[nesting];
        let construct = format!("{}{}{}", open.repeat(repeats), core(place), close.repeat(repeats));
        let mut text = generated_task(&construct, place, template);
        for m in &mutations {
            text = apply(&text, m);
        }
        exercise_generated(&text, Some(repeats * per), !mutations.is_empty());
    }

    #[test]
    fn long_chains_are_read_flat(
        chain in 0..CHAINS.len(),
        count in prop_oneof![1usize..50, 240usize..280, 1000usize..6000],
        template in 0usize..3,
        mutations in prop::collection::vec(mutation(), 0..3),
    ) {
        let (element, separator, place) = CHAINS[chain];
        let construct = vec![element; count].join(separator);
        let mut text = generated_task(&construct, place, template);
        for m in &mutations {
            text = apply(&text, m);
        }
        let levels = (separator == " × ").then(|| count - 1);
        exercise_generated(&text, levels, !mutations.is_empty());
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(10_000),
        failure_persistence: None,
        .. ProptestConfig::default()
    })]

    #[test]
    fn mutated_tasks_never_panic(file in 0usize..64, mutations in prop::collection::vec(mutation(), 1..6)) {
        let corpus = corpus();
        let mut text = corpus[file % corpus.len()].clone();
        for m in &mutations {
            text = apply(&text, m);
        }
        exercise(&text);
    }
}

#[test]
fn pathological_inputs() {
    for text in [
        "",
        "\n",
        "#",
        "(((((((((((",
        "TASK:",
        "RELATIONS:\n  A :\n    TERMINATION:\n",
        &"(".repeat(10_000),
        &"A AND ".repeat(5_000),
        "\u{feff}TASK: T",
    ] {
        exercise(text);
    }
}
