//! Every shipped cell loads from the embedded set, and every name the task
//! files in `tasks/` use (ENVIRONMENT, EFFECTOR, OBJECT) exists in its cell.

use std::path::PathBuf;

use coplan_world::CellSearchPath;

#[test]
fn every_shipped_cell_loads() {
    let names = CellSearchPath::builtin_cells();
    for expected in [
        "Zwei_Pumas",
        "Zwei_Pumas_mit_Tisch",
        "Zwei_Pumas_mit_Tisch_und_Kiste",
    ] {
        assert!(
            names.contains(&expected),
            "{expected} not shipped: {names:?}"
        );
    }
    for name in names {
        let cell = CellSearchPath::new()
            .load(name)
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(cell.robots.len(), 2, "{name}");
        assert!(cell.robot("Puma_1").is_some() && cell.robot("Puma_2").is_some());
        assert!(cell.workspace.is_some());
    }
    assert!(CellSearchPath::builtin_urdf("puma560").is_some());
}

#[test]
fn shipped_cells_load_from_any_directory() {
    let elsewhere = tempfile::tempdir().unwrap();
    let sp = CellSearchPath::discover(elsewhere.path()).unwrap();
    assert!(sp.load("Zwei_Pumas_mit_Tisch").is_ok());
}

#[test]
fn named_frames_the_tasks_use_exist() {
    let c = CellSearchPath::new().load("Zwei_Pumas_mit_Tisch").unwrap();
    assert!(c.named_frame("Tisch", "Tischkante").is_some());
    for cell in [
        "Zwei_Pumas",
        "Zwei_Pumas_mit_Tisch",
        "Zwei_Pumas_mit_Tisch_und_Kiste",
    ] {
        let c = CellSearchPath::new().load(cell).unwrap();
        assert!(c.named_frame("Werkstück", "Blickpunkt").is_some(), "{cell}");
        assert!(
            c.object("Werkstück").unwrap().world_from_object.is_some(),
            "{cell}"
        );
        assert!(
            c.object("Objekt").unwrap().world_from_object.is_some(),
            "{cell}"
        );
    }
}

/// Reads `ENVIRONMENT:`, `EFFECTOR` and `OBJECT` lines of a task file.
fn names(text: &str) -> (Option<String>, Vec<String>) {
    let mut env = None;
    let mut used = Vec::new();
    for line in text.lines() {
        let line = line.split('#').next().unwrap_or("").trim();
        if let Some(rest) = line.strip_prefix("ENVIRONMENT:") {
            env = Some(rest.trim().to_owned());
        } else if let Some(rest) = line
            .strip_prefix("EFFECTOR")
            .or_else(|| line.strip_prefix("OBJECT"))
        {
            used.extend(
                rest.split(',')
                    .map(|s| s.trim().to_owned())
                    .filter(|s| !s.is_empty()),
            );
        }
    }
    (env, used)
}

#[test]
fn every_task_file_finds_its_cell_and_names() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tasks");
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return;
    };
    let mut checked = 0;
    let mut missing = Vec::new();
    for e in entries.filter_map(Result::ok) {
        let path = e.path();
        if path.extension().and_then(|x| x.to_str()) != Some("coplan") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let (Some(env), used) = names(&text) else {
            continue;
        };
        let cell = match CellSearchPath::new().load(&env) {
            Ok(c) => c,
            Err(e) => {
                missing.push(format!("{}: {e}", path.display()));
                continue;
            }
        };
        for n in used {
            if !cell.has_name(&n) {
                missing.push(format!("{}: `{n}` not in cell `{env}`", path.display()));
            }
        }
        checked += 1;
    }
    assert!(missing.is_empty(), "{}", missing.join("\n"));
    assert!(checked > 0 || !dir.exists());
}
