//! Cell loading: a good cell, broken cells (file, line, column, field), the
//! search path and its refusals.

use std::path::PathBuf;

use coplan_world::{CellError, CellErrorKind, CellSearchPath, Geometry};

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

fn path() -> CellSearchPath {
    CellSearchPath::new().without_builtin().with_dir(fixtures())
}

const GOOD: &str = r#"
description = "two test arms and a table"
guard_layer_mm = 5

[workspace]
min_mm = [-300, -300, 700]
max_mm = [300, 300, 1100]

[[robot]]
name = "Arm_1"
urdf = "testarm"
base = [-800, 0, 0, 0, 0, 0]
tool = [0, 0, 100, 0, 0, 0]
limits = { acceleration_deg_s2 = [300, 300, 300, 600, 600, 600], lower_deg = [-150, -135, -135, -266, -99, -266] }
[[robot.tool_shape]]
kind = "box"
size_mm = [60, 60, 90]
pose = [0, 0, 45, 0, 0, 0]

[[robot]]
name = "Arm_2"
urdf = "testarm"
base = [800, 0, 0, 0, 0, 180]

[[obstacle]]
name = "Tisch"
pose = [0, 0, 380, 0, 0, 0]
shape = [
  { kind = "box", size_mm = [600, 400, 40] },
  { kind = "cylinder", radius_mm = 20, length_mm = 360, pose = [250, 150, -200, 0, 0, 0] },
]

[[object]]
name = "Block"
shape = [{ kind = "box", size_mm = [700, 150, 120] }]
frames = { Griff_1 = [320, 0, 60, 180, 0, 0], Griff_2 = [-320, 0, 60, 180, 0, 0] }

[[object]]
name = "Kugel"
shape = [{ kind = "sphere", radius_mm = 50 }]

[[allowed_contact]]
a = "Block"
b = "Arm_1/link5"
"#;

#[test]
fn good_cell_loads_in_si_units() {
    let cell = path().load_str("Good", "good.toml", GOOD).unwrap();
    assert_eq!(cell.robots.len(), 2);
    assert!((cell.guard_layer_m - 0.005).abs() < 1e-12);
    let arm = cell.robot("Arm_1").unwrap();
    assert!((arm.world_from_base.translation.vector.x + 0.8).abs() < 1e-12);
    assert!((arm.flange_from_tcp.translation.vector.z - 0.1).abs() < 1e-12);
    assert!((arm.limits[0].lower_rad + 150f64.to_radians()).abs() < 1e-12);
    assert!((arm.limits[0].acceleration_rad_s2.unwrap() - 300f64.to_radians()).abs() < 1e-9);
    assert_eq!(arm.tool.len(), 1);
    let table = cell.obstacle("Tisch").unwrap();
    assert_eq!(table.solids.len(), 2);
    assert!(
        matches!(table.solids[1].geometry, Geometry::Cylinder { radius_m, .. } if (radius_m - 0.02).abs() < 1e-12)
    );
    let block = cell.object("Block").unwrap();
    assert!((block.frames["Griff_1"].translation.vector.x - 0.32).abs() < 1e-12);
    assert_eq!(
        cell.allowed_contacts,
        vec![("Block".to_owned(), "Arm_1/link5".to_owned())]
    );
    let ws = cell.workspace.unwrap();
    assert!((ws.max_m.z - 1.1).abs() < 1e-12);
}

/// Replaces `from` (which must occur) in the good cell.
fn broken(from: &str, to: &str) -> String {
    assert!(GOOD.contains(from), "fixture lacks {from:?}");
    GOOD.replacen(from, to, 1)
}

fn line_of(text: &str, needle: &str) -> usize {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle:?} not in text"));
    text[..at].matches('\n').count() + 1
}

#[track_caller]
fn expect(text: &str, kind: CellErrorKind, field: &str, line_needle: &str) {
    let err = path().load_str("Broken", "broken.toml", text).unwrap_err();
    let CellError::Invalid {
        file,
        line,
        column,
        field: f,
        kind: k,
        message,
    } = &err
    else {
        panic!("expected Invalid, got {err:?}");
    };
    assert_eq!(file, "broken.toml");
    assert_eq!(*k, kind, "{err}");
    assert_eq!(f, field, "{err}");
    assert_eq!(*line, line_of(text, line_needle), "{err}");
    assert!(*column >= 1);
    assert!(!message.is_empty());
    // the rendered message names file:line:column and the field
    let shown = err.to_string();
    assert!(
        shown.starts_with(&format!("broken.toml:{line}:{column}: `{field}`")),
        "{shown}"
    );
}

#[test]
fn syntax_error() {
    let t = broken("guard_layer_mm = 5", "guard_layer_mm = = 5");
    expect(&t, CellErrorKind::Syntax, "", "guard_layer_mm = = 5");
}

#[test]
fn unknown_field() {
    let t = broken(
        "tool = [0, 0, 100, 0, 0, 0]",
        "tool = [0, 0, 100, 0, 0, 0]\ncolour = \"red\"",
    );
    expect(&t, CellErrorKind::UnknownField, "robot[0].colour", "colour");
}

#[test]
fn missing_field() {
    let t = broken(
        "urdf = \"testarm\"\nbase = [800, 0, 0, 0, 0, 180]",
        "base = [800, 0, 0, 0, 0, 180]",
    );
    let err = path().load_str("Broken", "broken.toml", &t).unwrap_err();
    assert_eq!(err.kind(), Some(CellErrorKind::MissingField), "{err}");
    let CellError::Invalid { field, .. } = &err else {
        unreachable!()
    };
    assert_eq!(field, "robot[1].urdf");
}

#[test]
fn wrong_type() {
    let t = broken("guard_layer_mm = 5", "guard_layer_mm = \"five\"");
    expect(&t, CellErrorKind::WrongType, "guard_layer_mm", "\"five\"");
}

#[test]
fn unknown_robot_urdf() {
    let t = broken(
        "base = [800, 0, 0, 0, 0, 180]",
        "base = [800, 0, 0, 0, 0, 180]",
    )
    .replacen(
        "urdf = \"testarm\"\nbase = [800",
        "urdf = \"kuka_kr6\"\nbase = [800",
        1,
    );
    expect(
        &t,
        CellErrorKind::UnknownRobot,
        "robot[1].urdf",
        "\"kuka_kr6\"",
    );
}

#[test]
fn urdf_reference_leaving_the_path() {
    let t = GOOD.replacen("urdf = \"testarm\"", "urdf = \"../testarm\"", 1);
    expect(
        &t,
        CellErrorKind::UnknownRobot,
        "robot[0].urdf",
        "\"../testarm\"",
    );
}

#[test]
fn duplicate_names() {
    let t = broken("name = \"Kugel\"", "name = \"Tisch\"");
    let err = path().load_str("Broken", "broken.toml", &t).unwrap_err();
    assert_eq!(err.kind(), Some(CellErrorKind::DuplicateName), "{err}");
    let CellError::Invalid {
        field,
        line,
        message,
        ..
    } = &err
    else {
        unreachable!()
    };
    assert_eq!(field, "object[1].name");
    let second = t.rfind("name = \"Tisch\"").unwrap();
    assert_eq!(*line, t[..second].matches('\n').count() + 1);
    assert!(message.contains("already used"), "{message}");
}

#[test]
fn bad_pose_length() {
    let t = broken("base = [-800, 0, 0, 0, 0, 0]", "base = [-800, 0, 0]");
    expect(
        &t,
        CellErrorKind::BadPoseLength,
        "robot[0].base",
        "[-800, 0, 0]",
    );
}

#[test]
fn negative_size() {
    let t = broken("size_mm = [600, 400, 40]", "size_mm = [600, -400, 40]");
    expect(
        &t,
        CellErrorKind::NegativeSize,
        "obstacle[0].shape[0].size_mm",
        "[600, -400, 40]",
    );
    let t = broken("radius_mm = 50", "radius_mm = 0");
    expect(
        &t,
        CellErrorKind::NegativeSize,
        "object[1].shape[0].radius_mm",
        "radius_mm = 0",
    );
}

#[test]
fn unknown_geometry_kind() {
    let t = broken("kind = \"sphere\"", "kind = \"cone\"");
    expect(
        &t,
        CellErrorKind::UnknownGeometryKind,
        "object[1].shape[0].kind",
        "\"cone\"",
    );
}

#[test]
fn geometry_missing_its_dimension() {
    let t = broken(
        "{ kind = \"cylinder\", radius_mm = 20, length_mm = 360,",
        "{ kind = \"cylinder\", radius_mm = 20,",
    );
    expect(
        &t,
        CellErrorKind::MissingGeometryField,
        "obstacle[0].shape[1].length_mm",
        "\"cylinder\"",
    );
}

#[test]
fn allowed_contact_with_unknown_body() {
    let t = broken("b = \"Arm_1/link5\"", "b = \"Arm_1/link9\"");
    expect(
        &t,
        CellErrorKind::UnknownName,
        "allowed_contact[0].b",
        "\"Arm_1/link9\"",
    );
}

#[test]
fn limits_with_wrong_count_and_widening() {
    let t = broken(
        "lower_deg = [-150, -135, -135, -266, -99, -266]",
        "lower_deg = [-150, -135]",
    );
    expect(
        &t,
        CellErrorKind::BadPoseLength,
        "robot[0].limits.lower_deg",
        "[-150, -135]",
    );
    let t = broken(
        "lower_deg = [-150, -135, -135, -266, -99, -266]",
        "lower_deg = [-170, -135, -135, -266, -99, -266]",
    );
    expect(
        &t,
        CellErrorKind::BadValue,
        "robot[0].limits",
        "[-170, -135",
    );
}

#[test]
fn mesh_obstacle_is_read_next_to_the_cell() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("keil.obj"),
        "v 0 0 0\nv 100 0 0\nv 0 100 0\nv 0 0 100\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n",
    )
    .unwrap();
    let cell = GOOD.replacen(
        "[[object]]\nname = \"Block\"",
        "[[obstacle]]\nname = \"Keil\"\nshape = [{ kind = \"mesh\", file = \"keil.obj\" }]\n\n[[object]]\nname = \"Block\"",
        1,
    );
    std::fs::write(dir.path().join("Mit_Keil.toml"), &cell).unwrap();
    // robots come from the fixtures directory, the cell from the temp directory
    let sp = CellSearchPath::new()
        .without_builtin()
        .with_dir(dir.path())
        .with_dir(fixtures());
    let c = sp.load("Mit_Keil").unwrap();
    let keil = c.obstacle("Keil").unwrap();
    assert!(
        matches!(&keil.solids[0].geometry, Geometry::ConvexMesh { vertices_m, .. } if vertices_m.len() == 4)
    );
    // a missing mesh names the field
    let cell2 = cell.replace("keil.obj", "fehlt.obj");
    std::fs::write(dir.path().join("Ohne_Keil.toml"), &cell2).unwrap();
    let err = sp.load("Ohne_Keil").unwrap_err();
    assert_eq!(err.kind(), Some(CellErrorKind::BadMesh), "{err}");
}

#[test]
fn environment_names_must_stay_inside_the_search_path() {
    for bad in [
        "../etc/passwd",
        "..",
        "a/b",
        "a\\b",
        "/abs/cell",
        "C:cell",
        "",
    ] {
        let err = path().load(bad).unwrap_err();
        assert!(
            matches!(err, CellError::InvalidName { .. }),
            "{bad}: {err:?}"
        );
    }
    let err = path().load("Nirgendwo").unwrap_err();
    assert!(matches!(err, CellError::NotFound { .. }), "{err:?}");
}

#[test]
fn discover_reads_the_nearest_project_file() {
    let root = tempfile::tempdir().unwrap();
    let tasks = root.path().join("project/tasks/sub");
    std::fs::create_dir_all(&tasks).unwrap();
    std::fs::create_dir_all(root.path().join("project/my_cells")).unwrap();
    std::fs::write(
        root.path().join("project/coplan.toml"),
        "[cells]\npath = [\"my_cells\", \"FIXTURES\"]\n".replace(
            "FIXTURES",
            &fixtures().display().to_string().replace('\\', "/"),
        ),
    )
    .unwrap();
    std::fs::write(root.path().join("project/my_cells/Eigene_Zelle.toml"), GOOD).unwrap();
    let sp = CellSearchPath::discover(&tasks).unwrap();
    assert_eq!(sp.dirs()[0], root.path().join("project/my_cells"));
    let cell = sp.load("Eigene_Zelle").unwrap();
    assert_eq!(cell.name, "Eigene_Zelle");
    assert!(cell.file.ends_with("Eigene_Zelle.toml"));
    // a broken project file is an error with its position
    std::fs::write(
        root.path().join("project/coplan.toml"),
        "[cells]\npath = 3\n",
    )
    .unwrap();
    let err = CellSearchPath::discover(&tasks).unwrap_err();
    assert!(matches!(err, CellError::Invalid { line: 2, .. }), "{err:?}");
}

#[test]
fn a_directory_is_searched_once_however_often_it_is_added() {
    let dir = tempfile::tempdir().unwrap();
    let sp = CellSearchPath::new()
        .with_dir(dir.path())
        .discover_from(dir.path())
        .unwrap()
        .with_dir(dir.path());
    assert_eq!(sp.dirs(), [dir.path().to_path_buf()]);
    let Err(CellError::NotFound { searched, .. }) = sp.load("Nirgends") else {
        panic!("no such cell");
    };
    assert_eq!(
        searched.len(),
        3,
        "{searched:?}: the directory, its cells/, the shipped cells"
    );
}

/// A search directory with the `testarm` robot beside a cell `Zelle`.
#[cfg(unix)]
fn search_dir_with_testarm() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let arm = dir.path().join("testarm");
    std::fs::create_dir(&arm).unwrap();
    std::fs::copy(
        fixtures().join("testarm/testarm.urdf"),
        arm.join("testarm.urdf"),
    )
    .unwrap();
    dir
}

#[cfg(unix)]
#[test]
fn a_cell_that_links_out_of_the_search_directory_is_refused() {
    let outside = tempfile::tempdir().unwrap();
    std::fs::write(outside.path().join("Zelle.toml"), GOOD).unwrap();
    let dir = search_dir_with_testarm();
    std::os::unix::fs::symlink(
        outside.path().join("Zelle.toml"),
        dir.path().join("Zelle.toml"),
    )
    .unwrap();
    let sp = CellSearchPath::new().without_builtin().with_dir(dir.path());
    let err = sp.load("Zelle").unwrap_err();
    assert!(
        err.to_string().contains("outside the search directory"),
        "{err}"
    );
    // A link that stays inside is followed.
    std::fs::remove_file(dir.path().join("Zelle.toml")).unwrap();
    std::fs::write(dir.path().join("Echt.toml"), GOOD).unwrap();
    std::os::unix::fs::symlink(dir.path().join("Echt.toml"), dir.path().join("Zelle.toml"))
        .unwrap();
    assert_eq!(sp.load("Zelle").unwrap().name, "Zelle");
}

#[cfg(unix)]
#[test]
fn a_urdf_that_links_out_of_the_search_directory_is_refused() {
    let outside = tempfile::tempdir().unwrap();
    let urdf = outside.path().join("testarm.urdf");
    std::fs::copy(fixtures().join("testarm/testarm.urdf"), &urdf).unwrap();
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("testarm")).unwrap();
    std::os::unix::fs::symlink(&urdf, dir.path().join("testarm/testarm.urdf")).unwrap();
    std::fs::write(dir.path().join("Zelle.toml"), GOOD).unwrap();
    let sp = CellSearchPath::new().without_builtin().with_dir(dir.path());
    let err = sp.load("Zelle").unwrap_err();
    assert!(
        err.to_string().contains("outside the search directory"),
        "{err}"
    );
}

#[cfg(unix)]
#[test]
fn fifos_and_devices_are_refused_without_waiting() {
    let dir = search_dir_with_testarm();
    let fifo = dir.path().join("Zelle.toml");
    assert!(
        std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let sp = CellSearchPath::new().without_builtin().with_dir(dir.path());
    let err = sp.load("Zelle").unwrap_err();
    assert!(err.to_string().contains("not a regular file"), "{err}");
    std::fs::remove_file(&fifo).unwrap();
    std::os::unix::fs::symlink("/dev/zero", &fifo).unwrap();
    let err = sp.load("Zelle").unwrap_err();
    assert!(
        err.to_string().contains("outside the search directory")
            || err.to_string().contains("not a regular file"),
        "{err}"
    );
    // A project file that is a device.
    let tasks = tempfile::tempdir().unwrap();
    std::os::unix::fs::symlink("/dev/zero", tasks.path().join("coplan.toml")).unwrap();
    let err = CellSearchPath::discover(tasks.path()).unwrap_err();
    assert!(err.to_string().contains("not a regular file"), "{err}");
}

#[test]
fn a_cell_larger_than_the_limit_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let big = "# padding\n".repeat((coplan_world::files::MAX_MODEL_BYTES / 10 + 1) as usize);
    std::fs::write(dir.path().join("Zelle.toml"), big).unwrap();
    let sp = CellSearchPath::new().without_builtin().with_dir(dir.path());
    let err = sp.load("Zelle").unwrap_err();
    assert!(err.to_string().contains("larger than"), "{err}");
}
