//! `coplanc verify` against tampered, degenerate and foreign programs: each
//! test takes one STANGE_TISCH build (at a low rate, so the checks are quick)
//! and changes one thing a careless or hostile hand could change.

use std::path::Path;
use std::sync::OnceLock;

mod support;
use support::{coplanc, root, stdout};

use serde_json::Value;

const TASK: &str = "stange_tisch";

/// The task built once at 50 Hz into a directory kept for the test run.
fn built() -> &'static Path {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let task = format!("tasks/{TASK}.coplan");
        let o = coplanc(&[
            "build",
            &task,
            "-o",
            dir.path().to_str().unwrap(),
            "--rate",
            "50",
        ]);
        assert!(
            o.status.success(),
            "{}{}",
            stdout(&o),
            String::from_utf8_lossy(&o.stderr)
        );
        dir
    })
    .path()
}

fn read(name: &str) -> String {
    std::fs::read_to_string(built().join(name)).unwrap()
}

/// A fresh directory with the built files, `changes` applied (name, text).
fn tampered(changes: &[(&str, String)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for ext in ["json", "csv", "rail"] {
        let name = format!("{TASK}.{ext}");
        std::fs::write(dir.path().join(&name), read(&name)).unwrap();
    }
    for (name, text) in changes {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    dir
}

fn json() -> Value {
    serde_json::from_str(&read(&format!("{TASK}.json"))).unwrap()
}

fn pretty(v: &Value) -> String {
    serde_json::to_string_pretty(v).unwrap() + "\n"
}

/// `verify` of `file` in `dir` (with more arguments): status code and output.
fn verify_in(dir: &Path, file: &str, more: &[&str]) -> (Option<i32>, String) {
    let path = dir.join(file);
    let mut args = vec!["verify", path.to_str().unwrap()];
    args.extend_from_slice(more);
    let o = coplanc(&args);
    (o.status.code(), stdout(&o))
}

fn json_name() -> String {
    format!("{TASK}.json")
}

fn refused_json(v: &Value) -> String {
    let dir = tampered(&[(&json_name(), pretty(v))]);
    let (code, out) = verify_in(dir.path(), &json_name(), &[]);
    assert_ne!(code, Some(0), "{out}");
    assert!(!out.contains(": ok:"), "{out}");
    out
}

#[test]
fn the_build_verifies_in_every_format_and_as_a_directory() {
    let (code, out) = verify_in(built(), "", &[]);
    assert_eq!(code, Some(0), "{out}");
    for ext in ["json", "csv", "rail"] {
        assert!(out.contains(&format!("{TASK}.{ext}: ok:")), "{out}");
    }
}

#[test]
fn a_program_without_samples_is_refused() {
    let mut v = json();
    v["program"]["trajectory"]["samples"] = Value::Array(vec![]);
    let out = refused_json(&v);
    assert!(out.contains("0 sample(s)"), "{out}");
}

#[test]
fn a_program_of_one_sample_is_refused() {
    let mut v = json();
    let samples = v["program"]["trajectory"]["samples"]
        .as_array_mut()
        .unwrap();
    samples.truncate(1);
    let out = refused_json(&v);
    assert!(out.contains("1 sample(s)"), "{out}");
}

#[test]
fn a_program_at_rate_zero_is_refused() {
    let mut v = json();
    v["program"]["trajectory"]["rate_hz"] = Value::from(0.0);
    let out = refused_json(&v);
    assert!(out.contains("controller rate"), "{out}");
}

#[test]
fn a_sample_with_a_missing_joint_is_refused_without_a_crash() {
    let mut v = json();
    v["program"]["trajectory"]["samples"][3]["positions_rad"][1]
        .as_array_mut()
        .unwrap()
        .pop();
    let out = refused_json(&v);
    assert!(out.contains("sample 3"), "{out}");
}

#[test]
fn limits_come_from_the_urdf_not_from_the_program() {
    // The program widens its own joint limits and moves a joint beyond the
    // URDF's: the URDF's limit is the one that counts.
    let mut v = json();
    let upper = v["program"]["robots"][0]["joints"][1]["upper_rad"]
        .as_f64()
        .unwrap();
    for r in v["program"]["robots"].as_array_mut().unwrap() {
        for j in r["joints"].as_array_mut().unwrap() {
            j["lower_rad"] = Value::from(-100.0);
            j["upper_rad"] = Value::from(100.0);
            j["velocity_rad_s"] = Value::from(1000.0);
            j["acceleration_rad_s2"] = Value::from(1e6);
        }
    }
    v["program"]["trajectory"]["samples"][5]["positions_rad"][0][1] = Value::from(upper + 0.2);
    let out = refused_json(&v);
    assert!(
        out.contains("`Puma_1` joint `joint_2`") && out.contains("beyond its limit"),
        "{out}"
    );
}

fn task_file() -> String {
    root()
        .join(format!("tasks/{TASK}.coplan"))
        .display()
        .to_string()
}

#[test]
fn the_program_records_the_task_it_was_built_from() {
    let v = json();
    let sha = v["program"]["task_sha256"].as_str().unwrap();
    assert_eq!(sha.len(), 64, "{sha}");
    let (code, out) = verify_in(built(), &json_name(), &["--task", &task_file()]);
    assert_eq!(code, Some(0), "{out}");
    assert!(out.contains("built from the given task"), "{out}");
}

#[test]
fn another_tasks_program_under_this_name_is_refused() {
    let mut v = json();
    v["program"]["task"] = Value::from("Stange");
    let dir = tampered(&[(&json_name(), pretty(&v))]);
    let (code, out) = verify_in(dir.path(), &json_name(), &["--task", &task_file()]);
    assert_eq!(code, Some(2), "{out}");
    assert!(out.contains("the program is of the task `Stange`"), "{out}");
}

#[test]
fn a_program_of_an_edited_task_is_refused() {
    let edited = tempfile::tempdir().unwrap();
    let task = edited.path().join(format!("{TASK}.coplan"));
    let text = std::fs::read_to_string(task_file()).unwrap();
    std::fs::write(&task, format!("{text}\n# edited\n")).unwrap();
    let (code, out) = verify_in(built(), &json_name(), &["--task", task.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{out}");
    assert!(out.contains("another text of the task"), "{out}");
}

#[test]
fn a_program_without_a_task_hash_is_refused_against_a_task() {
    let mut v = json();
    v["program"].as_object_mut().unwrap().remove("task_sha256");
    let dir = tampered(&[(&json_name(), pretty(&v))]);
    // Old files still parse and verify on their own …
    let (code, out) = verify_in(dir.path(), &json_name(), &[]);
    assert_eq!(code, Some(0), "{out}");
    // … but cannot show they belong to a task.
    let (code, out) = verify_in(dir.path(), &json_name(), &["--task", &task_file()]);
    assert_eq!(code, Some(2), "{out}");
    assert!(out.contains("records no task hash"), "{out}");
}

/// The RAIL text with every `AT` point of the first path changed by `edit`.
fn rail_with(edit: impl Fn(usize, &str) -> Option<String>) -> String {
    let mut out = String::new();
    let mut in_first_path = false;
    let mut k = 0;
    let mut seen_path = false;
    for line in read(&format!("{TASK}.rail")).lines() {
        let t = line.trim_start();
        if t.starts_with("PATH ") && !seen_path {
            in_first_path = true;
            seen_path = true;
        } else if t == "END PATH" {
            in_first_path = false;
        }
        if in_first_path && t.starts_with("AT ") {
            if let Some(l) = edit(k, line) {
                out.push_str(&l);
                out.push('\n');
            }
            k += 1;
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

fn rail_name() -> String {
    format!("{TASK}.rail")
}

#[test]
fn a_rail_program_shifted_by_two_degrees_fails() {
    let rail = rail_with(|_, line| {
        // The first joint position follows the opening parenthesis.
        let (head, tail) = line.split_once('(').unwrap();
        let (first, rest) = tail.split_once(',').unwrap();
        let v: f64 = first.trim().parse().unwrap();
        Some(format!("{head}({:.9},{rest}", v + 2f64.to_radians()))
    });
    let dir = tampered(&[(&rail_name(), rail)]);
    let (code, out) = verify_in(dir.path(), &rail_name(), &[]);
    assert_eq!(code, Some(1), "{out}");
    assert!(
        out.contains("RAIL program") && out.contains("joint `joint_1`"),
        "{out}"
    );
    let (code, out) = verify_in(dir.path(), "", &[]);
    assert_eq!(code, Some(1), "{out}");
}

#[test]
fn a_rail_program_cut_in_half_fails() {
    let n = json()["program"]["trajectory"]["samples"]
        .as_array()
        .unwrap()
        .len();
    let rail = rail_with(|k, line| (k < n / 2).then(|| line.to_string()));
    let dir = tampered(&[(&rail_name(), rail)]);
    let (code, out) = verify_in(dir.path(), "", &[]);
    assert_ne!(code, Some(0), "{out}");
    assert!(
        out.contains(&format!("{TASK}.rail: ")) && !out.contains(".rail: ok"),
        "{out}"
    );
}

#[test]
fn a_csv_cut_at_a_row_end_names_its_row_count() {
    let csv = read(&format!("{TASK}.csv"));
    let lines: Vec<&str> = csv.lines().collect();
    let rows = lines.len() - 1;
    let kept = rows / 2;
    let cut = lines[..=kept].join("\n") + "\n";
    let dir = tampered(&[(&format!("{TASK}.csv"), cut)]);
    let (code, out) = verify_in(dir.path(), "", &[]);
    assert_eq!(code, Some(1), "{out}");
    assert!(
        out.contains(&format!("the CSV has {kept} of {rows} rows")),
        "{out}"
    );
}

#[test]
fn a_csv_that_lost_its_last_bytes_fails() {
    let csv = read(&format!("{TASK}.csv"));
    let cut = &csv[..csv.len() - 3];
    let dir = tampered(&[(&format!("{TASK}.csv"), cut.to_string())]);
    let (code, out) = verify_in(dir.path(), "", &[]);
    assert_ne!(code, Some(0), "{out}");
    assert!(out.contains("cut short"), "{out}");
}

#[test]
fn a_minified_program_is_checked_in_a_directory_too() {
    // A 5° jump in the minified program must be found as if named directly.
    let mut v = json();
    let q = &mut v["program"]["trajectory"]["samples"][10]["positions_rad"][0][0];
    *q = Value::from(q.as_f64().unwrap() + 5f64.to_radians());
    let minified = serde_json::to_string(&v).unwrap();
    let dir = tampered(&[(&json_name(), minified)]);
    std::fs::remove_file(dir.path().join(format!("{TASK}.csv"))).unwrap();
    std::fs::remove_file(dir.path().join(rail_name())).unwrap();
    let (code, out) = verify_in(dir.path(), "", &[]);
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains(&format!("{TASK}.json: violation")), "{out}");
}

#[test]
fn an_empty_directory_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out) = verify_in(dir.path(), "", &[]);
    assert_eq!(code, Some(2), "{out}");
    assert!(out.contains("no coplan program"), "{out}");
}

#[test]
fn time_going_backwards_is_named() {
    let mut v = json();
    let samples = v["program"]["trajectory"]["samples"]
        .as_array_mut()
        .unwrap();
    let (a, b) = (samples[20]["time_s"].clone(), samples[21]["time_s"].clone());
    samples[20]["time_s"] = b;
    samples[21]["time_s"] = a;
    let out = refused_json(&v);
    assert!(out.contains("time goes backwards"), "{out}");
    assert!(!out.contains("acceleration"), "{out}");
}

#[test]
fn the_minimum_clearance_is_reported() {
    let (code, out) = verify_in(built(), &json_name(), &[]);
    assert_eq!(code, Some(0), "{out}");
    let mm: f64 = out
        .split("minimum clearance ")
        .nth(1)
        .and_then(|s| s.split(" mm").next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{out}"));
    assert!(mm > 0.0, "{out}");
}
