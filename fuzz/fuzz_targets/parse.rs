//! Parse, lower, render and (when clean) format arbitrary bytes, and tasks
//! generated from them: a first byte of 0xFE nests the rest thousands of
//! levels deep, 0xFF repeats it into a chain of thousands of terms (what
//! mutating real tasks never reaches; see `ast::MAX_NESTING`).
//! Run: `RUSTC_BOOTSTRAP=1 cargo fuzz run parse -- -dict=fuzz/coplan.dict` (see docs/testing.md).
#![no_main]

use coplan_diagnostics::render::{self, Source};
use libfuzzer_sys::fuzz_target;

const HEAD: &str = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT Block\n  FRAME Welt\n  R : Block -> Welt\nRELATIONS:\n";

/// What a nesting opens and closes, and where it stands.
const NESTINGS: &[(&str, &str, &str)] = &[
    ("(", ")", "  R : TZ = "),
    ("-", "", "  R : TZ = "),
    ("SQRT(", ")", "  R : TZ = "),
    ("1 + (", ")", "  R : START : ("),
    ("CROSS(", ", y)", "  R : TZ = "),
    ("(1, 2, ", ")", "  R : TZ = "),
    ("NOT ", "", "  R : "),
    ("NOT (", ")", "  R : "),
    ("(", ")", "  R : START : (0, 0, 0, 0, 0, 0)\n    TERMINATION:\n      A : FORCE(TZ) > 5 N\nTERMINATION_CONDITIONS:\n  E : "),
];

/// Chain separators and where the chain stands.
const CHAINS: &[(&str, &str)] = &[
    (" + ", "  R : TZ = "),
    ("*", "  R : START : ("),
    (" × ", "  R : TZ = "),
    (" AND ", "  R : "),
    (" OR\n    ", "  R :\n    "),
    (", ", "  R : START : "),
    (" AND ", "  R : START : (0, 0, 0, 0, 0, 0)\n    TERMINATION:\n      A : FORCE(TZ) > 5 N\nTERMINATION_CONDITIONS:\n  E : "),
];

/// A count from two bytes, and the rest.
fn count(data: &[u8]) -> (usize, u8, String) {
    match data {
        [a, b, pick, rest @ ..] => (
            usize::from(u16::from_le_bytes([*a, *b])),
            *pick,
            String::from_utf8_lossy(rest).into_owned(),
        ),
        _ => (0, 0, String::from_utf8_lossy(data).into_owned()),
    }
}

/// The text to check: the bytes as they are, or a generated task.
fn input(data: &[u8]) -> String {
    match data.split_first() {
        Some((0xFE, rest)) => {
            let (depth, pick, core) = count(rest);
            let (open, close, place) = NESTINGS[usize::from(pick) % NESTINGS.len()];
            format!("{HEAD}{place}{}{core}{}\n", open.repeat(depth), close.repeat(depth))
        }
        Some((0xFF, rest)) => {
            let (terms, pick, element) = count(rest);
            let (separator, place) = CHAINS[usize::from(pick) % CHAINS.len()];
            let chain = vec![element.as_str(); terms.max(1)].join(separator);
            format!("{HEAD}{place}{chain}\n")
        }
        _ => String::from_utf8_lossy(data).into_owned(),
    }
}

fuzz_target!(|data: &[u8]| {
    let text = input(data);
    let parse = coplan_syntax::parse(&text);
    let source = Source { path: "fuzz.coplan", text: &text };
    let _ = render::human::render_all(source, &parse.diagnostics, render::human::Options { color: true });
    let _ = render::json::render_files(&[(source, parse.diagnostics.as_slice())]);
    if !parse.has_errors() {
        let formatted = coplan_syntax::format::format(&text, &parse).expect("a clean parse formats");
        let again = coplan_syntax::format::format_text(&formatted).expect("formatted text parses");
        assert_eq!(formatted, again, "formatting is idempotent");
    }
});
