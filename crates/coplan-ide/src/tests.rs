//! Tests of the IDE functions on the shipped tasks.

use coplan_syntax::ast::MAX_NESTING;
use coplan_world::CellSearchPath;

use super::*;

pub(crate) fn task(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../tasks/{name}.coplan",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

pub(crate) fn doc(text: &str) -> Document {
    Document::new(text, None, &CellSearchPath::new())
}

/// The `nth` occurrence of `needle` after the comments (from `TASK:` on).
pub(crate) fn at(text: &str, needle: &str, nth: usize) -> usize {
    let body = text.find("TASK:").unwrap();
    body + text[body..].match_indices(needle).nth(nth).unwrap().0
}

#[test]
fn hover_on_selector_frame_relation_and_keyword() {
    let text = task("transport");
    let d = doc(&text);
    let h = hover(&d, at(&text, "TZ = 1027", 0)).unwrap();
    assert!(
        h.markdown.contains("mm") && h.markdown.contains("Transport"),
        "{}",
        h.markdown
    );
    let h = hover(&d, at(&text, "Block", 0)).unwrap();
    assert!(h.markdown.contains("OBJECT"), "{}", h.markdown);
    let h = hover(&d, at(&text, "Transport :", 0)).unwrap();
    assert!(
        h.markdown.contains("Welt") && h.markdown.contains("t = 0: `(94, -112, 1027, 0, 0, 0)`"),
        "{}",
        h.markdown
    );
    assert!(h.markdown.contains("Closed chains"), "{}", h.markdown);
    let h = hover(&d, at(&text, "GOAL", 0)).unwrap();
    assert!(h.markdown.contains("thesis 5.3.2"), "{}", h.markdown);
}

#[test]
fn definition_and_references_join_graph_and_relations() {
    let text = task("transport");
    let d = doc(&text);
    let in_relations = at(&text, "Greifpunkt_1 : FIXED", 0);
    let def = definition(&d, in_relations).unwrap();
    assert_eq!(def.start, at(&text, "Greifpunkt_1 : Puma_1", 0));
    assert_eq!(definition(&d, def.start).unwrap().start, in_relations);
    assert_eq!(references(&d, in_relations, true).len(), 2);
    let edits = rename(&d, in_relations, "Griff_1").unwrap();
    assert_eq!(edits.len(), 2);
    assert!(rename(&d, in_relations, "TZ").is_err());
    assert!(rename(&d, in_relations, "Greifpunkt_2").is_err());
}

#[test]
fn completion_inside_torque_offers_rotations_only() {
    let text = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT Block\n  Transport : Block -> Welt\nRELATIONS:\n  Transport : TORQUE(";
    let d = doc(text);
    let labels: Vec<String> = completions(&d, text.len())
        .into_iter()
        .map(|c| c.label)
        .collect();
    assert_eq!(labels, ["RX", "RY", "RZ"]);
    let text = format!("{}FORCE(", &text[..text.len() - 7]);
    let d = doc(&text);
    let labels: Vec<String> = completions(&d, text.len())
        .into_iter()
        .map(|c| c.label)
        .collect();
    assert_eq!(labels, ["TX", "TY", "TZ"]);
    let text2 = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT Block\n  Transport : Block -> Welt\nRELATIONS:\n  Transport : TORQUE(RX) < 5 ";
    let d = doc(text2);
    let labels: Vec<String> = completions(&d, text2.len())
        .into_iter()
        .map(|c| c.label)
        .collect();
    assert_eq!(labels, ["Nm"]);
    let text3 = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT Block\n  Transport : Block -> Welt\nRELATIONS:\n  Transport : RX < 5 ";
    let d = doc(text3);
    let labels: Vec<String> = completions(&d, text3.len())
        .into_iter()
        .map(|c| c.label)
        .collect();
    assert!(
        labels.contains(&"deg".to_string()) && !labels.contains(&"mm".to_string()),
        "{labels:?}"
    );
    let labels: Vec<String> = completions(&d, 0).into_iter().map(|c| c.label).collect();
    assert!(labels.contains(&"GRAPH".to_string()));
}

#[test]
fn every_task_gives_symbols_folds_tokens_lenses_and_a_graph() {
    for entry in std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../../tasks")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "coplan") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let d = Document::new(text.as_str(), Some(&path), &CellSearchPath::new());
        assert!(!document_symbols(&d).is_empty(), "{}", path.display());
        assert!(!folding_ranges(&d).is_empty(), "{}", path.display());
        let tokens = semantic_tokens(&d);
        assert!(
            tokens.iter().any(|t| t.kind == TokenKind::Frame),
            "{}",
            path.display()
        );
        assert_eq!(code_lenses(&d).len(), 1);
        assert!(graph_view(&d).is_some());
        // Every offset is safe.
        for off in (0..=text.len() + 2).step_by(7) {
            let _ = hover(&d, off);
            let _ = completions(&d, off);
            let _ = definition(&d, off);
        }
    }
}

#[test]
fn code_actions_from_suggestions_and_missing_edge() {
    let text = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT Block\n  FRAME Welt\n  Transport : Block -> Welt\nRELATIONS:\n  Transport : START : (0, 0, 0, 0, 0, 0)\n  Halten : FIXED : (0, 0, 0, 0, 0, 0)\n";
    let d = doc(text);
    let actions = code_actions(&d, Span::new(0, text.len()));
    let add = actions
        .iter()
        .find(|a| a.title.starts_with("Add edge"))
        .unwrap();
    let mut fixed = text.to_string();
    fixed.replace_range(
        add.edits[0].span.start..add.edits[0].span.end,
        &add.edits[0].new_text,
    );
    assert!(
        fixed.contains("  Halten : Block -> Welt\nRELATIONS"),
        "{fixed}"
    );
    let text = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT Block\n  FRAME Welt\n  Transport : Block -> Welt\nRELATIONS:\n  Transport : START : (0, 0, 0, 0, 0, 0) AND TZZ = 0\n";
    let d = doc(text);
    let actions = code_actions(&d, Span::new(0, text.len()));
    assert!(
        actions.iter().any(|a| a.edits[0].new_text == "TZ"),
        "{actions:?}"
    );
}

#[test]
fn formatting_is_the_fmt_engine() {
    let text = "TASK:   T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\nRELATIONS:\n";
    let d = doc(text);
    let edits = format(&d).unwrap();
    assert_eq!(
        edits[0].new_text,
        coplan_driver::format_source(text).unwrap()
    );
}

#[test]
fn hover_on_an_object_missing_from_the_cell_says_so() {
    let text = task("transport").replace("OBJECT   Block", "OBJECT   Klotz");
    let text = text
        .replace("-> Block", "-> Klotz")
        .replace("Transport    : Block", "Transport    : Klotz");
    let d = doc(&text);
    assert!(
        d.diagnostics().iter().any(|x| x.code.code == "CP1012"),
        "the task must name an object the cell lacks"
    );
    let h = hover(&d, at(&text, "Klotz", 0)).unwrap();
    assert!(
        h.markdown
            .contains("not an object of the environment `Zwei_Pumas_mit_Tisch`")
            && !h.markdown.contains("origin frame of cell object"),
        "{}",
        h.markdown
    );
    let text = task("transport");
    let h = hover(&doc(&text), at(&text, "Block", 0)).unwrap();
    assert!(
        h.markdown.contains("origin frame of cell object `Block`"),
        "{}",
        h.markdown
    );
}

#[test]
fn rename_keeps_cell_bound_frames_bound_to_the_cell() {
    let text = task("transport");
    let d = doc(&text);
    let block = at(&text, "Block", 0);
    let err = rename(&d, block, "Klotz").unwrap_err();
    assert!(
        matches!(
            &err,
            RenameError::BoundToCell {
                what: "an object",
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("`Block`"), "{err}");
    let puma = at(&text, "Puma_1", 0);
    assert!(matches!(
        rename(&d, puma, "Arm_1"),
        Err(RenameError::BoundToCell {
            what: "a manipulator",
            ..
        })
    ));
    let welt = at(&text, "Welt", 0);
    assert!(matches!(
        rename(&d, welt, "Boden"),
        Err(RenameError::BoundToCell {
            what: "the world",
            ..
        })
    ));
    // To another name the cell binds the same way, the rename goes through.
    assert_eq!(rename(&d, welt, "World").unwrap().len(), 2);
    // A name the cell does not know may be renamed to one it knows: the fix.
    let typo = text
        .replace("OBJECT   Block", "OBJECT   Blok")
        .replace("-> Block", "-> Blok")
        .replace("Transport    : Block", "Transport    : Blok");
    let d = doc(&typo);
    assert!(rename(&d, at(&typo, "Blok", 0), "Block").is_ok());
}

/// Tasks nested as deep as the parser reads, one per shape of nesting:
/// expressions, constraints, termination conditions, the global constraint.
fn nested_to_the_limit() -> Vec<(String, String)> {
    let head = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT   Block\n  FRAME    Welt\n  R : Block -> Welt\nRELATIONS:\n";
    // Before, the opener repeated, the core, the closer repeated, after.
    let shapes: &[(&str, &str, &str, &str, &str)] = &[
        ("  R : TZ = ", "-", "1", "", ""),
        ("  R : TZ = ", "(", "1", ")", ""),
        ("  R : TZ = ", "1 + (", "t", ")", ""),
        ("  R : TZ = ", "SQRT(", "1", ")", ""),
        ("  R : TZ = ", "CROSS(", "Z_VECTOR", ", X_VECTOR)", ""),
        ("  R : TZ = ", "(1, 2, ", "3", ")", ""),
        ("  R : START : (", "2 * (", "x", ")", ", 0, 0, 0, 0, 0)"),
        ("  R : ", "NOT ", "TZ = 1", "", ""),
        ("  R : ", "NOT (", "TZ = x", ")", ""),
        ("  R : ", "TX < 1 AND (", "TZ = 1", ")", ""),
        (
            "  R : START : (0, 0, 0, 0, 0, 0)\n    TERMINATION:\n      A : FORCE(TZ) > 5 N\nTERMINATION_CONDITIONS:\n  E : ",
            "NOT (",
            "A",
            ")",
            "",
        ),
        (
            "  R : START : (0, 0, 0, 0, 0, 0)\nGLOBAL_CONSTRAINT:\n  ",
            "NOT (",
            "R.TZ > 1",
            ")",
            "",
        ),
    ];
    shapes
        .iter()
        .map(|(before, open, core, close, after)| {
            let text = |n: usize| {
                format!(
                    "{head}{before}{}{core}{}{after}\n",
                    open.repeat(n),
                    close.repeat(n)
                )
            };
            let deep = |n: usize| {
                coplan_syntax::parse(&text(n))
                    .diagnostics
                    .iter()
                    .any(|d| d.code == coplan_syntax::codes::NESTING_TOO_DEEP.code)
            };
            // The most repetitions that are read in full.
            let mut n = 0;
            while !deep(n + 1) {
                n += 1;
                assert!(n <= MAX_NESTING, "{open}: no limit");
            }
            (format!("{open}…{core}{close} × {n}"), text(n))
        })
        .collect()
}

#[test]
fn every_phase_at_the_nesting_limit_fits_a_worker_threads_stack() {
    // The default stack of a tokio or test thread. A debug build needs about
    // a third of it at the limit, an optimised one far less; a stack
    // overflow aborts the test run.
    const STACK: usize = 2 << 20;
    let shapes = nested_to_the_limit();
    std::thread::Builder::new()
        .stack_size(STACK)
        .spawn(move || {
            for (name, text) in &shapes {
                let d = doc(text);
                assert!(
                    !d.diagnostics()
                        .iter()
                        .any(|x| x.code == coplan_syntax::codes::NESTING_TOO_DEEP.code),
                    "{name}"
                );
                assert!(d.analysis().ir.is_some(), "{name}: the semantic phase ran");
                let middle = text.len() - 10;
                let _ = semantic_tokens(&d);
                let _ = document_symbols(&d);
                let _ = folding_ranges(&d);
                let _ = code_lenses(&d);
                let _ = code_actions(&d, Span::new(0, text.len()));
                let _ = hover(&d, middle);
                let _ = completions(&d, middle);
                let _ = definition(&d, middle);
                let _ = references(&d, middle, true);
                let _ = graph_view(&d);
                let edits = format(&d).expect("formats");
                assert!(edits.len() <= 1, "{name}");
                let ast = &d.analysis().parse.ast;
                let json = coplan_syntax::ast_json(ast);
                assert!(json.len() > text.len(), "{name}");
                let copy = ast.clone();
                assert_eq!(&copy, ast);
                assert!(format!("{ast:?}").len() > text.len(), "{name}");
                let ir = d.analysis().ir.clone().expect("an IR");
                assert!(format!("{ir:?}").starts_with("TaskIr"), "{name}");
            }
        })
        .unwrap()
        .join()
        .unwrap();
}

/// A constraint of the relation `Transport` (Block in Welt) that uses `spelling`.
fn use_of(builtin: &coplan_syntax::builtins::Builtin, spelling: &str) -> String {
    use coplan_syntax::builtins::{Argument, BuiltinKind};
    match (builtin.kind, builtin.argument) {
        (BuiltinKind::Component(_), _) => format!("DIST(Block.{spelling}, Welt.ORIGIN) < 5"),
        (BuiltinKind::Cross, _) => {
            format!("DIST({spelling}(Block.Z_VECTOR, Welt.X_VECTOR), Welt.ORIGIN) < 5")
        }
        (_, Argument::Time) => format!("{spelling}(t) = 1"),
        (_, Argument::Dof { dofs, .. }) => format!("{spelling}({}) < 5", dofs[0]),
        (_, Argument::Components) => format!("{spelling}(Block.Z_AXIS, Welt.Z_AXIS) < 5"),
        (_, Argument::None) => format!("{spelling} < 5"),
        _ => format!("{spelling}(0.5) < 5"),
    }
}

#[test]
fn every_builtin_is_completed_hovered_and_typed() {
    use coplan_syntax::builtins::{BUILTINS, BuiltinKind};
    let head = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT Block\n  Transport : Block -> Welt\nRELATIONS:\n  Transport : ";
    let labels = |text: &str| -> Vec<String> {
        completions(&doc(text), text.len())
            .into_iter()
            .map(|c| c.label)
            .collect()
    };
    let in_expression = labels(head);
    let after_frame = labels(&format!("{head}Block."));
    for b in BUILTINS {
        let completed = match b.kind {
            BuiltinKind::Component(_) => &after_frame,
            _ => &in_expression,
        };
        assert!(
            completed.iter().any(|l| l == b.name),
            "`{}` is not completed",
            b.name
        );
        for spelling in std::iter::once(&b.name).chain(b.aliases) {
            let text = format!("{head}{}\n", use_of(b, spelling));
            let d = doc(&text);
            let types: Vec<_> = d
                .diagnostics()
                .iter()
                .filter(|x| x.code.code.starts_with("CP0") || x.code.code.starts_with("CP2"))
                .collect();
            assert!(types.is_empty(), "`{spelling}` in\n{text}\n{types:#?}");
            let offset = text.rfind(spelling).unwrap() + 1;
            let h = hover(&d, offset).unwrap_or_else(|| panic!("no hover on `{spelling}`"));
            assert!(h.markdown.contains(b.doc), "`{spelling}`: {}", h.markdown);
        }
    }
}

#[test]
fn every_keyword_is_hovered_and_completed_where_it_fits() {
    use coplan_syntax::builtins::{KEYWORDS, KeywordKind};
    let head = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT Block\n  Transport : Block -> Welt\nRELATIONS:\n  Transport : ";
    let labels = |text: &str| -> Vec<String> {
        completions(&doc(text), text.len())
            .into_iter()
            .map(|c| c.label)
            .collect()
    };
    let line_start = labels("");
    let in_graph = labels("TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  ");
    let in_expression = labels(head);
    let in_terminations = labels(&format!("{head}TZ = 1\nTERMINATION_CONDITIONS:\n  A : "));
    for k in KEYWORDS {
        let completed = match k.kind {
            KeywordKind::Section => &line_start,
            KeywordKind::FrameDeclaration => &in_graph,
            KeywordKind::EndOfTime => &in_terminations,
            _ => &in_expression,
        };
        assert!(
            completed.iter().any(|l| l == k.name),
            "`{}` is not completed",
            k.name
        );
        for spelling in std::iter::once(&k.name).chain(k.aliases) {
            let d = docs::keyword_doc(spelling).unwrap();
            assert_eq!(d.summary, k.doc, "`{spelling}`");
        }
    }
}

#[test]
fn hover_on_a_real_variable_says_where_its_value_comes_from() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("stab_tischkante.coplan");
    let text = task("stab_tischkante");
    std::fs::write(
        dir.path().join("coplan.toml"),
        "[variables]\nv = \"5 mm/s\"\n",
    )
    .unwrap();
    let d = Document::new(text.clone(), Some(&path), &CellSearchPath::new());
    let h = hover(&d, at(&text, "v cm/s", 0)).unwrap();
    assert!(h.markdown.contains("value: 5 mm/s, from"), "{}", h.markdown);
    assert!(h.markdown.contains("coplan.toml:2"), "{}", h.markdown);
}
