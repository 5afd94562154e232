//! Issue 9 (the closed loop itself is tested through the library in
//! `execute/tests/closed_loop.rs`): the youBot executes the primitives learned from identified demonstrations (no
//! ground truth on the path) — the nut's PickUpNut, Screw, Unscrew, PutDownNut and the wheel's
//! PickUpTire, Hang, Unhang, PutDownTire — in the default scene and in seeded perturbations of
//! it (hub moved and turned, a box beside it), the plan main1 and the taught command, and the
//! physics' predicates decide each one; `slhap report` runs it all and writes the page.

use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_slhap")).args(args).output().expect("run slhap")
}

#[test]
fn validate_refuses_bad_arguments() {
    let out = run(&["validate", "--perturb", "5000"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--perturb 5000"));
    let out = run(&["validate", "--perturb", "3", "--scenes", "1,4"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--scenes 4: expected scene indices from 0 to --perturb (3)"));
    let out = run(&["pipeline", "--perturb", "5000", "--out", env!("CARGO_TARGET_TMPDIR")]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--perturb 5000: expected at most 1000"));
    let out = run(&["validate", "--scene", "/nonexistent/scene.toml"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/scene.toml"));
}

#[test]
fn the_pipeline_runs_from_demonstrations_to_execution_and_its_report_opens() {
    let out_dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("report");
    let _ = std::fs::remove_dir_all(&out_dir);
    // `slhap report` runs the pipeline's stages (the same code as `slhap pipeline`) and draws
    // every figure; its execution stage on 5 scenes, not the standard run's 10 (2026-12-25: 80
    // of 80 primitives succeeded in those 10), to keep the test command under 20 minutes.
    let out = run(&["report", "--users", "2", "--perturb", "4", "--out", out_dir.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "slhap report: {}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON output");
    let stages: Vec<&str> = v["stages"].as_array().unwrap().iter().map(|s| s[0].as_str().unwrap()).collect();
    assert_eq!(
        stages,
        ["initial state", "demonstrations", "hierarchy", "identification", "TSR planning", "execution", "relevance", "figures"]
    );
    // Execution in the default scene and its perturbations, from identified trajectories.
    assert_eq!(v["command"]["results"].as_array().unwrap().len(), 6);
    assert!(out_dir.join("execution/add_three_nuts.mcap").exists());
    let main1 = v["main1"]["results"].as_array().unwrap();
    assert_eq!(main1.len() + v["main1"]["skipped"].as_array().unwrap().len(), 14);
    assert!(main1.len() >= 7, "{}", v["main1"]);
    // main1 is executed as the hierarchy learned from user 1's narration expands it, and recorded.
    assert!(
        v["main1"]["narration"].as_array().unwrap().iter().any(|s| s["text"] == "starting task add nut (nut 1, table, left hub stud 1)")
    );
    assert!(out_dir.join("execution/main1.mcap").exists());
    assert!(v["main1"]["recorded_states"].as_u64().unwrap() > 100, "{}", v["main1"]["recorded_states"]);
    let runs = v["execution_runs"].as_array().unwrap();
    assert_eq!(runs.len(), 5);
    for s in v["execution"].as_array().unwrap() {
        let (ok, n) = (s["successes"].as_u64().unwrap(), s["scheduled"].as_u64().unwrap());
        assert!(n >= 1 && ok * 4 >= n * 3, "{}: {ok}/{n}", s["primitive"]);
    }

    // The page: every figure it shows and every recording it links exists, each SVG parses
    // as XML with an <svg> root and each PNG decodes to a non-empty image.
    let page = std::fs::read_to_string(out_dir.join("index.html")).expect("index.html");
    // The per-primitive table of the 5 scenes, with each rate's 95 % Wilson interval.
    assert!(page.contains("95 % Wilson interval") && page.contains("PutDownTire"), "the page has no per-primitive table");
    let figures = v["figures"].as_array().unwrap();
    let names: Vec<&str> = figures.iter().map(|f| f["file"].as_str().unwrap()).collect();
    for expected in [
        "scene.png",
        "signal.svg",
        "variants.svg",
        "motifs_Screw.svg",
        "tsr_Unhang.svg",
        "tsr_Screw.svg",
        "relevance_ndcg.svg",
        "relevance_grid.svg",
        "study_fig3.svg",
        "noise.svg",
    ] {
        assert!(names.iter().any(|n| n.ends_with(expected)), "no {expected} among {names:?}");
    }
    assert!(names.iter().any(|n| n.ends_with("main1_htn.svg")), "{names:?}");
    let mut targets: Vec<String> = Vec::new();
    for attr in ["src=\"", "href=\""] {
        for part in page.split(attr).skip(1) {
            targets.push(part.split('"').next().unwrap().to_string());
        }
    }
    for n in &names {
        assert!(targets.iter().any(|t| t == n), "the page does not show {n}");
    }
    assert!(targets.iter().any(|t| t == "execution/add_three_nuts.mcap"), "the page does not link the execution");
    assert!(targets.iter().filter(|t| t.starts_with("dataset/") && t.ends_with(".mcap")).count() >= 8);
    for t in &targets {
        let path = out_dir.join(t);
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        if t.ends_with(".svg") {
            let text = String::from_utf8(bytes).expect("UTF-8 SVG");
            let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{t}: not valid XML: {e}"));
            assert_eq!(doc.root_element().tag_name().name(), "svg", "{t}");
            assert!(doc.descendants().count() > 20, "{t}: an almost empty SVG");
        } else if t.ends_with(".png") {
            let mut reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap_or_else(|e| panic!("{t}: {e}"));
            let mut buf = vec![0; reader.output_buffer_size().unwrap()];
            let info = reader.next_frame(&mut buf).unwrap_or_else(|e| panic!("{t}: {e}"));
            assert!(info.width >= 320 && info.height >= 240, "{t}: {}x{}", info.width, info.height);
            assert!(buf.iter().any(|&b| b != buf[0]), "{t}: a blank image");
        } else if t.ends_with(".mcap") {
            assert!(bytes.starts_with(b"\x89MCAP0\r\n"), "{t}: not an MCAP file");
        }
    }
}

#[test]
fn add_three_nuts_to_the_right_hub_is_executed_and_recorded() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("validation_record");
    let _ = std::fs::remove_dir_all(&dir);
    let out = run(&["validate", "--command", "3", "--record", dir.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "slhap validate: {}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON output");
    let commands = v["commands"].as_array().unwrap();
    assert_eq!(commands.len(), 3);
    for c in commands {
        // Six primitives: pick up a nut and screw it on, for each stud of the right hub.
        let calls: Vec<&str> = c["results"].as_array().unwrap().iter().map(|r| r["call"].as_str().unwrap()).collect();
        assert_eq!(calls.len(), 6, "{calls:?}");
        for (k, stud) in [(1, "right hub stud 1"), (3, "right hub stud 2"), (5, "right hub stud 3")] {
            assert!(calls[k].starts_with("Screw(") && calls[k].ends_with(&format!("{stud})")), "{calls:?}");
        }
        assert_eq!(c["studs"], 3);
        // The robot narrates each task and primitive as it starts: 1 + 3 × (1 + 2) lines.
        assert_eq!(c["narration"].as_array().unwrap().len(), 10);
    }
    let full = commands.iter().filter(|c| c["seated"].as_array().unwrap().len() == 3).count();
    assert!(full >= 2, "all three nuts seated in only {full} of 3 seeds");

    // The episode opens with the recorder's reader; its /tf youBot links agree with the
    // forward kinematics of its /youbot/joint_states at every recorded step, and its last
    // frame has the nuts on the studs the physics judged seated.
    let scene = slhap_sim::Scene::default_scene().unwrap();
    let world = slhap_sim::World::new(&scene).unwrap();
    let model = &world.youbot().unwrap().model;
    let file = dir.join("add_three_nuts_seed0.mcap");
    let ep = slhap_recorder::read_episode(&file).expect("episode reads back");
    let d = &ep.recording.demonstration;
    assert_eq!(d.narration.len(), 10);
    assert!(
        d.frames.len() > 1000 && d.frames.len() == d.joint_states.len(),
        "{} frames, {} joint states",
        d.frames.len(),
        d.joint_states.len()
    );
    let links: Vec<(usize, usize)> = d.frame_names.iter().enumerate().filter_map(|(i, n)| model.tree.link(n).map(|t| (i, t))).collect();
    assert!(links.len() >= 10, "{:?}", d.frame_names);
    let mut worst: f64 = 0.0;
    for (f, j) in d.frames.iter().zip(&d.joint_states) {
        assert!((f.time - j.time).abs() < 1e-9);
        let q = &j.positions;
        let base = slhap_sim::robot::BasePose::new(q[7], q[8], q[9]);
        let fk = model.link_poses(&base, &[q[0], q[1], q[2], q[3], q[4]], [q[5], q[6]]);
        for (i, t) in &links {
            let p = f.poses[*i].expect("every frame is tracked");
            worst = worst.max((p.translation.vector - fk[*t].translation.vector).norm());
        }
    }
    println!("worst /tf link vs joint-state FK: {:.3} mm over {} steps", worst * 1e3, d.frames.len());
    assert!(worst < 1e-3, "worst /tf link vs joint-state FK: {:.3} mm", worst * 1e3);
    let c0 = &commands[0];
    let last = d.frames.last().unwrap();
    for stud in c0["seated"].as_array().unwrap() {
        let s = world.object_pose(world.id(stud.as_str().unwrap()).unwrap());
        let near = (0..d.frame_names.len()).filter(|i| d.frame_names[*i].starts_with("nut ")).any(|i| {
            let p = last.poses[i].unwrap();
            (p.translation.vector.xy() - s.translation.vector.xy()).norm() < 1.5e-3
        });
        assert!(near, "no recorded nut on {stud} in the last frame");
    }
}

#[test]
fn main1_is_executed_by_the_youbot_through_the_hung_wheel() {
    // The youBot picks the wheel up by its knob, hangs it on the left hub with the Hang chain
    // learned from identified demonstrations, screws a nut on through the wheel and off again,
    // puts it down, unhangs the wheel, does the same on the right hub and puts the wheel back
    // on the table: main1 end to end, each primitive judged by the physics.
    // Planner seeds 0 and 1 on the default dataset, seeds the executor was tuned on (2026-12-25:
    // seeds 0-2 all 14 of 14): the closing notes report main1 on held-out demonstration seeds,
    // each from its own dataset. Two seeds, not three, keep the test command under 20 minutes.
    let out = run(&["validate", "--main1", "2", "--json"]);
    assert!(out.status.success(), "slhap validate: {}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON output");
    let plans = v["main1"].as_array().unwrap();
    assert_eq!(plans.len(), 2);
    let first = [
        "PickUpTire(tire, table)",
        "Hang(tire, left hub)",
        "PickUpNut(nut 1, table)",
        "Screw(nut 1, left hub stud 1)",
        "Unscrew(nut 1, left hub stud 1)",
        "PutDownNut(nut 1, table)",
        "Unhang(tire, left hub)",
    ];
    for r in plans {
        let results = r["results"].as_array().unwrap();
        assert!(results.len() >= first.len(), "{r}");
        for (x, call) in results.iter().zip(first) {
            assert_eq!(x["call"], call);
            assert_eq!(x["success"], true, "{x}");
        }
        assert!(results[1]["detail"].as_str().unwrap().contains("3 of 3 studs through holes"), "{}", results[1]);
        assert!(results[3]["detail"].as_str().unwrap().contains("above the wheel"), "{}", results[3]);
    }
    // The learned hierarchy drives it: the robot announces each learned task as it starts.
    let said: Vec<&str> = plans[0]["narration"].as_array().unwrap().iter().map(|s| s["text"].as_str().unwrap()).collect();
    for task in ["put on tire (tire, table, left hub)", "add nut (nut 1, table, left hub stud 1)", "move tire (tire, left hub, right hub)"]
    {
        assert!(said.contains(&format!("starting task {task}").as_str()), "no `{task}` in {said:?}");
    }
    // Every primitive is judged and logged; a failure carries its class.
    for r in plans {
        let results = r["results"].as_array().unwrap();
        assert_eq!(results.len() + r["skipped"].as_array().unwrap().len(), 14);
        for x in results {
            assert!(!x["predicate"].as_str().unwrap().is_empty(), "{x}");
            assert_eq!(x["success"].as_bool().unwrap(), x["failure"].is_null(), "{x}");
        }
    }
    let whole = plans.iter().filter(|r| r["results"].as_array().unwrap().iter().filter(|x| x["success"] == true).count() == 14).count();
    println!("main1 end to end in {whole} of 2 planner seeds");
    assert_eq!(whole, 2, "main1 end to end in only {whole} of 2 planner seeds");
}
