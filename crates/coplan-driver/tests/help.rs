//! Every error about names, the graph, types and units that the files of
//! `tasks/invalid/` produce says what to do: it has a `help:` line (a fix
//! alone is not enough, the human output shows a fix only without help).

use coplan_driver::diagnostics::Severity;
use coplan_driver::world::CellSearchPath;

mod corpus;
use corpus::invalid_files;

#[test]
fn every_name_graph_type_and_unit_error_has_a_help_line() {
    let search = CellSearchPath::new();
    let mut missing = Vec::new();
    for path in invalid_files() {
        let text = std::fs::read_to_string(&path).unwrap();
        let analysis = coplan_driver::check_source_at(&text, Some(&path), &search);
        for d in &analysis.diagnostics {
            let phase = ["CP1", "CP2"].iter().any(|p| d.code.code.starts_with(p));
            if phase && d.severity == Severity::Error && d.help.is_empty() {
                missing.push(format!(
                    "{}: {} {}",
                    path.file_name().unwrap().to_string_lossy(),
                    d.code.code,
                    d.message
                ));
            }
        }
    }
    assert!(missing.is_empty(), "\n{}", missing.join("\n"));
}

#[test]
fn dimensions_are_named_with_their_article() {
    let text = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  EFFECTOR Puma_1, Puma_2\n  OBJECT   Glasplatte\n  \
                Greifpunkt_1 : Puma_1 -> Glasplatte\n  Greifpunkt_2 : Puma_2 -> Glasplatte\n  Transport : Glasplatte -> Welt\n\
                RELATIONS:\n  Greifpunkt_1 : FIXED : (-200, 0, 100, 0, 0, 0)\n  Greifpunkt_2 : FIXED : (200, 0, 100, 0, 0, 0)\n  \
                Transport :\n    START : (100, -450, 100, 0, 0, 0) AND\n    RZ = TZ AND\n    TX = 10 deg AND\n    SIN(TZ) = 0\n";
    let analysis = coplan_driver::check_source(text);
    let messages: Vec<&str> = analysis
        .diagnostics
        .iter()
        .filter(|d| d.severity == Severity::Error)
        .map(|d| d.message.as_str())
        .collect();
    for wanted in [
        "an angle is compared with a length",
        "unit `deg` (an angle) does not fit a length",
        "`SIN` takes an angle, found a length",
    ] {
        assert!(
            messages.contains(&wanted),
            "{wanted:?} not in {messages:#?}"
        );
    }
}
