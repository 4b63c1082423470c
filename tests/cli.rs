//! End-to-end tests of the `coplanc` binary: exit codes, output formats, and
//! that bad input never crashes it or loses a file.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn coplanc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_coplanc"))
        .args(args)
        .current_dir(root())
        .env_remove("NO_COLOR")
        .output()
        .expect("coplanc runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn task_files() -> Vec<String> {
    let mut files: Vec<String> = std::fs::read_dir(root().join("tasks"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "coplan"))
        .map(|p| format!("tasks/{}", p.file_name().unwrap().to_string_lossy()))
        .collect();
    files.sort();
    files
}

const BROKEN: &str = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  R : A -> Welt\nRELATIONS:\n  R :\n    LINEAR_INTERPOLATED\n      (0, 0, 0, 0, 0, 0),\n      (1, 0, 0, 0, 0, 0)\n";

#[test]
fn check_passes_on_every_shipped_task() {
    let files = task_files();
    let args: Vec<&str> = std::iter::once("check")
        .chain(files.iter().map(String::as_str))
        .collect();
    let out = coplanc(&args);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}{}",
        stdout(&out),
        stderr(&out)
    );
    assert!(stdout(&out).contains(&format!("checked {} file(s)", files.len())));
    assert!(!stdout(&out).contains("error["), "{}", stdout(&out));
}

#[test]
fn check_reports_errors_with_path_line_column_and_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("broken.coplan");
    std::fs::write(&path, BROKEN).unwrap();
    let out = coplanc(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let text = stdout(&out);
    assert!(
        text.contains(&format!("{}:9:25: error[CP0003]", path.display())),
        "{text}"
    );
    assert!(text.contains("opened on line 7"), "{text}");
    assert!(
        !text.contains('\x1b'),
        "colours when stdout is not a terminal"
    );
}

#[test]
fn check_json_is_machine_readable() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("broken.coplan");
    std::fs::write(&path, BROKEN).unwrap();
    let out = coplanc(&[
        "check",
        "--format",
        "json",
        path.to_str().unwrap(),
        "tasks/transport.coplan",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).expect("valid JSON");
    assert_eq!(v["files"].as_array().unwrap().len(), 2);
    let d = &v["files"][0]["diagnostics"][0];
    assert_eq!(d["code"], "CP0003");
    assert_eq!(d["name"], "unclosed-interpolation");
    assert_eq!(d["severity"], "error");
    assert_eq!(d["range"]["start"]["line"], 9);
    assert!(v["summary"]["errors"].as_u64().unwrap() >= 1);
}

#[test]
fn colours_only_when_asked() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("broken.coplan");
    std::fs::write(&path, BROKEN).unwrap();
    let out = coplanc(&["--color", "always", "check", path.to_str().unwrap()]);
    assert!(stdout(&out).contains("\x1b["));
    let out = Command::new(env!("CARGO_BIN_EXE_coplanc"))
        .args(["check", path.to_str().unwrap()])
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    assert!(!stdout(&out).contains('\x1b'));
}

#[test]
fn unreadable_input_is_exit_2_naming_the_file() {
    let out = coplanc(&["check", "tasks/does-not-exist.coplan"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("tasks/does-not-exist.coplan"),
        "{}",
        stderr(&out)
    );

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("latin1.coplan");
    std::fs::write(&path, b"TASK: Peil\xf6ffnung\n").unwrap();
    let out = coplanc(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("not UTF-8"), "{}", stderr(&out));
}

#[test]
fn usage_errors_are_exit_2_and_help_documents_exit_codes() {
    assert_eq!(coplanc(&["check"]).status.code(), Some(2));
    assert_eq!(coplanc(&["frobnicate"]).status.code(), Some(2));
    let help = coplanc(&["--help"]);
    assert_eq!(help.status.code(), Some(0));
    assert!(stdout(&help).contains("Exit codes:"), "{}", stdout(&help));
}

#[test]
fn fmt_check_passes_on_shipped_tasks() {
    let files = task_files();
    let args: Vec<&str> = ["fmt", "--check"]
        .into_iter()
        .chain(files.iter().map(String::as_str))
        .collect();
    let out = coplanc(&args);
    assert_eq!(out.status.code(), Some(0), "{}", stdout(&out));
}

#[test]
fn fmt_rewrites_in_place_and_refuses_broken_files_without_touching_them() {
    let dir = tempfile::tempdir().unwrap();
    let messy = dir.path().join("messy.coplan");
    std::fs::write(
        &messy,
        "TASK:T\nENVIRONMENT:Zwei_Pumas\nGRAPH:\n R:A->Welt\nRELATIONS:\n R:ZIEL:(1,2,3,4,5,6)\n",
    )
    .unwrap();
    let out = coplanc(&["fmt", "--check", messy.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stdout(&out).contains("would reformat"));
    let out = coplanc(&["fmt", messy.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(
        std::fs::read_to_string(&messy).unwrap(),
        "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  R : A -> Welt\nRELATIONS:\n  R : GOAL : (1, 2, 3, 4, 5, 6)\n"
    );

    let broken = dir.path().join("broken.coplan");
    std::fs::write(&broken, BROKEN).unwrap();
    let out = coplanc(&["fmt", broken.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("syntax error"), "{}", stderr(&out));
    assert_eq!(std::fs::read_to_string(&broken).unwrap(), BROKEN);
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 2, "no temporary files left: {names:?}");
}

#[test]
fn parse_prints_the_tree_and_the_ast() {
    let out = coplanc(&["parse", "--tree", "tasks/transport.coplan"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(
        stdout(&out).starts_with("source_file [0, 0]"),
        "{}",
        stdout(&out)
    );
    assert!(stdout(&out).contains("edge_declaration"));
    let out = coplanc(&["parse", "--ast", "tasks/transport.coplan"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(v["name"]["text"], "Transport");
}

#[test]
fn explain_and_generated_docs() {
    let out = coplanc(&["explain", "CP0003"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(stdout(&out).contains("unclosed-interpolation"));
    assert_eq!(coplanc(&["explain", "CP9999"]).status.code(), Some(2));
    let out = coplanc(&["explain", "--markdown"]);
    let docs = std::fs::read_to_string(root().join("docs/diagnostics.md")).unwrap_or_default();
    assert_eq!(
        stdout(&out),
        docs,
        "docs/diagnostics.md is stale: run `coplanc explain --markdown > docs/diagnostics.md`"
    );
}

#[test]
fn output_into_a_closed_pipe_does_not_panic() {
    use std::process::Stdio;
    let files = task_files();
    let mut child = Command::new(env!("CARGO_BIN_EXE_coplanc"))
        .args(["parse", "--tree", &files[0]])
        .current_dir(root())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert!(!stderr(&out).contains("panicked"), "{}", stderr(&out));
}

/// A user cell: the shipped `Zwei_Pumas` under another name, in a directory of its own.
fn user_cell(dir: &Path, name: &str) {
    let text = std::fs::read_to_string(root().join("robots/cells/Zwei_Pumas.toml")).unwrap();
    let text = text.replacen("name = \"Zwei_Pumas\"", &format!("name = \"{name}\""), 1);
    std::fs::write(dir.join(format!("{name}.toml")), text).unwrap();
}

#[test]
fn user_cells_come_from_cell_path_and_coplan_toml() {
    let dir = tempfile::tempdir().unwrap();
    let cells = dir.path().join("meine_zellen");
    std::fs::create_dir(&cells).unwrap();
    user_cell(&cells, "Meine_Zelle");
    let task = std::fs::read_to_string(root().join("tasks/stange.coplan"))
        .unwrap()
        .replace("ENVIRONMENT: Zwei_Pumas", "ENVIRONMENT: Meine_Zelle");
    let task_path = dir.path().join("stange.coplan");
    std::fs::write(&task_path, &task).unwrap();

    let unknown = coplanc(&["check", task_path.to_str().unwrap()]);
    assert_eq!(unknown.status.code(), Some(1), "{}", stdout(&unknown));
    assert!(
        stdout(&unknown).contains("error[CP1010]"),
        "{}",
        stdout(&unknown)
    );
    let allowed = coplanc(&[
        "check",
        "--allow-unknown-environment",
        task_path.to_str().unwrap(),
    ]);
    assert_eq!(allowed.status.code(), Some(0), "{}", stdout(&allowed));
    assert!(
        stdout(&allowed).contains("warning[CP1010]"),
        "{}",
        stdout(&allowed)
    );

    let with_flag = coplanc(&[
        "--cell-path",
        cells.to_str().unwrap(),
        "check",
        task_path.to_str().unwrap(),
    ]);
    assert_eq!(with_flag.status.code(), Some(0));
    assert!(
        !stdout(&with_flag).contains("CP1010"),
        "{}",
        stdout(&with_flag)
    );

    std::fs::write(
        dir.path().join("coplan.toml"),
        "[cells]\npath = [\"meine_zellen\"]\n",
    )
    .unwrap();
    let with_project = coplanc(&["check", task_path.to_str().unwrap()]);
    assert_eq!(with_project.status.code(), Some(0));
    assert!(
        !stdout(&with_project).contains("CP1010"),
        "{}",
        stdout(&with_project)
    );

    std::fs::write(dir.path().join("coplan.toml"), "[cells]\npath = 3\n").unwrap();
    let broken = coplanc(&["check", task_path.to_str().unwrap()]);
    assert_eq!(broken.status.code(), Some(2));
    assert!(
        stderr(&broken).contains("coplan.toml"),
        "{}",
        stderr(&broken)
    );
}

#[test]
fn environment_names_cannot_leave_the_search_path() {
    let dir = tempfile::tempdir().unwrap();
    let task = std::fs::read_to_string(root().join("tasks/stange.coplan"))
        .unwrap()
        .replace("ENVIRONMENT: Zwei_Pumas", "ENVIRONMENT: ..");
    let path = dir.path().join("t.coplan");
    std::fs::write(&path, task).unwrap();
    let out = coplanc(&["check", path.to_str().unwrap()]);
    assert_ne!(out.status.code(), Some(0), "{}", stdout(&out));
}

#[test]
fn cspace_measures_the_free_fraction() {
    let out = coplanc(&[
        "cspace",
        "--sets",
        "2",
        "--samples",
        "400",
        "--json",
        "tasks/transport.coplan",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}{}",
        stdout(&out),
        stderr(&out)
    );
    let v: serde_json::Value = serde_json::from_str(stdout(&out).lines().next().unwrap()).unwrap();
    assert_eq!(v["task"], "Transport");
    assert_eq!(v["samples"], 800);
    let free = v["free_configurations_percent"].as_f64().unwrap();
    assert!((0.0..100.0).contains(&free));
    // Not plannable: a diagnostic and exit 1.
    let out = coplanc(&[
        "cspace",
        "--sets",
        "1",
        "--samples",
        "10",
        "tasks/peilstab_einführen.coplan",
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stdout(&out));
}

/// `coplanc bench --json`: one object per task with the fields,
/// the search time not above the whole planning time, the thesis's figures
/// beside them; the table has a row per task; an ablation names itself; a
/// run that fails (budget too small) makes the exit status 1.
#[test]
fn bench_reports_the_figures_per_task() {
    let out = coplanc(&[
        "bench",
        "--runs",
        "2",
        "--budget-ms",
        "60000",
        "--json",
        "tasks/platte.coplan",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}{}",
        stdout(&out),
        stderr(&out)
    );
    let v: serde_json::Value = serde_json::from_str(stdout(&out).lines().next().unwrap()).unwrap();
    assert_eq!(v["task"], "Platte");
    assert_eq!(v["runs"], 2);
    assert_eq!(v["successes"], 2);
    assert!(v["threads"].as_u64() >= Some(1), "{v}");
    assert!(v["median_checks_all_threads"].as_f64() >= v["median_checks"].as_f64());
    for key in [
        "median_ms",
        "median_search_ms",
        "mean_ms",
        "min_ms",
        "max_ms",
        "mean_subgoals",
        "median_checks",
        "check_efficiency",
    ] {
        assert!(v[key].as_f64().is_some_and(f64::is_finite), "{key}: {v}");
    }
    let (all, search) = (
        v["median_ms"].as_f64().unwrap(),
        v["median_search_ms"].as_f64().unwrap(),
    );
    assert!(search > 0.0 && search <= all, "{search} {all}");
    assert_eq!(v["seed_section"], "6.8.3");
    assert!(v["median_checks"].as_f64().unwrap() > 100.0);

    let out = coplanc(&[
        "bench",
        "--runs",
        "1",
        "--budget-ms",
        "1",
        "--no-post-process",
        "tasks/stange.coplan",
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stdout(&out));
    let text = stdout(&out);
    assert!(text.contains("budget 1 ms, no post-processing, "), "{text}");
    assert!(text.contains(" thread(s)"), "{text}");
    assert!(text.contains("| Stange | 0/1 |"), "{text}");
    assert!(text.contains("Stange: 1 failed run(s) (seeds 0)"), "{text}");
}

/// `--max-checks` stops a run after that many world queries, whatever the
/// machine's speed: the same seed gives the same figures twice, a run cut
/// short reports the checks it spent (not a wall-clock budget it did not
/// reach), and the label names the budget.
#[test]
fn a_check_budget_makes_runs_reproducible() {
    let run = |max: &str| plan_stange_json(max, &[]);
    let (code, cut) = run("500");
    assert_eq!(code, Some(1), "{cut}");
    assert_eq!(cut["options"], "at most 500 checks");
    let spent = cut["validity_checks"].as_u64().unwrap() + cut["motion_checks"].as_u64().unwrap();
    assert!((500..600).contains(&spent), "{spent}");
    let d = &cut["diagnostics"]["files"][0]["diagnostics"][0];
    let message = d["message"].as_str().unwrap();
    assert!(
        message.starts_with("no path found within the budget:"),
        "{message}"
    );
    assert!(
        d["help"][0].as_str().unwrap().contains("--max-checks"),
        "{d}"
    );
    let (code, a) = run("5000000");
    assert_eq!(code, Some(0), "{a}");
    let (_, b) = run("5000000");
    let figures = |v: &serde_json::Value| {
        (
            v["validity_checks"].clone(),
            v["motion_checks"].clone(),
            v["path_length_m"].clone(),
            v["intermediate_goal_spaces"].clone(),
        )
    };
    assert_eq!(figures(&a), figures(&b));
    assert!(a["validity_checks"].as_u64().unwrap() > 500);
    assert!(a["path_length_m"].as_f64().unwrap() > 0.0);
}

/// `coplanc plan tasks/stange.coplan --seed 3 --json` within `max_checks`
/// (and a wall clock it does not reach) with `extra` switches: the exit
/// code and the JSON.
fn plan_stange_json(max_checks: &str, extra: &[&str]) -> (Option<i32>, serde_json::Value) {
    plan_json("tasks/stange.coplan", "3", max_checks, extra)
}

/// `coplanc plan TASK --seed SEED --max-checks MAX --json` with a long
/// wall-clock budget and `extra` switches: the exit code and the JSON.
fn plan_json(
    task: &str,
    seed: &str,
    max_checks: &str,
    extra: &[&str],
) -> (Option<i32>, serde_json::Value) {
    let mut args = vec![
        "plan",
        task,
        "--seed",
        seed,
        "--budget-ms",
        "600000",
        "--max-checks",
        max_checks,
        "--json",
    ];
    args.extend_from_slice(extra);
    if !extra.contains(&"--threads") {
        // The figures these tests compare are the sequential planner's.
        args.extend_from_slice(&["--threads", "1"]);
    }
    let out = coplanc(&args);
    assert_no_spinner(&out);
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    (out.status.code(), v)
}

/// A piped run draws no progress spinner: no carriage returns, escape
/// sequences or spinner glyphs (braille) on stderr.
fn assert_no_spinner(out: &Output) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !err.contains(['\r', '\u{1b}'])
            && !err.contains(|c| ('\u{2800}'..='\u{28ff}').contains(&c)),
        "a spinner on piped stderr: {err:?}"
    );
}

/// `--threads 2` plans the same path for a seed every time, and says so;
/// `--threads 1` is the sequential planner, whose checks are all its own.
#[test]
fn plan_on_two_threads_is_reproducible_and_reports_its_threads() {
    let (code, a) = plan_json(
        "tasks/transport.coplan",
        "2",
        "1000000",
        &["--threads", "2"],
    );
    assert_eq!(code, Some(0), "{a}");
    let (_, b) = plan_json(
        "tasks/transport.coplan",
        "2",
        "1000000",
        &["--threads", "2"],
    );
    assert_eq!(a["threads"], 2);
    for key in ["validity_checks", "path_length_m", "kinematic_states"] {
        assert_eq!(a[key], b[key], "{key}");
    }
    assert!(a["validity_checks_all_threads"].as_u64() >= a["validity_checks"].as_u64());
    let (_, one) = plan_json(
        "tasks/transport.coplan",
        "2",
        "1000000",
        &["--threads", "1"],
    );
    assert_eq!(one["threads"], 1);
    assert_eq!(one["validity_checks_all_threads"], one["validity_checks"]);
}

/// `plan --json` reports the share of post-processing: its checks within
/// the totals, its time within the planning time; without it both are 0
/// and the path is the one found.
#[test]
fn plan_reports_the_post_processing() {
    let (code, v) = plan_json("tasks/stange.coplan", "0", "1000000", &[]);
    assert_eq!(code, Some(0), "{v}");
    let total = v["validity_checks"].as_u64().unwrap() + v["motion_checks"].as_u64().unwrap();
    let post = v["post_process_checks"].as_u64().unwrap();
    assert!(post > 0 && post < total, "{post} of {total}");
    let ms = v["post_process_ms"].as_f64().unwrap();
    assert!(
        ms > 0.0 && ms < v["planning_time_ms"].as_f64().unwrap(),
        "{v}"
    );
    assert!(
        v["path_length_m"].as_f64() < v["raw_path_length_m"].as_f64(),
        "{v}"
    );
    let (_, raw) = plan_json(
        "tasks/stange.coplan",
        "0",
        "1000000",
        &["--no-post-process"],
    );
    assert_eq!(raw["post_process_checks"], 0, "{raw}");
    assert_eq!(raw["post_process_ms"], 0.0, "{raw}");
    assert_eq!(raw["path_length_m"], raw["raw_path_length_m"], "{raw}");
    // The search is the same with or without it.
    assert_eq!(
        raw["validity_checks"].as_u64().unwrap() + raw["motion_checks"].as_u64().unwrap(),
        total - post
    );
}

/// The strategy switches beyond the seed reach the planner: their labels,
/// the meeting-point figures in the JSON, and the state shares change the
/// work (STANGE's second state starts with a joint at its limit and gets a
/// fiftieth of the runs unless `--equal-state-shares`). Without the
/// continued slides, with which its first run arrives, so that it needs
/// more runs.
#[test]
fn the_strategy_switches_reach_the_planner() {
    let run = |extra: &[&str]| {
        let mut args = vec!["--no-slide-continuation"];
        args.extend_from_slice(extra);
        let (code, v) = plan_stange_json("5000000", &args);
        assert_eq!(code, Some(0), "{v}");
        v
    };
    let weighted = run(&[]);
    let equal = run(&["--equal-state-shares"]);
    let off = run(&["--no-meeting-samples"]);
    assert_eq!(
        equal["options"],
        "no slide continuation, equal state shares, at most 5000000 checks"
    );
    assert_eq!(
        off["options"],
        "no slide continuation, no meeting samples, at most 5000000 checks"
    );
    for v in [&weighted, &equal, &off] {
        assert!(v["meeting_points"].is_u64(), "{v}");
        assert!(v["near_meeting_samples"].is_u64(), "{v}");
    }
    assert!(
        weighted["local_plans"].as_u64() < equal["local_plans"].as_u64(),
        "{} against {}",
        weighted["local_plans"],
        equal["local_plans"]
    );
}

/// `--no-slide-continuation` reaches the local planner: STANGE's run
/// continues slides, and none with the switch.
#[test]
fn the_slide_continuation_switch_reaches_the_local_planner() {
    let run = |extra: &[&str]| {
        let mut args = vec!["--no-post-process"];
        args.extend_from_slice(extra);
        let (code, v) = plan_stange_json("1000000", &args);
        assert_eq!(code, Some(0), "{v}");
        assert_eq!(v["status"], "solved", "{v}");
        v
    };
    let on = run(&[]);
    let off = run(&["--no-slide-continuation"]);
    assert_eq!(
        off["options"],
        "no slide continuation, no post-processing, at most 1000000 checks"
    );
    let continued = |v: &serde_json::Value| v["continued_slides"].as_u64().unwrap();
    assert!(
        continued(&on) > 0 && continued(&on) <= on["sliding_steps"].as_u64().unwrap(),
        "{on}"
    );
    assert_eq!(continued(&off), 0, "{off}");
}

/// `--no-turning-connections`, `--no-turning-reaches` and `--all-reaches`
/// reach the global strategy: on TRANSPORT seed 1 the components meet in
/// front of the cube with the block turned differently, a turning
/// connection joins them, and without it (and the turning reaches) the
/// search needs several times the runs; running also from members already
/// joined to the target costs more runs again. On seed 3 a run from the
/// goal side ends beside the cube turned by about 80°, and a turning reach
/// takes it to the start.
#[test]
fn the_connection_switches_reach_the_global_strategy() {
    let run = |extra: &[&str]| {
        let mut args = vec!["--no-post-process"];
        args.extend_from_slice(extra);
        let (_, v) = plan_json("tasks/transport.coplan", "1", "1000000", &args);
        assert_eq!(v["status"], "solved", "{v}");
        v
    };
    let count = |v: &serde_json::Value, key: &str| v[key].as_u64().unwrap();
    let on = run(&[]);
    let no_turns = run(&["--no-turning-connections", "--no-turning-reaches"]);
    let all = run(&[
        "--no-turning-connections",
        "--no-turning-reaches",
        "--all-reaches",
    ]);
    assert_eq!(
        all["options"],
        "no post-processing, all reaches, no turning connections, no turning reaches, at most \
         1000000 checks"
    );
    assert!(count(&on, "turning_connections_joined") >= 1, "{on}");
    assert!(
        count(&on, "turning_connections_joined") <= count(&on, "turning_connections"),
        "{on}"
    );
    assert_eq!(count(&no_turns, "turning_connections"), 0, "{no_turns}");
    assert!(
        2 * count(&on, "local_plans") < count(&no_turns, "local_plans"),
        "{on} against {no_turns}"
    );
    assert!(
        count(&no_turns, "local_plans") < count(&all, "local_plans"),
        "{no_turns} against {all}"
    );
    let seed_3 = |extra: &[&str]| {
        let mut args = vec!["--no-post-process"];
        args.extend_from_slice(extra);
        let (_, v) = plan_json("tasks/transport.coplan", "3", "1000000", &args);
        assert_eq!(v["status"], "solved", "{v}");
        v
    };
    let on = seed_3(&[]);
    let off = seed_3(&["--no-turning-reaches"]);
    assert_eq!(
        off["options"],
        "no post-processing, no turning reaches, at most 1000000 checks"
    );
    assert!(count(&on, "turning_reaches_arrived") >= 1, "{on}");
    assert!(
        count(&on, "turning_reaches_arrived") <= count(&on, "turning_reaches"),
        "{on}"
    );
    assert_eq!(count(&off, "turning_reaches"), 0, "{off}");
    assert!(
        2 * count(&on, "local_plans") < count(&off, "local_plans"),
        "{on} against {off}"
    );
}

/// `--no-component-slides` reaches the local planner: KISTE's first runs
/// from the box climb along its walls by component slides (counted among
/// the sliding steps), which the switch leaves out.
#[test]
fn the_component_slides_switch_reaches_the_local_planner() {
    let run = |extra: &[&str]| {
        let (_, v) = plan_json("tasks/transport_aus_kiste.coplan", "5", "3000", extra);
        assert_eq!(v["status"], "budget-exhausted", "{v}");
        v
    };
    let on = run(&[]);
    let off = run(&["--no-component-slides"]);
    assert_eq!(on["options"], "at most 3000 checks");
    assert_eq!(off["options"], "no component slides, at most 3000 checks");
    let slides = |v: &serde_json::Value| {
        (
            v["component_slides"].as_u64().unwrap(),
            v["sliding_steps"].as_u64().unwrap(),
        )
    };
    let (c_on, s_on) = slides(&on);
    assert!(c_on > 0 && c_on <= s_on, "{on}");
    assert_eq!(slides(&off).0, 0, "{off}");
}

#[test]
fn check_never_calls_a_file_it_could_not_read_clean() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.coplan");
    let missing = missing.to_str().unwrap();
    let o = coplanc(&["check", missing]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!stdout(&o).contains("no errors"), "{}", stdout(&o));
    assert!(
        stdout(&o).contains("could not be checked"),
        "{}",
        stdout(&o)
    );

    // JSON: the file is an entry with its error, not left out.
    let o = coplanc(&["check", "--format", "json", missing]);
    assert_eq!(o.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["files"][0]["path"], missing);
    assert!(
        v["files"][0]["error"]
            .as_str()
            .unwrap()
            .contains("missing.coplan")
    );
    assert_eq!(v["summary"]["unreadable"], 1);

    // A broken coplan.toml: the task is not checked, and not called clean.
    std::fs::write(dir.path().join("coplan.toml"), "[cells]\npath = 3\n").unwrap();
    let task = dir.path().join("t.coplan");
    std::fs::copy(root().join("tasks/stange.coplan"), &task).unwrap();
    let o = coplanc(&["check", task.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("coplan.toml"), "{}", stderr(&o));
    assert!(!stdout(&o).contains("no errors"), "{}", stdout(&o));
}
