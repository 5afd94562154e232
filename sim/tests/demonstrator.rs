//! The synthetic demonstrator performs plans in the physics: every
//! primitive's predicate holds (or the run fails), the record is
//! deterministic per seed, bad plans are refused with the step named, and
//! no recorded frame shows parts interpenetrating.

use slhap_sim::Scene;
use slhap_sim::demonstration::{
    DemoConfig, DemoError, Demonstration, NarrationTruth, NoiseParams, UserStyle, deepest_interpenetration, demonstrate,
};
use slhap_sim::task::{Plan, PlanError, parse_narration};

fn run(plan: &str, user: usize, seed: u64, noise: NoiseParams) -> Result<Demonstration, DemoError> {
    let scene = Scene::default_scene().unwrap();
    let plan = Plan::builtin(plan).unwrap();
    let cfg = DemoConfig { noise, ..DemoConfig::default() };
    demonstrate(&scene, &plan, &UserStyle::draw(seed, user), &format!("user {}", user + 1), seed ^ user as u64, &cfg, None)
}

#[test]
fn main1_is_demonstrated_with_narration_and_ground_truth() {
    let d = run("main1", 0, 11, NoiseParams::default()).expect("demonstration");
    let scene = Scene::default_scene().unwrap();
    assert_eq!(d.ground_truth.len(), 14);
    assert_eq!(d.narration.len(), 14);
    let names = scene.names_and_kinds();
    let mut prev_end = 0.0;
    for (span, utt) in d.ground_truth.iter().zip(&d.narration) {
        assert_eq!(span.call, utt.call);
        assert_eq!(span.narration, NarrationTruth::Spoken);
        assert_eq!(parse_narration(&utt.text, &names).unwrap(), span.call, "{}", utt.text);
        assert!(span.transition_start >= prev_end && span.transition_start < span.start && span.start < span.end, "{span:?}");
        assert!(
            span.essential[0] >= span.start - 1e-9 && span.essential[1] <= span.end + 1e-9 && span.essential[0] < span.essential[1],
            "{span:?}"
        );
        assert!(span.start_band[0] <= span.start && span.start <= span.start_band[1]);
        prev_end = span.end;
    }
    // Utterances in plan order, one at a time, all within the recording.
    for w in d.narration.windows(2) {
        assert!(w[1].onset >= w[0].onset + w[0].duration, "{:?} overlaps {:?}", w[0], w[1]);
    }
    let last = d.narration.last().unwrap();
    assert!(last.onset + last.duration <= d.frames.last().unwrap().time);
    // 100 Hz with ~1 % dropped frames.
    let expected = d.duration() * 100.0;
    assert!(d.frames.len() as f64 > 0.97 * expected && (d.frames.len() as f64) < expected + 1.5);
    assert_eq!(d.frame_names[0], "hand");
}

#[test]
fn same_seed_same_record_other_seed_other_record() {
    let a = run("nut", 2, 5, NoiseParams::default()).unwrap();
    let b = run("nut", 2, 5, NoiseParams::default()).unwrap();
    let c = run("nut", 2, 6, NoiseParams::default()).unwrap();
    assert_eq!(a, b);
    assert_ne!(a.frames, c.frames);
}

#[test]
fn plans_with_failing_preconditions_are_refused_naming_the_step() {
    let scene = Scene::default_scene().unwrap();
    let bad = r#"
name = "pick a nut that is on a stud under the wheel"
[initial]
hung = [{ tire = "tire", hub = "left hub" }]
seated = [{ nut = "nut 1", stud = "left hub stud 2" }]
[[step]]
primitive = "PickUpNut"
target = "nut 2"
reference = "table"
[[step]]
primitive = "PutDownNut"
target = "nut 2"
reference = "table"
[[step]]
primitive = "PickUpNut"
target = "nut 1"
reference = "table"
"#;
    let plan = Plan::from_text(bad, "bad.toml").unwrap();
    let err = plan.check(&scene).unwrap_err();
    let msg = err.to_string();
    println!("{msg}");
    assert!(matches!(err, PlanError::Precondition { ref error, .. } if error.step == 3));
    assert!(msg.contains("left hub stud 2"));
    let occupied = r#"
name = "hang on an occupied hub"
[initial]
seated = [{ nut = "nut 1", stud = "left hub stud 2" }]
[[step]]
primitive = "PUT"
target = "tire"
reference = "table"
[[step]]
primitive = "Hang"
target = "tire"
reference = "left hub"
"#;
    let err = Plan::from_text(occupied, "occupied.toml").unwrap().check(&scene).unwrap_err().to_string();
    println!("{err}");
    assert!(err.contains("step 2") && err.contains("occupied") && err.contains("nut 1"));
    let unknown = "name = \"x\"\n[[step]]\nprimitive = \"Juggle\"\ntarget = \"tire\"\nreference = \"table\"\n";
    assert!(Plan::from_text(unknown, "u.toml").unwrap_err().to_string().contains("unknown primitive `Juggle`"));
}

#[test]
fn no_recorded_frame_interpenetrates() {
    let scene = Scene::default_scene().unwrap();
    let clean = NoiseParams::none(100.0);
    for (plan, user) in [("main1", 3), ("main2", 4)] {
        let d = run(plan, user, 21, clean).unwrap();
        let w = deepest_interpenetration(&d, &scene).unwrap();
        println!("{plan}, user {user}: {} frames, deepest interpenetration {:.3} mm ({})", w.frames, w.depth * 1e3, w.what);
        assert!(w.depth < 0.001, "{w:?}");
    }
}

#[test]
fn move_demonstrations_reach_their_goals() {
    use slhap_sim::demonstration::{ARM_GOAL, BASE_GOAL, MoveExperiment, SnapshotPhase, demonstrate_moves};
    let scene = Scene::builtin("work_arena").unwrap();
    let clean = NoiseParams { position_sd: 0.0, rotation_sd: 0.0, ..NoiseParams::default() };
    for e in MoveExperiment::ALL {
        let d = demonstrate_moves(&scene, e, 3, 9, &clean).unwrap();
        assert_eq!(d.snapshots.len(), 6, "{}", e.name());
        for s in d.snapshots.iter().filter(|s| s.phase == SnapshotPhase::End) {
            let f = |k: &str| s.features[k].unwrap();
            match e {
                MoveExperiment::BaseAbsolute => assert!((f("base_link_x") - BASE_GOAL[0]).hypot(f("base_link_y") - BASE_GOAL[1]) < 0.04),
                MoveExperiment::ArmAbsolute => assert!((0..5).all(|i| (f(&format!("arm_joint_{}", i + 1)) - ARM_GOAL[i]).abs() < 0.05)),
                MoveExperiment::BaseRelative => {
                    let d = (f("base_link_x") - f("cube_x")).hypot(f("base_link_y") - f("cube_y"));
                    assert!((d - 0.52).abs() < 0.04, "{d}");
                }
                MoveExperiment::ArmRelative => {
                    // The palm hovers over the cube.
                    let d = (f("gripper_palm_link_x") - f("cube_x")).hypot(f("gripper_palm_link_y") - f("cube_y"));
                    assert!(d < 0.02, "{d}");
                }
            }
            for k in ["arm_joint_1", "base_link_ow", "platform_c_z", "gripper_finger_link_l_x", "block_oz"] {
                assert!(s.features.contains_key(k), "missing {k}");
            }
        }
    }
}

/// Issue 14 acceptance 3: narration is concurrent (some onsets fall inside
/// cores, some before the transition starts), and occlusion gaps and
/// outliers occur at their configured rates, measured from the recorded
/// frames alone.
#[test]
fn narration_is_concurrent_and_the_tracker_fails_at_its_rates() {
    let noise = NoiseParams { occlusions_per_minute: 4.0, outlier_probability: 0.002, ..NoiseParams::default() };
    let (mut inside, mut before, mut total) = (0, 0, 0);
    let (mut marker_minutes, mut gaps, mut frames_seen, mut jumps, mut dropped, mut expected_frames) = (0.0, 0, 0usize, 0, 0.0, 0.0);
    for user in 0..6 {
        let d = run("main1", user, 40 + user as u64, noise).expect("demonstration");
        for (span, utt) in d.ground_truth.iter().zip(&d.narration) {
            total += 1;
            inside += usize::from(utt.onset > span.start && utt.onset < span.end);
            before += usize::from(utt.onset < span.transition_start);
        }
        let markers = d.frame_names.len();
        marker_minutes += markers as f64 * d.duration() / 60.0;
        expected_frames += d.duration() * noise.rate_hz + 1.0;
        dropped += d.duration() * noise.rate_hz + 1.0 - d.frames.len() as f64;
        for k in 0..markers {
            // Gaps: runs of frames where this marker is missing while another is tracked.
            let mut open = false;
            for f in &d.frames {
                let missing = f.poses[k].is_none() && f.poses.iter().any(|p| p.is_some());
                gaps += usize::from(missing && !open);
                open = missing;
            }
            // Outliers: a sample over 15 mm off the line between its neighbours 10 ms away,
            // further off than either neighbour is from its own (a jump also pulls its
            // neighbours' lines half as far).
            let dev: Vec<Option<f64>> = d
                .frames
                .windows(3)
                .map(|w| {
                    let (Some(a), Some(b), Some(c)) = (w[0].poses[k], w[1].poses[k], w[2].poses[k]) else { return None };
                    (w[2].time - w[0].time <= 0.021)
                        .then(|| (b.translation.vector - (a.translation.vector + c.translation.vector) / 2.0).norm())
                })
                .collect();
            frames_seen += dev.iter().flatten().count();
            for i in 0..dev.len() {
                let Some(x) = dev[i] else { continue };
                let around = [i.checked_sub(1).and_then(|j| dev[j]), dev.get(i + 1).copied().flatten()];
                jumps += usize::from(x > 0.015 && around.iter().all(|n| n.is_none_or(|n| x > n)));
            }
        }
    }
    let gap_rate = gaps as f64 / marker_minutes;
    let outlier_rate = jumps as f64 / frames_seen as f64;
    println!(
        "onsets inside cores {inside}/{total}, before the transition {before}/{total}; \
         {gap_rate:.2} gaps per marker-minute (configured 4), outliers {outlier_rate:.5} per marker-frame (configured 0.002), \
         {:.2} % frames dropped (configured 1 %)",
        100.0 * dropped / expected_frames
    );
    assert!(inside >= total / 10 && before >= total / 20, "inside {inside}, before {before} of {total}");
    assert!(inside + before < total, "some onsets fall in the transition");
    assert!((3.3..=4.7).contains(&gap_rate), "{gap_rate}");
    assert!((0.0014..=0.0026).contains(&outlier_rate), "{outlier_rate}");
    assert!((0.005..0.015).contains(&(dropped / expected_frames)));
}

#[test]
fn a_stop_mid_motion_is_reported_as_a_stop_not_as_a_failed_primitive() {
    // Issue 16, item 9: Ctrl-C sets the flag while a motion is under way; whatever the cut
    // motion leaves undone must come back as `Stopped`, never as a demonstration failure.
    let scene = Scene::default_scene().unwrap();
    let plan = Plan::builtin("main1").unwrap();
    let cfg = DemoConfig::default();
    for delay_ms in [15u64, 40, 80, 130, 200, 280] {
        let flag = std::sync::atomic::AtomicBool::new(false);
        let out = std::thread::scope(|s| {
            s.spawn(|| {
                std::thread::sleep(std::time::Duration::from_millis(delay_ms));
                flag.store(true, std::sync::atomic::Ordering::Relaxed);
            });
            demonstrate(&scene, &plan, &UserStyle::draw(4, 0), "user 1", 4, &cfg, Some(&flag))
        });
        match out {
            Err(DemoError::Stopped(partial)) => {
                // Only completed primitives are in the ground truth, each before the stop.
                assert!(partial.ground_truth.len() < plan.steps.len());
                assert!(partial.ground_truth.iter().all(|g| g.end <= partial.duration() + 1e-9));
            }
            Ok(d) => assert_eq!(d.ground_truth.len(), plan.steps.len()),
            Err(e) => panic!("stopped after {delay_ms} ms: reported as {e}"),
        }
    }
}
