//! Parse, lower, render and (when clean) format arbitrary bytes.
//! Run: `RUSTC_BOOTSTRAP=1 cargo fuzz run parse -- -dict=fuzz/coplan.dict` (see docs/testing.md).
#![no_main]

use coplan_diagnostics::render::{self, Source};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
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
