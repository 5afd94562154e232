//! Issue 5 acceptance on the demonstrator's recordings: TSRs learned from
//! one identified demonstration per passage primitive; Table 1 (with an
//! iteration budget instead of wall-clock time, so the outcome is the same
//! on a loaded machine; every row with the same step, issue 19): unconstrained
//! RRT-Connect and bridge sampling fail, CBiRRT with pose and guiding TSRs
//! solves every trial, the ablation rows are there and described, every solved path
//! re-checks every 0.2 mm / 0.5° with no penetration over 0.1 mm; the TSRs
//! carry over to a moved hub with an obstacle beside it; a colliding
//! demonstration is refused naming the pose.

use slhap_recorder::read::read_recording;
use slhap_recorder::write::write_demonstration;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn slhap(args: &[&str]) -> (String, String, bool) {
    let out = Command::new(env!("CARGO_BIN_EXE_slhap")).args(args).output().expect("run slhap");
    (String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned(), out.status.success())
}

/// One user's recordings, generated once per test process (half a second): the tests run on
/// parallel threads, so the first caller generates and the others wait; a runner that starts
/// each test in its own process (cargo nextest) gives each its own folder.
fn user1() -> PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("tsr_user1-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        let (_, err, ok) =
            slhap(&["generate", "--plan", "main1,main2,nut,tire", "--users", "1", "--seed", "1", "--out", d.to_str().unwrap()]);
        assert!(ok, "{err}");
        d
    })
    .clone()
}

fn cells(args: &[&str]) -> Vec<serde_json::Value> {
    let (out, err, ok) = slhap(args);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    v["cells"].as_array().unwrap().clone()
}

#[test]
fn learned_tsrs_make_the_passages_plannable() {
    let d = user1();
    let c = cells(&["plan-bench", d.to_str().unwrap(), "--trials", "3", "--max-iterations", "1000", "--time-limit", "300", "--json"]);
    let get = |p: &str, v: &str| c.iter().find(|x| x["primitive"] == p && x["variant"] == v).unwrap_or_else(|| panic!("{p} {v}")).clone();
    // Each row's description, as issue 19 asks: one step for all, and the three choices.
    let rows = [
        ("RRT-Connect", "uniform", "none", false, false),
        ("bridge sampling", "bridge", "none", false, false),
        ("CBiRRT guiding", "uniform", "guiding", true, false),
        ("CBiRRT pose+guiding", "uniform", "pose-and-guiding", true, false),
        ("RRT-Connect waypoints", "uniform", "none", true, true),
        ("CBiRRT guiding 1 leg", "uniform", "guiding", false, true),
        ("CBiRRT pose+guid. 1 leg", "uniform", "pose-and-guiding", false, true),
    ];
    assert_eq!(c.len(), 4 * rows.len());
    for p in ["Unhang", "Hang", "Unscrew", "Screw"] {
        let s = |v: &str| get(p, v)["successes"].as_u64().unwrap();
        for (v, sampler, constraints, waypoints, ablation) in rows {
            let x = get(p, v);
            assert_eq!(x["step"]["fixed"], 0.05, "{p} {v}: every row steps 0.05");
            assert_eq!((x["sampler"].as_str(), x["constraints"].as_str()), (Some(sampler), Some(constraints)), "{p} {v}");
            assert_eq!((x["waypoints"].as_bool(), x["ablation"].as_bool()), (Some(waypoints), Some(ablation)), "{p} {v}");
            // A solved path that failed the fine re-check would be listed as "Solved but ... deep".
            let outcomes = x["outcomes"].as_array().unwrap();
            assert!(outcomes.iter().all(|o| !o[0].as_str().unwrap().contains("deep")), "{p} {v}: {outcomes:?}");
            assert!(x["worst_recheck_depth"].as_f64().unwrap() <= 0.0001);
        }
        println!(
            "{p:<8} RRT {}/3, bridge {}/3, guiding {}/3, pose+guiding {}/3 (median {:.0} iterations); RRT through waypoints {}/3, guiding 1 leg {}/3, pose+guiding 1 leg {}/3",
            s("RRT-Connect"),
            s("bridge sampling"),
            s("CBiRRT guiding"),
            s("CBiRRT pose+guiding"),
            get(p, "CBiRRT pose+guiding")["median_iterations"].as_f64().unwrap(),
            s("RRT-Connect waypoints"),
            s("CBiRRT guiding 1 leg"),
            s("CBiRRT pose+guid. 1 leg"),
        );
        // With CBiRRT's step and 1000 iterations, the unconstrained planners fail and the
        // learned TSRs with their waypoints solve every trial; the waypoints alone help.
        assert!(s("RRT-Connect") <= 1 && s("bridge sampling") <= 1, "{p}: unconstrained planners should fail in 1000 iterations");
        assert_eq!(s("CBiRRT pose+guiding"), 3, "{p}: pose and guiding TSRs should solve every trial");
        assert!(s("CBiRRT guiding") >= s("RRT-Connect"));
        assert!(s("RRT-Connect waypoints") >= s("RRT-Connect"), "{p}: the demonstrated waypoints should not hurt");
    }
}

#[test]
fn learned_tsrs_carry_over_to_a_moved_hub_with_an_obstacle() {
    let d = user1();
    for perturb in ["moved", "both"] {
        let c = cells(&[
            "plan-bench",
            d.to_str().unwrap(),
            "--trials",
            "6",
            "--max-iterations",
            "400",
            "--time-limit",
            "300",
            "--perturb",
            perturb,
            "--variants",
            "pose-guiding",
            "--json",
        ]);
        for x in &c {
            println!("{perturb}: {} {}/6", x["primitive"], x["successes"]);
            assert!(x["successes"].as_u64().unwrap() >= 5, "{perturb}: {x}");
        }
    }
}

#[test]
fn learn_tsr_writes_the_chain_and_refuses_a_colliding_demonstration() {
    let d = user1();
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("screw_tsr.json");
    let (stdout, err, ok) = slhap(&["learn-tsr", d.to_str().unwrap(), "--primitive", "Screw", "--out", out.to_str().unwrap()]);
    assert!(ok, "{err}");
    println!("{stdout}");
    let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(j["primitive"], "Screw");
    let segments = j["tsr"]["guiding"].as_array().unwrap();
    assert!(segments.len() >= 2 && segments.iter().any(|g| !g["unbounded"].as_bool().unwrap()));
    // Push the nut 3 mm into the stud during its Screw: refused, naming the pose.
    let bad = Path::new(env!("CARGO_TARGET_TMPDIR")).join("tsr_bad");
    let _ = std::fs::remove_dir_all(&bad);
    std::fs::create_dir_all(&bad).unwrap();
    let mut demo = read_recording(d.join("main1_user1.mcap")).unwrap().demonstration;
    let span = demo.ground_truth.iter().find(|g| g.call.primitive == slhap_sim::task::Primitive::Screw).unwrap().clone();
    let k = demo.frame_index(&span.call.target).unwrap();
    let mid = (span.essential[0] + span.essential[1]) / 2.0;
    for f in demo.frames.iter_mut().filter(|f| (f.time - mid).abs() < 0.3) {
        if let Some(p) = f.poses[k].as_mut() {
            p.translation.vector.x += 0.003;
        }
    }
    write_demonstration(bad.join("main1_user1.mcap"), &demo).unwrap();
    let (_, err, ok) =
        slhap(&["learn-tsr", bad.to_str().unwrap(), "--primitive", "Screw", "--from", "ground-truth", "--out", out.to_str().unwrap()]);
    println!("{err}");
    assert!(!ok);
    assert!(err.contains("demonstrated pose") && err.contains("inside") && err.contains("expected a collision-free trajectory"), "{err}");
    assert!(err.contains(" stud ") && !err.contains("Object("), "the obstacle should be named: {err}");
    // A NaN in the nut's track is refused at the recorder, naming the frame.
    let mut demo = read_recording(d.join("main1_user1.mcap")).unwrap().demonstration;
    let f = demo.frames.iter().position(|f| f.time > mid).unwrap();
    demo.frames[f].poses[k].as_mut().unwrap().translation.vector.y = f64::NAN;
    let err = write_demonstration(bad.join("nan.mcap"), &demo).unwrap_err().to_string();
    println!("{err}");
    assert!(err.contains(&format!("frame {f} ")) && err.contains("not finite"), "{err}");
    // A core with a single tracked frame is refused.
    let mut demo = read_recording(d.join("main1_user1.mcap")).unwrap().demonstration;
    let mut kept = false;
    for fr in demo.frames.iter_mut().filter(|fr| fr.time >= span.start && fr.time <= span.end) {
        if kept {
            fr.poses[k] = None;
        }
        kept = true;
    }
    write_demonstration(bad.join("main1_user1.mcap"), &demo).unwrap();
    let (_, err, ok) =
        slhap(&["learn-tsr", bad.to_str().unwrap(), "--primitive", "Screw", "--from", "ground-truth", "--out", out.to_str().unwrap()]);
    println!("{err}");
    assert!(!ok && err.contains("1 frames of nut") && err.contains("expected at least 2"), "{err}");
}
