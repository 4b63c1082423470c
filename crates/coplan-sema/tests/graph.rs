//! Snapshots of the graph pictures of Glasplattentransport (two closed chains).

mod common;

fn glasplatte() -> coplan_sema::TaskIr {
    let text =
        std::fs::read_to_string(common::tasks_dir().join("glasplattentransport.coplan")).unwrap();
    common::check(&text).0
}

#[test]
fn glasplattentransport_dot() {
    insta::assert_snapshot!(coplan_sema::render::dot(&glasplatte()));
}

#[test]
fn glasplattentransport_json() {
    insta::assert_snapshot!(coplan_sema::render::json(&glasplatte()));
}

#[test]
fn glasplattentransport_mermaid_and_svg_name_both_chains() {
    let ir = glasplatte();
    let svg = coplan_sema::render::svg(&ir);
    assert!(svg.starts_with("<svg"));
    assert!(svg.contains("closed chain 1: Welt → Glasplatte → Puma_1 → Welt"));
    assert!(svg.contains("closed chain 2: Welt → Glasplatte → Puma_2 → Welt"));
    let mermaid = coplan_sema::render::mermaid(&ir);
    assert!(mermaid.contains("-- \"Greifpunkt_1\" -->"));
    assert!(mermaid.contains("linkStyle"));
}

#[test]
fn every_task_renders() {
    for entry in std::fs::read_dir(common::tasks_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "coplan") {
            continue;
        }
        let ir = common::check(&std::fs::read_to_string(&path).unwrap()).0;
        for picture in [
            coplan_sema::render::dot(&ir),
            coplan_sema::render::mermaid(&ir),
            coplan_sema::render::svg(&ir),
            coplan_sema::render::json(&ir),
        ] {
            assert!(!picture.is_empty(), "{}", path.display());
        }
    }
}
