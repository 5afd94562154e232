//! Issue 7 acceptance: the relevance-template recommender (seed 002) on the work arena's move
//! demonstrations. With entropy and 3 demonstrations the expected template wins in ≥ 95 % of
//! draws in all four experiments (conditional entropy reported beside it); nDCG@3 rises with
//! more demonstrations; the youBot reaches the goal predicted from the winning template; the
//! importer path works end to end; entropies equal hand-computed values through the whole
//! feature path; bad input gives clear errors.

use slhap_learning::relevance::{Assessment, Demonstration, FeatureTable, FrameRoles, KnowledgeBase, Quantiser, RelevanceConfig, Snapshot};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_slhap")).args(args).output().expect("run slhap")
}

fn slhap(args: &[&str]) -> String {
    let out = run(args);
    assert!(out.status.success(), "slhap {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Runs slhap expecting a usage error (exit code 2); returns stderr.
fn refused(args: &[&str]) -> String {
    let out = run(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "slhap {args:?} should be refused: {err}");
    err
}

fn json(out: &str) -> serde_json::Value {
    serde_json::from_str(out).expect("JSON output")
}

fn tmp(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("relevance");
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn row<'a>(e: &'a serde_json::Value, n: u64, measure: &str) -> &'a serde_json::Value {
    e["rows"].as_array().unwrap().iter().find(|r| r["demonstrations"] == n && r["measure"] == measure).unwrap()
}

#[test]
fn experiments_pick_the_expected_template_ndcg_rises_and_the_youbot_reaches_the_goal() {
    let t = std::time::Instant::now();
    let r = json(&slhap(&["recommend", "--experiments", "--draws", "100", "--pool", "12", "--seed", "1", "--execute", "3", "--json"]));
    println!("recommend --experiments --draws 100 --execute 3: {:.1} s", t.elapsed().as_secs_f64());
    let exps = r["experiments"].as_array().unwrap();
    assert_eq!(exps.len(), 4);
    let (mut entropy, mut conditional) = (0.0, 0.0);
    for e in exps {
        let name = e["experiment"].as_str().unwrap();
        let h = row(e, 3, "entropy")["win_fraction"].as_f64().unwrap();
        let c = row(e, 3, "conditional")["win_fraction"].as_f64().unwrap();
        let n3: Vec<f64> = (2..=12).map(|n| row(e, n, "entropy")["mean_ndcg_at_3"].as_f64().unwrap()).collect();
        println!("{name:<14} 3 demos: entropy {:.0} %, conditional {:.0} %; nDCG@3 2..12: {n3:.2?}", 100.0 * h, 100.0 * c);
        assert!(h >= 0.95, "{name}: expected template won {h} of the draws with entropy and 3 demonstrations");
        assert!((0.0..=1.0).contains(&c));
        // nDCG@3 with 3 demonstrations, well above the seed's 60 %, and never worse with 12 than with 2.
        assert!(n3[1] >= 0.6, "{name}: nDCG@3 with 3 demonstrations {}", n3[1]);
        assert!(n3[10] >= n3[0] - 0.02, "{name}: nDCG@3 fell from {} (2 demos) to {} (12 demos)", n3[0], n3[10]);
        entropy += h / 4.0;
        conditional += c / 4.0;
    }
    let mean = |n: u64| exps.iter().map(|e| row(e, n, "entropy")["mean_ndcg_at_3"].as_f64().unwrap()).sum::<f64>() / 4.0;
    assert!(mean(12) > mean(2) && mean(3) > mean(2), "mean nDCG@3: 2 demos {}, 3 demos {}, 12 demos {}", mean(2), mean(3), mean(12));
    // The seed's finding: conditional entropy is the worse measure (62.8 % against 100 %).
    println!("all four, 3 demos: entropy {:.1} %, conditional entropy {:.1} %", 100.0 * entropy, 100.0 * conditional);
    assert!(conditional < entropy);
    // Execution: the goal of the winning template, from 3 new start states per experiment.
    let ex = r["execution"].as_array().unwrap();
    assert_eq!(ex.len(), 4);
    for x in ex {
        let (k, n) = (x["successes"].as_u64().unwrap(), x["trials"].as_array().unwrap().len() as u64);
        println!("{:<14} {} executed: {k}/{n}", x["experiment"].as_str().unwrap(), x["template"].as_str().unwrap());
        assert_eq!(n, 3);
        assert!(k + 1 >= n, "{}: {k}/{n} reached: {x}", x["experiment"]);
    }
}

/// Writes the start and end snapshots of a recording as the original recorder's two JSON lists.
fn write_original_json(mcap: &Path, initial: &Path, fin: &Path) {
    let rec = slhap_recorder::read::read_recording(mcap).unwrap();
    let mut starts = Vec::new();
    let mut ends = Vec::new();
    for s in &rec.demonstration.snapshots {
        let obj: serde_json::Map<String, serde_json::Value> = s.features.iter().map(|(k, v)| (k.clone(), serde_json::json!(v))).collect();
        match s.phase {
            slhap_sim::demonstration::SnapshotPhase::Start => starts.push(obj),
            slhap_sim::demonstration::SnapshotPhase::End => ends.push(obj),
        }
    }
    std::fs::write(initial, serde_json::to_string(&starts).unwrap()).unwrap();
    std::fs::write(fin, serde_json::to_string(&ends).unwrap()).unwrap();
}

/// A knowledge base of the arm joints and the base's absolute pose only, plus `extra` TOML.
fn small_kb(extra: &str) -> String {
    let mut kb = String::from("[[role]]\nname = \"base\"\ndefault = \"base_link\"\n\n[[role]]\nname = \"object_1\"\n\n");
    for j in 1..=5 {
        kb += &format!("[[feature]]\nname = \"arm_joint_{j}\"\nkind = \"value\"\nkey = \"arm_joint_{j}\"\n\n");
    }
    for (name, kind, field) in [
        ("base_x", "position", "axis = \"x\""),
        ("base_y", "position", "axis = \"y\""),
        ("base_qz", "orientation", "component = \"z\""),
        ("base_qw", "orientation", "component = \"w\""),
    ] {
        kb += &format!("[[feature]]\nname = \"{name}\"\nkind = \"{kind}\"\nframe = \"base\"\n{field}\n\n");
    }
    kb += "[[part]]\nname = \"arm\"\nmoved_if = [\"arm_joint_1\", \"arm_joint_2\", \"arm_joint_3\", \"arm_joint_4\", \"arm_joint_5\"]\n\n";
    kb += "[[part]]\nname = \"base\"\nmoved_if = [\"base_x\", \"base_y\"]\n\n";
    kb += "[[template]]\nname = \"arm_joints\"\npart = \"arm\"\nmetric = \"absolute\"\ntype = \"position\"\n";
    kb += "features = [\"arm_joint_1\", \"arm_joint_2\", \"arm_joint_3\", \"arm_joint_4\", \"arm_joint_5\"]\n\n";
    kb += "[[template]]\nname = \"base_absolute_pose\"\npart = \"base\"\nmetric = \"absolute\"\ntype = \"pose\"\n";
    kb += "features = [\"base_x\", \"base_y\", \"base_qz\", \"base_qw\"]\n\n";
    kb + extra
}

/// Imports the shipped snapshot files (tests/data, the original recorder's format) into `name`.
fn import_shipped(name: &str) -> PathBuf {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let out = tmp(name);
    let (initial, fin) = (data.join("snapshots_initial.json"), data.join("snapshots_final.json"));
    slhap(&["import-snapshots", initial.to_str().unwrap(), fin.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    out
}

#[test]
fn importer_path_gives_a_ranking_end_to_end() {
    // A generated recording, written out in the original JSON format, imported and ranked.
    let generated = tmp("import_source.mcap");
    slhap(&["generate-moves", "--experiment", "base-absolute", "--demos", "4", "--seed", "5", "--out", generated.to_str().unwrap()]);
    let (initial, fin, imported) = (tmp("initial.json"), tmp("final.json"), tmp("imported.mcap"));
    write_original_json(&generated, &initial, &fin);
    slhap(&["import-snapshots", initial.to_str().unwrap(), fin.to_str().unwrap(), "--out", imported.to_str().unwrap()]);
    let r = json(&slhap(&[
        "recommend",
        imported.to_str().unwrap(),
        "--role",
        "object_1=cube",
        "--role",
        "object_2=cylinder",
        "--experiment",
        "base-absolute",
        "--json",
    ]));
    let scores = r["ranking"]["scores"].as_array().unwrap();
    assert_eq!(scores.len(), 27);
    assert_eq!(r["demonstrations"], 4);
    assert_eq!(scores[0]["template"], "base_absolute_pose");
    assert_eq!(r["ndcg_at_1"], 1.0);
    let betas: Vec<f64> = scores.iter().map(|s| s["beta"].as_f64().unwrap()).collect();
    assert!(betas.windows(2).all(|w| w[0] <= w[1]), "ranked by β: {betas:?}");
    // The same demonstrations straight from the generated file rank the same.
    let direct = json(&slhap(&["recommend", generated.to_str().unwrap(), "--json"]));
    assert_eq!(direct["ranking"]["scores"][0]["template"], "base_absolute_pose");
    assert_eq!(direct["experiment"], "base-absolute");

    // The shipped snapshot files in the original format (arm joints, base and a cube; one
    // marker lost) with a knowledge base of what they record: the arm went to one posture.
    let shipped = import_shipped("shipped.mcap");
    let kb = tmp("small_kb.toml");
    std::fs::write(&kb, small_kb("")).unwrap();
    let out = slhap(&["recommend", shipped.to_str().unwrap(), "--kb", kb.to_str().unwrap()]);
    println!("{out}");
    let r = json(&slhap(&["recommend", shipped.to_str().unwrap(), "--kb", kb.to_str().unwrap(), "--json"]));
    assert_eq!(r["ranking"]["scores"][0]["template"], "arm_joints");
    assert_eq!(r["ranking"]["scores"].as_array().unwrap().len(), 2);
}

/// The committed files in the original recorder's format: 12 arm-relative demonstrations
/// (`generate-moves --seed 11`) written by tests/data/original_format.py (seed 11) with gaps,
/// or, with `complete`, without them. Returns (initial, final).
fn original_format(complete: bool) -> (String, String) {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/original_format");
    let p = if complete { "complete_" } else { "" };
    (d.join(format!("{p}initial.json")).display().to_string(), d.join(format!("{p}final.json")).display().to_string())
}

fn import_original(complete: bool, out: &str) -> String {
    let (initial, fin) = original_format(complete);
    let out = tmp(out).display().to_string();
    slhap(&["import-snapshots", &initial, &fin, "--out", &out]);
    out
}

/// The expected template's win fraction with 3 demonstrations over 400 draws, per measure.
fn wins_with_three(file: &str, rule: &str) -> (f64, f64) {
    let d =
        json(&slhap(&["recommend", file, "--counts", "3", "--draws", "400", "--experiment", "arm-relative", "--gap-rule", rule, "--json"]));
    let f = |m: &str| d["rows"].as_array().unwrap().iter().find(|r| r["measure"] == m).unwrap()["win_fraction"].as_f64().unwrap();
    (f("entropy"), f("conditional"))
}

#[test]
fn original_format_files_import_and_rank_as_they_are_for_every_demonstration_count() {
    // Issue 17: a string `state` field, 7-number poses, objects named like the roles, objects,
    // joints and links missing from some snapshots; no hand edits and no --role.
    let gaps = import_original(false, "original_gaps.mcap");
    let (initial, fin) = original_format(false);
    let summary = slhap(&["import-snapshots", &initial, &fin, "--out", &tmp("original_again.mcap").display().to_string()]);
    assert!(summary.contains("kept as labels (not numbers): state"), "{summary}");
    assert!(summary.contains("object_1_x: 2 of 24 snapshots (demonstration 0 start, 5 end)"), "{summary}");
    assert!(summary.contains("knowledge-base role object_1: recorded as `object_1`"), "{summary}");
    for n in 2..=12 {
        let r = json(&slhap(&["recommend", &gaps, "--demos", &n.to_string(), "--json"]));
        assert_eq!(r["demonstrations"], n);
        assert_eq!((r["roles"]["object_1"].as_str(), r["roles"]["object_2"].as_str()), (Some("object_1"), Some("object_2")));
        let scores = r["ranking"]["scores"].as_array().unwrap();
        assert_eq!(scores.len(), 27);
        assert_eq!(scores[0]["rankable"], true, "{n} demonstrations");
        if n == 12 {
            assert_eq!(scores[0]["template"], "arm_relative_pose_object_1");
            // Demonstration 5's joints were not published at its start: the joints template is
            // scored on the other 11, and the output says so.
            let joints = scores.iter().find(|s| s["template"] == "arm_joints").unwrap();
            assert_eq!(joints["demonstrations"], 11);
            assert_eq!(r["ranking"]["carried"].as_array().unwrap().len(), 4);
        }
    }
    // Draws over the file, per count, without labels: the winner's frequency.
    let d = json(&slhap(&["recommend", &gaps, "--counts", "2..12", "--draws", "20", "--json"]));
    let rows = d["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 22);
    assert!(d["expected"].is_null() && rows[0]["win_fraction"].is_null());
    let last = &rows[20];
    assert_eq!((last["demonstrations"].as_u64(), last["measure"].as_str()), (Some(12), Some("entropy")));
    assert_eq!((last["winners"][0]["template"].as_str(), last["top_fraction"].as_f64()), (Some("arm_relative_pose_object_1"), Some(1.0)));
    let text = slhap(&["recommend", &gaps, "--counts", "2,3", "--draws", "20"]);
    assert!(text.contains("20 random draws per count") && text.contains("most frequent winner"), "{text}");
    let e = refused(&["recommend", &gaps, "--counts", "2..13"]);
    assert!(e.contains("--counts `2..13`: 13 is outside 2 to 12"), "{e}");
    // And its plot.
    let svg = tmp("original_curve.svg");
    slhap(&["plot", "relevance", "--recording", &gaps, "--counts", "2..4", "--draws", "10", "--out", svg.to_str().unwrap()]);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("arm_relative_pose_object_1"));
}

#[test]
fn missing_values_cost_little_against_the_same_demonstrations_without_gaps() {
    // Issue 17 acceptance 2 on the committed file (seed 11, the seed the gap rule was chosen
    // on): with 3 demonstrations the expected template's wins with gaps beside the same
    // demonstrations without them, and beside the rule without carrying still objects' poses.
    let gaps = import_original(false, "gaps_for_draws.mcap");
    let complete = import_original(true, "complete_for_draws.mcap");
    let (full, _) = wins_with_three(&complete, "carry");
    let (carry, _) = wins_with_three(&gaps, "carry");
    let (plain, _) = wins_with_three(&gaps, "plain");
    println!("3 demonstrations, entropy: complete {full:.3}, gaps with carry {carry:.3}, gaps plain {plain:.3}");
    // Measured at this commit: 0.950, 0.938 and 0.855 (all 220 subsets: 0.964 and 0.945).
    assert!(full >= 0.93, "complete {full}");
    assert!(carry >= 0.92, "gaps {carry}");
    assert!(full - carry <= 0.05, "complete {full}, gaps {carry}");
    assert!(carry > plain, "carrying still poses should help: {carry} vs {plain}");
}

#[test]
fn original_format_bad_input_names_the_file_the_demonstration_and_the_field() {
    let (initial, fin) = original_format(false);
    let read = |p: &str| -> Vec<serde_json::Value> { serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap() };
    let write = |name: &str, v: &[serde_json::Value]| -> String {
        let p = tmp(name);
        std::fs::write(&p, serde_json::to_string(v).unwrap()).unwrap();
        p.display().to_string()
    };
    let out = tmp("bad_original.mcap").display().to_string();
    let starts = read(&initial);
    // A snapshot count mismatch between the two files.
    let short = write("short_final.json", &read(&fin)[..11]);
    let e = refused(&["import-snapshots", &initial, &short, "--out", &out]);
    assert!(e.contains(&format!("{initial} has 12 demonstrations but {short} has 11")), "{e}");
    // A non-numeric value in a numeric field.
    let mut v = starts.clone();
    v[4]["object_1_x"] = serde_json::json!("0.71 m");
    let bad = write("text_value_initial.json", &v);
    let e = refused(&["import-snapshots", &bad, &fin, "--out", &out]);
    assert!(e.contains(&format!("{bad}: demonstration 4, feature `object_1_x` is a string, expected a number or null")), "{e}");
    // A state label that contradicts its file.
    let mut v = starts;
    v[7]["state"] = serde_json::json!("final");
    let bad = write("final_in_initial.json", &v);
    let e = refused(&["import-snapshots", &bad, &fin, "--out", &out]);
    assert!(e.contains(&format!("{bad}: demonstration 7, field `state` is \"final\", expected")), "{e}");
    assert!(!Path::new(&out).exists(), "nothing is written for refused input");
}

#[test]
fn bad_input_is_refused_with_errors_naming_what_is_wrong() {
    let shipped = import_shipped("shipped_bad.mcap");
    let file = shipped.to_str().unwrap();
    // Fewer than two demonstrations.
    let e = refused(&["recommend", file, "--demos", "1"]);
    assert!(e.contains("--demos 1: expected 2 to 3"), "{e}");
    let one = tmp("one_demo.mcap");
    slhap(&["generate-moves", "--experiment", "arm-absolute", "--demos", "1", "--seed", "2", "--out", one.to_str().unwrap()]);
    let e = refused(&["recommend", one.to_str().unwrap()]);
    assert!(e.contains("1 demonstration(s), the recommender needs at least 2"), "{e}");
    // Features missing from snapshots rank on what is there: the shipped knowledge base needs
    // the tool tip, which these files do not record, so every arm template but the joints is
    // listed as not rankable; the cube's lost marker (demonstration 1's end, from 0) is taken from that
    // demonstration's start, since the knowledge base's objects are still during a move.
    let r = json(&slhap(&["recommend", file, "--role", "object_1=cube", "--role", "object_2=cube", "--json"]));
    let scores = r["ranking"]["scores"].as_array().unwrap();
    let tool_tip = scores.iter().find(|s| s["template"] == "arm_absolute_pose").unwrap();
    assert_eq!((tool_tip["rankable"].as_bool(), tool_tip["demonstrations"].as_u64()), (Some(false), Some(0)));
    assert!(tool_tip["beta"].is_null());
    assert_eq!(scores[0]["rankable"], true);
    assert_eq!(r["ranking"]["carried"][0]["frame"], "cube");
    assert_eq!(
        (r["ranking"]["carried"][0]["demonstration"].as_u64(), r["ranking"]["carried"][0]["phase"].as_str()),
        (Some(1), Some("end"))
    );
    let text = slhap(&["recommend", file, "--role", "object_1=cube", "--role", "object_2=cube"]);
    assert!(text.contains("not rankable: a feature seen in 0 demonstration(s)"), "{text}");
    assert!(text.contains("poses of still objects taken from the demonstration's other snapshot: cube in 1 end"), "{text}");
    // Without carrying, the cube templates are scored on the 2 demonstrations that have it.
    let kb = tmp("kb_with_cube.toml");
    let cube = "[[feature]]\nname = \"base_cube\"\nkind = \"distance\"\nframe = \"base\"\nother = \"object_1\"\nplanar = true\n\n[[template]]\nname = \"near_cube\"\npart = \"base\"\nmetric = \"relative\"\ntype = \"position\"\nfeatures = [\"base_cube\"]\n";
    std::fs::write(&kb, small_kb(cube)).unwrap();
    let r = json(&slhap(&["recommend", file, "--kb", kb.to_str().unwrap(), "--role", "object_1=cube", "--json"]));
    let near = r["ranking"]["scores"].as_array().unwrap().iter().find(|s| s["template"] == "near_cube").unwrap().clone();
    assert_eq!((near["demonstrations"].as_u64(), near["rankable"].as_bool()), (Some(2), Some(true)));
    let e = refused(&["recommend", file, "--gap-rule", "guess"]);
    assert!(e.contains("--gap-rule `guess`: expected carry, correct or plain"), "{e}");
    // A knowledge base whose template names an unknown feature: the file, the template and the feature.
    let bad = tmp("kb_unknown_feature.toml");
    std::fs::write(&bad, small_kb(&cube.replace("features = [\"base_cube\"]", "features = [\"base_cube\", \"base_colour\"]"))).unwrap();
    let e = refused(&["recommend", file, "--kb", bad.to_str().unwrap()]);
    assert!(e.contains(bad.to_str().unwrap()) && e.contains("template 'near_cube' names unknown feature 'base_colour'"), "{e}");
    // Other arguments.
    assert!(refused(&["recommend", file, "--measure", "mutual"]).contains("--measure `mutual`"));
    assert!(refused(&["recommend", file, "--role", "cube"]).contains("--role `cube`: expected ROLE=FRAME"));
    assert!(refused(&["recommend", file, "--execute", "3"]).contains("--execute needs --experiments"));
    assert!(refused(&["recommend", "--experiments", "--pool", "1"]).contains("--pool 1"));
}

fn snapshot(values: &[(&str, f64)]) -> Snapshot {
    let mut s = Snapshot::new();
    for (k, v) in values {
        s.set(*k, *v);
    }
    s
}

#[test]
fn entropies_equal_hand_computed_values_through_the_feature_path() {
    // Four demonstrations of five joint readings; 9 plain bins over each feature's range.
    // joint 1: starts 0, 0.9, 1.8, 2.7 (bins 0, 3, 6, 8 of width 0.3), ends 1.8 ×3 and 0:
    //          H(e) = H(3/4, 1/4) = 0.811 bit; every start bin distinct, H(e|s) = 0.
    // joint 2: never changes: H = H(e|s) = 0, fails stages 1 and 2 (cost 2).
    // joint 3: starts 0, 0, 1, 1, ends 0, 1, 0, 1: independent, H(e) = H(e|s) = 1.
    // joint 4: starts 0, 0, 0, 0.9, ends 0.9, 0.9, 0, 0.9 (bins 0/8 of width 0.1):
    //          H(e) = 0.811; H(e|s) = 3/4 · H(2/3, 1/3) = 0.689 (start bin 8 is determined).
    // joint 5: empty bins between two clusters: starts 0, 0.1, 0.2, 0.3; ends 9 ×4: H = 0.
    let s = [[0.0, 0.5, 0.0, 0.0, 0.0], [0.9, 0.5, 0.0, 0.0, 0.1], [1.8, 0.5, 1.0, 0.0, 0.2], [2.7, 0.5, 1.0, 0.9, 0.3]];
    let e = [[1.8, 0.5, 0.0, 0.9, 9.0], [1.8, 0.5, 1.0, 0.9, 9.0], [1.8, 0.5, 0.0, 0.0, 9.0], [0.0, 0.5, 1.0, 0.9, 9.0]];
    let names = ["arm_joint_1", "arm_joint_2", "arm_joint_3", "arm_joint_4", "arm_joint_5"];
    let demos: Vec<Demonstration> = (0..4)
        .map(|i| Demonstration {
            start: snapshot(&names.iter().zip(s[i]).map(|(n, v)| (*n, v)).collect::<Vec<_>>()),
            end: snapshot(&names.iter().zip(e[i]).map(|(n, v)| (*n, v)).collect::<Vec<_>>()),
        })
        .collect();
    let kb = KnowledgeBase::from_toml_str(&small_kb("").replace("[\"base_x\", \"base_y\"]", "[]").replace(
        "[[template]]\nname = \"base_absolute_pose\"\npart = \"base\"\nmetric = \"absolute\"\ntype = \"pose\"\nfeatures = [\"base_x\", \"base_y\", \"base_qz\", \"base_qw\"]\n\n",
        "",
    ))
    .unwrap();
    let table = FeatureTable::compute(&kb, &FrameRoles::new(), &demos).unwrap();
    let config = RelevanceConfig { quantiser: Quantiser { bins: 9, shifts: 1 }, ..RelevanceConfig::default() };
    let a = Assessment::new(&kb, &table, &config).unwrap();
    let h = |p: f64| -(p * p.log2() + (1.0 - p) * (1.0 - p).log2());
    let want = [(h(0.75), 0.0), (0.0, 0.0), (1.0, 1.0), (h(0.75), 0.75 * h(2.0 / 3.0)), (0.0, 0.0)];
    for (name, (he, hes)) in names.iter().zip(want) {
        let f = a.feature(name).unwrap();
        println!("{name}: H(e) {:.4} (hand {he:.4}), H(e|s) {:.4} (hand {hes:.4})", f.entropy, f.conditional_entropy);
        assert!((f.entropy - he).abs() < 1e-12, "{name}: H(e) {} vs {he}", f.entropy);
        assert!((f.conditional_entropy - hes).abs() < 1e-12, "{name}: H(e|s) {} vs {hes}", f.conditional_entropy);
    }
    let still = a.feature("arm_joint_2").unwrap();
    assert!(!still.changed && !still.converged);
    assert_eq!(still.cost(slhap_learning::relevance::Measure::Entropy), 2.0);
}

#[test]
fn plot_relevance_writes_both_figures() {
    let (bars, grid) = (tmp("ndcg.svg"), tmp("grid.svg"));
    slhap(&["plot", "relevance", "--out", bars.to_str().unwrap(), "--grid", grid.to_str().unwrap(), "--draws", "2", "--pool", "4"]);
    for (f, needle) in [(&bars, "nDCG@3"), (&grid, "cond. entropy")] {
        let svg = std::fs::read_to_string(f).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains(needle), "{}", f.display());
    }
}
