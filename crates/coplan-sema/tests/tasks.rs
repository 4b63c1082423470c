//! The shipped tasks: no errors, no warnings, the right plannability.

mod common;

use coplan_diagnostics::{LineIndex, Severity};
use coplan_sema::ir::{Plannability, Requirement};

const PLANNABLE: &[&str] = &[
    "stange.coplan",
    "stange_tisch.coplan",
    "platte.coplan",
    "transport.coplan",
    "transport_aus_kiste.coplan",
    // One arm carries, the other is idle.
    "transport_abkuehlend.coplan",
    // Grasps held by force set-points at their START.
    "glasplattentransport.coplan",
    "transport_feder.coplan",
];

fn tasks() -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = std::fs::read_dir(common::tasks_dir())
        .unwrap()
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "coplan"))
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

#[test]
fn shipped_tasks_have_no_errors_or_warnings() {
    let tasks = tasks();
    assert_eq!(tasks.len(), 18);
    let mut problems = Vec::new();
    for (name, text) in &tasks {
        let (_, syntax, sema) = common::check(text);
        let index = LineIndex::new(text);
        for d in syntax.iter().chain(&sema) {
            if d.severity != Severity::Info {
                let lc = index.line_col(text, d.span.start);
                problems.push(format!(
                    "{name}:{}: {} {}",
                    lc.line + 1,
                    d.code.code,
                    d.message
                ));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn plannability_of_the_shipped_tasks() {
    for (name, text) in tasks() {
        let (ir, _, _) = common::check(&text);
        let expected = PLANNABLE.contains(&name.as_str());
        assert_eq!(
            ir.plannability.is_plannable(),
            expected,
            "{name}: {:?}",
            ir.plannability
        );
        if let Plannability::NotPlannable { reasons } = &ir.plannability {
            let first = reasons[0].0;
            // The remaining tasks need a static reference other than the
            // world or a moving frame that is not an object (thesis 6.9).
            let want = Requirement::ObjectWorldRelation;
            assert_eq!(first, want, "{name}: {reasons:?}");
        }
    }
}

#[test]
fn glasplattentransport_has_two_closed_chains() {
    let text =
        std::fs::read_to_string(common::tasks_dir().join("glasplattentransport.coplan")).unwrap();
    let (ir, _, _) = common::check(&text);
    let chains: Vec<Vec<&str>> = ir
        .graph
        .cycles
        .iter()
        .map(|c| {
            c.frames
                .iter()
                .map(|&f| ir.frames[f].name.as_str())
                .collect()
        })
        .collect();
    assert_eq!(
        chains,
        vec![
            vec!["Welt", "Glasplatte", "Puma_1"],
            vec!["Welt", "Glasplatte", "Puma_2"]
        ]
    );
}

#[test]
fn transport_ir_is_in_si() {
    let text = std::fs::read_to_string(common::tasks_dir().join("transport.coplan")).unwrap();
    let (ir, _, _) = common::check(&text);
    let Plannability::Plannable(spec) = &ir.plannability else {
        panic!("not plannable")
    };
    assert!((spec.world_from_object_start.translation.vector.z - 1.027).abs() < 1e-12);
    assert_eq!(spec.value_constraints.len(), 3);
    assert!((spec.value_constraints[0].value_si - 1.027).abs() < 1e-12);
    assert_eq!(spec.effector_chains.len(), 2);
}

#[test]
fn dump() {
    if std::env::var_os("COPLAN_DUMP").is_none() {
        return;
    }
    for (name, text) in tasks() {
        let (ir, syntax, sema) = common::check(&text);
        let index = LineIndex::new(&text);
        println!("== {name}: plannable {}", ir.plannability.is_plannable());
        for d in syntax.iter().chain(&sema) {
            let lc = index.line_col(&text, d.span.start);
            println!(
                "  {}:{} {} {:?} {}",
                lc.line + 1,
                lc.column + 1,
                d.code.code,
                d.severity,
                d.message
            );
            for l in &d.labels {
                println!("      label: {}", l.message);
            }
        }
    }
}

/// Analysis never panics: every prefix of every task (cut every few bytes),
/// and every task with one line removed, is analysed without panicking.
#[test]
fn analysis_survives_truncated_and_damaged_tasks() {
    for (_, text) in tasks() {
        let mut cut = 0;
        while cut < text.len() {
            if text.is_char_boundary(cut) {
                let _ = common::check(&text[..cut]);
            }
            cut += 5;
        }
        let lines: Vec<&str> = text.lines().collect();
        for skip in 0..lines.len() {
            let damaged: Vec<&str> = lines
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != skip)
                .map(|(_, l)| *l)
                .collect();
            let _ = common::check(&damaged.join("\n"));
        }
    }
}
