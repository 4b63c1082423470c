//! Tests of links, definitions into the cell, highlights, signature help,
//! inlay hints, selection ranges and workspace symbols.

use coplan_world::CellSearchPath;

use super::*;
use crate::tests::{at, doc, task};

fn cell_target(t: Option<Target>) -> (CellFile, Span) {
    match t {
        Some(Target::Cell { file, span }) => (file, span),
        other => panic!("not into the cell: {other:?}"),
    }
}

#[test]
fn the_environment_links_to_its_cell_shipped_or_on_disk() {
    let text = task("transport");
    let d = doc(&text);
    let links = document_links(&d);
    assert_eq!(links.len(), 1);
    assert_eq!(
        &text[links[0].span.start..links[0].span.end],
        "Zwei_Pumas_mit_Tisch"
    );
    assert_eq!(links[0].target.name, "Zwei_Pumas_mit_Tisch");
    assert_eq!(links[0].target.path, None, "a shipped cell");
    assert!(links[0].target.text.contains("name = \"Puma_1\""));

    let dir = tempfile::tempdir().unwrap();
    let cell = dir.path().join("Eigene_Zelle.toml");
    std::fs::write(&cell, CELL).unwrap();
    let text = text.replace("Zwei_Pumas_mit_Tisch", "Eigene_Zelle");
    let path = dir.path().join("t.coplan");
    let d = Document::new(text.as_str(), Some(&path), &CellSearchPath::new());
    let links = document_links(&d);
    assert_eq!(links[0].target.path.as_deref(), Some(cell.as_path()));
    assert!(document_links(&doc("TASK: X\nENVIRONMENT: Gibt_es_nicht\n")).is_empty());
}

const CELL: &str = r#"
[[robot]]
name = "Puma_1"
urdf = "puma560"
base = [600, 0, 0, 0, 0, 180]

[[robot]]
name = "Puma_2"
urdf = "puma560"
base = [-600, 0, 0, 0, 0, 0]

[[object]]
name = "Block"
shape = [{ kind = "box", size_mm = [700, 150, 120] }]
frames = { Griff = [1, 2, 3, 0, 0, 0] }
"#;

#[test]
fn definition_goes_into_the_cell_from_the_environment_and_declarations() {
    let text = task("transport");
    let d = doc(&text);
    let (file, span) = cell_target(goto_definition(&d, at(&text, "Zwei_Pumas_mit_Tisch", 0)));
    assert_eq!(
        (file.name.as_str(), span),
        ("Zwei_Pumas_mit_Tisch", Span::empty(0))
    );
    let entry = |offset| {
        let (file, span) = cell_target(goto_definition(&d, offset));
        file.text[span.start..span.end].to_string()
    };
    assert_eq!(entry(at(&text, "Puma_2", 0)), "\"Puma_2\"");
    assert_eq!(entry(at(&text, "Block", 0)), "\"Block\"");
    // A use goes to the declaration in the task, as before.
    let decl = at(&text, "Puma_1", 0);
    assert_eq!(
        goto_definition(&d, at(&text, "Puma_1 ->", 0)),
        Some(Target::Task(Span::new(decl, decl + "Puma_1".len())))
    );
    // A named frame of a cell body: to its pose in the cell.
    let text = task("stab_tischkante");
    let d = doc(&text);
    let (file, span) = cell_target(goto_definition(&d, at(&text, " Tischkante", 0) + 1));
    assert_eq!(&file.text[span.start..span.end], "[300, 0, 800, 0, 0, 90]");
}

#[test]
fn highlights_mark_the_declaration_as_write_and_uses_as_read() {
    let text = task("transport");
    let d = doc(&text);
    let hs = document_highlights(&d, at(&text, "Block ->", 0) + 1);
    let kinds: Vec<HighlightKind> = hs.iter().map(|h| h.kind).collect();
    use HighlightKind::{Read, Write};
    assert_eq!(kinds, [Write, Read, Read, Read]);
    assert_eq!(hs[0].span.start, at(&text, "Block", 0));
    assert!(
        hs.iter()
            .all(|h| &text[h.span.start..h.span.end] == "Block")
    );
    assert!(document_highlights(&d, at(&text, "START", 0)).is_empty());
}

fn help(line: &str) -> Option<SignatureHelp> {
    let text = format!("TASK: T\nRELATIONS:\n  R :\n    {line}");
    signature_help(&doc(&text), text.len())
}

#[test]
fn signature_help_names_the_arguments_and_the_active_one() {
    let h = help("TORQUE(").unwrap();
    assert_eq!(h.label, "TORQUE(RX | RY | RZ) → Real, Nm");
    assert_eq!(h.active_parameter, 0);
    let (a, b) = h.parameters[0].range;
    assert_eq!(&h.label[a..b], "RX | RY | RZ");
    let h = help("DIST(A.ORIGIN, ").unwrap();
    assert_eq!(h.label, "DIST(a, b) → Real, mm");
    assert_eq!(h.active_parameter, 1);
    let h = help("DIST(SIN(x), ").unwrap();
    assert!(h.label.starts_with("DIST("), "{}", h.label);
    assert_eq!(h.active_parameter, 1);
    let h = help("x = DIST(A.ORIGIN, SIN(").unwrap();
    assert_eq!(h.label, "SIN(angle) → angle → Real");
    assert_eq!(
        help("SPEED(").unwrap().label,
        "SPEED([TX | TY | TZ | RX | RY | RZ]) → Real, mm/s or deg/s"
    );
    assert!(help("START : (").is_none());
    assert!(help("DIST(a, b) ").is_none());
    assert!(help("# TORQUE(").is_none());
}

#[test]
fn inlay_hints_show_units_transforms_and_the_planned_state() {
    let text = task("transport");
    let d = doc(&text);
    let all = Span::new(0, text.len());
    let hints = inlay_hints(&d, all, Some("Puma_1: right/up/noflip"));
    // The hints at the end of `needle` (without a trailing ` :` and newline).
    let after = |needle: &str, kind: InlayKind| -> Vec<String> {
        let o = at(&text, needle, 0) + needle.trim_end_matches(" :\n").len();
        hints
            .iter()
            .filter(|h| h.offset == o && h.kind == kind)
            .map(|h| h.label.clone())
            .collect()
    };
    assert_eq!(after("(94", InlayKind::Unit), ["mm"]);
    assert_eq!(after("(94, -112", InlayKind::Unit), ["mm"]);
    assert_eq!(after("(94, -112, 1027, 0", InlayKind::Unit), ["°"]);
    assert_eq!(
        after("  Transport :\n", InlayKind::Transform),
        ["t = 0: (94, -112, 1027, 0, 0, 0) · t = 1: (94, 900, 1027, 0, 0, 0)"]
    );
    assert!(
        after("  Greifpunkt_1", InlayKind::Transform).is_empty(),
        "FIXED"
    );
    assert_eq!(
        after(
            "START : (94, -112, 1027, 0, 0, 0)",
            InlayKind::KinematicState
        ),
        ["planned START: Puma_1: right/up/noflip"]
    );
    let goal = at(&text, "GOAL", 0);
    let some = inlay_hints(&d, Span::new(goal, goal + 40), None);
    assert_eq!(some.len(), 6, "the six units of GOAL only: {some:?}");
    assert!(
        !inlay_hints(&d, all, None)
            .iter()
            .any(|h| h.kind == InlayKind::KinematicState)
    );
}

#[test]
fn inlay_hints_show_the_units_of_bare_numbers_outside_poses() {
    let labels = |text: &str, needle: &str| -> Vec<String> {
        let d = doc(text);
        let o = at(text, needle, 0) + needle.len();
        inlay_hints(&d, Span::new(0, text.len()), None)
            .into_iter()
            .filter(|h| h.offset == o && h.kind == InlayKind::Unit)
            .map(|h| h.label)
            .collect()
    };
    let text = task("transport");
    assert_eq!(labels(&text, "TZ = 1027"), ["mm"]);
    assert_eq!(labels(&text, "RX = 0"), ["°"]);
    let text = task("stab_tischkante");
    assert_eq!(labels(&text, "TZ(t) = -10"), ["mm"]);
    assert!(
        labels(&text, "FORCE(TZ) = 2").is_empty(),
        "the unit is written"
    );
    assert!(
        labels(&text, "SPEED(TX) = 0").is_empty(),
        "the unit is written"
    );
    let text = task("transport").replace("RY = 0", "RY = 0 AND SPEED(TZ) < 5 AND DURATION < 30");
    assert_eq!(labels(&text, "SPEED(TZ) < 5"), ["mm/s"]);
    assert_eq!(labels(&text, "DURATION < 30"), ["s"]);
}

#[test]
fn selection_grows_from_the_token_to_the_file() {
    let text = task("transport");
    let d = doc(&text);
    let o = at(&text, "TZ = 1027", 0);
    let chain = &selection_ranges(&d, &[o])[0];
    let texts: Vec<&str> = chain.iter().map(|s| &text[s.start..s.end]).collect();
    assert_eq!(texts[0], "TZ");
    assert!(texts.contains(&"TZ = 1027"), "{texts:?}");
    assert!(
        texts
            .iter()
            .any(|t| t.starts_with("Transport :") && t.ends_with("RY = 0")),
        "{texts:?}"
    );
    assert!(
        texts.iter().any(|t| t.starts_with("RELATIONS:")),
        "{texts:?}"
    );
    assert_eq!(*chain.last().unwrap(), Span::new(0, text.len()));
    assert!(
        chain
            .windows(2)
            .all(|w| w[0].len() < w[1].len() && w[1].start <= w[0].start)
    );
}

#[test]
fn workspace_symbols_walk_tasks_and_cells_within_bounds() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("transport.coplan"), task("transport")).unwrap();
    std::fs::create_dir(dir.path().join("cells")).unwrap();
    std::fs::write(dir.path().join("cells/Zelle.toml"), CELL).unwrap();
    std::fs::write(dir.path().join("Cargo.toml"), "[package]\nname = \"x\"\n").unwrap();
    std::fs::create_dir(dir.path().join("target")).unwrap();
    std::fs::write(dir.path().join("target/skip.coplan"), "TASK: Versteckt\n").unwrap();
    let roots = [dir.path().to_path_buf()];
    let none_open = |_: &std::path::Path| false;
    let found = workspace_symbols(&roots, &none_open, "grf1", WorkspaceLimits::default());
    let names: Vec<(&str, Option<&str>)> = found
        .iter()
        .flat_map(|f| {
            f.symbols
                .iter()
                .map(|s| (s.name.as_str(), s.container.as_deref()))
        })
        .collect();
    assert_eq!(
        names,
        [("Greifpunkt_1", Some("Transport"))],
        "the edge once, not its RELATIONS entry"
    );
    let found = workspace_symbols(&roots, &none_open, "Griff", WorkspaceLimits::default());
    assert_eq!(found.len(), 1);
    let s = &found[0].symbols[0];
    assert_eq!(
        (s.name.as_str(), s.container.as_deref()),
        ("Griff", Some("Block"))
    );
    assert_eq!(
        &found[0].text[s.span.start..s.span.end],
        "[1, 2, 3, 0, 0, 0]"
    );
    assert!(
        workspace_symbols(&roots, &none_open, "Versteckt", WorkspaceLimits::default()).is_empty()
    );
    let one = WorkspaceLimits {
        max_results: 1,
        ..WorkspaceLimits::default()
    };
    let found = workspace_symbols(&roots, &none_open, "", one);
    assert_eq!(found.iter().map(|f| f.symbols.len()).sum::<usize>(), 1);
    let all_open = |_: &std::path::Path| true;
    assert!(workspace_symbols(&roots, &all_open, "", WorkspaceLimits::default()).is_empty());
    assert!(matches_query("Greifpunkt_1", "GP1") && !matches_query("Block", "bx"));
}
