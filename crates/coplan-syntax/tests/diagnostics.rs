//! Snapshot tests of the rendered syntax diagnostics of broken files
//! (`tests/broken/*.coplan`; review changes with `cargo insta review`).

use coplan_diagnostics::render::{self, Source};

#[test]
fn broken_files_render_their_diagnostics() {
    insta::glob!("broken/*.coplan", |path| {
        let text = std::fs::read_to_string(path).unwrap();
        let parse = coplan_syntax::parse(&text);
        assert!(
            !parse.diagnostics.is_empty(),
            "{} gave no diagnostic",
            path.display()
        );
        let name = format!("broken/{}", path.file_name().unwrap().to_string_lossy());
        let rendered = render::human::render_all(
            Source {
                path: &name,
                text: &text,
            },
            &parse.diagnostics,
            render::human::Options { color: false },
        );
        insta::assert_snapshot!(rendered);
    });
}
