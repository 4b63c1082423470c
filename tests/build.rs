//! End-to-end tests of `coplanc build` and `coplanc verify` on the five
//! planning tasks of the thesis: every format, verification of every output,
//! corrupted joint streams, RAIL against CSV, determinism, snapshots, plots,
//! and the build errors (real variables, unwritable output, unplannable task).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

mod support;
use support::{coplanc, root, stdout};

use coplan_driver::verify;

/// The five planning tasks of thesis 6.8, built once for the tests below.
const TASKS: [&str; 5] = [
    "stange",
    "stange_tisch",
    "platte",
    "transport",
    "transport_aus_kiste",
];

/// Every task built once (all formats and plots), shared by the tests.
struct Fixture {
    _dir: tempfile::TempDir,
    out: PathBuf,
    results: Vec<(String, Output)>,
}

fn build_all(tasks: &[&str]) -> Fixture {
    {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().to_path_buf();
        let results = tasks
            .iter()
            .map(|t| {
                let file = format!("tasks/{t}.coplan");
                let o = coplanc(&[
                    "build",
                    &file,
                    "-o",
                    out.to_str().unwrap(),
                    "--plot",
                    "--budget-ms",
                    "60000",
                ]);
                (t.to_string(), o)
            })
            .collect();
        Fixture {
            _dir: dir,
            out,
            results,
        }
    }
}

fn fixture() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| build_all(&TASKS))
}

/// Every task of `f` built in every format, and each JSON and CSV verified.
fn all_formats_verify(f: &Fixture, tasks: &[&str]) {
    let mut failures = Vec::new();
    for &task in tasks {
        let (_, o) = f.results.iter().find(|(t, _)| t == task).unwrap();
        if !o.status.success() {
            failures.push(format!("{task}: build failed:\n{}", stdout(o)));
            continue;
        }
        for ext in ["rail", "csv", "json", "Puma_1.svg", "Puma_2.svg"] {
            assert!(
                f.out.join(format!("{task}.{ext}")).is_file(),
                "{task}.{ext}"
            );
        }
        for file in [format!("{task}.json"), format!("{task}.csv")] {
            let path = f.out.join(&file);
            let v = coplanc(&["verify", path.to_str().unwrap()]);
            let text = stdout(&v);
            if !v.status.success() || !text.contains(": ok:") {
                failures.push(format!("verify {file}: {text}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn built(task: &str) -> &'static Path {
    let f = fixture();
    let (_, o) = f.results.iter().find(|(t, _)| t == task).unwrap();
    assert!(
        o.status.success(),
        "build of {task} failed:\n{}{}",
        stdout(o),
        String::from_utf8_lossy(&o.stderr)
    );
    &f.out
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap()
}

#[test]
fn planned_tasks_build_in_every_format_and_verify() {
    all_formats_verify(fixture(), &TASKS);
}

/// Tasks of the 6.9 class: one arm carries while the other is idle
/// (TRANSPORT_ABKUEHLEND), grasps held by force set-points at their START
/// (GLASPLATTENTRANSPORT, TRANSPORT_FEDER).
const CLASS_69_TASKS: [&str; 3] = [
    "transport_abkuehlend",
    "glasplattentransport",
    "transport_feder",
];

#[test]
fn tasks_of_the_wider_class_build_in_every_format_and_verify() {
    let f = build_all(&CLASS_69_TASKS);
    all_formats_verify(&f, &CLASS_69_TASKS);
}

/// Piped, `coplanc build` draws no progress spinner: no carriage returns,
/// escape sequences or spinner glyphs (braille) on stderr.
#[test]
fn a_piped_build_shows_no_spinner() {
    for (task, o) in &fixture().results {
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !err.contains(['\r', '\u{1b}'])
                && !err.contains(|c| ('\u{2800}'..='\u{28ff}').contains(&c)),
            "{task}: a spinner on piped stderr: {err:?}"
        );
    }
}

/// `--report` writes `report.html` next to STANGE's programs: the relation
/// graph, the replay page with the program's data, the joint plots, the
/// planning statistics, the verification and the thesis's figures.
#[test]
fn build_report_holds_graph_replay_statistics_and_verification() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = coplanc(&["build", "tasks/stange.coplan", "-o", out, "--report"]);
    assert!(o.status.success(), "{}", stdout(&o));
    let page = read(dir.path(), "report.html");
    assert!(stdout(&o).contains("report.html"), "{}", stdout(&o));
    assert!(page.contains("closed chain 1: Welt"), "the graph SVG");
    assert_eq!(page.matches("<svg").count(), 3, "the graph and two plots");
    for kind in ["position", "velocity", "acceleration"] {
        assert_eq!(
            page.matches(&format!("<polyline class=\"{kind}\"")).count(),
            12,
            "the {kind} of each of both arms' six joints"
        );
    }
    assert!(page.contains("joint accelerations (rad/s²)"));
    let start = page.find("srcdoc=\"").unwrap() + "srcdoc=\"".len();
    let end = start + page[start..].find('"').unwrap();
    let replay = page[start..end]
        .replace("&quot;", "\"")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    let data = coplan_view::embedded_data(&replay).expect("the replay's data");
    assert_eq!(data["kind"], "program");
    assert_eq!(data["robots"][0]["name"], "Puma_1");
    assert_eq!(data["object"]["name"], "Stange");
    assert!(page.contains("<table id=\"statistics\">"));
    assert!(page.contains("<td>validity_checks</td>"));
    assert!(page.contains("<p class=\"ok\" id=\"verification\">ok: "));
    assert!(page.contains("<td>6.8.1</td>"), "the thesis's figures");

    let two = coplanc(&[
        "build",
        "tasks/stange.coplan",
        "tasks/platte.coplan",
        "-o",
        out,
        "--report",
    ]);
    assert_eq!(two.status.code(), Some(2), "--report takes one task");
}

/// PLATTE turns the plate through most of a turn (joint 6 of the holding
/// arm planned in one of its end windows): the plot draws its joint 6 over
/// more than 180°, inside the ±266° limits.
#[test]
fn plot_has_one_svg_per_robot_for_platte() {
    plot_has_one_svg_per_robot(built("platte"), "platte");
    let program = verify::read_program_json(&read(built("platte"), "platte.json")).unwrap();
    let j6: Vec<f64> = program
        .trajectory
        .samples
        .iter()
        .map(|s| s.positions_rad[0][5])
        .collect();
    let (lo, hi) = j6
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    assert!(
        hi - lo > std::f64::consts::PI,
        "{} … {}",
        lo.to_degrees(),
        hi.to_degrees()
    );
    assert!(lo >= (-266f64).to_radians() - 1e-9 && hi <= 266f64.to_radians() + 1e-9);
}

/// PLATTE at other seeds: the joint splines of the time scaling must stay on
/// the closed chain and inside the limits at the rim's corners (seeds 1–3
/// broke the chain by up to 0.11 mm or a limit by 2 µrad before the build
/// tested its splines).
#[test]
fn platte_verifies_at_other_seeds() {
    let dir = tempfile::tempdir().unwrap();
    std::thread::scope(|scope| {
        for seed in ["1", "2", "3"] {
            let out = dir.path().join(seed);
            scope.spawn(move || {
                let o = coplanc(&[
                    "build",
                    "tasks/platte.coplan",
                    "--seed",
                    seed,
                    "--format",
                    "json",
                    "-o",
                    out.to_str().unwrap(),
                ]);
                assert!(o.status.success(), "seed {seed}: {}", stdout(&o));
                let v = coplanc(&["verify", out.join("platte.json").to_str().unwrap()]);
                let text = stdout(&v);
                assert!(
                    v.status.success() && text.contains(": ok:"),
                    "seed {seed}: {text}"
                );
            });
        }
    });
}

#[test]
fn verify_takes_a_directory() {
    let dir = built("stange");
    let v = coplanc(&["verify", dir.to_str().unwrap()]);
    let text = stdout(&v);
    assert!(text.contains("stange.json: ok:"), "{text}");
    assert!(text.contains("stange.csv: ok:"), "{text}");
}

#[test]
fn rail_parses_back_to_the_csv_samples() {
    let mut checked = 0;
    for task in TASKS {
        let f = fixture();
        let (_, o) = f.results.iter().find(|(t, _)| *t == task).unwrap();
        if !o.status.success() {
            continue;
        }
        let program = verify::read_program_json(&read(&f.out, &format!("{task}.json"))).unwrap();
        let n = verify::rail_matches_csv(
            &read(&f.out, &format!("{task}.rail")),
            &read(&f.out, &format!("{task}.csv")),
            &program,
        )
        .unwrap_or_else(|e| panic!("{task}: {e}"));
        assert_eq!(n, program.trajectory.samples.len());
        checked += 1;
    }
    assert_eq!(checked, TASKS.len(), "every task must build");
}

/// Writes a corrupted copy of `task`'s CSV (with its JSON) and verifies it.
fn verify_corrupted(task: &str, corrupt: impl FnOnce(&mut Vec<Vec<f64>>)) -> String {
    let dir = built(task);
    let csv = read(dir, &format!("{task}.csv"));
    let mut lines = csv.lines();
    let header = lines.next().unwrap().to_string();
    let mut rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    corrupt(&mut rows);
    let tmp = tempfile::tempdir().unwrap();
    std::fs::copy(
        dir.join(format!("{task}.json")),
        tmp.path().join(format!("{task}.json")),
    )
    .unwrap();
    let mut text = header + "\n";
    for r in &rows {
        let cells: Vec<String> = r.iter().map(|v| format!("{v:.9}")).collect();
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    let path = tmp.path().join(format!("{task}.csv"));
    std::fs::write(&path, text).unwrap();
    let v = coplanc(&["verify", path.to_str().unwrap()]);
    assert_eq!(v.status.code(), Some(1), "{}", stdout(&v));
    stdout(&v)
}

#[test]
fn corrupted_csv_joint_beyond_its_limit_is_rejected() {
    let program =
        verify::read_program_json(&read(built("stange_tisch"), "stange_tisch.json")).unwrap();
    let upper = program.robots[0].joints[1].upper_rad;
    let out = verify_corrupted("stange_tisch", |rows| rows[40][2] = upper + 0.3);
    assert!(out.contains("`Puma_1` joint `joint_2`"), "{out}");
    assert!(out.contains("beyond its limit"), "{out}");
    assert!(!out.contains("velocity"), "{out}");
}

#[test]
fn corrupted_csv_teleporting_sample_is_rejected() {
    let out = verify_corrupted("stange_tisch", |rows| {
        let far = rows[rows.len() - 1].clone();
        let t = rows[100][0];
        rows[100] = far;
        rows[100][0] = t;
    });
    assert!(out.contains("teleporting sample"), "{out}");
}

#[test]
fn corrupted_csv_broken_closed_chain_is_rejected() {
    // A constant offset of one joint of the second arm: no jump, the same
    // velocities, but the arms no longer hold the object together.
    let out = verify_corrupted("stange_tisch", |rows| {
        for r in rows.iter_mut() {
            r[7] += 0.002;
        }
    });
    assert!(out.contains("closed chain broken"), "{out}");
}

#[test]
fn corrupted_csv_colliding_sample_is_rejected() {
    // Both arms hold the object (closed chain intact, at rest) where it
    // collides: below the start pose, into the table.
    let dir = built("stange_tisch");
    let program = verify::read_program_json(&read(dir, "stange_tisch.json")).unwrap();
    let replay =
        verify::Replay::new(&program, &coplan_driver::world::CellSearchPath::new()).unwrap();
    let first = program.trajectory.samples[0].positions_rad.clone();
    let start = replay.world_from_object(&first);
    let mut scratch = replay.scratch();
    let mut colliding = None;
    'search: for dz in 1..60 {
        for (dx, dy) in [(0.0, 0.0), (0.1, 0.0), (-0.1, 0.0), (0.0, 0.1), (0.0, -0.1)] {
            let pose = coplan_driver::world::Pose::translation(dx, dy, -0.01 * dz as f64) * start;
            if let Some(q) = replay.closed_chain_configuration(&pose) {
                let inside = program.robots.iter().zip(&q).all(|(r, qa)| {
                    r.joints
                        .iter()
                        .zip(qa)
                        .all(|(j, v)| *v >= j.lower_rad && *v <= j.upper_rad)
                });
                if inside && replay.collision(&mut scratch, &q).is_some() {
                    colliding = Some(q);
                    break 'search;
                }
            }
        }
    }
    let q = colliding.expect("a reachable colliding pose below the start");
    let out = verify_corrupted("stange_tisch", |rows| {
        for r in rows.iter_mut() {
            let mut k = 1;
            for arm in &q {
                for v in arm {
                    r[k] = *v;
                    k += 1;
                }
            }
        }
    });
    assert!(out.contains("collision:"), "{out}");
}

#[test]
fn same_inputs_give_identical_bytes() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    for d in [&a, &b] {
        let o = coplanc(&[
            "build",
            "tasks/stange_tisch.coplan",
            "-o",
            d.path().to_str().unwrap(),
            "--rate",
            "50",
            "--plot",
        ]);
        assert!(o.status.success(), "{}", stdout(&o));
    }
    for name in [
        "stange_tisch.rail",
        "stange_tisch.csv",
        "stange_tisch.json",
        "stange_tisch.Puma_1.svg",
        "stange_tisch.Puma_2.svg",
    ] {
        assert_eq!(
            std::fs::read(a.path().join(name)).unwrap(),
            std::fs::read(b.path().join(name)).unwrap(),
            "{name}"
        );
    }
}

#[test]
fn snapshots_of_two_programs() {
    for task in ["stange", "transport_aus_kiste"] {
        let d = tempfile::tempdir().unwrap();
        let o = coplanc(&[
            "build",
            &format!("tasks/{task}.coplan"),
            "-o",
            d.path().to_str().unwrap(),
            "--rate",
            "2",
        ]);
        assert!(o.status.success(), "{}", stdout(&o));
        for ext in ["rail", "csv", "json"] {
            insta::assert_snapshot!(
                format!("{task}.{ext}"),
                read(d.path(), &format!("{task}.{ext}"))
            );
        }
    }
}

/// `--plot` writes one SVG per robot (issue: checked on TRANSPORT), and on
/// the transport from the box.
#[test]
fn plot_has_one_svg_per_robot_for_transport() {
    plot_has_one_svg_per_robot(built("transport"), "transport");
    plot_has_one_svg_per_robot(built("transport_aus_kiste"), "transport_aus_kiste");
}

fn plot_has_one_svg_per_robot(dir: &Path, task: &str) {
    let program = verify::read_program_json(&read(dir, &format!("{task}.json"))).unwrap();
    for robot in &program.robots {
        let svg = read(dir, &format!("{task}.{}.svg", robot.name));
        let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        let lines = |class: &str| {
            doc.descendants()
                .filter(|n| {
                    n.tag_name().name() == "polyline" && n.attribute("class") == Some(class)
                })
                .count()
        };
        assert_eq!(lines("position"), robot.joints.len());
        assert_eq!(lines("velocity"), robot.joints.len());
        let limits = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("limit"))
            .count();
        assert!(limits >= 2 * robot.joints.len(), "{limits}");
    }
}

/// STANGE with its START height as the real variable `z0`, written into `dir`.
fn stange_with_variable_z0(dir: &std::path::Path) -> std::path::PathBuf {
    let text = std::fs::read_to_string(root().join("tasks/stange.coplan"))
        .unwrap()
        .replace(
            "(67, -356, 1062, 86, -157, 1)",
            "(67, -356, z0, 86, -157, 1)",
        );
    let task = dir.join("stange_var.coplan");
    std::fs::write(&task, text).unwrap();
    task
}

#[test]
fn real_variables_need_values_and_take_the_languages_units() {
    let dir = tempfile::tempdir().unwrap();
    let task = stange_with_variable_z0(dir.path());
    let out = dir.path().join("out");
    let o = coplanc(&["build", task.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stdout(&o));
    let text = stdout(&o);
    assert!(text.contains("CP7001") && text.contains("`z0`"), "{text}");
    assert!(!out.exists(), "nothing is written");
    let o = coplanc(&[
        "build",
        task.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--set",
        "zz=1",
    ]);
    assert!(stdout(&o).contains("CP7002"), "{}", stdout(&o));
    let o = coplanc(&[
        "build",
        task.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--set",
        "z0=1062",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stdout(&o));
    let program = verify::read_program_json(&read(&out, "stange_var.json")).unwrap();
    let z = program.objects[0].world_from_object.translation_m[2];
    assert!((z - 1.062).abs() < 1e-9, "{z}");
}

#[test]
fn unwritable_output_is_an_error_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let blocker = dir.path().join("file");
    std::fs::write(&blocker, "x").unwrap();
    let out = blocker.join("out");
    let o = coplanc(&[
        "build",
        "tasks/stange_tisch.coplan",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stdout(&o));
    assert!(stdout(&o).contains("CP7003"), "{}", stdout(&o));
    let entries: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(entries.len(), 1, "only the blocking file");
}

/// The id of a process that has finished.
fn finished_pid() -> u32 {
    let mut child = Command::new("true").spawn().unwrap();
    let pid = child.id();
    child.wait().unwrap();
    pid
}

fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// An output that is a directory fails the build before any output changed
/// (the old RAIL stays, no temporary is left), and the temporaries a killed
/// build left behind are removed.
#[test]
fn an_output_that_is_a_directory_changes_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path();
    std::fs::create_dir(out.join("stange_tisch.csv")).unwrap();
    std::fs::write(out.join("stange_tisch.rail"), "old").unwrap();
    let stale = format!(".stange_tisch.rail.{}.tmp", finished_pid());
    std::fs::write(out.join(&stale), "half a program").unwrap();
    let o = coplanc(&[
        "build",
        "tasks/stange_tisch.coplan",
        "-o",
        out.to_str().unwrap(),
        "--rate",
        "50",
    ]);
    let text = stdout(&o);
    assert_eq!(o.status.code(), Some(2), "{text}");
    assert!(
        text.contains("CP7003") && text.contains("stange_tisch.csv"),
        "{text}"
    );
    assert!(text.contains("no output file was changed"), "{text}");
    assert_eq!(read(out, "stange_tisch.rail"), "old");
    assert_eq!(names_in(out), ["stange_tisch.csv", "stange_tisch.rail"]);
}

/// Builds TRANSPORT with `extra` constraints on its object relation and
/// `args`, in a temporary directory; the output and whether anything was written.
fn build_transport_with(extra: &str, args: &[&str]) -> (Output, bool) {
    let dir = tempfile::tempdir().unwrap();
    let goal = "GOAL : (94, 900, 1027, 0, 0, 0) AND";
    let text = std::fs::read_to_string(root().join("tasks/transport.coplan")).unwrap();
    assert!(text.contains(goal));
    let task = dir.path().join("transport.coplan");
    std::fs::write(&task, text.replace(goal, &format!("{goal} {extra}"))).unwrap();
    let out = dir.path().join("out");
    let mut all = vec!["build", task.to_str().unwrap(), "-o", out.to_str().unwrap()];
    all.extend_from_slice(args);
    let o = coplanc(&all);
    (o, out.exists())
}

/// A motion of weeks at the controller rate is refused with the numbers,
/// not sampled for minutes.
#[test]
fn a_tiny_speed_with_a_short_duration_is_refused_at_once() {
    let started = std::time::Instant::now();
    let (o, written) = build_transport_with("SPEED < 0.001 mm/s AND DURATION < 2 s AND", &[]);
    let text = stdout(&o);
    assert_eq!(o.status.code(), Some(1), "{text}");
    assert!(
        text.contains("CP6001") && text.contains("DURATION 2 s"),
        "{text}"
    );
    assert!(text.contains("a build writes at most 100000"), "{text}");
    assert!(!written);
    assert!(started.elapsed().as_secs() < 60, "{:?}", started.elapsed());
}

#[test]
fn a_tiny_acceleration_is_refused_for_its_sample_count() {
    let (o, written) = build_transport_with("ACCELERATION < 0.0001 mm/s^2 AND", &[]);
    let text = stdout(&o);
    assert_eq!(o.status.code(), Some(1), "{text}");
    assert!(
        text.contains("CP6004") && text.contains("at 250 Hz"),
        "{text}"
    );
    assert!(text.contains("more than the bound of 100000"), "{text}");
    assert!(!written);
}

#[test]
fn rates_that_sample_too_finely_or_too_coarsely_are_refused() {
    let (o, written) = build_transport_with("", &["--rate", "1e9"]);
    let text = stdout(&o);
    assert_eq!(o.status.code(), Some(1), "{text}");
    assert!(
        text.contains("CP6004") && text.contains("at 1000000000 Hz"),
        "{text}"
    );
    assert!(!written);
    let (o, written) = build_transport_with("", &["--rate", "1e-9"]);
    let text = stdout(&o);
    assert_eq!(o.status.code(), Some(1), "{text}");
    assert!(text.contains("CP6005") && text.contains("1 Hz"), "{text}");
    assert!(!written);
}

/// Every program reports the smallest clearance of its samples, the summary
/// prints it, and a clearance inside the guard layer is a warning.
#[test]
fn programs_report_the_clearance_they_deliver() {
    for task in ["transport", "transport_aus_kiste"] {
        let dir = built(task);
        let program = verify::read_program_json(&read(dir, &format!("{task}.json"))).unwrap();
        let c = program.clearance.expect("the build measures the clearance");
        assert!(c.min_distance_m > 0.0, "{c:?}");
        assert!((c.guard_layer_m - 0.01).abs() < 1e-12, "{c:?}");
        let (_, o) = fixture().results.iter().find(|(t, _)| t == task).unwrap();
        let text = stdout(o);
        assert!(text.contains(", clearance "), "{text}");
        assert_eq!(
            text.contains("warning[CP6007]"),
            c.min_distance_m < c.guard_layer_m,
            "{text}"
        );
    }
}

#[test]
fn unplannable_task_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let o = coplanc(&[
        "build",
        "tasks/bolzen_einsetzen.coplan",
        "-o",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stdout(&o));
    assert!(stdout(&o).contains("not built"), "{}", stdout(&o));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn exact_duration_speed_and_degrees() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(root().join("tasks/stange_tisch.coplan")).unwrap();
    let start = "Startposition : START : (67, -356, 1062, 86, -157, 1)";
    assert!(base.contains(start));
    let timed = base.replace(
        start,
        &format!("{start} AND DURATION = 20 s AND SPEED <= 200 mm/s"),
    );
    let task = dir.path().join("timed.coplan");
    std::fs::write(&task, &timed).unwrap();
    let out = dir.path().join("out");
    let o = coplanc(&[
        "build",
        task.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--rate",
        "50",
        "--degrees",
    ]);
    assert!(o.status.success(), "{}", stdout(&o));
    let program = verify::read_program_json(&read(&out, "timed.json")).unwrap();
    let last = program.trajectory.samples.last().unwrap().time_s;
    assert!((last - 20.0).abs() < 1e-9, "{last}");
    let v = coplanc(&["verify", "--degrees", out.to_str().unwrap()]);
    assert!(v.status.success(), "{}", stdout(&v));
    assert!(stdout(&v).contains("timed.csv: ok:"), "{}", stdout(&v));
    // Too short: an error at the DURATION constraint, nothing written.
    let short = base.replace(start, &format!("{start} AND DURATION <= 1 s"));
    std::fs::write(&task, short).unwrap();
    let out2 = dir.path().join("out2");
    let o = coplanc(&[
        "build",
        task.to_str().unwrap(),
        "-o",
        out2.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stdout(&o));
    assert!(stdout(&o).contains("CP6001"), "{}", stdout(&o));
    assert!(!out2.exists());
}

#[test]
fn compliance_monitors_conditions_and_result_record() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("tasks/stange_tisch.coplan"))
        .unwrap()
        .replace(
            "  Greifpunkt : FIXED : (-26, 0, 0, 90, 0, 90)\n",
            "  Greifpunkt : FIXED : (-26, 0, 0, 90, 0, 90) AND FORCE(TZ) = -10 N AND TRACK(TX)\n    TERMINATION:\n      ANSCHLAG : FORCE(TZ) < -15 N\n",
        );
    let text = text.trim_end().to_string() + "\nTERMINATION_CONDITIONS:\n  FERTIG : ANSCHLAG\n";
    let task = dir.path().join("compliant.coplan");
    std::fs::write(&task, text).unwrap();
    let out = dir.path().join("out");
    let o = coplanc(&[
        "build",
        task.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--rate",
        "10",
    ]);
    assert!(o.status.success(), "{}", stdout(&o));
    let rail = read(&out, "compliant.rail");
    for line in [
        "COMPLIANCE Greifpunkt IN FRAME Puma_1",
        "  FORCE(TZ) = -10.000000000 N",
        "  TRACK(TX)",
        "MONITOR ANSCHLAG ON Greifpunkt : FORCE(TZ) < -15 N",
        "CONDITION FERTIG : ANSCHLAG",
        "  UNTIL FERTIG REPORT FERTIG",
        "  TB OK",
        "  SI Greifpunkt_FORCE_TZ = -10.000000000 N",
    ] {
        assert!(
            rail.lines().any(|l| l == line),
            "missing `{line}` in\n{rail}"
        );
    }
    let t: Vec<&str> = rail.lines().filter(|l| l.starts_with("  T ")).collect();
    assert!(
        t[0].starts_with("  T Startposition "),
        "the object relation first: {t:?}"
    );
    assert_eq!(t.len(), 3);
}

#[test]
fn real_variables_take_the_projects_values_and_set_overrides_them() {
    let dir = tempfile::tempdir().unwrap();
    let task = stange_with_variable_z0(dir.path());
    let project = dir.path().join("coplan.toml");
    let out = dir.path().join("out");
    let build = |extra: &[&str]| {
        let mut args = vec!["build", task.to_str().unwrap(), "-o", out.to_str().unwrap()];
        args.extend_from_slice(&["--format", "json"]);
        args.extend_from_slice(extra);
        coplanc(&args)
    };
    let height = || {
        let program = verify::read_program_json(&read(&out, "stange_var.json")).unwrap();
        program.objects[0].world_from_object.translation_m[2]
    };
    std::fs::write(&project, "[variables]\nz0 = \"5 furlong\"\n").unwrap();
    let o = build(&[]);
    let text = stdout(&o);
    assert!(
        text.contains("CP7001") && text.contains("coplan.toml:2"),
        "{text}"
    );
    assert!(text.contains("not a unit"), "{text}");
    std::fs::write(
        &project,
        "[variables]\nz0 = 1\n\n[variables.stange_var]\nz0 = \"1.062 m\"\n",
    )
    .unwrap();
    let o = build(&[]);
    assert!(o.status.success(), "{}", stdout(&o));
    assert!(stdout(&o).contains("z0 = 1.062 m (from"), "{}", stdout(&o));
    assert!((height() - 1.062).abs() < 1e-9, "{}", height());
    let o = build(&["--set", "z0=1000"]);
    assert!(o.status.success(), "{}", stdout(&o));
    assert!(
        stdout(&o).contains("z0 = 1000 (from --set)"),
        "{}",
        stdout(&o)
    );
    assert!((height() - 1.0).abs() < 1e-9, "{}", height());
    let check = coplanc(&["check", task.to_str().unwrap()]);
    assert!(
        stdout(&check).contains("1.062 m from"),
        "{}",
        stdout(&check)
    );
}
