//! The grips of the shipped tasks touch what they hold (`CP5030`), except
//! the listed ones of the sensor-guided tasks: their pin, work piece and
//! cooling object are shared with other tasks whose numbers ask for other
//! geometry (the pin's tip at +60 mm in Bolzen_Montage, its gripper at
//! +100 mm in Passung_Suchen), left for when those tasks are built.

use coplan_driver::world::CellSearchPath;

mod corpus;

/// Shipped tasks and the messages still reported (file stem, message).
const KNOWN: &[(&str, &str)] = &[
    (
        "bolzen_einsetzen",
        "at the grip `Greifpunkt_1` the fingers of `Puma_1` reach 4.0 mm into `Bolzen`",
    ),
    (
        "bolzen_einsetzen",
        "at the grip `Greifpunkt_2` the fingers of `Puma_2` reach 25.0 mm into `Passung`",
    ),
    (
        "bolzen_montage",
        "at the grip `Greifpunkt_1` the fingers of `Puma_1` reach 4.0 mm into `Bolzen`",
    ),
    (
        "bolzen_montage",
        "at the grip `Greifpunkt_2` the fingers of `Puma_2` reach 25.0 mm into `Passung`",
    ),
    (
        "passung_suchen",
        "at the grip `Greifpunkt_1` the fingers of `Puma_1` reach 8.0 mm into `Bolzen`",
    ),
    (
        "passung_suchen",
        "at the grip `Greifpunkt_2` the fingers of `Puma_2` stay 65.0 mm off `Passung`",
    ),
];

#[test]
fn shipped_grips_touch_their_objects() {
    let search = CellSearchPath::new();
    let mut found = Vec::new();
    for path in corpus::task_files("") {
        let text = std::fs::read_to_string(&path).unwrap();
        let analysis = coplan_driver::check_source_at(&text, Some(&path), &search);
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        for d in analysis
            .diagnostics
            .iter()
            .filter(|d| d.code.code == "CP5030")
        {
            found.push(format!("{stem}: {}", d.message));
        }
    }
    let known: Vec<String> = KNOWN.iter().map(|(t, r)| format!("{t}: {r}")).collect();
    assert_eq!(found, known);
}
