//! The closed loop through the library's one entry point: the youBot executes the primitives
//! learned from identified demonstrations (no ground truth on the path) — the nut's PickUpNut,
//! Screw, Unscrew, PutDownNut and the wheel's PickUpTire, Hang, Unhang, PutDownTire — in the
//! default scene and in seeded perturbations of it (hub moved and turned, a box beside it),
//! and the physics' predicates decide each one.

use slhap_execute::validate::{ValidateSpec, validate};
use slhap_sim::Scene;
use slhap_sim::demonstration::DemoConfig;
use slhap_sim::perception::PerceptionParams;

/// User 1 of the default dataset (seed 1), written to a folder named for `test` and read back as
/// a user of the files would.
fn user1(test: &str) -> slhap_sim::demonstration::UserRecordings {
    let dir = std::env::temp_dir().join(format!("slhap-execute-{test}-{}", std::process::id()));
    slhap_recorder::generate_default(1, 1, &DemoConfig::default(), &dir, None, &slhap_sim::progress::quiet).unwrap();
    let users = slhap_recorder::load_users_at(std::slice::from_ref(&dir)).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    users.into_iter().next().unwrap()
}

#[test]
fn the_youbot_executes_the_learned_nut_and_wheel_primitives_in_perturbed_scenes() {
    let user = user1("closed-loop");
    let scene = Scene::default_scene().unwrap();
    let spec = ValidateSpec { perturb: 3, seed: 1, ..ValidateSpec::default() };
    let report = validate(&scene, &user, &spec, &slhap_sim::progress::quiet).unwrap();
    assert_eq!(report.scenes, 4);
    // Learned from identified intervals, not from ground truth: all eight primitives, the
    // pick-ups' and put-downs' heights from the user's occurrences of them.
    assert_eq!(report.learned.len(), 8);
    for l in &report.learned {
        assert!(l.source.contains("identified"), "{}", l.source);
        assert!(!l.handling.occurrences.is_empty() && l.handling.occurrences.iter().all(|o| o.source.contains("identified")), "{l:?}");
        let h = &l.handling.chosen;
        let positive = |v: Option<f64>| v.is_some_and(|v| v > 0.005 && v < 0.5);
        let name = &l.call[..l.call.find('(').unwrap_or(0)];
        assert_eq!(l.handling.goal.is_some(), name.starts_with("PutDown"), "{l:?}");
        match name {
            "PickUpNut" | "PickUpTire" => {
                assert!(positive(h.hold) && positive(h.approach) && positive(h.lift) && h.retreat.is_none(), "{l:?}")
            }
            "PutDownNut" | "PutDownTire" => {
                assert!(h.hold.is_none() && positive(h.descent) && positive(h.retreat) && h.release.is_some(), "{l:?}");
                // The goal region is where the demonstrations left the object on the table: a
                // box on its 0.1 m high top (the table's origin is on the floor), a centimetre
                // thick at most, within the 0.40 x 0.60 m top (the table's origin at its middle).
                let g = l.handling.goal.as_ref().unwrap_or_else(|| panic!("no goal region: {l:?}"));
                let [z0, z1] = g.bw.axes[2];
                assert!(z0 > 0.095 && z1 < 0.3 && z1 - z0 < 0.01, "{g:?}");
                assert!(g.bw.axes[..2].iter().zip([0.20, 0.30]).all(|([lo, hi], half)| -half <= *lo && *hi <= half), "{g:?}");
            }
            "Screw" | "Hang" => assert!(positive(h.retreat) && h.approach.is_none() && l.passage.is_some(), "{l:?}"),
            _ => assert!(positive(h.hold) && positive(h.approach) && h.retreat.is_none() && l.passage.is_some(), "{l:?}"),
        }
    }
    assert_eq!(report.runs.len(), 4);
    // Scene 0 is the unperturbed mockup; the others really moved the hub.
    assert_eq!(report.runs[0].perturbation.hub_shift, 0.0);
    assert!(report.runs[1..].iter().any(|r| r.perturbation.hub_shift.abs() > 0.01));
    for r in &report.runs {
        for x in &r.results {
            // Every primitive is judged by a named predicate; a failure carries its class.
            assert!(!x.predicate.is_empty());
            assert_eq!(x.success, x.failure.is_none(), "{x:?}");
        }
    }
    // The unperturbed scene: all eight primitives succeed, the nut seated within 1 mm of the
    // stud's axis (the predicate's own tolerance) and back on the table, the wheel hung on the
    // hub's three studs and back on the table.
    let first: Vec<bool> = report.runs[0].results.iter().map(|x| x.success).collect();
    assert_eq!(first, vec![true; 8], "{:?}", report.runs[0]);
    let names: Vec<&str> = report.summary.iter().map(|s| s.primitive.as_str()).collect();
    assert_eq!(names, ["PickUpNut", "Screw", "Unscrew", "PutDownNut", "PickUpTire", "Hang", "Unhang", "PutDownTire"]);
    for s in &report.summary {
        assert!(s.attempted >= 1 && s.successes * 4 >= s.attempted * 3, "{}: {}/{}", s.primitive, s.successes, s.attempted);
    }
    // The report serialises for the command line's --json and for Python.
    let json = serde_json::to_value(&report).unwrap();
    assert_eq!(json["scenes"], 4);

    // A sensor with a 2 mm calibration bias per rigid body (sd per axis, seven times the
    // default): the nut is still seated, or the primitive fails with a class; nothing panics
    // and nothing is an error of the run.
    let biased = PerceptionParams { bias_sd: 0.002, ..PerceptionParams::default() };
    let spec = ValidateSpec { perturb: 1, seed: 1, perception: biased, ..ValidateSpec::default() };
    let report = validate(&scene, &user, &spec, &slhap_sim::progress::quiet).expect("a biased sensor is no error");
    assert_eq!(report.runs.len(), 2);
    for x in report.runs.iter().flat_map(|r| &r.results) {
        assert!(x.success || x.failure.is_some(), "{x:?}");
        if !x.success {
            assert!(!x.detail.is_empty(), "{x:?}");
        }
    }
    let screws = report.summary.iter().find(|s| s.primitive == "Screw").unwrap();
    // The biased sensor reached the insertion: a Screw was planned and run, not only skipped.
    assert!(screws.attempted >= 1, "{screws:?}");
    println!("with a 2 mm bias: Screw {} of {} scheduled", screws.successes, screws.scheduled);
}

#[test]
fn a_demonstration_pushed_into_the_stud_gives_way_to_the_next_occurrence() {
    use slhap_execute::skill::{Source, occurrences};
    use slhap_sim::task::Primitive;
    let user = user1("unusable");
    let mut cases = occurrences(&user, &[Primitive::Screw], Source::Identified).unwrap();
    assert!(cases[0].len() >= 2, "{} occurrences of Screw", cases[0].len());
    let first = cases[0][0].source.clone();
    // The selected occurrence's seated pose 10 mm down the stud: inside the hub.
    let bad = &mut cases[0][0];
    let last = bad.trajectory.len() - 1;
    bad.trajectory[last].translation.vector.z -= 0.010;
    let skills = slhap_execute::scenario::learn_skills(&cases).unwrap();
    assert!(!skills[0].source.starts_with(&first), "{}", skills[0].source);
    assert!(cases[0][1..].iter().any(|c| skills[0].source.starts_with(&c.source)), "{}", skills[0].source);
    // With every occurrence unusable the error names the first and counts the others.
    for c in cases[0].iter_mut() {
        let last = c.trajectory.len() - 1;
        c.trajectory[last].translation.vector.z -= 0.010;
    }
    let err = slhap_execute::scenario::learn_skills(&cases).err().expect("no occurrence is usable").to_string();
    assert!(err.contains("inside") && err.contains("other occurrences"), "{err}");
}

#[test]
fn a_scene_without_a_robot_is_refused_with_its_name() {
    let scene = Scene::builtin("work_arena").unwrap();
    let mut scene = scene;
    scene.robot = None;
    let user = slhap_sim::demonstration::UserRecordings { user: "nobody".into(), demos: Vec::new(), labels: Vec::new() };
    let err = validate(&scene, &user, &ValidateSpec::default(), &slhap_sim::progress::quiet).err().expect("refused");
    assert!(err.to_string().contains("no robot"), "{err}");
    assert!(err.to_string().contains(&scene.name), "{err}");
}
