//! The generated pages hold their data (robots, obstacles, samples) and
//! load nothing from the network. No browser: `tests/view/run.sh` opens them.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use coplan_driver::build::{BuildOptions, Format, build_source};
use coplan_driver::world::CellSearchPath;
use coplan_view::{ViewError, embedded_data, program::frame_indices};
use serde_json::Value;

fn task_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../tasks/{name}.coplan"))
}

fn search_for(path: &Path) -> CellSearchPath {
    coplan_driver::cell_search_path(Some(path), &[]).unwrap()
}

/// TRANSPORT built (JSON only), as `coplanc build` writes it.
fn transport_program() -> String {
    let path = task_file("transport");
    let text = std::fs::read_to_string(&path).unwrap();
    let options = BuildOptions {
        formats: vec![Format::Json],
        ..BuildOptions::default()
    };
    let built = build_source(
        &text,
        Some(&path),
        &search_for(&path),
        &options,
        &AtomicBool::new(false),
    )
    .unwrap_or_else(|f| panic!("TRANSPORT builds: {:?}", f.diagnostics));
    built.files.into_iter().next().unwrap().contents
}

fn names(v: &Value) -> Vec<String> {
    let mut out: Vec<String> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["name"].as_str().unwrap().to_string())
        .collect();
    out.sort();
    out
}

/// Every URL in the page is an XML namespace name (three.js creates elements
/// with it); nothing is loaded from anywhere.
fn assert_offline(page: &str) {
    for scheme in ["http://", "https://"] {
        for (at, _) in page.match_indices(scheme) {
            let rest = &page[at..];
            assert!(
                rest.starts_with("http://www.w3.org/"),
                "a URL in the page: {}",
                &rest[..rest.len().min(60)]
            );
        }
    }
    for needle in [
        "<script src",
        "<link",
        "fetch(",
        "XMLHttpRequest",
        "import(",
    ] {
        assert!(!page.contains(needle), "the page contains `{needle}`");
    }
}

#[test]
fn a_program_page_holds_robots_obstacles_and_the_motion() {
    let json = transport_program();
    let program: Value = serde_json::from_str(&json).unwrap();
    let program = &program["program"];
    let search = search_for(&task_file("transport"));
    let page = coplan_view::program_page(&json, &search).unwrap();
    assert_offline(&page);
    let data = embedded_data(&page).expect("the page holds its data");
    assert_eq!(data["kind"], "program");
    assert_eq!(data["task"], "Transport");
    assert_eq!(names(&data["robots"]), names(&program["robots"]));
    assert_eq!(names(&data["obstacles"]), names(&program["obstacles"]));
    assert_eq!(data["object"]["name"], program["objects"][0]["name"]);
    let bodies: usize = data["robots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            let n = r["bodies"].as_array().unwrap().len();
            assert!(n >= 7, "links and tool of {}: {n}", r["name"]);
            n
        })
        .sum();
    let motion = &data["motion"];
    let frames = motion["times"].as_array().unwrap().len();
    let samples = program["trajectory"]["samples"].as_array().unwrap();
    assert_eq!(motion["samples"].as_u64().unwrap() as usize, samples.len());
    assert!(frames > 100 && frames < samples.len(), "{frames} frames");
    assert_eq!(
        motion["bodies"].as_array().unwrap().len(),
        7 * bodies * frames
    );
    assert_eq!(motion["object"].as_array().unwrap().len(), 7 * frames);
    let last = samples.last().unwrap()["time_s"].as_f64().unwrap();
    assert_eq!(motion["times"][frames - 1].as_f64().unwrap(), last);
    assert_eq!(motion["duration"].as_f64().unwrap(), last);
    let clearance = &motion["clearance"];
    assert_eq!(clearance["distanceMm"].as_array().unwrap().len(), frames);
    assert!(
        clearance["distanceMm"]
            .as_array()
            .unwrap()
            .iter()
            .all(|d| d.as_f64().unwrap() > 0.0),
        "a verified program never touches"
    );
    // The last frame puts the object at the GOAL of the result record.
    let object = motion["object"].as_array().unwrap();
    let end: Vec<f64> = object[7 * (frames - 1)..7 * (frames - 1) + 3]
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let goal = &program["result"]["relations"][0]["pose"]["translation_m"];
    for (e, g) in end.iter().zip(goal.as_array().unwrap()) {
        assert!((e - g.as_f64().unwrap()).abs() < 1e-4, "{end:?} vs {goal}");
    }
    // The planning record: the formal time per frame, the goal spaces.
    let formal = motion["formal"].as_array().unwrap();
    assert_eq!(formal.len(), frames);
    assert_eq!(formal[0], 0.0);
    assert_eq!(formal[frames - 1], 1.0);
    let spaces = data["goalSpaces"].as_array().unwrap();
    let recorded = program["planning"]["goal_spaces"].as_array().unwrap();
    assert!(!recorded.is_empty(), "TRANSPORT's path passes goal spaces");
    assert_eq!(spaces.len(), recorded.len());
    for (s, r) in spaces.iter().zip(recorded) {
        assert_eq!(s["free"], serde_json::json!(["RZ"]));
        assert_eq!(s["t"], Value::Null, "TRANSPORT is time-independent");
        for i in 0..2 {
            let fixed = r["dofs"][i].as_f64().unwrap();
            assert!((s["position"][i].as_f64().unwrap() - fixed).abs() < 1e-5);
        }
    }
}

#[test]
fn a_task_page_shows_the_cell_at_start_and_the_goal() {
    let path = task_file("transport");
    let text = std::fs::read_to_string(&path).unwrap();
    let page = coplan_view::task_page(&text, Some(&path), &search_for(&path)).unwrap();
    assert_offline(&page);
    let data = embedded_data(&page).unwrap();
    assert_eq!(data["kind"], "task");
    assert_eq!(data["robots"].as_array().unwrap().len(), 2);
    assert_eq!(names(&data["obstacles"]).len(), 4);
    assert_eq!(data["motion"]["times"].as_array().unwrap().len(), 1);
    let start: Vec<f64> = serde_json::from_value(data["start"].clone()).unwrap();
    let goal: Vec<f64> = serde_json::from_value(data["goal"].clone()).unwrap();
    assert_eq!(&start[..3], &[0.094, -0.112, 1.027]);
    assert_eq!(&goal[..3], &[0.094, 0.9, 1.027]);
    assert!(
        data["robots"]
            .as_array()
            .unwrap()
            .iter()
            .all(|r| r["state"].is_string()),
        "both arms hold the object at START in a named kinematic state"
    );
}

#[test]
fn a_task_without_a_goal_pose_has_no_goal_ghost() {
    let path = task_file("stange");
    let text = std::fs::read_to_string(&path).unwrap();
    let data = coplan_view::task_view(&text, Some(&path), &search_for(&path)).unwrap();
    assert!(data.start.is_some());
    assert!(data.goal.is_none(), "STANGE ends anywhere at t = 1");
}

#[test]
fn a_task_with_errors_gives_its_diagnostics() {
    let text = "TASK: x\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT a\n  b : a -> c\n";
    match coplan_view::task_page(text, None, &CellSearchPath::new()) {
        Err(ViewError::Diagnostics(d)) => assert!(!d.is_empty()),
        other => panic!("expected diagnostics, got {:?}", other.map(|p| p.len())),
    }
}

#[test]
fn a_script_end_in_a_name_does_not_end_the_data() {
    let path = task_file("transport");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut data = coplan_view::task_view(&text, Some(&path), &search_for(&path)).unwrap();
    data.task = "</script><b>".into();
    let page = coplan_view::html(&data).unwrap();
    assert!(!page.contains("</script><b>"));
    assert_eq!(embedded_data(&page).unwrap()["task"], "</script><b>");
}

#[test]
fn frames_are_spread_evenly_and_capped() {
    let times: Vec<f64> = (0..1001).map(|k| k as f64 * 0.004).collect(); // 4 s at 250 Hz
    let f = frame_indices(&times, 30.0, 2000);
    assert_eq!(f.first(), Some(&0));
    assert_eq!(f.last(), Some(&1000));
    assert_eq!(f.len(), 121);
    assert!(f.windows(2).all(|w| w[0] < w[1]));
    let capped = frame_indices(&times, 30.0, 50);
    assert_eq!((capped.len(), capped[49]), (50, 1000));
    assert_eq!(frame_indices(&times[..1], 30.0, 50), vec![0]);
    assert_eq!(frame_indices(&times[..3], 30.0, 50), vec![0, 2]);
    assert_eq!(frame_indices(&[0.0, 1.0, 2.0], 30.0, 50), vec![0, 1, 2]);
}
