use super::object::simplify;
use super::*;
use coplan_world::Pose;

fn stange() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tasks/stange.coplan"
    ))
    .unwrap()
}

#[test]
fn set_values_replace_every_use_and_unknown_or_missing_names_are_errors() {
    let text = stange().replace(
        "(67, -356, 1062, 86, -157, 1)",
        "(67, -356, h, 86, -157, h)",
    );
    let analysis = crate::check_source(&text);
    let missing = apply_set(&text, &analysis, &[]).unwrap_err();
    assert_eq!(missing.len(), 1);
    assert_eq!(missing[0].code.code, "CP7001");
    assert!(missing[0].message.contains("`h`"));
    let unknown = apply_set(&text, &analysis, &[("h".into(), 1.0), ("k".into(), 2.0)]).unwrap_err();
    assert_eq!(unknown.len(), 1);
    assert_eq!(unknown[0].code.code, "CP7002");
    let set = apply_set(&text, &analysis, &[("h".into(), -2.5)])
        .unwrap()
        .unwrap();
    assert!(
        set.contains("(67, -356, (-2.5), 86, -157, (-2.5))"),
        "{set}"
    );
    assert_eq!(
        apply_set(&stange(), &crate::check_source(&stange()), &[]).unwrap(),
        None
    );
}

#[test]
fn grasp_entries_keep_ends_and_corners_only() {
    let p = |x: f64, rz: f64| {
        Pose::from_parts(
            nalgebra::Translation3::new(x, 0.0, 0.0),
            coplan_values::rotation_from_rpy(0.0, 0.0, rz),
        )
    };
    assert_eq!(simplify(&[p(0.0, 0.0); 5]), vec![0]);
    let line: Vec<Pose> = (0..11).map(|k| p(k as f64 * 0.1, 0.0)).collect();
    assert_eq!(simplify(&line), vec![0, 10]);
    let mut corner: Vec<Pose> = (0..6).map(|k| p(k as f64 * 0.1, 0.0)).collect();
    corner.extend((1..6).map(|k| p(0.5, k as f64 * 0.1)));
    assert_eq!(simplify(&corner), vec![0, 5, 10]);
}

#[test]
fn poses_print_without_negative_zero() {
    let q = cg_pose(&Pose::from_parts(
        nalgebra::Translation3::new(-0.0, 1.0, 0.0),
        nalgebra::UnitQuaternion::identity(),
    ));
    assert!(q.translation_m[0].is_sign_positive());
    assert_eq!(q.rpy_rad, [0.0; 3]);
}

fn project(text: &str) -> coplan_world::ProjectVariables {
    coplan_world::ProjectVariables::parse("p/coplan.toml".into(), text)
        .unwrap()
        .unwrap()
}

#[test]
fn project_values_are_converted_and_set_overrides_them() {
    let text = stange().replace(
        "(67, -356, 1062, 86, -157, 1)",
        "(67, -356, h, 86, -157, 1)",
    );
    let analysis = crate::check_source(&text);
    let vars = project("[variables]\nh = \"1.062 m\"\n[variables.other]\nh = 5\n");
    let (out, values) = apply_values(&text, &analysis, &[], Some((&vars, Some("stange")))).unwrap();
    assert!(out.unwrap().contains("(67, -356, 1062, 86, -157, 1)"));
    assert_eq!(values[0].source, "p/coplan.toml:2");
    assert_eq!(values[0].unit.as_deref(), Some("m"));
    let own = apply_values(&text, &analysis, &[], Some((&vars, Some("other")))).unwrap();
    assert!(own.0.unwrap().contains("(67, -356, 5, 86"));
    let (out, values) =
        apply_values(&text, &analysis, &[("h".into(), 7.0)], Some((&vars, None))).unwrap();
    assert!(out.unwrap().contains("(67, -356, 7, 86"));
    assert_eq!(values[0].source, "--set");
}

#[test]
fn bad_project_values_name_the_file_and_line() {
    let text = stange().replace(
        "(67, -356, 1062, 86, -157, 1)",
        "(67, -356, h, 86, -157, 1)",
    );
    let analysis = crate::check_source(&text);
    for (value, expected) in [
        ("\"high\"", "does not start with a finite number"),
        ("\"5 furlong\"", "not a unit"),
    ] {
        let vars = project(&format!("[variables]\n\nh = {value}\n"));
        let errors = apply_values(&text, &analysis, &[], Some((&vars, None))).unwrap_err();
        assert_eq!(errors[0].code.code, "CP7001");
        assert!(
            errors[0].message.contains("p/coplan.toml:3"),
            "{}",
            errors[0].message
        );
        assert!(
            errors[0].message.contains(expected),
            "{}",
            errors[0].message
        );
    }
}

#[test]
fn a_unit_of_another_dimension_is_refused() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tasks/stab_tischkante.coplan"
    ))
    .unwrap();
    let analysis = crate::check_source(&text);
    let vars = project("[variables]\nv = \"2 N\"\n");
    let errors = apply_values(&text, &analysis, &[], Some((&vars, None))).unwrap_err();
    assert!(
        errors[0].message.contains("is a force"),
        "{}",
        errors[0].message
    );
    let vars = project("[variables]\nv = \"5 mm/s\"\n");
    let (out, _) = apply_values(&text, &analysis, &[], Some((&vars, None))).unwrap();
    assert!(out.unwrap().contains("SPEED(TY) = 0.5 cm/s"));
}

#[test]
fn an_unplannable_task_is_not_built() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tasks/bolzen_einsetzen.coplan"
    ))
    .unwrap();
    let out = build_source(
        &text,
        None,
        &CellSearchPath::new(),
        &BuildOptions::default(),
        &AtomicBool::new(false),
    );
    let failure = out.unwrap_err();
    assert!(!failure.diagnostics.is_empty());
}

#[test]
fn codes_are_in_their_bands() {
    for c in CODES {
        assert!(c.code.code.starts_with("CP6") || c.code.code.starts_with("CP7"));
    }
}

#[test]
fn a_time_scaling_grid_beyond_its_bound_is_refused() {
    let mut problem = ScalingProblem {
        name: "x".into(),
        path: Vec::new(),
        limits: Default::default(),
        constraints: Default::default(),
        options: Default::default(),
    };
    problem.options.min_grid_segments = MAX_GRID_SEGMENTS;
    assert!(timing::check_grid(&problem, Span::empty(0)).is_ok());
    problem.options.min_grid_segments = MAX_GRID_SEGMENTS + 1;
    let d = timing::check_grid(&problem, Span::empty(0)).unwrap_err();
    assert_eq!(d[0].code.code, "CP6006");
}

#[test]
fn the_progress_callback_sees_the_phases_in_order() {
    let seen = std::cell::RefCell::new(Vec::new());
    let cancel = AtomicBool::new(false);
    let control = RunControl {
        cancel: &cancel,
        progress: &|p| seen.borrow_mut().push(p),
    };
    let options = BuildOptions {
        rate_hz: 50.0,
        ..BuildOptions::default()
    };
    build_source_with(&stange(), None, &CellSearchPath::new(), &options, control)
        .unwrap_or_else(|f| panic!("{:?}", f.diagnostics));
    assert_eq!(
        seen.into_inner(),
        [
            Phase::Planning,
            Phase::Simplifying,
            Phase::SolvingJoints,
            Phase::TimeScaling,
            Phase::Writing
        ]
    );
}
